# The spatial database and click-to-query (paper section 5.4).
add_library(plumbline_spatial kd_tree.cpp spatial_database.cpp query.cpp project_planes.cpp options_check.cpp)
target_link_libraries(plumbline_spatial PUBLIC plumbline_cad plumbline_project plumbline_planes)
