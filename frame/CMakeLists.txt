# granfem_frame: the frame data model, the one interface between solving and
# rendering. No dependencies at all.
file(GLOB GRANFEM_FRAME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granfem_frame STATIC ${GRANFEM_FRAME_SOURCES})
granfem_layer_include_root(granfem_frame frame)
granfem_forbid_pipeline_headers(granfem_frame)
set_target_properties(granfem_frame PROPERTIES POSITION_INDEPENDENT_CODE ON)
