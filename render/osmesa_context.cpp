// The OSMesa backend: Mesa's off-screen rendering into a client buffer
// (llvmpipe). Needs no display and no GPU; the default backend.
#include <GL/osmesa.h>

#include <vector>

#include "render/native_context.hpp"
#include "render/render_error.hpp"

namespace granfem::render {
namespace {

class OsmesaContext final : public NativeContext {
 public:
  OsmesaContext(int width, int height) {
    // OpenGL 3.2 core: the minimum VTK 9.1's OpenGL2 backend accepts.
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           8,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           2,
                           0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_)
      throw RenderError(
          "OSMesa backend: OSMesaCreateContextAttribs (OpenGL 3.2 core) failed; install Debian "
          "package libosmesa6 (scripts/install_deps.sh), or use render backend \"egl\"");
    resize(width, height);
  }
  ~OsmesaContext() override {
    if (OSMesaGetCurrentContext() == ctx_) OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(ctx_);
  }
  void make_current() override {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
      throw RenderError("OSMesa backend: OSMesaMakeCurrent failed (" + std::to_string(width_) + " x " +
                        std::to_string(height_) + " px)");
  }
  bool is_current() const override { return OSMesaGetCurrentContext() == ctx_; }
  void resize(int width, int height) override {
    width_ = width;
    height_ = height;
    // The default framebuffer. VTK draws into its own framebuffer object and
    // never blits here (NoBlit), but OSMesa needs a buffer to make current.
    buffer_.assign(static_cast<std::size_t>(width) * height * 4, 0);
    make_current();
  }
  std::string description() const override { return "OSMesa"; }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_;  // RGBA8
  int width_ = 0, height_ = 0;
};

}  // namespace

std::unique_ptr<NativeContext> make_osmesa_context(int width, int height) {
  return std::make_unique<OsmesaContext>(width, height);
}

}  // namespace granfem::render
