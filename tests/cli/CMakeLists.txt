add_executable(cli_test cli_test.cpp)
target_link_libraries(cli_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json SQLite::SQLite3)
target_compile_definitions(cli_test PRIVATE
  PLUMBLINE_SHARED_DIR="${PLUMBLINE_SHARED_DIR}"
  PLUMBLINE_BIN="$<TARGET_FILE:plumbline>"
  TINY_SITE="${CMAKE_BINARY_DIR}/test-sites/tiny"
  SCRATCH_DIR="${CMAKE_BINARY_DIR}/test-scratch")
add_dependencies(cli_test plumbline)
gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_300} FIXTURES_REQUIRED tiny_site)

# A project from files, COLMAP as the mapper (the real colmap), a video, moving and relinking.
add_executable(cli_inputs_test cli_inputs_test.cpp)
target_link_libraries(cli_inputs_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json
  opencv_core opencv_imgcodecs opencv_videoio)
target_compile_definitions(cli_inputs_test PRIVATE
  PLUMBLINE_SHARED_DIR="${PLUMBLINE_SHARED_DIR}"
  PLUMBLINE_BIN="$<TARGET_FILE:plumbline>"
  TINY_SITE="${CMAKE_BINARY_DIR}/test-sites/tiny"
  SCRATCH_DIR="${CMAKE_BINARY_DIR}/test-scratch")
add_dependencies(cli_inputs_test plumbline)
gtest_discover_tests(cli_inputs_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_600} FIXTURES_REQUIRED tiny_site)

# A split reconstruction: both models kept, the other placed by clicks of its own.
add_executable(cli_place_test cli_place_test.cpp)
target_link_libraries(cli_place_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json plumbline_slam)
target_compile_definitions(cli_place_test PRIVATE
  PLUMBLINE_SHARED_DIR="${PLUMBLINE_SHARED_DIR}"
  PLUMBLINE_BIN="$<TARGET_FILE:plumbline>"
  TINY_SITE="${CMAKE_BINARY_DIR}/test-sites/tiny"
  SCRATCH_DIR="${CMAKE_BINARY_DIR}/test-scratch")
add_dependencies(cli_place_test plumbline)
gtest_discover_tests(cli_place_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_600} FIXTURES_REQUIRED tiny_site)

# Saves that survive SIGKILL: the real CLI killed at 50 save steps and at 20 times (issue 15).
add_executable(cli_kill_test cli_kill_test.cpp)
target_link_libraries(cli_kill_test PRIVATE GTest::gtest_main plumbline_project SQLite::SQLite3
  nlohmann_json::nlohmann_json)
target_include_directories(cli_kill_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
target_compile_definitions(cli_kill_test PRIVATE
  PLUMBLINE_BIN="$<TARGET_FILE:plumbline>"
  TINY_SITE="${CMAKE_BINARY_DIR}/test-sites/tiny"
  SCRATCH_DIR="${CMAKE_BINARY_DIR}/test-scratch")
add_dependencies(cli_kill_test plumbline)
gtest_discover_tests(cli_kill_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_900} FIXTURES_REQUIRED tiny_site)

# Flights over time (issue 17): the tiny sequence registered flight after flight, the later ones
# without clicks, against each flight's truth; refusals that change nothing.
add_executable(cli_flights_test cli_flights_test.cpp)
target_link_libraries(cli_flights_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(cli_flights_test PRIVATE
  PLUMBLINE_SHARED_DIR="${PLUMBLINE_SHARED_DIR}"
  PLUMBLINE_BIN="$<TARGET_FILE:plumbline>"
  SEQUENCE_SITE="${SEQUENCE_SITE}"
  OTHER_SITE="${OTHER_BUILDING_SITE}"
  NORTH_ONLY_SITE="${NORTH_ONLY_SITE}"
  EAST_ONLY_SITE="${EAST_ONLY_SITE}"
  SCRATCH_DIR="${CMAKE_BINARY_DIR}/test-scratch")
add_dependencies(cli_flights_test plumbline)
# The project of the three flights, made once by the real CLI; the tests read it, and each refusal
# is tried on a copy of its own (the tests run in parallel).
set(FLIGHTS_PROJECT_DIR ${CMAKE_BINARY_DIR}/test-scratch/flights)
add_test(NAME cli_flights_setup
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/flights_setup.sh $<TARGET_FILE:plumbline> ${SEQUENCE_SITE}
          ${FLIGHTS_PROJECT_DIR})
set_tests_properties(cli_flights_setup PROPERTIES FIXTURES_REQUIRED sequence_site
  FIXTURES_SETUP flights_project TIMEOUT ${PLUMBLINE_TIMEOUT_600})
target_compile_definitions(cli_flights_test PRIVATE FLIGHTS_PROJECT_DIR="${FLIGHTS_PROJECT_DIR}")
gtest_discover_tests(cli_flights_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_900} FIXTURES_REQUIRED flights_project)
