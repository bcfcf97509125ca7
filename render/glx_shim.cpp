// GLX shim for headless VTK (render/offscreen_context.hpp, DEVELOPERS.md).
//
// Debian 12's VTK 9.1 links the GLX flavour of GLEW. glewInit() asks
// glXGetProcAddressARB for every entry point, then glxewInit() asks for
// glXGetCurrentDisplay and fails with GLEW_ERROR_NO_GLX_DISPLAY when it
// returns null - which it always does with no X server. VTK then skips its GL
// set-up and textures (text, scalar bars) render black.
//
// This file is compiled into every executable that links granfem_render
// (an INTERFACE source of that target) and its three symbols are exported
// from the executable (--export-dynamic-symbol), so the dynamic linker binds
// GLEW's calls here rather than to libGLX:
//  - glXGetProcAddressARB forwards to OSMesaGetProcAddress when an OSMesa
//    context is current, else to eglGetProcAddress; asked for
//    glXGetCurrentDisplay it returns a function giving a non-null dummy display;
//  - glXQueryVersion answers GLX 1.4 (GLEW only records it);
//  - glXGetClientString answers "" (no GLX extensions).
// The dummy display is never dereferenced: GLEW only passes it back to the
// two functions above.
#include <EGL/egl.h>
#include <GL/osmesa.h>

#include <cstring>

namespace {

char dummy_display_storage;  // its address is the "display" GLEW gets

void* shim_glx_get_current_display() { return &dummy_display_storage; }

using ProcAddress = void (*)();

}  // namespace

extern "C" {

__attribute__((visibility("default"))) ProcAddress glXGetProcAddressARB(const unsigned char* name) {
  const char* n = reinterpret_cast<const char*>(name);
  if (std::strcmp(n, "glXGetCurrentDisplay") == 0) return reinterpret_cast<ProcAddress>(&shim_glx_get_current_display);
  if (std::strncmp(n, "glX", 3) == 0) return nullptr;  // no other GLX entry point exists here
  if (OSMesaGetCurrentContext() != nullptr) return reinterpret_cast<ProcAddress>(OSMesaGetProcAddress(n));
  return reinterpret_cast<ProcAddress>(eglGetProcAddress(n));
}

__attribute__((visibility("default"))) int glXQueryVersion(void* /*display*/, int* major, int* minor) {
  if (major) *major = 1;
  if (minor) *minor = 4;
  return 1;  // True
}

__attribute__((visibility("default"))) const char* glXGetClientString(void* /*display*/, int /*name*/) { return ""; }

}  // extern "C"
