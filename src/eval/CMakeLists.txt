# Evaluation against ground truth (issue 13): everything that needs a synthetic site's truth or its
# generator's renderer sits here, above the algorithms it evaluates. The product (the window, and
# the core libraries below) never links this module or synth; the CLI's eval commands and the
# tests do. OpenCV stays in these .cpp files.
add_library(plumbline_eval
  registration_truth.cpp site_truth.cpp paper_experiment.cpp paper_stats.cpp
  texture_methods.cpp texture_eval.cpp textured_renderer.cpp reference_texture.cpp edge_locator.cpp edge_straightness.cpp
  options_check.cpp bcf_truth.cpp click_faults.cpp)
target_link_libraries(plumbline_eval
  PUBLIC plumbline_metric plumbline_texture plumbline_inputs plumbline_report
  PRIVATE plumbline_synth opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json
          Boost::headers Threads::Threads)
