# gesturelab::study — the study database writer (store.h, over the SQLite wrapper sqlite.h), the
# paper observer's response model (paper_observer.h) and the camera observer (observer.h, pure:
# it sees only hand tracks). Depends on SQLite and nlohmann-json; never on analysis/
# (docs/design.md).
find_package(SQLite3 REQUIRED)
add_library(gesturelab_study error.cpp sqlite.cpp store.cpp paper_observer.cpp observer.cpp)
add_library(gesturelab::study ALIAS gesturelab_study)
target_include_directories(gesturelab_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gesturelab_study PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json
                      gesturelab::base gesturelab::options)

# gesturelab::study_runner — the study runner: the stimulus set's manifest as the runner reads
# it, the study definition (XML), the randomisation, the runner's database tables, the CSV export,
# the HTTP server (cpp-httplib: server.cpp's route table over its rooms, participants,
# commit_queue, media, api_bodies, admin_page, access, http_reply, run_until_signal), the
# simulated participants through its API (http_client.h, simulate_http.h) and the paper
# observer's participants written straight into a database of a definition over a set
# (simulate.h).
find_package(OpenSSL REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
add_library(gesturelab_study_runner definition.cpp export.cpp manifest.cpp randomise.cpp
            runner_db.cpp server.cpp participants.cpp commit_queue.cpp media.cpp api_bodies.cpp
            admin_page.cpp access.cpp http_reply.cpp run_until_signal.cpp http_client.cpp
            simulate_http.cpp simulate.cpp)
add_library(gesturelab::study_runner ALIAS gesturelab_study_runner)
target_include_directories(gesturelab_study_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gesturelab_study_runner PUBLIC gesturelab::study
                      PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json PkgConfig::HTTPLIB
                      OpenSSL::Crypto Threads::Threads gesturelab::options pugixml::pugixml
                      gesturelab::stimuli_manifest gesturelab::base)
