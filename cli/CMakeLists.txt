# The one `gesturelab` executable: wires the modules together, nothing else.
add_executable(gesturelab main.cpp expressivity_options.cpp)
target_link_libraries(gesturelab PRIVATE gesturelab::synth gesturelab::render CLI11::CLI11
                      gesturelab::options)
# The executable is build/gesturelab (the documented command line).
set_target_properties(gesturelab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
