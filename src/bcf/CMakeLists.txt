# BCF-XML 2.1/3.0 (issue 14): pugixml and libzip stay in these .cpp files.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(pugixml REQUIRED)
add_library(plumbline_bcf ifc_guid.cpp bcf_xml.cpp bcf_parse.cpp bcf_zip.cpp)
target_link_libraries(plumbline_bcf PUBLIC plumbline_util Eigen3::Eigen PRIVATE pugixml PkgConfig::LIBZIP)
