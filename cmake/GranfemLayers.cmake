# The layers' include paths (docs/ARCHITECTURE.md, "Layers").
#
# Sources name every project header from the repository root ("solver/...",
# "render/..."). Exporting the root itself would let any file include any
# layer, so a layer exports instead a folder of its own that holds one link,
# <folder> -> the source folder: "solver/..." resolves in granfem_solver and in
# whatever links it, "render/..." does not. The links live in the build tree
# (build/include_roots/); compiler messages name headers by the link's path.
set(GRANFEM_INCLUDE_ROOTS ${PROJECT_BINARY_DIR}/include_roots)

# [in] target: a layer's library; folder: its folder under the repository root.
function(granfem_layer_include_root target folder)
  set(root ${GRANFEM_INCLUDE_ROOTS}/${folder})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
  # Build tree only: the links are no path to export from an install, which
  # names its own include folder (INSTALL_INTERFACE).
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${root}>)
endfunction()

# nlohmann-json and CLI11 sit in /usr/include, on every compiler's default
# path, where no include path can hide them. The layers below pipelines/ put a
# folder of same-named headers in front of it, each of which stops the compile
# with #error.
set(GRANFEM_FORBIDDEN_HEADERS ${PROJECT_BINARY_DIR}/forbidden_headers)
foreach(header nlohmann/json.hpp nlohmann/json_fwd.hpp CLI/CLI.hpp CLI/App.hpp)
  set(content "#error \"<${header}> is forbidden in this layer: only pipelines/ reads JSON and the command line (docs/ARCHITECTURE.md, Layers)\"\n")
  file(CONFIGURE OUTPUT ${GRANFEM_FORBIDDEN_HEADERS}/${header} CONTENT "${content}" @ONLY)
endforeach()

# [in] target: a layer below pipelines/ (frame, solver, render).
function(granfem_forbid_pipeline_headers target)
  target_include_directories(${target} BEFORE PRIVATE ${GRANFEM_FORBIDDEN_HEADERS})
endfunction()
