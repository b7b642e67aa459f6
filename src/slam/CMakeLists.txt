add_library(plumbline_slam slam_map.cpp map_parts.cpp colmap_common.cpp colmap_text.cpp colmap_binary.cpp stella_io.cpp json_io.cpp map_io.cpp)
target_link_libraries(plumbline_slam PUBLIC plumbline_geometry PRIVATE nlohmann_json::nlohmann_json)
