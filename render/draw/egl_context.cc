// The EGL surfaceless backend: a display on Mesa's surfaceless platform
// (EGL_MESA_platform_surfaceless: no window system, no GPU needed), a
// configless core-profile context (EGL_KHR_no_config_context) made current
// with no surface at all (EGL_KHR_surfaceless_context). The drawing code
// renders into its own framebuffer objects, so nothing else is needed. This
// is what replaces OSMesa, which Mesa 25.1 removes.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <mutex>
#include <string>

#include "draw/offscreen_context.h"
#include "draw/render_error.h"

namespace atlas::internal {
namespace {

std::string EglError(const char* what) {
  char text[96];
  std::snprintf(text, sizeof text, "%s failed (EGL error 0x%04X)", what,
                static_cast<unsigned>(eglGetError()));
  return text;
}

bool HasExtension(const char* list, const std::string& name) {
  if (list == nullptr) return false;
  const std::string all = std::string(" ") + list + " ";
  return all.find(" " + name + " ") != std::string::npos;
}

// eglTerminate ends every context on a display, and the surfaceless display
// is one per process: count the users and terminate after the last.
std::mutex display_mutex;
int display_users = 0;

class EglContext final : public OffscreenContext {
 public:
  explicit EglContext(const OffscreenContextOptions& options) {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!HasExtension(client, "EGL_MESA_platform_surfaceless")) {
      throw RenderError(
          "GL context: EGL has no EGL_MESA_platform_surfaceless (is libegl-mesa0 installed?)");
    }
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_display == nullptr) throw RenderError("GL context: EGL lacks eglGetPlatformDisplayEXT");
    display_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY)
      throw RenderError("GL context: " + EglError("EGL surfaceless display"));
    {
      std::lock_guard<std::mutex> lock(display_mutex);
      EGLint major = 0, minor = 0;
      if (!eglInitialize(display_, &major, &minor)) {
        throw RenderError("GL context: " + EglError("eglInitialize (surfaceless)"));
      }
      ++display_users;
    }
    try {
      const char* extensions = eglQueryString(display_, EGL_EXTENSIONS);
      for (const char* needed : {"EGL_KHR_surfaceless_context", "EGL_KHR_no_config_context"}) {
        if (!HasExtension(extensions, needed)) {
          throw RenderError(std::string("GL context: the EGL display lacks ") + needed);
        }
      }
      if (!eglBindAPI(EGL_OPENGL_API)) throw RenderError("GL context: " + EglError("eglBindAPI"));
      const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                   options.gl_major,
                                   EGL_CONTEXT_MINOR_VERSION,
                                   options.gl_minor,
                                   EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                   EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                   EGL_NONE};
      context_ = eglCreateContext(display_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
      if (context_ == EGL_NO_CONTEXT) {
        throw RenderError("GL context: EGL refused a core-profile OpenGL " +
                          std::to_string(options.gl_major) + "." +
                          std::to_string(options.gl_minor) + " context (" +
                          EglError("eglCreateContext") + ")");
      }
      MakeCurrent();
    } catch (...) {
      Release();
      throw;
    }
  }

  ~EglContext() override { Release(); }

  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  GlBackend backend() const override { return GlBackend::kEglSurfaceless; }

  void MakeCurrent() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      throw RenderError("GL context: " + EglError("eglMakeCurrent (no surface)"));
    }
  }

  GlProc GetProcAddress(const char* name) const override {
    // EGL_KHR_get_all_proc_addresses (Mesa): core entry points too.
    return reinterpret_cast<GlProc>(eglGetProcAddress(name));
  }

  std::string Describe() const override {
    const char* vendor = eglQueryString(display_, EGL_VENDOR);
    return std::string("EGL surfaceless (") + (vendor ? vendor : "?") + "), " + DescribeGl(*this);
  }

 private:
  void Release() {
    if (context_ != EGL_NO_CONTEXT) {
      if (eglGetCurrentContext() == context_) {
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      }
      eglDestroyContext(display_, context_);
      context_ = EGL_NO_CONTEXT;
    }
    std::lock_guard<std::mutex> lock(display_mutex);
    if (display_ != EGL_NO_DISPLAY && --display_users == 0) eglTerminate(display_);
    display_ = EGL_NO_DISPLAY;
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<OffscreenContext> CreateEglContext(const OffscreenContextOptions& options) {
  return std::make_unique<EglContext>(options);
}

}  // namespace atlas::internal
