plumbline_test(spatial_test SOURCES kd_tree_test.cpp options_check_test.cpp LIBS plumbline_spatial)

add_executable(query_test query_test.cpp)
target_link_libraries(query_test PRIVATE plumbline_metric plumbline_spatial plumbline_registration plumbline_synth plumbline_planes GTest::gtest_main)
target_compile_definitions(query_test PRIVATE TINY_SITE="${CMAKE_BINARY_DIR}/test-sites/tiny"
  PAPER_SITE="${PAPER_SITE}")
# The paper-site tests wait for the paper site, the others only for the tiny one.
gtest_discover_tests(query_test DISCOVERY_TIMEOUT 60 TEST_FILTER "-*PaperSite*"
  PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_600} FIXTURES_REQUIRED tiny_site)
gtest_discover_tests(query_test DISCOVERY_TIMEOUT 60 TEST_FILTER "*PaperSite*"
  PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_900} FIXTURES_REQUIRED paper_site)

# Site-scale query latency and project open time: build/tests/spatial/query_benchmark
add_executable(query_benchmark query_benchmark.cpp)
target_link_libraries(query_benchmark PRIVATE plumbline_spatial plumbline_synth benchmark::benchmark)
