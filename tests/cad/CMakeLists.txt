plumbline_test(cad_test SOURCES cad_io_test.cpp ray_caster_test.cpp duplex_test.cpp visibility_test.cpp options_check_test.cpp
  ifc_text_test.cpp cad_cache_test.cpp LIBS plumbline_cad)
