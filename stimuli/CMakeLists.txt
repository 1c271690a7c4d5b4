# gesturelab::stimuli — stimulus sets: the set format, expansion, content hashes, the builder,
# the manifest and the preview page (docs/design.md "Modules").
find_package(OpenSSL REQUIRED)
find_package(Threads REQUIRED)
add_library(gesturelab_stimuli
  error.cpp
  sha256.cpp
  set.cpp
  expand.cpp
  manifest.cpp
  preview.cpp
  build.cpp
  merge.cpp
)
add_library(gesturelab::stimuli ALIAS gesturelab_stimuli)
target_include_directories(gesturelab_stimuli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gesturelab_stimuli
  PUBLIC gesturelab::synth gesturelab::render gesturelab::options
  PRIVATE gesturelab::base pugixml::pugixml nlohmann_json::nlohmann_json OpenSSL::Crypto
          Threads::Threads)
