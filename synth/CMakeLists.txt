# gesturelab::synth — the pure synthesis core (docs/design.md): no GL, video, HTTP or SQL here.
find_library(FLITE_LIB flite REQUIRED)
find_library(FLITE_USENGLISH_LIB flite_usenglish REQUIRED)
find_library(FLITE_CMULEX_LIB flite_cmulex REQUIRED)
find_library(FLITE_VOICE_LIB flite_cmu_us_slt REQUIRED)
find_path(FLITE_INCLUDE_DIR flite/flite.h REQUIRED)

add_library(gesturelab_synth
  error.cpp
  data_dir.cpp
  xml_reader.cpp
  expressivity.cpp
  model.cpp
  agent.cpp
  apml.cpp
  speech.cpp
  gesture_lang.cpp
  gesture_lang_tokens.cpp
  lexicon.cpp
  sectors.cpp
  tcb.cpp
  ik.cpp
  camera.cpp
  compare.cpp
  skeleton.cpp
  joint_limits.cpp
  planning.cpp
  gesture_planner.cpp
  motor_planner.cpp
  idle.cpp
  interpolator.cpp
  synthesize.cpp
  features.cpp
  signature.cpp
  export_common.cpp
  export_json.cpp
  export_bvh.cpp
  export_bap.cpp
  file_io.cpp
)
add_library(gesturelab::synth ALIAS gesturelab_synth)
target_include_directories(gesturelab_synth PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(gesturelab_synth SYSTEM PRIVATE ${FLITE_INCLUDE_DIR})
target_link_libraries(gesturelab_synth
  PUBLIC glm::glm nlohmann_json::nlohmann_json gesturelab::options
  PRIVATE gesturelab::base pugixml::pugixml ${FLITE_VOICE_LIB} ${FLITE_CMULEX_LIB} ${FLITE_USENGLISH_LIB} ${FLITE_LIB} m)
