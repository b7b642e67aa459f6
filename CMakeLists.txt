cmake_minimum_required(VERSION 3.25)
# C is enabled because PCL's config pulls VTK, whose VTK::mpi needs MPI::MPI_C (shared/BUILD-NOTES.md).
project(plumbline VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PLUMBLINE_BUILD_TESTS "Build the tests" ON)
# `make fuzz` (issue 15): clang, every target instrumented for libFuzzer with ASan and UBSan.
option(PLUMBLINE_FUZZ "Build the libFuzzer harnesses (clang only)" OFF)
# `make sanitize` (issue 15): the whole suite with AddressSanitizer and UndefinedBehaviorSanitizer;
# an undefined-behaviour report ends the process so that the test fails.
option(PLUMBLINE_SANITIZE "Build with ASan and UBSan" OFF)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d features2d stitching)
find_package(assimp REQUIRED)
find_package(embree 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Ceres REQUIRED)
find_package(Boost REQUIRED)
# The workstation window (src/app): GLFW, glm, Dear ImGui 1.86 (Debian: core library via pkg-config,
# backends as sources), libepoxy as the GL loader.
find_package(glfw3 REQUIRED)
find_package(glm REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui stb)  # libimgui.a needs -lstb
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
if(PLUMBLINE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
endif()

# Where tests find shared/ (real files made elsewhere) and the source tree.
set(PLUMBLINE_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "The read-only shared/ folder")

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(PLUMBLINE_FUZZ)
  # -gline-tables-only as OSS-Fuzz builds: symbolized reports at a fraction of -g's compile time.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PLUMBLINE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

# Modules, lowest layer first; each target links only what it may use (shared/STYLE.md).
add_subdirectory(src/util)
add_subdirectory(src/geometry)
add_subdirectory(src/image)
add_subdirectory(src/cad)
add_subdirectory(src/bcf)
add_subdirectory(src/slam)
add_subdirectory(src/inputs)
add_subdirectory(src/synth)
add_subdirectory(src/registration)
add_subdirectory(src/project)
add_subdirectory(src/planes)
add_subdirectory(src/spatial)
add_subdirectory(src/texture)
add_subdirectory(src/metric)
add_subdirectory(src/eval)
add_subdirectory(src/report)
add_subdirectory(src/cli)
add_subdirectory(src/app)

# The layering, as built: docs/data-model.md, tests/style (module_graph.cmake).
include(scripts/module_graph.cmake)
plumbline_write_module_graph(
  plumbline_util plumbline_geometry plumbline_image plumbline_cad plumbline_bcf plumbline_slam plumbline_inputs
  plumbline_synth plumbline_registration plumbline_project plumbline_planes plumbline_spatial
  plumbline_texture plumbline_metric plumbline_eval plumbline_report plumbline plumbline_app_core
  plumbline-app)

if(PLUMBLINE_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
