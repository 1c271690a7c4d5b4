# gesturelab::base — the bottom module: file I/O shared by every layer (base/file_io.h), HTML
# escaping and a small HTML builder, ISO 8601 times, the read-only checks on a SQLite file
# (base/html.h, base/iso_time.h, base/sqlite_file.h). It depends on no other module of the project; gesturelab::options only sets
# its warnings and sanitizers.
add_library(gesturelab_base file_io.cpp iso_time.cpp sqlite_file.cpp)
add_library(gesturelab::base ALIAS gesturelab_base)
target_include_directories(gesturelab_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gesturelab_base PRIVATE gesturelab::options)
