add_library(plumbline_synth
  site_config.cpp building_parts.cpp building.cpp model_building.cpp shading.cpp renderer.cpp
  flight.cpp map_simulator.cpp site_json.cpp site_writer.cpp site_reader.cpp site_visibility.cpp)
target_link_libraries(plumbline_synth
  PUBLIC plumbline_cad plumbline_slam
  PRIVATE nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
target_compile_definitions(plumbline_synth PRIVATE PLUMBLINE_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
