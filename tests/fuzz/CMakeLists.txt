# Fuzzing the readers (issue 15). Every harness fuzz_<name>.cpp defines LLVMFuzzerTestOneInput.
#  - In every build: fuzz_regression_<name> runs the harness over tests/fuzz/corpus/<name> (the
#    seeds and each input a fuzzing run found), a ctest that `make test` runs.
#  - With -DPLUMBLINE_FUZZ=ON (clang; `make fuzz` configures build-fuzz so): fuzz_<name>, the
#    libFuzzer binary, with AddressSanitizer and UndefinedBehaviorSanitizer.
set(PLUMBLINE_FUZZ_HARNESSES
  cad:plumbline_cad
  ifc_text:plumbline_cad
  colmap_text:plumbline_slam
  colmap_binary:plumbline_slam
  stella:plumbline_slam
  map_json:plumbline_slam
  site:plumbline_inputs
  synth_config:plumbline_inputs
  clicks:plumbline_registration
  project:plumbline_project
  bcf:plumbline_bcf)

if(PLUMBLINE_FUZZ)
  add_custom_target(fuzz_all)
endif()
foreach(entry IN LISTS PLUMBLINE_FUZZ_HARNESSES)
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 lib)
  add_executable(fuzz_regression_${name} regression_main.cpp fuzz_${name}.cpp)
  target_link_libraries(fuzz_regression_${name} PRIVATE ${lib})
  add_test(NAME fuzz_corpus_${name}
    COMMAND fuzz_regression_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_corpus_${name} PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_600})
  if(PLUMBLINE_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${lib})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    # The harness reads in this process (coverage); the regression replay reads as the program does.
    target_compile_definitions(fuzz_${name} PRIVATE PLUMBLINE_LIBFUZZER=1)
    add_dependencies(fuzz_all fuzz_${name})
  endif()
endforeach()
