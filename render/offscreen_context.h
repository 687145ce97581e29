// An off-screen OpenGL context: the one thing the drawing code needs from the
// platform. It makes a core-profile context current on the calling thread and
// hands out GL entry points by name; it owns no framebuffer the drawing code
// relies on. The drawing code (Canvas) always renders into framebuffer
// objects of its own and reads them back with glReadPixels, so a backend
// without a default framebuffer (EGL surfaceless, the successor of OSMesa,
// which Mesa 25.1 removes) can be added here without touching any drawing
// code: implement OffscreenContext and add a case to CreateOffscreenContext.
//
//   atlas::OffscreenContextOptions options;          // OSMesa, GL 3.3 core
//   std::unique_ptr<atlas::OffscreenContext> gl = atlas::CreateOffscreenContext(options);
//   auto clear = reinterpret_cast<PFNGLCLEARPROC>(gl->GetProcAddress("glClear"));
//
// Rendering runs on one thread (rank 0, after the sweep); a context is
// current on the thread that created it.
#ifndef ATLAS_RENDER_OFFSCREEN_CONTEXT_H_
#define ATLAS_RENDER_OFFSCREEN_CONTEXT_H_

#include <memory>
#include <string>

namespace atlas {

enum class GlBackend {
  kOsMesa,          // Mesa's software off-screen API (llvmpipe), Mesa ≤ 25.0
  kEglSurfaceless,  // EGL_MESA_platform_surfaceless: not built yet
};

struct OffscreenContextOptions {
  GlBackend backend = GlBackend::kOsMesa;
  int gl_major = 3;     // core profile version asked for; 3.3 is all we use
  int gl_minor = 3;
  int depth_bits = 24;  // asked for explicitly: OSMesa's default is none

  bool IsValid(std::string* error) const;
};

using GlProc = void (*)();

class OffscreenContext {
 public:
  virtual ~OffscreenContext() = default;

  // Makes this context current on the calling thread.
  virtual void MakeCurrent() = 0;
  // The entry point `name` ("glDrawArrays"), or null if the driver lacks it.
  virtual GlProc GetProcAddress(const char* name) const = 0;
  // One line for logs and PNG metadata, e.g. "OSMesa, OpenGL 4.5 core, llvmpipe".
  virtual std::string Describe() const = 0;
};

// The context asked for, current on this thread; throws RenderError with the
// reason when it cannot be had (invalid options, a backend not built in, the
// driver refusing the version or profile).
std::unique_ptr<OffscreenContext> CreateOffscreenContext(
    const OffscreenContextOptions& options = {});

namespace internal {
std::unique_ptr<OffscreenContext> CreateOsMesaContext(const OffscreenContextOptions& options);
}  // namespace internal

}  // namespace atlas

#endif  // ATLAS_RENDER_OFFSCREEN_CONTEXT_H_
