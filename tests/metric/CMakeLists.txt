add_executable(metric_test window_detector_test.cpp measure_test.cpp inspect_test.cpp
  corner_snap_test.cpp keyframe_check_test.cpp keyframe_place_test.cpp options_check_test.cpp
  window_history_test.cpp)
target_link_libraries(metric_test PRIVATE plumbline_eval plumbline_metric plumbline_registration plumbline_planes plumbline_synth GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(metric_test PRIVATE
  TINY_SITE="${CMAKE_BINARY_DIR}/test-sites/tiny"
  TINY_SITE_ASDESIGNED="${CMAKE_BINARY_DIR}/test-sites/tiny-asdesigned"
  PAPER_SITE="${PAPER_SITE}"
  PLUMBLINE_BINARY_DIR="${CMAKE_BINARY_DIR}")
gtest_discover_tests(metric_test DISCOVERY_TIMEOUT 60 TEST_FILTER "-*PaperSite*"
  PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_600} FIXTURES_REQUIRED tiny_site)
gtest_discover_tests(metric_test DISCOVERY_TIMEOUT 60 TEST_FILTER "*PaperSite*"
  PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_900} FIXTURES_REQUIRED paper_site)
