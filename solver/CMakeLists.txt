# granfem_solver: std + Eigen + OpenMP. Never JSON, never VTK.
file(GLOB_RECURSE GRANFEM_SOLVER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/elements/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/materials/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/time/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/energy/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/contact/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/activity/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fidelity/*.cpp)
add_library(granfem_solver STATIC ${GRANFEM_SOLVER_SOURCES})
granfem_layer_include_root(granfem_solver solver)
granfem_forbid_pipeline_headers(granfem_solver)
target_link_libraries(granfem_solver PUBLIC granfem_frame OpenMP::OpenMP_CXX Eigen3::Eigen)

# Gmsh meshes arbitrary grain outlines (solver/mesh/outline_mesh.cpp).
find_library(GMSH_LIBRARY NAMES gmsh REQUIRED)
find_path(GMSH_INCLUDE_DIR NAMES gmsh.h REQUIRED)
target_include_directories(granfem_solver PRIVATE ${GMSH_INCLUDE_DIR})
target_link_libraries(granfem_solver PRIVATE ${GMSH_LIBRARY})

# The solver never reads errno after a math call: without errno, std::sqrt is one
# instruction and the element and node loops vectorise. Values are unchanged
# (IEEE sqrt either way), so results stay bitwise reproducible.
target_compile_options(granfem_solver PRIVATE -fno-math-errno)
