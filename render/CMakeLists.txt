# gesturelab::render — offscreen OpenGL (OSMesa or EGL surfaceless) body renderer, libav encoder,
# composites, stills.
pkg_check_modules(OSMESA REQUIRED osmesa)
# glvnd's libEGL only: it exports no gl* functions, so the renderer's gl* calls stay libOSMesa's
# (Mesa's shared glapi, which serves both backends; see gl_context.cpp). Do not link libOpenGL
# or libGL here.
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
# GLOBAL: the tests that read videos with libav themselves link it (tests/CMakeLists.txt).
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET GLOBAL libavcodec libavformat libavutil libswscale libswresample)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)

# libOSMesa and libav are compiled against but not linked: the render layer opens them at run
# time (render/shared_library.h), so that commands which neither render nor encode do not pay
# their dynamic linking (about 0.18 s). It opens them by the sonames of the libraries found here,
# the ones the headers belong to; the Debian package depends on their packages explicitly
# (dpkg-shlibdeps cannot see them).
function(gesturelab_runtime_library out_define library_path)
  execute_process(COMMAND "${CMAKE_OBJDUMP}" -p "${library_path}" OUTPUT_VARIABLE dump
                  RESULT_VARIABLE rc ERROR_QUIET)
  if(NOT rc EQUAL 0 OR NOT dump MATCHES "SONAME +([^ \n]+)")
    message(FATAL_ERROR "cannot read the SONAME of ${library_path} with ${CMAKE_OBJDUMP}")
  endif()
  set(${out_define} "${CMAKE_MATCH_1}" PARENT_SCOPE)
  file(REAL_PATH "${library_path}" real)
  execute_process(COMMAND dpkg-query -S "${real}" OUTPUT_VARIABLE owner RESULT_VARIABLE rc
                  ERROR_QUIET)
  if(rc EQUAL 0 AND owner MATCHES "^([^:]+)")
    set_property(GLOBAL APPEND PROPERTY GESTURELAB_RUNTIME_PACKAGES "${CMAKE_MATCH_1}")
  endif()
endfunction()
set(runtime_sonames)
gesturelab_runtime_library(soname "${OSMESA_LINK_LIBRARIES}")
list(APPEND runtime_sonames GESTURELAB_OSMESA_SONAME="${soname}")
foreach(lib avcodec avformat avutil swresample)
  set(path)
  foreach(candidate IN LISTS LIBAV_LINK_LIBRARIES)
    if(candidate MATCHES "/lib${lib}\\.so$")
      set(path "${candidate}")
    endif()
  endforeach()
  if(NOT path)
    message(FATAL_ERROR "pkg-config found no lib${lib}.so among ${LIBAV_LINK_LIBRARIES}")
  endif()
  gesturelab_runtime_library(soname "${path}")
  string(TOUPPER "${lib}" upper)
  list(APPEND runtime_sonames GESTURELAB_${upper}_SONAME="${soname}")
endforeach()
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)

add_library(gesturelab_render
  error.cpp
  shared_library.cpp
  gl_api.cpp
  libav_api.cpp
  gl_context.cpp
  gl_context_osmesa.cpp
  gl_context_egl.cpp
  mesh.cpp
  renderer.cpp
  renderer_frame.cpp
  image.cpp
  encoder.cpp
  yuv.cpp
  composite.cpp
  clip.cpp
  stills.cpp
  decoder.cpp
)
add_library(gesturelab::render ALIAS gesturelab_render)
# The RGBA -> yuv420p loops are written for the vectoriser, which GCC's -O2 cost model ("very
# cheap") does not apply to them: 0.86 ms a 640x480 frame instead of 0.34.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(yuv.cpp PROPERTIES COMPILE_OPTIONS "-fvect-cost-model=dynamic")
endif()
target_include_directories(gesturelab_render PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(gesturelab_render PRIVATE GL_GLEXT_PROTOTYPES ${runtime_sonames}
  GESTURELAB_FONT_FILE="/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf")
# The headers of the run-time libraries (tests that call GL or libav include them too).
target_include_directories(gesturelab_render SYSTEM PUBLIC ${OSMESA_INCLUDE_DIRS} ${LIBAV_INCLUDE_DIRS})
target_link_libraries(gesturelab_render
  PUBLIC gesturelab::synth gesturelab::options
  PRIVATE gesturelab::base PkgConfig::EGL PkgConfig::FREETYPE PNG::PNG Threads::Threads
          ${CMAKE_DL_LIBS})
