add_library(plumbline_planes
  plane_fit.cpp plane_search.cpp plane_cluster.cpp point_pool.cpp worker_pool.cpp options_check.cpp)
target_link_libraries(plumbline_planes PUBLIC plumbline_util Eigen3::Eigen PRIVATE Threads::Threads)
