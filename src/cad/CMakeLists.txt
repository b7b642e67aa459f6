# assimp and Embree headers stay in these .cpp files.
add_library(plumbline_cad cad_model.cpp cad_io.cpp cad_isolated_read.cpp cad_encoding.cpp
  cad_cache.cpp ray_caster.cpp visibility.cpp options_check.cpp ifc_text.cpp)
target_link_libraries(plumbline_cad PUBLIC plumbline_geometry PRIVATE assimp::assimp embree)

# The model cache (cad_cache.cpp) names its files by, among others, a hash of the reader's own
# source, so that a change to how a model is read never serves a model read the old way. An edit
# to one of these files re-runs CMake, which hashes them again.
set(cad_reader_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/cad_io.cpp ${CMAKE_CURRENT_SOURCE_DIR}/ifc_text.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cad_model.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cad_encoding.cpp
  ${PROJECT_SOURCE_DIR}/include/plumbline/cad/cad_model.hpp)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${cad_reader_sources})
set(cad_reader_text "")
foreach(source ${cad_reader_sources})
  file(READ ${source} text)
  string(APPEND cad_reader_text "${text}")
endforeach()
string(SHA256 cad_reader_hash "${cad_reader_text}")
string(SUBSTRING ${cad_reader_hash} 0 16 cad_reader_hash)
set_source_files_properties(cad_cache.cpp PROPERTIES
  COMPILE_DEFINITIONS PLUMBLINE_CAD_READER_HASH="${cad_reader_hash}")
