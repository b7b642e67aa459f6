# Checks of the code's shape (issue 13), in ctest so that they hold: the layering of the CMake
# targets, no long functions in the core libraries, the checked-in clang-format style.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_test(NAME style_layering
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check-layering.py ${CMAKE_BINARY_DIR})

# Core libraries: everything but the CLI and the window. A function listed in
# long-functions.allow may keep its current length until it is split, and no longer.
set(PLUMBLINE_CORE_DIRS util geometry image cad bcf slam inputs synth registration project planes spatial
    texture metric eval report)
list(TRANSFORM PLUMBLINE_CORE_DIRS PREPEND src/)
add_test(NAME style_function_length
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/long-functions.py --limit 80
          --allow ${CMAKE_CURRENT_SOURCE_DIR}/long-functions.allow --root ${CMAKE_SOURCE_DIR}
          ${PLUMBLINE_CORE_DIRS}
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

# The checked-in .clang-format (Google, 100 columns) holds for src/, include/ and tests/.
add_test(NAME style_format COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-format.sh ${CMAKE_SOURCE_DIR})
