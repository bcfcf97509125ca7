// Internal to render/: the platform GL context under an OffscreenContext.
// OSMesa and EGL each live in their own file (osmesa_context.cpp,
// egl_context.cpp) because their headers pull in gl.h, which must never meet
// VTK's GLEW header in one translation unit.
#pragma once
#include <memory>
#include <string>

namespace granfem::render {

class NativeContext {
 public:
  virtual ~NativeContext() = default;
  virtual void make_current() = 0;  // throws RenderError on failure
  virtual bool is_current() const = 0;
  virtual void resize(int width, int height) = 0;  // [px]
  virtual std::string description() const = 0;     // "OSMesa", "EGL surfaceless", "EGL device 0"
};

// Both create the context (OpenGL 3.2 core, as VTK 9.1 needs) and make it
// current. Throw RenderError naming the backend and what to install.
std::unique_ptr<NativeContext> make_osmesa_context(int width, int height);
std::unique_ptr<NativeContext> make_egl_context(int width, int height);

}  // namespace granfem::render
