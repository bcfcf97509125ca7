# granfem: explicit finite elements for granular flows of deformable grains.
# Layers are CMake targets, and each target's include path holds only itself
# and what it may use, so that a forbidden include fails to build
# (cmake/GranfemLayers.cmake; tests/layers/ proves it):
#   granfem_frame  (no dependencies)  <- granfem_solver (Eigen, OpenMP)
#   granfem_frame  <- granfem_render (VTK, OSMesa/EGL, libav*)
#   granfem_solver + granfem_render <- granfem_pipelines (nlohmann-json, CLI11) <- granfem CLI
cmake_minimum_required(VERSION 3.22)
# C is declared as well as CXX: VTK's MPI dependency needs MPI's C component.
project(granfem VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# No fused multiply-add contraction: the same bits on every x86-64 machine
# for a given thread count (reproducibility is a contract, see README).
add_compile_options(-Wall -Wextra -ffp-contract=off)
include(cmake/sanitize.cmake)
include(cmake/fuzz.cmake)
# A compiler cache, where one is installed, makes rebuilds of several
# checkouts of the tree cheap; it never changes what is compiled.
find_program(GRANFEM_CCACHE ccache)
if(GRANFEM_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${GRANFEM_CCACHE})
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(cmake/GranfemLayers.cmake)

add_subdirectory(frame)
add_subdirectory(solver)
add_subdirectory(render)
add_subdirectory(pipelines)

enable_testing()
add_subdirectory(tests)
# The benchmarks are no test: the sanitizer and fuzz builds do not build them
# unless asked (they are out of `all` there).
if(GRANFEM_SANITIZE OR GRANFEM_FUZZ)
  add_subdirectory(bench EXCLUDE_FROM_ALL)
else()
  add_subdirectory(bench)
endif()
include(cmake/install.cmake)
