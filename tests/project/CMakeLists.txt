plumbline_test(project_test
  SOURCES project_test.cpp project_save_test.cpp project_load_test.cpp project_planes_test.cpp
          project_measurements_test.cpp project_region_test.cpp project_paths_test.cpp
          project_registration_test.cpp project_writers_test.cpp options_check_test.cpp
          project_flights_test.cpp
  LIBS plumbline_project SQLite::SQLite3)

# Speed is measured here, never asserted in a test: run build/tests/project/project_benchmark.
add_executable(project_benchmark project_benchmark.cpp)
target_link_libraries(project_benchmark PRIVATE plumbline_project benchmark::benchmark)
target_compile_definitions(project_benchmark PRIVATE PLUMBLINE_BINARY_DIR="${CMAKE_BINARY_DIR}")
