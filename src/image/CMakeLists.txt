add_library(plumbline_image gray_image.cpp image_size.cpp)
target_link_libraries(plumbline_image PUBLIC plumbline_util Eigen3::Eigen PRIVATE opencv_core opencv_imgcodecs)
