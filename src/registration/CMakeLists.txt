# Registration of the SLAM map to the CAD model (paper sections 5.1-5.2, and a refinement beyond).
add_library(plumbline_registration
  p3p.cpp pose_from_four.cpp horn.cpp ncc_matcher.cpp triangulation.cpp second_view.cpp refine.cpp register.cpp report_json.cpp click_checks.cpp
  options_check.cpp)
target_link_libraries(plumbline_registration
  PUBLIC plumbline_cad plumbline_slam plumbline_image
  PRIVATE Ceres::ceres nlohmann_json::nlohmann_json)
