# The one `gesturelab` executable: wires the modules together, nothing else.
# gesturelab_cli: the command line's pieces that the tests link too (data lookup, options).
add_library(gesturelab_cli STATIC data_lookup.cpp expressivity_options.cpp compare_command.cpp
            stimuli_command.cpp)
# The study and analysis commands (and the demo's study step).
target_sources(gesturelab_cli PRIVATE analyze_command.cpp study_command.cpp)
target_link_libraries(gesturelab_cli PUBLIC gesturelab::analysis gesturelab::study)
# The study runner's server (gesturelab study serve).
target_sources(gesturelab_cli PRIVATE study_serve_command.cpp)
# gesturelab study export (the long-format CSV).
target_sources(gesturelab_cli PRIVATE study_export_command.cpp)
target_link_libraries(gesturelab_cli PRIVATE gesturelab::base)
# Simulated participants (gesturelab study simulate) and the demo's study step through the API.
target_sources(gesturelab_cli PRIVATE study_simulate_command.cpp)
target_link_libraries(gesturelab_cli PUBLIC gesturelab::study_runner)
add_library(gesturelab::cli ALIAS gesturelab_cli)
target_link_libraries(gesturelab_cli PUBLIC gesturelab::synth gesturelab::stimuli CLI11::CLI11
                      gesturelab::options)
target_compile_definitions(gesturelab_cli PRIVATE GESTURELAB_VERSION="${PROJECT_VERSION}")

add_executable(gesturelab main.cpp)
target_link_libraries(gesturelab PRIVATE gesturelab::cli gesturelab::synth gesturelab::render
                      CLI11::CLI11 gesturelab::options)
target_compile_definitions(gesturelab PRIVATE GESTURELAB_VERSION="${PROJECT_VERSION}")
# jemalloc with transparent huge pages as the executable's allocator (cli/allocator.cpp says why);
# not under the sanitizers, which bring their own.
if(NOT GESTURELAB_SANITIZE AND NOT GESTURELAB_SANITIZE_THREAD)
  find_library(GESTURELAB_JEMALLOC NAMES jemalloc REQUIRED)
  target_sources(gesturelab PRIVATE allocator.cpp)
  target_link_libraries(gesturelab PRIVATE ${GESTURELAB_JEMALLOC})
endif()
# The executable is build/gesturelab (the documented command line); it finds its data in
# build/share/gesturelab, staged by the top-level CMakeLists.txt (cli/data_lookup.h).
set_target_properties(gesturelab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS gesturelab RUNTIME DESTINATION bin)
