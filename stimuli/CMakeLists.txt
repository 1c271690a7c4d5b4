# gesturelab::stimuli — stimulus sets: the set format, expansion, content hashes, the builder,
# the manifest and the preview page (docs/design.md "Modules").
find_package(OpenSSL REQUIRED)
find_package(Threads REQUIRED)
# gesturelab::stimuli_manifest — the manifest (manifest.h) and the layer's error type alone, for
# the study runner, which reads built sets but never builds one (docs/design.md "Modules").
add_library(gesturelab_stimuli_manifest difference_json.cpp error.cpp manifest.cpp)
add_library(gesturelab::stimuli_manifest ALIAS gesturelab_stimuli_manifest)
target_include_directories(gesturelab_stimuli_manifest PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gesturelab_stimuli_manifest PUBLIC gesturelab::synth
                      PRIVATE gesturelab::base nlohmann_json::nlohmann_json)

add_library(gesturelab_stimuli
  sha256.cpp
  set.cpp
  expand.cpp
  preview.cpp
  build.cpp
  build_plan.cpp
  build_state.cpp
  merge.cpp
)
add_library(gesturelab::stimuli ALIAS gesturelab_stimuli)
target_include_directories(gesturelab_stimuli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gesturelab_stimuli
  PUBLIC gesturelab::stimuli_manifest gesturelab::synth gesturelab::render gesturelab::options
  PRIVATE gesturelab::base pugixml::pugixml nlohmann_json::nlohmann_json OpenSSL::Crypto
          Threads::Threads)
