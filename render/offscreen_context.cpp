// Headless OpenGL contexts (OSMesa, EGL) and the VTK window that draws into
// them. See offscreen_context.hpp for why the GLX shim exists.
//
// VTK 9.1 renders into its own framebuffer object (RenderFramebuffer); the
// window is put in NoBlit mode so nothing is ever copied to the default
// framebuffer (EGL surfaceless has none), and pixels are read back from VTK's
// framebuffer with GetPixelData(front = 0).
#include "render/offscreen_context.hpp"

// VTK's GLEW header must precede any gl.h (GL/osmesa.h includes it).
#include <vtk_glew.h>  // glGetString (through VTK's GLEW, as VTK itself calls GL)

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include "render/native_context.hpp"
#include "render/render_error.hpp"

namespace granfem::render {
namespace {

std::atomic<std::int64_t> g_contexts_created{0};

}  // namespace

struct OffscreenContext::Impl {
  Backend backend = Backend::osmesa;
  int width = 0, height = 0;
  std::unique_ptr<NativeContext> native;
  std::string description;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkCallbackCommand> make_current_cb, is_current_cb, frame_cb, error_cb;
  std::string vtk_error;                // the first error VTK reported on the window, "" if none
  vtkNew<vtkUnsignedCharArray> pixels;  // read-back buffer, reused frame after frame

  void make_current() { native->make_current(); }

  void check_vtk_error(const char* during) {
    if (vtk_error.empty()) return;
    std::string msg = std::string(backend_name(backend)) + " backend (" + description + "): VTK reported an error " +
                      during + ": " + vtk_error;
    if (vtk_error.find("GLEW") != std::string::npos)
      msg +=
          " - this executable lacks render/glx_shim.cpp's exported glX* symbols (link granfem_render into it "
          "PUBLIC, see render/CMakeLists.txt)";
    vtk_error.clear();
    throw RenderError(msg);
  }

  void create_window() {
    window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
    // VTK asks through events whether our context is current, and to make it so.
    make_current_cb->SetClientData(this);
    make_current_cb->SetCallback(
        [](vtkObject*, unsigned long, void* client, void*) { static_cast<Impl*>(client)->native->make_current(); });
    is_current_cb->SetClientData(this);
    is_current_cb->SetCallback([](vtkObject*, unsigned long, void* client, void* call) {
      *static_cast<bool*>(call) = static_cast<Impl*>(client)->native->is_current();
    });
    frame_cb->SetCallback([](vtkObject*, unsigned long, void*, void*) {});  // nothing to swap
    window->AddObserver(vtkCommand::WindowMakeCurrentEvent, make_current_cb);
    window->AddObserver(vtkCommand::WindowIsCurrentEvent, is_current_cb);
    window->AddObserver(vtkCommand::WindowFrameEvent, frame_cb);
    // VTK reports a failed GL set-up (e.g. "GLEW could not be initialized")
    // as an error event and carries on, drawing wrong images: catch it.
    error_cb->SetClientData(this);
    error_cb->SetCallback([](vtkObject*, unsigned long, void* client, void* call) {
      auto* self = static_cast<Impl*>(client);
      if (self->vtk_error.empty()) self->vtk_error = call ? static_cast<const char*>(call) : "unknown VTK error";
    });
    window->AddObserver(vtkCommand::ErrorEvent, error_cb);
    window->SetOwnContext(false);
    window->SetMultiSamples(0);  // exact, reproducible pixels (no MSAA resolve)
    window->SetFrameBlitModeToNoBlit();
    window->SetSize(width, height);
    window->SetReadyForRendering(true);
    window->SetIsCurrent(true);
    window->SetShowWindow(false);
  }

  ~Impl() {
    if (native && window) {
      native->make_current();
      window->ReleaseGraphicsResources(window);  // while the context still lives
    }
    window = nullptr;
    native.reset();
  }
};

OffscreenContext::OffscreenContext(Backend backend, int width, int height) : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0)
    throw RenderError("OffscreenContext: size " + std::to_string(width) + " x " + std::to_string(height) +
                      " px: both must be > 0");
  impl_->backend = backend;
  impl_->width = width;
  impl_->height = height;
  impl_->native = backend == Backend::osmesa ? make_osmesa_context(width, height) : make_egl_context(width, height);
  impl_->description = impl_->native->description();
  impl_->create_window();
  // Initialise VTK's GL state now (GLEW included), so a broken set-up fails here.
  // VTK sets up its GL state (GLEW included) on the first render: do it now,
  // with no renderers, so that a broken set-up fails here, loudly.
  impl_->window->Render();
  impl_->check_vtk_error("setting up OpenGL");
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  impl_->description += std::string(", ") + (renderer ? renderer : "unknown renderer");
  ++g_contexts_created;
}

OffscreenContext::~OffscreenContext() = default;

Backend OffscreenContext::backend() const { return impl_->backend; }
std::string OffscreenContext::description() const { return impl_->description; }
int OffscreenContext::width() const { return impl_->width; }
int OffscreenContext::height() const { return impl_->height; }
vtkGenericOpenGLRenderWindow* OffscreenContext::window() { return impl_->window; }
void OffscreenContext::make_current() { impl_->make_current(); }
std::int64_t OffscreenContext::contexts_created() { return g_contexts_created.load(); }

void OffscreenContext::resize(int width, int height) {
  if (width <= 0 || height <= 0)
    throw RenderError("OffscreenContext::resize: " + std::to_string(width) + " x " + std::to_string(height) +
                      " px: both must be > 0");
  if (width == impl_->width && height == impl_->height) return;
  impl_->width = width;
  impl_->height = height;
  impl_->native->resize(width, height);
  impl_->make_current();
  impl_->window->SetSize(width, height);
}

RgbImage OffscreenContext::render_and_read() {
  RgbImage img;
  render_and_read(img);
  return img;
}

void OffscreenContext::render_and_read(RgbImage& img) {
  impl_->make_current();
  vtkGenericOpenGLRenderWindow* w = impl_->window;
  w->Render();
  impl_->check_vtk_error("rendering");
  const int W = impl_->width, H = impl_->height;
  const auto n_px = static_cast<vtkIdType>(W) * H;
  // The same array every frame: VTK reuses its storage when the size is
  // unchanged, so a movie frame allocates nothing (a fresh 6 MB buffer per
  // 1080p frame costs page faults comparable to the rendering itself).
  vtkUnsignedCharArray* data = impl_->pixels;
  // front = 0: VTK's render framebuffer (NoBlit: nothing went to a front buffer).
  w->GetPixelData(0, 0, W - 1, H - 1, 0, data, 0);
  if (data->GetNumberOfTuples() != n_px || data->GetNumberOfComponents() != 3)
    throw RenderError(std::string(backend_name(impl_->backend)) + ": read back " +
                      std::to_string(data->GetNumberOfTuples()) + " pixels, expected " + std::to_string(n_px));
  img.width = W;
  img.height = H;
  img.rgb.resize(static_cast<std::size_t>(n_px) * 3);  // no-op when reused at the same size
  // OpenGL's rows go bottom-up; images top-down.
  const std::size_t row = static_cast<std::size_t>(W) * 3;
  const unsigned char* src = data->GetPointer(0);
  for (int y = 0; y < H; ++y) std::memcpy(img.rgb.data() + row * y, src + row * (H - 1 - y), row);
}

const char* backend_name(Backend b) { return b == Backend::osmesa ? "osmesa" : "egl"; }

Backend parse_backend(const std::string& name) {
  if (name == "osmesa") return Backend::osmesa;
  if (name == "egl") return Backend::egl;
  throw RenderError("render backend \"" + name + "\": valid backends are \"osmesa\", \"egl\"");
}

Backend default_backend() {
  const char* env = std::getenv("GRANFEM_RENDER_BACKEND");
  return env && *env ? parse_backend(env) : Backend::osmesa;
}

}  // namespace granfem::render
