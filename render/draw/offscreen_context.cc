#include "draw/offscreen_context.h"

#include <GL/glcorearb.h>

#include <cstdlib>

#include "draw/render_error.h"

namespace atlas {

std::string_view GlBackendName(GlBackend backend) {
  switch (backend) {
    case GlBackend::kAuto:
      return "auto";
    case GlBackend::kOsMesa:
      return "osmesa";
    case GlBackend::kEglSurfaceless:
      return "egl";
  }
  return "?";
}

std::optional<GlBackend> ParseGlBackend(std::string_view name) {
  for (GlBackend b : {GlBackend::kAuto, GlBackend::kOsMesa, GlBackend::kEglSurfaceless}) {
    if (GlBackendName(b) == name) return b;
  }
  return std::nullopt;
}

std::vector<GlBackend> BuiltGlBackends() {
  std::vector<GlBackend> built;
#ifdef ATLAS_WITH_OSMESA
  built.push_back(GlBackend::kOsMesa);
#endif
#ifdef ATLAS_WITH_EGL
  built.push_back(GlBackend::kEglSurfaceless);
#endif
  return built;
}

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

namespace internal {

std::string DescribeGl(const OffscreenContext& context) {
  using GetString = const unsigned char* (*)(unsigned int);
  auto get_string = reinterpret_cast<GetString>(context.GetProcAddress("glGetString"));
  auto text = [&](unsigned int name) {
    const unsigned char* value = get_string != nullptr ? get_string(name) : nullptr;
    return value != nullptr ? std::string(reinterpret_cast<const char*>(value)) : "?";
  };
  return "OpenGL " + text(GL_VERSION) + ", " + text(GL_RENDERER);
}

}  // namespace internal

namespace {

std::unique_ptr<OffscreenContext> CreateBuilt(GlBackend backend,
                                              const OffscreenContextOptions& options) {
  switch (backend) {
    case GlBackend::kOsMesa:
#ifdef ATLAS_WITH_OSMESA
      return internal::CreateOsMesaContext(options);
#else
      throw RenderError("GL context: the OSMesa backend is not built into this binary");
#endif
    case GlBackend::kEglSurfaceless:
#ifdef ATLAS_WITH_EGL
      return internal::CreateEglContext(options);
#else
      throw RenderError("GL context: the EGL surfaceless backend is not built into this binary");
#endif
    case GlBackend::kAuto:
      break;
  }
  throw RenderError("GL context: unknown backend");
}

}  // namespace

std::unique_ptr<OffscreenContext> CreateOffscreenContext(const OffscreenContextOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw RenderError("GL context: " + error);
  GlBackend backend = options.backend;
  if (backend == GlBackend::kAuto) {
    if (const char* env = std::getenv("ATLAS_GL_BACKEND"); env != nullptr && *env != '\0') {
      const std::optional<GlBackend> named = ParseGlBackend(env);
      if (!named) {
        throw RenderError(std::string("GL context: ATLAS_GL_BACKEND='") + env +
                          "' is not one of auto, osmesa, egl");
      }
      backend = *named;
    }
  }
  if (backend != GlBackend::kAuto) return CreateBuilt(backend, options);
  std::string reasons;
  for (GlBackend candidate : BuiltGlBackends()) {
    try {
      return CreateBuilt(candidate, options);
    } catch (const RenderError& e) {
      reasons += (reasons.empty() ? "" : "; ") + std::string(e.what());
    }
  }
  throw RenderError("GL context: no backend could start (" + reasons + ")");
}

}  // namespace atlas
