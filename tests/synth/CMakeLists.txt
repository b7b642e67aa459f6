# The tiny site is generated once by the real CLI (a ctest fixture) and read by the tests.
set(TINY_SITE ${CMAKE_BINARY_DIR}/test-sites/tiny)
add_test(NAME synth_generate_tiny
  COMMAND plumbline synth --preset tiny --out ${TINY_SITE} --force --quiet)
set_tests_properties(synth_generate_tiny PROPERTIES FIXTURES_SETUP tiny_site TIMEOUT ${PLUMBLINE_TIMEOUT_600})
add_test(NAME synth_generate_tiny_again
  COMMAND plumbline synth --preset tiny --out ${TINY_SITE}-again --force --quiet)
# Both generations set up the same fixture (a list-valued FIXTURES_REQUIRED does not survive
# gtest_discover_tests' PROPERTIES), so every test that needs the tiny site waits for both.
set_tests_properties(synth_generate_tiny_again PROPERTIES FIXTURES_SETUP tiny_site TIMEOUT ${PLUMBLINE_TIMEOUT_600})
# The paper site (issue 15 item 5): the five paper-site acceptance tests run on it in `make test`
# and CI. Generated once per build folder (minutes on 2 cores); --force only when it is missing or
# incomplete, so a second `make test` reuses it.
set(PAPER_SITE ${CMAKE_BINARY_DIR}/test-sites/paper CACHE INTERNAL "")
add_test(NAME synth_generate_paper
  COMMAND ${CMAKE_COMMAND} -DPLUMBLINE=$<TARGET_FILE:plumbline> -DOUT=${PAPER_SITE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/generate_once.cmake)
set_tests_properties(synth_generate_paper PROPERTIES FIXTURES_SETUP paper_site TIMEOUT ${PLUMBLINE_TIMEOUT_1800})
# The control for `inspect`: the tiny site with every window built exactly to design.
add_test(NAME synth_generate_tiny_asdesigned
  COMMAND plumbline synth --preset tiny --out ${TINY_SITE}-asdesigned --force --quiet
          --set window_asbuilt_width_m=1.8288 --set window_deviation_m=0)
set_tests_properties(synth_generate_tiny_asdesigned PROPERTIES FIXTURES_SETUP tiny_site TIMEOUT ${PLUMBLINE_TIMEOUT_600})

add_executable(synth_test site_test.cpp building_test.cpp options_check_test.cpp)
target_link_libraries(synth_test PRIVATE plumbline_synth GTest::gtest_main opencv_core opencv_imgcodecs)
target_compile_definitions(synth_test PRIVATE
  PLUMBLINE_SHARED_DIR="${PLUMBLINE_SHARED_DIR}"
  PLUMBLINE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TINY_SITE="${TINY_SITE}")
gtest_discover_tests(synth_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_600} FIXTURES_REQUIRED tiny_site)
