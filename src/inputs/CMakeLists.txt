# Reading the engineer's inputs (issue 12): site folders, checked input sets for a new project, the
# clicks file, and the COLMAP driver that makes a map from photos or a video. No generator here:
# the workstation and the CLI read inputs without linking synth. OpenCV stays in these .cpp files.
add_library(plumbline_inputs
  site_config.cpp site_reader.cpp project_inputs.cpp
  colmap_mapper.cpp colmap_progress.cpp subprocess.cpp video_frames.cpp options_check.cpp)
target_link_libraries(plumbline_inputs
  PUBLIC plumbline_project plumbline_slam plumbline_cad plumbline_image plumbline_util
  PRIVATE nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio Threads::Threads)
# Presets (data/presets/*.json) are read by name from the source tree.
target_compile_definitions(plumbline_inputs PRIVATE PLUMBLINE_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
