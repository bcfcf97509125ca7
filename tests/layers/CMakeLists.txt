# The layering rules as tests (docs/ARCHITECTURE.md, "Layers"). Each test
# compiles `#include HEADER` with the very command that compiles one of the
# layer's own files (compile_commands.json) and asserts that a forbidden header
# fails to compile, named as missing or forbidden, and that an allowed one
# compiles. The allowed cases are the controls: a "rejects" test cannot pass
# because the command itself is broken.
#
# Tried by hand. With granfem_solver exporting the repository root again (its
# include path before cmake/GranfemLayers.cmake),
# layers.solver.rejects.render_image_hpp fails: `#include "render/image.hpp"
# compiles in the layer of .../solver/core/errors.cpp`, and
# layers.solver.rejects.pipelines_run_plan_hpp fails because plan.hpp is found
# and only something it includes is not ("failed to compile, but not because
# the header is out of reach"). With the layers as they are,
# `#include "render/image.hpp"` added to solver/core/errors.cpp fails to
# compile with "render/image.hpp: No such file or directory", and
# `#include <nlohmann/json.hpp>` there with "<nlohmann/json.hpp> is forbidden
# in this layer".
set(GRANFEM_LAYER_PROBES ${CMAKE_CURRENT_BINARY_DIR}/probes)
file(MAKE_DIRECTORY ${GRANFEM_LAYER_PROBES})

# [in] layer: the test names' prefix; source: a file of the layer, from the
# root; expect: allows | rejects; ARGN: the headers.
function(granfem_layer_rule layer source expect)
  foreach(header ${ARGN})
    string(MAKE_C_IDENTIFIER "${header}" id)
    set(name layers.${layer}.${expect}.${id})
    add_test(NAME ${name}
      COMMAND ${CMAKE_COMMAND}
        -DCOMPILE_COMMANDS=${PROJECT_BINARY_DIR}/compile_commands.json
        -DSOURCE=${PROJECT_SOURCE_DIR}/${source} -DHEADER=${header} -DEXPECT=${expect}
        -DPROBE_DIR=${GRANFEM_LAYER_PROBES}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/check_include.cmake)
    set_tests_properties(${name} PROPERTIES LABELS layers)
  endforeach()
endfunction()

# frame: the frame data model alone; nothing of the project, no library.
granfem_layer_rule(frame frame/frame.cpp allows frame/frame.hpp)
granfem_layer_rule(frame frame/frame.cpp rejects
  solver/core/types.hpp render/image.hpp pipelines/run/plan.hpp
  Eigen/Core vtkRenderer.h nlohmann/json.hpp CLI/CLI.hpp)

# solver: itself, frame, Eigen, OpenMP. Never render, pipelines, JSON, CLI, VTK.
granfem_layer_rule(solver solver/core/errors.cpp allows
  solver/core/types.hpp frame/frame.hpp Eigen/Core omp.h)
granfem_layer_rule(solver solver/core/errors.cpp rejects
  render/image.hpp pipelines/run/plan.hpp nlohmann/json.hpp nlohmann/json_fwd.hpp
  CLI/CLI.hpp vtkRenderer.h)

# render: itself, frame, VTK (privately). Never solver, pipelines, JSON, CLI, Eigen.
granfem_layer_rule(render render/image.cpp allows
  render/image.hpp frame/frame.hpp vtkRenderer.h)
granfem_layer_rule(render render/image.cpp rejects
  solver/core/types.hpp pipelines/run/plan.hpp nlohmann/json.hpp CLI/CLI.hpp Eigen/Core)

# pipelines and the CLI: everything below them, nlohmann-json, CLI11.
granfem_layer_rule(pipelines pipelines/run/plan.cpp allows
  pipelines/run/plan.hpp solver/time/explicit_solver.hpp render/fringe_renderer.hpp
  frame/frame.hpp nlohmann/json.hpp)
granfem_layer_rule(cli pipelines/main.cpp allows CLI/CLI.hpp)
