#include "render/offscreen_context.h"

#include "render/render_error.h"

namespace atlas {

bool OffscreenContextOptions::IsValid(std::string* error) const {
  if (gl_major < 3 || (gl_major == 3 && gl_minor < 3) || gl_minor < 0) {
    *error = "OpenGL " + std::to_string(gl_major) + "." + std::to_string(gl_minor) +
             " asked for; the drawing code needs a 3.3 core profile at least";
    return false;
  }
  if (depth_bits != 0 && depth_bits != 16 && depth_bits != 24 && depth_bits != 32) {
    *error = "depth_bits must be 0, 16, 24 or 32, got " + std::to_string(depth_bits);
    return false;
  }
  return true;
}

std::unique_ptr<OffscreenContext> CreateOffscreenContext(const OffscreenContextOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw RenderError("GL context: " + error);
  switch (options.backend) {
    case GlBackend::kOsMesa:
      return internal::CreateOsMesaContext(options);
    case GlBackend::kEglSurfaceless:
      throw RenderError(
          "GL context: the EGL surfaceless backend is not built into this binary; use OSMesa");
  }
  throw RenderError("GL context: unknown backend");
}

}  // namespace atlas
