// The OSMesa backend (Mesa 22.3: llvmpipe, OpenGL up to 4.5 core). OSMesa
// needs a client buffer to make a context current; the drawing code never
// reads it (it renders into its own framebuffer objects), so one pixel
// suffices.
#include <GL/osmesa.h>

#include <array>
#include <string>

#include "draw/offscreen_context.h"
#include "draw/render_error.h"

namespace atlas::internal {
namespace {

class OsMesaContext final : public OffscreenContext {
 public:
  explicit OsMesaContext(const OffscreenContextOptions& options) {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              options.depth_bits,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_ACCUM_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              options.gl_major,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              options.gl_minor,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (context_ == nullptr) {
      throw RenderError("GL context: OSMesa refused a core-profile OpenGL " +
                        std::to_string(options.gl_major) + "." + std::to_string(options.gl_minor) +
                        " context with a " + std::to_string(options.depth_bits) +
                        "-bit depth buffer");
    }
    MakeCurrent();
  }

  ~OsMesaContext() override { OSMesaDestroyContext(context_); }

  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  void MakeCurrent() override {
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      throw RenderError("GL context: OSMesaMakeCurrent failed");
    }
  }

  GlProc GetProcAddress(const char* name) const override {
    return reinterpret_cast<GlProc>(OSMesaGetProcAddress(name));
  }

  GlBackend backend() const override { return GlBackend::kOsMesa; }

  std::string Describe() const override { return "OSMesa, " + DescribeGl(*this); }

 private:
  OSMesaContext context_ = nullptr;
  std::array<unsigned char, 4> buffer_{};
};

}  // namespace

std::unique_ptr<OffscreenContext> CreateOsMesaContext(const OffscreenContextOptions& options) {
  return std::make_unique<OsMesaContext>(options);
}

}  // namespace atlas::internal
