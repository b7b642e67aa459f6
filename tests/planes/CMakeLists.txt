plumbline_test(planes_test SOURCES plane_fit_test.cpp plane_fit_edge_test.cpp options_check_test.cpp LIBS plumbline_planes)

# Facade planes of a generated paper site (minutes to generate, so not in CI): skipped unless
# PLUMBLINE_PAPER_SITE names the site folder. See docs/planes.md.
add_executable(paper_site_planes_test paper_site_planes_test.cpp)
target_link_libraries(paper_site_planes_test PRIVATE
  plumbline_planes plumbline_synth plumbline_slam plumbline_cad GTest::gtest_main)
gtest_discover_tests(paper_site_planes_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Speed against PCL, measured, never asserted (shared/BUILD-NOTES.md: MPI before PCL, and only the
# PCL component libraries used, in this one target).
find_package(MPI COMPONENTS C)
find_package(PCL 1.13 COMPONENTS common sample_consensus segmentation kdtree search filters)
if(PCL_FOUND)
  add_executable(plane_benchmark plane_benchmark.cpp)
  target_link_libraries(plane_benchmark PRIVATE
    plumbline_planes benchmark::benchmark pcl_segmentation pcl_sample_consensus pcl_filters pcl_common)
else()
  message(WARNING "PCL 1.13 not found: plane_benchmark (the PCL comparison) is not built")
endif()
