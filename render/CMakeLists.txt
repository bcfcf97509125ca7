# granfem_render: headless VTK (OSMesa or EGL) + libav*. Reads frames only
# (frame/frame.hpp): no solver internals, no JSON. Its public headers
# are VTK-free (pimpl), so VTK and libav* are PRIVATE dependencies.
file(GLOB GRANFEM_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The GLX shim is compiled into every executable that links granfem_render
# (INTERFACE source below), not into the library itself.
list(FILTER GRANFEM_RENDER_SOURCES EXCLUDE REGEX ".*/glx_shim\\.cpp$")

find_package(PkgConfig REQUIRED)
# OSMesa must come before VTK on the link line: libOSMesa and glvnd's libGL
# both export the gl* entry points, and ours must win (both dispatch through
# Mesa's shared libglapi, which the EGL backend's Mesa driver also sets).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
# VTK's MPI dependency needs MPI's C component found first (Debian's VTK 9.1).
find_package(MPI COMPONENTS C)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonColor
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation
  RenderingContext2D RenderingContextOpenGL2 ChartsCore
  IOImage)

# The one font every label uses (fonts-dejavu-core, scripts/install_deps.sh).
set(GRANFEM_FONT_FILE /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf)
if(NOT EXISTS ${GRANFEM_FONT_FILE})
  message(FATAL_ERROR "granfem_render: ${GRANFEM_FONT_FILE} missing: install Debian package fonts-dejavu-core (scripts/install_deps.sh)")
endif()

add_library(granfem_render STATIC ${GRANFEM_RENDER_SOURCES})
granfem_layer_include_root(granfem_render render)
granfem_forbid_pipeline_headers(granfem_render)
target_compile_definitions(granfem_render PRIVATE GRANFEM_FONT_FILE="${GRANFEM_FONT_FILE}")
target_link_libraries(granfem_render
  PUBLIC granfem_frame
  PRIVATE PkgConfig::OSMESA PkgConfig::EGL ${VTK_LIBRARIES} PkgConfig::LIBAV)
vtk_module_autoinit(TARGETS granfem_render MODULES ${VTK_LIBRARIES})

# GLX shim (see glx_shim.cpp): compiled into each consumer and its symbols
# exported from the executable's dynamic symbol table, where GLEW (loaded by
# VTK) finds them before libGLX's.
target_sources(granfem_render INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/glx_shim.cpp)
target_link_libraries(granfem_render INTERFACE PkgConfig::OSMESA PkgConfig::EGL)
foreach(sym glXGetProcAddressARB glXQueryVersion glXGetClientString)
  target_link_options(granfem_render INTERFACE "LINKER:--export-dynamic-symbol=${sym}")
endforeach()
