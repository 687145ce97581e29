#include "render/offscreen_context.h"

#include <GL/glcorearb.h>

#include <gtest/gtest.h>

#include "render/render_error.h"

namespace atlas {
namespace {

TEST(OffscreenContext, OsMesaGivesACoreProfileWithItsEntryPoints) {
  std::unique_ptr<OffscreenContext> gl = CreateOffscreenContext();
  const std::string description = gl->Describe();
  EXPECT_NE(description.find("Core Profile"), std::string::npos) << description;
  // Entry points come from the context by name, core-only ones included.
  EXPECT_NE(gl->GetProcAddress("glBlitFramebuffer"), nullptr);
  EXPECT_NE(gl->GetProcAddress("glGenVertexArrays"), nullptr);
  // The depth buffer was asked for explicitly: 24 bits.
  auto get_integer = reinterpret_cast<PFNGLGETINTEGERVPROC>(gl->GetProcAddress("glGetIntegerv"));
  auto get_attachment = reinterpret_cast<PFNGLGETFRAMEBUFFERATTACHMENTPARAMETERIVPROC>(
      gl->GetProcAddress("glGetFramebufferAttachmentParameteriv"));
  ASSERT_NE(get_integer, nullptr);
  ASSERT_NE(get_attachment, nullptr);
  GLint depth_bits = 0;
  get_attachment(GL_FRAMEBUFFER, GL_DEPTH, GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE, &depth_bits);
  EXPECT_EQ(depth_bits, 24);
}

TEST(OffscreenContext, RefusedVersionIsAClearError) {
  OffscreenContextOptions options;
  options.gl_major = 9;  // no driver offers OpenGL 9
  options.gl_minor = 0;
  try {
    CreateOffscreenContext(options);
    FAIL() << "expected a RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("OpenGL 9.0"), std::string::npos) << e.what();
  }
}

TEST(OffscreenContext, UnbuiltBackendAndBadOptionsAreClearErrors) {
  OffscreenContextOptions egl;
  egl.backend = GlBackend::kEglSurfaceless;
  EXPECT_THROW(CreateOffscreenContext(egl), RenderError);

  OffscreenContextOptions old;
  old.gl_major = 2;  // the drawing code needs 3.3 core
  old.gl_minor = 1;
  std::string error;
  EXPECT_FALSE(old.IsValid(&error));
  EXPECT_NE(error.find("3.3"), std::string::npos) << error;
  EXPECT_THROW(CreateOffscreenContext(old), RenderError);

  OffscreenContextOptions odd_depth;
  odd_depth.depth_bits = 20;  // OSMesa offers 0, 16, 24 or 32
  EXPECT_FALSE(odd_depth.IsValid(&error));
}

}  // namespace
}  // namespace atlas
