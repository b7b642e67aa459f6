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

# Issue 17: the tiny building's construction sequence (three flights), and flights that must not
# register through it: another building (other proportions and textures), and the tiny building's
# north side alone and east side alone (no overlap with the sequence's south flights; each looks
# like a part of the south side, the generator's facades being alike).
set(SEQUENCE_SITE ${CMAKE_BINARY_DIR}/test-sites/tiny-sequence CACHE INTERNAL "")
set(OTHER_BUILDING_SITE ${CMAKE_BINARY_DIR}/test-sites/tiny-other-building CACHE INTERNAL "")
set(NORTH_ONLY_SITE ${CMAKE_BINARY_DIR}/test-sites/tiny-north-only CACHE INTERNAL "")
set(EAST_ONLY_SITE ${CMAKE_BINARY_DIR}/test-sites/tiny-east-only CACHE INTERNAL "")
add_test(NAME synth_generate_tiny_sequence
  COMMAND plumbline synth --preset tiny-sequence --out ${SEQUENCE_SITE} --force --quiet)
add_test(NAME synth_generate_tiny_other_building
  COMMAND plumbline synth --preset tiny --out ${OTHER_BUILDING_SITE} --force --quiet
          --set seed=99 --set bays=3 --set bay_width_m=3.6 --set storey_height_m=3.9
          --set sill_height_m=0.6 --set texture_salt=1)
# The north side while its windows are still openings: a facade the south flights never saw,
# looking like none of theirs. (The generator gives all facades the same structure and bricks: the
# north side with glazed windows is a copy of the south side turned about the building, which no
# image test can tell apart; docs/flights.md.)
add_test(NAME synth_generate_tiny_north_only
  COMMAND plumbline synth --preset tiny --out ${NORTH_ONLY_SITE} --force --quiet
          --set flight_facades=[\"north\"] --set flight_seed=5 --set window_state_default=opening)
add_test(NAME synth_generate_tiny_east_only
  COMMAND plumbline synth --preset tiny --out ${EAST_ONLY_SITE} --force --quiet
          --set flight_facades=[\"east\"] --set flight_seed=5)
set_tests_properties(synth_generate_tiny_sequence synth_generate_tiny_other_building
  synth_generate_tiny_north_only synth_generate_tiny_east_only PROPERTIES FIXTURES_SETUP sequence_site TIMEOUT ${PLUMBLINE_TIMEOUT_600})

add_executable(synth_test site_test.cpp building_test.cpp options_check_test.cpp)
target_link_libraries(synth_test PRIVATE plumbline_synth GTest::gtest_main opencv_core opencv_imgcodecs)
target_compile_definitions(synth_test PRIVATE
  PLUMBLINE_SHARED_DIR="${PLUMBLINE_SHARED_DIR}"
  PLUMBLINE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TINY_SITE="${TINY_SITE}")
gtest_discover_tests(synth_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_600} FIXTURES_REQUIRED tiny_site)
