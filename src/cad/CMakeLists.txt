# assimp and Embree headers stay in these .cpp files.
add_library(plumbline_cad cad_model.cpp cad_io.cpp cad_isolated_read.cpp ray_caster.cpp visibility.cpp options_check.cpp
  ifc_text.cpp)
target_link_libraries(plumbline_cad PUBLIC plumbline_geometry PRIVATE assimp::assimp embree)
