# The inputs module: site config, a project from files (on the tiny site, fixture tiny_site), the
# COLMAP driver (a fake colmap and the real one) and video frames.
add_executable(inputs_test site_config_test.cpp project_inputs_test.cpp colmap_mapper_test.cpp video_frames_test.cpp
  options_check_test.cpp)
target_link_libraries(inputs_test PRIVATE plumbline_inputs GTest::gtest_main GTest::gmock
  opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
target_compile_definitions(inputs_test PRIVATE
  PLUMBLINE_SHARED_DIR="${PLUMBLINE_SHARED_DIR}"
  PLUMBLINE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  PLUMBLINE_BINARY_DIR="${CMAKE_BINARY_DIR}")
gtest_discover_tests(inputs_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_600} FIXTURES_REQUIRED tiny_site)
