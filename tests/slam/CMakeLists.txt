plumbline_test(slam_test SOURCES colmap_io_test.cpp stella_io_test.cpp json_io_test.cpp palace_test.cpp map_parts_test.cpp LIBS plumbline_slam)
