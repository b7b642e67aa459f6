# Sanitized code (make sanitize) runs several times slower: every test's time limit is scaled, so
# that a limit reached means a hang, not AddressSanitizer's overhead.
if(PLUMBLINE_SANITIZE)
  set(PLUMBLINE_TIMEOUT_SCALE 6)
else()
  set(PLUMBLINE_TIMEOUT_SCALE 1)
endif()
foreach(limit 300 600 900 1800)
  math(EXPR PLUMBLINE_TIMEOUT_${limit} "${limit} * ${PLUMBLINE_TIMEOUT_SCALE}")
endforeach()

# One gtest target per module, mirroring src/ (shared/STYLE.md).
function(plumbline_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    PLUMBLINE_SHARED_DIR="${PLUMBLINE_SHARED_DIR}"
    PLUMBLINE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    PLUMBLINE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${PLUMBLINE_TIMEOUT_600})
endfunction()

add_subdirectory(geometry)
add_subdirectory(cad)
add_subdirectory(bcf)
add_subdirectory(slam)
add_subdirectory(inputs)
add_subdirectory(synth)
add_subdirectory(registration)
add_subdirectory(project)
add_subdirectory(planes)
add_subdirectory(spatial)
add_subdirectory(texture)
add_subdirectory(metric)
add_subdirectory(eval)
add_subdirectory(report)
add_subdirectory(cli)
add_subdirectory(app)
add_subdirectory(style)
add_subdirectory(fuzz)
