# Findings out (issue 14): BCF topics with photo snapshots, the HTML report, the CSV.
# OpenCV stays in snapshot_image.cpp.
add_library(plumbline_report snapshot_camera.cpp snapshot_image.cpp findings.cpp html_report.cpp
  report.cpp)
target_link_libraries(plumbline_report PUBLIC plumbline_metric plumbline_bcf plumbline_cad
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
