find_package(GTest REQUIRED)
include(GoogleTest)

# The tests read the built-in data from the build tree's staged data directory (the installed
# layout) and the documents from the source tree: tests/test_data.h.
function(gesturelab_test_data target)
  target_compile_definitions(${target} PRIVATE GESTURELAB_TEST_DATA="${GESTURELAB_STAGED_DATA}"
                             GESTURELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

add_executable(base_tests base/file_io_test.cpp base/html_test.cpp base/iso_time_test.cpp
                          base/sqlite_file_test.cpp)
target_link_libraries(base_tests PRIVATE gesturelab::base GTest::gtest_main gesturelab::options)
gtest_discover_tests(base_tests PROPERTIES LABELS base DISCOVERY_TIMEOUT 60)

add_executable(synth_tests
  synth/expressivity_test.cpp
  synth/agent_test.cpp
  synth/apml_test.cpp
  synth/speech_test.cpp
  synth/gesture_lang_test.cpp
  synth/lexicon_test.cpp
  synth/tcb_test.cpp
  synth/ik_test.cpp
  synth/skeleton_test.cpp
  synth/bvh_test.cpp
  synth/bap_test.cpp
  synth/planner_test.cpp
  synth/sync_test.cpp
  synth/manipulation_test.cpp
  synth/paper_examples_test.cpp
  synth/paper2005_test.cpp
  synth/signature_test.cpp
  synth/json_test.cpp
  synth/camera_test.cpp
  synth/compare_test.cpp
  synth/joint_limits_test.cpp
  synth/geometry_test.cpp
  synth/idle_test.cpp
)
target_link_libraries(synth_tests PRIVATE gesturelab::synth GTest::gtest_main GTest::gmock gesturelab::options)
gesturelab_test_data(synth_tests)
gtest_discover_tests(synth_tests PROPERTIES LABELS synth DISCOVERY_TIMEOUT 60)

add_executable(render_tests
  render/renderer_test.cpp
  render/gl_context_test.cpp
  render/image_test.cpp
  render/encoder_test.cpp
  render/composite_test.cpp
  render/clip_test.cpp
  render/yuv_test.cpp
  render/decoder_test.cpp
  render/shared_library_test.cpp
)
# libav directly too: the tests read back and compare what the render layer wrote with it.
target_link_libraries(render_tests PRIVATE gesturelab::render gesturelab::base PkgConfig::LIBAV
                      GTest::gtest_main gesturelab::options)
gesturelab_test_data(render_tests)
# llvmpipe rasterizes on the calling thread, as the executable has it (cli/main.cpp): with its
# worker threads still alive at exit, LeakSanitizer's tracer can die (a race, not a leak).
gtest_discover_tests(render_tests PROPERTIES LABELS render ENVIRONMENT LP_NUM_THREADS=0
                     DISCOVERY_TIMEOUT 60)

# Stimulus sets without rendering, one file per unit: the set format, expansion and hashes, the
# builder's shards, plan and dry run, the manifest, check and merge.
add_executable(stimuli_tests stimuli/set_test.cpp stimuli/expand_test.cpp stimuli/build_test.cpp
               stimuli/manifest_test.cpp stimuli/merge_test.cpp)
target_link_libraries(stimuli_tests PRIVATE gesturelab::stimuli GTest::gtest_main gesturelab::options)
gesturelab_test_data(stimuli_tests)
gtest_discover_tests(stimuli_tests PROPERTIES LABELS stimuli DISCOVERY_TIMEOUT 60)

# The command line's pieces: the data directory lookup.
add_executable(cli_tests cli/data_lookup_test.cpp)
target_link_libraries(cli_tests PRIVATE gesturelab::cli GTest::gtest_main gesturelab::options)
gesturelab_test_data(cli_tests)
gtest_discover_tests(cli_tests PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

# The analysis statistics against scipy's values (tests/analysis/fixtures/) and their invariants.
add_executable(analysis_tests analysis/stats_test.cpp)
target_link_libraries(analysis_tests PRIVATE gesturelab::analysis_stats GTest::gtest_main
                      gesturelab::options)
gesturelab_test_data(analysis_tests)
gtest_discover_tests(analysis_tests PROPERTIES LABELS analysis DISCOVERY_TIMEOUT 60)

# The analysis from the database to the report (reference values from make_reference.py, the
# read-only reader's errors, the report files) and the study database writer and simulation.
find_package(OpenSSL REQUIRED)
find_package(SQLite3 REQUIRED)
add_executable(analysis_report_tests
  analysis/reference_test.cpp
  analysis/database_test.cpp
  analysis/store_test.cpp
  analysis/report_test.cpp
  analysis/model_test.cpp
)
target_link_libraries(analysis_report_tests PRIVATE gesturelab::analysis gesturelab::study
                      gesturelab::study_runner gesturelab::base SQLite::SQLite3 OpenSSL::Crypto
                      nlohmann_json::nlohmann_json GTest::gtest_main gesturelab::options)
target_include_directories(analysis_report_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gesturelab_test_data(analysis_report_tests)
gtest_discover_tests(analysis_report_tests PROPERTIES LABELS analysis DISCOVERY_TIMEOUT 60)

# Command-line behaviour, exercised through the real executable.
add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:gesturelab>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli PROPERTIES LABELS cli)
add_test(NAME render_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/render_cli_test.sh
         $<TARGET_FILE:gesturelab> ${PROJECT_SOURCE_DIR})
set_tests_properties(render_cli PROPERTIES LABELS "cli;render")
# `gesturelab study simulate` and `gesturelab analyze` through the executable.
add_test(NAME analyze_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/analyze_cli_test.sh
         $<TARGET_FILE:gesturelab> ${PROJECT_SOURCE_DIR})
set_tests_properties(analyze_cli PROPERTIES LABELS "cli;analysis")
# `gesturelab study serve --study` and `gesturelab study export` through the executable.
add_test(NAME study_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/study_cli_test.sh
         $<TARGET_FILE:gesturelab> ${PROJECT_SOURCE_DIR})
set_tests_properties(study_cli PROPERTIES LABELS "cli;study" TIMEOUT 120)
# `gesturelab study simulate --stimuli` on the tiny set: the camera observer through an
# in-process server (--db) and a running one (--url), the tables, the rows, the option errors.
add_test(NAME study_simulate_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/study_simulate_cli_test.sh
         $<TARGET_FILE:gesturelab> ${PROJECT_SOURCE_DIR})
set_tests_properties(study_simulate_cli PROPERTIES LABELS "cli;study" TIMEOUT 300)
# `gesturelab stimuli build|merge|check` on a tiny set: incremental, resumable, shards, errors.
add_test(NAME stimuli_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/stimuli_cli_test.sh
         $<TARGET_FILE:gesturelab> ${PROJECT_SOURCE_DIR})
set_tests_properties(stimuli_cli PROPERTIES LABELS stimuli TIMEOUT 300)
# `cmake --install` of this build tree, moved elsewhere, finds its data relative to itself; and
# `cpack -G DEB` makes a package with the installed layout under /usr.
add_test(NAME install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/install_test.sh
         $<TARGET_FILE:gesturelab> ${PROJECT_BINARY_DIR})
set_tests_properties(install PROPERTIES LABELS cli TIMEOUT 180)

# The cluster path on a real one-node Slurm cluster that the test starts on localhost (slurm-wlm
# and munge from ./lab setup-slurm; skipped, saying why, only when they cannot be installed):
# docs/formats.md's two Slurm scripts as they stand there, 4 shards, the merge and the check, then
# the merged set against a one-machine build of the same set.
add_test(NAME slurm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_test.sh
         $<TARGET_FILE:gesturelab> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm PROPERTIES LABELS cluster TIMEOUT 420 SKIP_RETURN_CODE 77)

# An outside parser's view of the BVH export: three.js's BVHLoader (installed by ./lab setup).
add_test(NAME bvh_three COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/outside/bvh_three_test.sh
         $<TARGET_FILE:gesturelab> ${PROJECT_SOURCE_DIR})
set_tests_properties(bvh_three PROPERTIES LABELS outside)
# Chromium (Debian's, driven by playwright-core) plays our MP4 and shows our frames.
add_test(NAME mp4_chromium COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/outside/mp4_chromium_test.sh
         $<TARGET_FILE:gesturelab> ${PROJECT_SOURCE_DIR})
set_tests_properties(mp4_chromium PROPERTIES LABELS outside TIMEOUT 120)
# Chromium opens a stimulus set's preview.html without errors.
add_test(NAME stimuli_preview COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/outside/stimuli_preview_test.sh
         $<TARGET_FILE:gesturelab> ${PROJECT_SOURCE_DIR})
set_tests_properties(stimuli_preview PROPERTIES LABELS outside TIMEOUT 120)
# A whole participant session of `gesturelab study serve` in Chromium (drag ranking, a reload that
# resumes), then the database rows.
add_test(NAME study_chromium COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/outside/study_chromium_test.sh
         $<TARGET_FILE:gesturelab> ${PROJECT_SOURCE_DIR})
set_tests_properties(study_chromium PROPERTIES LABELS "outside;study" TIMEOUT 180)
# Keyboard-only sessions in Firefox (WebDriver BiDi) and Chromium through puppeteer-core, at a
# phone's 390x844 and at 1280x800: no horizontal scroll, no black bars, the layouts, every
# control reached by Tab, the rows.
add_test(NAME study_firefox COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/outside/study_firefox_test.sh
         $<TARGET_FILE:gesturelab> ${PROJECT_SOURCE_DIR})
set_tests_properties(study_firefox PROPERTIES LABELS "outside;study" TIMEOUT 420)

# Chromium opens a simulated study's HTML report: no console errors, self-contained, every chart.
add_test(NAME report_chromium COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/outside/report_chromium_test.sh
         $<TARGET_FILE:gesturelab> ${PROJECT_SOURCE_DIR})
set_tests_properties(report_chromium PROPERTIES LABELS outside TIMEOUT 120)

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(gesturelab_bench bench/synth_bench.cpp bench/render_bench.cpp
                 bench/analysis_bench.cpp)
  target_link_libraries(gesturelab_bench PRIVATE gesturelab::synth gesturelab::render
                        gesturelab::analysis_stats PkgConfig::LIBAV benchmark::benchmark
                        gesturelab::options)
  gesturelab_test_data(gesturelab_bench)
  set_target_properties(gesturelab_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
# The study runner under load: concurrent simulated participants on loopback (./lab bench).
add_executable(study_load_bench bench/study_load.cpp)
target_link_libraries(study_load_bench PRIVATE gesturelab::study_runner PkgConfig::HTTPLIB
                      SQLite::SQLite3 nlohmann_json::nlohmann_json Threads::Threads
                      gesturelab::options)
target_include_directories(study_load_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(study_load_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The repository stands on its own: no tracked file points outside it or to issue numbers.
add_test(NAME standalone COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/repo/standalone_test.sh
         ${PROJECT_SOURCE_DIR})
set_tests_properties(standalone PROPERTIES LABELS repo)
# No function over 150 lines and no file over 800 outside tests/ (docs/design.md, Conventions).
add_test(NAME sizes COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/function_lengths.py --check
         ${PROJECT_SOURCE_DIR})
set_tests_properties(sizes PROPERTIES LABELS repo)

# The study runner: the randomisation's invariants over many seeds, and the HTTP API on an
# ephemeral loopback port over a temporary database (refusals, Range, admin, restart, kill -9),
# study definitions, the SQLite wrapper study/sqlite.h, and the server's rooms on their own (the
# participants' recovery, the group commit, media and Range, the rate limit and tokens, the API's
# bodies, the admin pages).
add_executable(study_tests study/randomise_test.cpp study/server_test.cpp
               study/definition_test.cpp study/server_start_test.cpp study/sqlite_test.cpp
               study/store_schema_test.cpp study/participants_test.cpp
               study/commit_queue_test.cpp study/media_test.cpp study/access_test.cpp
               study/admin_page_test.cpp study/api_bodies_test.cpp)
target_link_libraries(study_tests PRIVATE gesturelab::study_runner gesturelab::study
                      SQLite::SQLite3 nlohmann_json::nlohmann_json PkgConfig::HTTPLIB
                      Threads::Threads GTest::gtest_main gesturelab::options)
target_include_directories(study_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(study_tests PRIVATE GESTURELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(study_tests PROPERTIES LABELS study DISCOVERY_TIMEOUT 60)

# The camera observer on a tiny real set (noise-free recovery of clear pairs, rates falling with
# the noise, calibration, ranking, refusals) and simulated participants through the HTTP API of
# an in-process server, checked in the database; and the paper observer's simulation of the
# built-in paper-models set's manifest (expanded, not rendered) under paper-test1.xml.
add_executable(observer_tests study/observer_test.cpp study/simulate_set_test.cpp)
target_link_libraries(observer_tests PRIVATE gesturelab::cli gesturelab::study_runner
                      gesturelab::study gesturelab::synth SQLite::SQLite3
                      nlohmann_json::nlohmann_json Threads::Threads GTest::gtest_main
                      gesturelab::options)
target_include_directories(observer_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gesturelab_test_data(observer_tests)
gtest_discover_tests(observer_tests PROPERTIES LABELS study DISCOVERY_TIMEOUT 60)
