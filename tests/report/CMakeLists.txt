add_executable(report_test snapshot_camera_test.cpp findings_test.cpp)
target_link_libraries(report_test PRIVATE plumbline_eval plumbline_report plumbline_metric plumbline_inputs
  plumbline_slam plumbline_cad opencv_core opencv_imgcodecs GTest::gtest_main)
target_compile_definitions(report_test PRIVATE
  TINY_SITE="${CMAKE_BINARY_DIR}/test-sites/tiny"
  PLUMBLINE_SHARED_DIR="${PLUMBLINE_SHARED_DIR}")
gtest_discover_tests(report_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_600} FIXTURES_REQUIRED tiny_site)

# Issue 14's acceptance figure on the paper site (fixture paper_site, tests/synth).
add_executable(paper_site_bcf_test paper_site_bcf_test.cpp)
target_link_libraries(paper_site_bcf_test PRIVATE plumbline_eval plumbline_report plumbline_metric
  plumbline_inputs plumbline_slam plumbline_cad GTest::gtest_main)
target_compile_definitions(paper_site_bcf_test PRIVATE PAPER_SITE="${PAPER_SITE}")
gtest_discover_tests(paper_site_bcf_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_900} FIXTURES_REQUIRED paper_site)
