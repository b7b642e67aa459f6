plumbline_test(bcf_test SOURCES ifc_guid_test.cpp bcf_test.cpp LIBS plumbline_bcf plumbline_cad)
