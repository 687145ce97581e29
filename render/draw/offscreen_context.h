// An off-screen OpenGL context: the one thing the drawing code needs from the
// platform. It makes a core-profile context current on the calling thread and
// hands out GL entry points by name; it owns no framebuffer the drawing code
// relies on. The drawing code (Canvas) always renders into framebuffer
// objects of its own and reads them back with glReadPixels, so any backend
// that gives a context works, with or without a default framebuffer.
//
// Two backends, each built when its package is present (CMake options
// ATLAS_GL_OSMESA, ATLAS_GL_EGL) and chosen at run time:
//   - OSMesa: Mesa's software off-screen API (llvmpipe). Removed in Mesa 25.1.
//   - EGL surfaceless: EGL_MESA_platform_surfaceless, a context with no
//     window system and no surface (llvmpipe where there is no GPU; set
//     LIBGL_ALWAYS_SOFTWARE=1 to insist on it).
// GlBackend::kAuto takes the environment variable ATLAS_GL_BACKEND ("osmesa",
// "egl" or "auto") and otherwise tries the built backends in the order OSMesa,
// EGL, so that a machine without OSMesa still renders.
//
//   atlas::OffscreenContextOptions options;          // kAuto, GL 3.3 core
//   std::unique_ptr<atlas::OffscreenContext> gl = atlas::CreateOffscreenContext(options);
//   using ClearFunction = void (*)(unsigned mask);   // PFNGLCLEARPROC of <GL/gl.h>
//   auto clear = reinterpret_cast<ClearFunction>(gl->GetProcAddress("glClear"));
//
// Rendering runs on one thread (rank 0, after the sweep); a context is
// current on the thread that created it.
#ifndef ATLAS_DRAW_OFFSCREEN_CONTEXT_H_
#define ATLAS_DRAW_OFFSCREEN_CONTEXT_H_

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace atlas {

enum class GlBackend {
  kAuto,            // ATLAS_GL_BACKEND, else the first built backend that starts
  kOsMesa,          // Mesa's software off-screen API (llvmpipe), Mesa ≤ 25.0
  kEglSurfaceless,  // EGL_MESA_platform_surfaceless
};

// "auto", "osmesa", "egl".
std::string_view GlBackendName(GlBackend backend);
// The backend named `name` (as GlBackendName), or nullopt.
std::optional<GlBackend> ParseGlBackend(std::string_view name);
// The backends built into this binary, in the order kAuto tries them.
std::vector<GlBackend> BuiltGlBackends();

struct OffscreenContextOptions {
  GlBackend backend = GlBackend::kAuto;
  int gl_major = 3;  // core profile version asked for; 3.3 is all we use
  int gl_minor = 3;
  int depth_bits = 24;  // of OSMesa's default framebuffer (EGL has none)

  bool IsValid(std::string* error) const;
};

using GlProc = void (*)();

class OffscreenContext {
 public:
  virtual ~OffscreenContext() = default;

  // Which implementation this is (never kAuto).
  virtual GlBackend backend() const = 0;
  // Makes this context current on the calling thread.
  virtual void MakeCurrent() = 0;
  // The entry point `name` ("glDrawArrays"), or null if the driver lacks it.
  virtual GlProc GetProcAddress(const char* name) const = 0;
  // One line for logs and PNG metadata, e.g. "OSMesa, OpenGL 4.5 (Core
  // Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)".
  virtual std::string Describe() const = 0;
};

// The context asked for, current on this thread; throws RenderError with the
// reason when it cannot be had (invalid options, a backend not built in, the
// driver refusing the version or profile; for kAuto, every backend's reason).
std::unique_ptr<OffscreenContext> CreateOffscreenContext(
    const OffscreenContextOptions& options = {});

namespace internal {
std::unique_ptr<OffscreenContext> CreateOsMesaContext(const OffscreenContextOptions& options);
std::unique_ptr<OffscreenContext> CreateEglContext(const OffscreenContextOptions& options);
// "OpenGL <version>, <renderer>" of the current context, via glGetString.
std::string DescribeGl(const OffscreenContext& context);
}  // namespace internal

}  // namespace atlas

#endif  // ATLAS_DRAW_OFFSCREEN_CONTEXT_H_
