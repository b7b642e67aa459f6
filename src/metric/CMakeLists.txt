# Metric data analysis (paper section 5.5). OpenCV stays in these .cpp files.
add_library(plumbline_metric window_detector.cpp window_match.cpp measure.cpp paper_measure.cpp
  inspect.cpp corner_snap.cpp keyframe_check.cpp view_consistency.cpp keyframe_relocalise.cpp keyframe_place.cpp
  register_project.cpp flight_registration.cpp flight_check.cpp window_state.cpp window_history.cpp options_check.cpp)
target_link_libraries(plumbline_metric PUBLIC plumbline_image plumbline_spatial plumbline_registration PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d opencv_flann opencv_calib3d nlohmann_json::nlohmann_json Threads::Threads)
