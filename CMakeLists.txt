cmake_minimum_required(VERSION 3.25)
project(GestureLab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GESTURELAB_WERROR "Treat warnings as errors" OFF)
option(GESTURELAB_SANITIZE "Build with ASan + UBSan" OFF)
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

# Where the built-in data (lexicon, presets, agents, utterances) lives; overridable at run time
# with $GESTURELAB_DATA.
set(GESTURELAB_SOURCE_DATA "${CMAKE_CURRENT_SOURCE_DIR}")

find_package(glm REQUIRED)
find_package(pugixml REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)

add_subdirectory(base)
add_subdirectory(synth)
add_subdirectory(render)
add_subdirectory(cli)

if(GESTURELAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
