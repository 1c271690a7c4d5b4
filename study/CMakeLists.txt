# gesturelab::study — the study database writer (store.h) and the simulated participants
# (simulate.h). Depends on SQLite and nlohmann-json; never on analysis/ (docs/design.md).
find_package(SQLite3 REQUIRED)
add_library(gesturelab_study error.cpp store.cpp simulate.cpp)
add_library(gesturelab::study ALIAS gesturelab_study)
target_include_directories(gesturelab_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gesturelab_study PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json
                      gesturelab::options)
