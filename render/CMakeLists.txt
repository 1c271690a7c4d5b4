# gesturelab::render — offscreen OpenGL (OSMesa or EGL surfaceless) body renderer, libav encoder,
# composites, stills.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# glvnd's libEGL only: it exports no gl* functions, so the renderer's gl* calls stay libOSMesa's
# (Mesa's shared glapi, which serves both backends; see gl_context.cpp). Do not link libOpenGL
# or libGL here.
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale libswresample)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)

add_library(gesturelab_render
  error.cpp
  gl_context.cpp
  gl_context_osmesa.cpp
  gl_context_egl.cpp
  mesh.cpp
  renderer.cpp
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
target_compile_definitions(gesturelab_render PRIVATE GL_GLEXT_PROTOTYPES
  GESTURELAB_FONT_FILE="/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf")
target_link_libraries(gesturelab_render
  PUBLIC gesturelab::synth gesturelab::options
  PRIVATE gesturelab::base PkgConfig::OSMESA PkgConfig::EGL PkgConfig::LIBAV PkgConfig::FREETYPE
          PNG::PNG Threads::Threads)
