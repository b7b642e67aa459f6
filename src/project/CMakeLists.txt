# SQLite stays in these .cpp files (sqlite_db.hpp is the only header that includes sqlite3.h, and
# it is private to this folder).
add_library(plumbline_project
  project.cpp
  flights.cpp project_paths.cpp project_schema.cpp project_validate.cpp project_write.cpp project_save.cpp
  project_load.cpp project_merge.cpp save_steps.cpp sqlite_db.cpp options_check.cpp)
target_link_libraries(plumbline_project PUBLIC plumbline_slam PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json)
# meta.written_by names the build that wrote a project, for version messages.
target_compile_definitions(plumbline_project PRIVATE PLUMBLINE_VERSION="${PROJECT_VERSION}")
