# The photo-textured as-built model (paper section 5.6; issue 7). OpenCV stays in these .cpp files.
add_library(plumbline_texture
  texture_region.cpp texture.cpp ortho_texture.cpp paper_texture.cpp hole_fill.cpp atlas.cpp image_cache.cpp
  texture_io.cpp cad_face_charts.cpp view_alignment.cpp view_alignment_patches.cpp view_alignment_solve.cpp chart_mesh.cpp window_openings.cpp options_check.cpp mosaic_check.cpp view_cull.cpp)
target_link_libraries(plumbline_texture
  PUBLIC plumbline_spatial plumbline_cad plumbline_image
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_features2d opencv_stitching
          nlohmann_json::nlohmann_json Threads::Threads)
