# The workstation (src/app). app_test: the window-free parts on the CPU. app_gui_test: the real
# plumbline-app under Xvfb (xvfb-run -a, Mesa llvmpipe) on a registered tiny site, driven by
# --script and checked through --dump-state and --screenshot.
plumbline_test(app_test
  SOURCES script_test.cpp view_camera_test.cpp model_mesh_test.cpp app_core_test.cpp region_select_test.cpp
          fly_camera_test.cpp script_region_fly_test.cpp project_dialogs_test.cpp findings_test.cpp
          flight_view_test.cpp
  LIBS plumbline_app_core)

# The registered project the GUI tests open: the tiny site (fixture tiny_site), registered and with
# planes, by the real CLI.
set(APP_TINY_SITE ${CMAKE_BINARY_DIR}/test-sites/tiny)
set(APP_TINY_PROJECT ${CMAKE_BINARY_DIR}/test-sites/tiny-app.plumbline)
add_test(NAME app_register_tiny
  COMMAND sh -c "\"$<TARGET_FILE:plumbline>\" register '${APP_TINY_SITE}' --out '${APP_TINY_PROJECT}' > /dev/null && \"$<TARGET_FILE:plumbline>\" planes '${APP_TINY_PROJECT}' > /dev/null")
set_tests_properties(app_register_tiny PROPERTIES
  FIXTURES_REQUIRED tiny_site FIXTURES_SETUP tiny_project TIMEOUT ${PLUMBLINE_TIMEOUT_600})

add_executable(app_gui_test app_gui_test.cpp)
target_link_libraries(app_gui_test PRIVATE plumbline_synth plumbline_project
  nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs GTest::gtest_main)
target_compile_definitions(app_gui_test PRIVATE
  PLUMBLINE_APP="$<TARGET_FILE:plumbline-app>"
  TINY_SITE="${APP_TINY_SITE}"
  TINY_PROJECT="${APP_TINY_PROJECT}"
  SCRATCH_DIR="${CMAKE_BINARY_DIR}/test_tmp/app")
add_dependencies(app_gui_test plumbline-app)
# One Xvfb at a time: parallel `xvfb-run -a` can race for the same display number.
gtest_discover_tests(app_gui_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_600} FIXTURES_REQUIRED tiny_project RESOURCE_LOCK xvfb)

# The registration wizard's work, without a window, on the tiny site; File > New project and
# Locate without a window (new_project_test.cpp, with a fake colmap).
add_executable(wizard_test wizard_test.cpp new_project_test.cpp)
target_link_libraries(wizard_test PRIVATE plumbline_eval plumbline_app_core opencv_core opencv_imgcodecs GTest::gtest_main)
target_compile_definitions(wizard_test PRIVATE TINY_SITE="${APP_TINY_SITE}")
gtest_discover_tests(wizard_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_600} FIXTURES_REQUIRED tiny_site)

# Issue 7 in the window (app_fly_gui_test.cpp): the inspection region, texturing, the
# fly-through checked frame by frame against the texture module's CPU ray tracer.
add_executable(app_fly_gui_test app_fly_gui_test.cpp)
target_link_libraries(app_fly_gui_test PRIVATE plumbline_eval plumbline_texture plumbline_synth plumbline_project
  nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs GTest::gtest_main)
target_compile_definitions(app_fly_gui_test PRIVATE
  PLUMBLINE_APP="$<TARGET_FILE:plumbline-app>"
  TINY_SITE="${APP_TINY_SITE}"
  TINY_PROJECT="${APP_TINY_PROJECT}"
  SCRATCH_DIR="${CMAKE_BINARY_DIR}/test_tmp/app_fly")
add_dependencies(app_fly_gui_test plumbline-app)
gtest_discover_tests(app_fly_gui_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_600} FIXTURES_REQUIRED tiny_project RESOURCE_LOCK xvfb)

# Issue 12 in the window (app_project_gui_test.cpp): File > New project, the folder browser,
# Locate..., recent projects, the clicks file checked against `plumbline register`.
add_executable(app_project_gui_test app_project_gui_test.cpp)
target_link_libraries(app_project_gui_test PRIVATE plumbline_inputs plumbline_registration plumbline_project
  nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs GTest::gtest_main)
target_compile_definitions(app_project_gui_test PRIVATE
  PLUMBLINE_APP="$<TARGET_FILE:plumbline-app>"
  PLUMBLINE_CLI="$<TARGET_FILE:plumbline>"
  TINY_SITE="${APP_TINY_SITE}"
  TINY_PROJECT="${APP_TINY_PROJECT}"
  SCRATCH_DIR="${CMAKE_BINARY_DIR}/test_tmp/app_project")
add_dependencies(app_project_gui_test plumbline-app plumbline)
gtest_discover_tests(app_project_gui_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_600} FIXTURES_REQUIRED tiny_project RESOURCE_LOCK xvfb)

# Issue 12 "the same in the window" (app_place_gui_test.cpp): a split reconstruction's excluded
# part placed by clicks of its own in the wizard's place mode, saved in place; a refusal and
# Cancel leave the file untouched; `plumbline place` with the window's clicks gives the same poses.
add_executable(app_place_gui_test app_place_gui_test.cpp)
target_link_libraries(app_place_gui_test PRIVATE plumbline_inputs plumbline_slam plumbline_registration
  plumbline_project nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(app_place_gui_test PRIVATE
  PLUMBLINE_APP="$<TARGET_FILE:plumbline-app>"
  PLUMBLINE_CLI="$<TARGET_FILE:plumbline>"
  TINY_SITE="${APP_TINY_SITE}"
  SCRATCH_DIR="${CMAKE_BINARY_DIR}/test_tmp/app_place")
add_dependencies(app_place_gui_test plumbline-app plumbline)
gtest_discover_tests(app_place_gui_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_600} FIXTURES_REQUIRED tiny_site RESOURCE_LOCK xvfb)

# Issue 14 in the window (app_findings_gui_test.cpp): Inspect all colouring the windows by
# deviation (checked against InspectWindows run in the test and on the screen), the element
# browser, Export BCF and Report beside the project, the exported BCF read back at its topic's
# camera, the shared BCF 2.1 example through File > Open, damaged BCF files as messages.
add_executable(app_findings_gui_test app_findings_gui_test.cpp)
target_link_libraries(app_findings_gui_test PRIVATE plumbline_report plumbline_project
  nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs GTest::gtest_main)
target_compile_definitions(app_findings_gui_test PRIVATE
  PLUMBLINE_APP="$<TARGET_FILE:plumbline-app>"
  PLUMBLINE_SHARED_DIR="${PLUMBLINE_SHARED_DIR}"
  TINY_PROJECT="${APP_TINY_PROJECT}"
  SCRATCH_DIR="${CMAKE_BINARY_DIR}/test_tmp/app_findings")
add_dependencies(app_findings_gui_test plumbline-app)
gtest_discover_tests(app_findings_gui_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_900} FIXTURES_REQUIRED tiny_project RESOURCE_LOCK xvfb)

# The window as a writer: its save killed at 28 points, a window and plumbline planes on one file,
# two windows on one file (issue 15).
add_executable(app_writers_gui_test app_writers_gui_test.cpp)
target_link_libraries(app_writers_gui_test PRIVATE plumbline_synth plumbline_project
  nlohmann_json::nlohmann_json SQLite::SQLite3 GTest::gtest_main)
target_include_directories(app_writers_gui_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
target_compile_definitions(app_writers_gui_test PRIVATE
  PLUMBLINE_APP="$<TARGET_FILE:plumbline-app>"
  PLUMBLINE_BIN="$<TARGET_FILE:plumbline>"
  TINY_SITE="${APP_TINY_SITE}"
  TINY_PROJECT="${APP_TINY_PROJECT}"
  SCRATCH_DIR="${CMAKE_BINARY_DIR}/test_tmp/app")
add_dependencies(app_writers_gui_test plumbline-app plumbline)
gtest_discover_tests(app_writers_gui_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_900} FIXTURES_REQUIRED tiny_project RESOURCE_LOCK xvfb)

# Issue 17 item 5 in the window (app_flights_gui_test.cpp): the timeline, window states against
# `plumbline history`, the changes, then and now, another flight; on the project of the tiny
# sequence's three flights that tests/cli's fixture flights_project makes.
add_executable(app_flights_gui_test app_flights_gui_test.cpp)
target_link_libraries(app_flights_gui_test PRIVATE plumbline_spatial plumbline_project
  nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs GTest::gtest_main)
target_compile_definitions(app_flights_gui_test PRIVATE
  PLUMBLINE_APP="$<TARGET_FILE:plumbline-app>"
  PLUMBLINE_CLI="$<TARGET_FILE:plumbline>"
  FLIGHTS_PROJECT_DIR="${CMAKE_BINARY_DIR}/test-scratch/flights"
  SCRATCH_DIR="${CMAKE_BINARY_DIR}/test_tmp/app_flights")
add_dependencies(app_flights_gui_test plumbline-app plumbline)
gtest_discover_tests(app_flights_gui_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_900} FIXTURES_REQUIRED flights_project RESOURCE_LOCK xvfb)
