# Generates the paper site into OUT with the plumbline CLI unless a complete one is there (its
# site.json is written last). cmake -DPLUMBLINE=... -DOUT=... -P generate_once.cmake
if(EXISTS "${OUT}/site.json" AND EXISTS "${OUT}/ground_truth.json")
  message(STATUS "paper site present: ${OUT}")
  return()
endif()
execute_process(COMMAND "${PLUMBLINE}" synth --preset paper --out "${OUT}" --force --quiet
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plumbline synth --preset paper failed (${rc})")
endif()
