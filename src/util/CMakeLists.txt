add_library(plumbline_util files.cpp utc_time.cpp)
target_include_directories(plumbline_util PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_compile_features(plumbline_util PUBLIC cxx_std_20)
