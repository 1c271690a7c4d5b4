cmake_minimum_required(VERSION 3.25)
project(GestureLab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GESTURELAB_WERROR "Treat warnings as errors" OFF)
option(GESTURELAB_SANITIZE "Build with ASan + UBSan" OFF)
option(GESTURELAB_SANITIZE_THREAD "Build with ThreadSanitizer" OFF)
option(GESTURELAB_BUILD_TESTS "Build the test suites" ON)

# Warnings and sanitizers are attached to every project target through this interface target.
add_library(gesturelab_options INTERFACE)
add_library(gesturelab::options ALIAS gesturelab_options)
target_compile_options(gesturelab_options INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${GESTURELAB_WERROR}>:-Werror>)
if(GESTURELAB_SANITIZE)
  target_compile_options(gesturelab_options INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(gesturelab_options INTERFACE -fsanitize=address,undefined)
endif()
if(GESTURELAB_SANITIZE_THREAD)
  if(GESTURELAB_SANITIZE)
    message(FATAL_ERROR "GESTURELAB_SANITIZE_THREAD and GESTURELAB_SANITIZE exclude each other")
  endif()
  target_compile_options(gesturelab_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(gesturelab_options INTERFACE -fsanitize=thread)
endif()

# The built-in data (synth/data_dir.h has the layout): the installed directory's entries and
# the source files or folders they come from. An install puts them in PREFIX/share/gesturelab,
# next to PREFIX/bin/gesturelab; the build tree stages the same layout in BUILD/share/gesturelab
# (symbolic links into the source tree, so they follow every edit) next to BUILD/gesturelab.
# The executable looks for either relative to itself (cli/data_lookup.h).
set(GESTURELAB_DATA_DESTINATION share/gesturelab)
set(GESTURELAB_DATA_ENTRIES lexicon presets.xml agents utterances sets)
set(GESTURELAB_DATA_SOURCES synth/data/lexicon synth/data/presets.xml stimuli/data/agents
    stimuli/data/utterances stimuli/sets)
# The study runner's participant pages (gesturelab study serve).
list(APPEND GESTURELAB_DATA_ENTRIES web)
list(APPEND GESTURELAB_DATA_SOURCES study/web)
set(GESTURELAB_STAGED_DATA "${PROJECT_BINARY_DIR}/${GESTURELAB_DATA_DESTINATION}")
file(MAKE_DIRECTORY "${GESTURELAB_STAGED_DATA}")
foreach(entry source IN ZIP_LISTS GESTURELAB_DATA_ENTRIES GESTURELAB_DATA_SOURCES)
  file(CREATE_LINK "${PROJECT_SOURCE_DIR}/${source}" "${GESTURELAB_STAGED_DATA}/${entry}"
       SYMBOLIC)
  if(IS_DIRECTORY "${PROJECT_SOURCE_DIR}/${source}")
    install(DIRECTORY "${source}/" DESTINATION "${GESTURELAB_DATA_DESTINATION}/${entry}")
  else()
    install(FILES "${source}" DESTINATION "${GESTURELAB_DATA_DESTINATION}")
  endif()
endforeach()
install(FILES README.md DESTINATION share/doc/gesturelab)
install(DIRECTORY docs/ DESTINATION share/doc/gesturelab FILES_MATCHING PATTERN "*.md")

find_package(glm REQUIRED)
find_package(pugixml REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)

add_subdirectory(base)
add_subdirectory(synth)
add_subdirectory(render)
add_subdirectory(stimuli)
add_subdirectory(study)
add_subdirectory(analysis)
add_subdirectory(cli)

# `cpack -G DEB` in the build directory: gesturelab_VERSION_ARCH.deb installing /usr/bin/gesturelab
# and /usr/share/gesturelab; Depends from dpkg-shlibdeps plus the label font's package.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME gesturelab)
set(CPACK_PACKAGE_VENDOR GestureLab)
set(CPACK_PACKAGE_CONTACT "GestureLab maintainers <gesturelab@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "expressive gesture synthesis (GRETA model) with an offscreen renderer")
string(CONCAT CPACK_DEBIAN_PACKAGE_DESCRIPTION
       "Synthesizes communicative gestures from APML utterances with the expressivity model of\n"
       "Hartmann, Mancini and Pelachaud (GRETA), exports them as JSON, BVH and MPEG-4 BAP and\n"
       "renders them offscreen to MP4 clips with their flite speech.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The libraries the render layer opens at run time (libOSMesa, libav; render/CMakeLists.txt),
# which dpkg-shlibdeps cannot see in the executable, are named here.
get_property(gesturelab_runtime_packages GLOBAL PROPERTY GESTURELAB_RUNTIME_PACKAGES)
list(REMOVE_DUPLICATES gesturelab_runtime_packages)
list(PREPEND gesturelab_runtime_packages fonts-dejavu-core)
list(JOIN gesturelab_runtime_packages ", " CPACK_DEBIAN_PACKAGE_DEPENDS)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
include(CPack)

if(GESTURELAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
