// The EGL backend: a GPU's EGL device when one is present
// (EGL_EXT_platform_device), else Mesa's surfaceless platform (llvmpipe).
// The context is made current with no surface (EGL_KHR_surfaceless_context):
// VTK renders into its own framebuffer object.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "render/native_context.hpp"
#include "render/render_error.hpp"

namespace granfem::render {
namespace {

std::string egl_error() {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04x", static_cast<unsigned>(eglGetError()));
  return buf;
}

class EglContext final : public NativeContext {
 public:
  EglContext() {
    const char* client_ext_c = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    const std::string client_ext = client_ext_c ? client_ext_c : "";
    auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display && client_ext.find("EGL_EXT_platform_device") != std::string::npos)
      try_devices(get_platform_display);
    if (display_ == EGL_NO_DISPLAY && get_platform_display &&
        client_ext.find("EGL_MESA_platform_surfaceless") != std::string::npos) {
      EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      EGLint major = 0, minor = 0;
      if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) {
        display_ = d;
        how_ = "EGL surfaceless";
      }
    }
    if (display_ == EGL_NO_DISPLAY)
      throw RenderError(
          "EGL backend: neither an EGL device nor Mesa's surfaceless platform could be initialised "
          "(last EGL error " +
          egl_error() +
          "); install Debian packages libegl1 libegl-mesa0 "
          "(scripts/install_deps.sh), or use render backend \"osmesa\"");
    if (!eglBindAPI(EGL_OPENGL_API)) throw RenderError("EGL backend (" + how_ + "): eglBindAPI(OpenGL) failed");
    // EGL_SURFACE_TYPE defaults to EGL_WINDOW_BIT, which neither a device
    // nor the surfaceless platform offers; ask for pbuffer-capable configs,
    // then for any (a mask of 0 matches every config).
    EGLConfig config = nullptr;
    EGLint n_configs = 0;
    for (EGLint surface_type : {EGLint{EGL_PBUFFER_BIT}, EGLint{0}}) {
      const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                       surface_type,
                                       EGL_RENDERABLE_TYPE,
                                       EGL_OPENGL_BIT,
                                       EGL_RED_SIZE,
                                       8,
                                       EGL_GREEN_SIZE,
                                       8,
                                       EGL_BLUE_SIZE,
                                       8,
                                       EGL_DEPTH_SIZE,
                                       24,
                                       EGL_NONE};
      if (eglChooseConfig(display_, config_attribs, &config, 1, &n_configs) && n_configs >= 1) break;
    }
    if (n_configs < 1)
      throw RenderError("EGL backend (" + how_ + "): no RGB8 + depth24 OpenGL config (eglChooseConfig)");
    // OpenGL 3.2 core: the minimum VTK 9.1's OpenGL2 backend accepts.
    const EGLint context_attribs[] = {
        EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 2, EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
    if (context_ == EGL_NO_CONTEXT)
      throw RenderError("EGL backend (" + how_ + "): eglCreateContext (OpenGL 3.2 core) failed, error " + egl_error());
    make_current();
  }
  ~EglContext() override {
    if (eglGetCurrentContext() == context_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    // eglTerminate is not called: the display is shared process-wide by EGL
    // and other live contexts on it would die with it.
  }
  void make_current() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw RenderError("EGL backend (" + how_ + "): eglMakeCurrent without a surface failed, error " + egl_error() +
                        " (needs EGL_KHR_surfaceless_context)");
  }
  bool is_current() const override { return eglGetCurrentContext() == context_; }
  void resize(int, int) override {}  // no surface: VTK's framebuffer object has the size
  std::string description() const override { return how_; }

 private:
  void try_devices(PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display) {
    auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    auto query_device_string =
        reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
    if (!query_devices) return;
    EGLDeviceEXT devices[16];
    EGLint n = 0;
    if (!query_devices(16, devices, &n)) return;
    for (EGLint i = 0; i < n && display_ == EGL_NO_DISPLAY; ++i) {
      // Mesa's software device is the same llvmpipe as surfaceless: skip it
      // here so that this branch picks real GPUs only.
      const char* dext = query_device_string ? query_device_string(devices[i], EGL_EXTENSIONS) : nullptr;
      if (dext && std::strstr(dext, "EGL_MESA_device_software")) continue;
      EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
      EGLint major = 0, minor = 0;
      if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) {
        display_ = d;
        how_ = "EGL device " + std::to_string(i);
      }
    }
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::string how_;
};

}  // namespace

std::unique_ptr<NativeContext> make_egl_context(int, int) { return std::make_unique<EglContext>(); }

}  // namespace granfem::render
