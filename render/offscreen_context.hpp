// A headless OpenGL context with a VTK render window drawing into it:
// OSMesa (the default) or EGL (a GPU's EGL device when one is
// present, else Mesa's surfaceless platform). Works with DISPLAY unset.
//
// Make ONE per run and reuse it for every frame and plot: creating a context
// costs tens of milliseconds and VTK's shaders are compiled per context.
// Not thread-safe: use a context from the thread that created it.
//
// Why the GLX shim (render/glx_shim.cpp): Debian's VTK 9.1 is built for X and
// its GLEW is the GLX flavour, so glewInit fails without an X display and VTK
// skips its GL set-up (textures, hence text and scalar bars, come out black).
// Every executable that links granfem_render therefore carries glx_shim.cpp,
// which answers GLEW's few GLX calls by forwarding to OSMesa or EGL.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "render/image.hpp"
#include "render/render_settings.hpp"

class vtkGenericOpenGLRenderWindow;  // VTK stays out of users' includes

namespace granfem::render {

class OffscreenContext {
 public:
  // [in] backend: which context to make; width, height: initial window size [px].
  // Throws RenderError naming the backend and the Debian package to install
  // when it cannot start (e.g. "EGL: eglInitialize failed ... install libegl-mesa0").
  OffscreenContext(Backend backend, int width, int height);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  Backend backend() const;
  std::string description() const;  // e.g. "OSMesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)"

  // Resizes the window (cheap when unchanged). [in] width, height [px] > 0.
  void resize(int width, int height);
  int width() const;
  int height() const;

  // Makes this context current (done by every render call; public for tests).
  void make_current();

  // Renders the window's renderers now and reads back the colour buffer.
  // [out] the image, top row first.
  RgbImage render_and_read();
  // The same into an image the caller keeps: reuses img's storage when the
  // size is unchanged (no allocation per movie frame). [out] img.
  void render_and_read(RgbImage& img);

  // The VTK window that draws into this context. Owned by the context, valid
  // for its lifetime. For render/ internals (FringeRenderer, plots).
  vtkGenericOpenGLRenderWindow* window();

  // Process-wide count of contexts created so far (the pipeline's plan tests
  // check "no GL context when nothing is rendered" with it).
  static std::int64_t contexts_created();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// "osmesa" / "egl" <-> Backend. parse throws RenderError listing valid names.
const char* backend_name(Backend b);
Backend parse_backend(const std::string& name);

// The backend a caller gets when none is configured: GRANFEM_RENDER_BACKEND
// if set in the environment ("osmesa" or "egl"), else osmesa.
Backend default_backend();

}  // namespace granfem::render
