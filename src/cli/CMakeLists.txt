add_executable(plumbline main.cpp args.cpp cmd_info.cpp cmd_synth.cpp cmd_register.cpp cmd_query.cpp cmd_planes.cpp cmd_measure.cpp cmd_eval.cpp cmd_inspect.cpp)
target_link_libraries(plumbline PRIVATE plumbline_synth plumbline_registration plumbline_project plumbline_spatial plumbline_planes plumbline_metric plumbline_cad plumbline_slam nlohmann_json::nlohmann_json)
