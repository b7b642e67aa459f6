add_library(plumbline_synth
  building_parts.cpp building.cpp model_building.cpp shading.cpp renderer.cpp
  flight.cpp map_simulator.cpp site_json.cpp site_writer.cpp options_check.cpp)
target_link_libraries(plumbline_synth
  PUBLIC plumbline_inputs plumbline_cad plumbline_slam
  PRIVATE nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
