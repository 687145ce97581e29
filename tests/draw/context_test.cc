#include <GL/glcorearb.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include "draw/offscreen_context.h"
#include "draw/render_error.h"

namespace atlas {
namespace {

// Every backend built into this binary; each test runs on each.
class ContextTest : public ::testing::TestWithParam<GlBackend> {};

TEST_P(ContextTest, GivesACoreProfileWithItsEntryPoints) {
  OffscreenContextOptions options;
  options.backend = GetParam();
  std::unique_ptr<OffscreenContext> gl = CreateOffscreenContext(options);
  EXPECT_EQ(gl->backend(), GetParam());
  const std::string description = gl->Describe();
  EXPECT_NE(description.find("Core Profile"), std::string::npos) << description;
  // Entry points come from the context by name, core-only ones included.
  EXPECT_NE(gl->GetProcAddress("glBlitFramebuffer"), nullptr);
  EXPECT_NE(gl->GetProcAddress("glGenVertexArrays"), nullptr);
  auto get_integer = reinterpret_cast<PFNGLGETINTEGERVPROC>(gl->GetProcAddress("glGetIntegerv"));
  ASSERT_NE(get_integer, nullptr);
  GLint major = 0, minor = 0;
  get_integer(GL_MAJOR_VERSION, &major);
  get_integer(GL_MINOR_VERSION, &minor);
  EXPECT_GE(major * 10 + minor, 33) << "a 3.3 core profile was asked for";
}

TEST_P(ContextTest, RefusedVersionIsAClearError) {
  OffscreenContextOptions options;
  options.backend = GetParam();
  options.gl_major = 9;  // no driver offers OpenGL 9
  options.gl_minor = 0;
  try {
    CreateOffscreenContext(options);
    FAIL() << "expected a RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("OpenGL 9.0"), std::string::npos) << e.what();
  }
}

TEST_P(ContextTest, TwoContextsLiveSideBySide) {
  // The EGL display is shared: dropping one context must not end the other.
  OffscreenContextOptions options;
  options.backend = GetParam();
  auto first = CreateOffscreenContext(options);
  { auto second = CreateOffscreenContext(options); }
  first->MakeCurrent();
  auto get_error = reinterpret_cast<PFNGLGETERRORPROC>(first->GetProcAddress("glGetError"));
  ASSERT_NE(get_error, nullptr);
  EXPECT_EQ(get_error(), static_cast<GLenum>(GL_NO_ERROR));
}

INSTANTIATE_TEST_SUITE_P(BuiltBackends, ContextTest, ::testing::ValuesIn(BuiltGlBackends()),
                         [](const auto& info) { return std::string(GlBackendName(info.param)); });

// Both backends are built on this project's machines (Debian 12 has both
// packages); a build that lost one would silently test only the other.
TEST(OffscreenContext, BothBackendsAreBuiltHere) { EXPECT_EQ(BuiltGlBackends().size(), 2u); }

TEST(OffscreenContext, EnvironmentChoosesTheBackend) {
  for (GlBackend backend : BuiltGlBackends()) {
    ::setenv("ATLAS_GL_BACKEND", std::string(GlBackendName(backend)).c_str(), 1);
    EXPECT_EQ(CreateOffscreenContext()->backend(), backend);
  }
  ::setenv("ATLAS_GL_BACKEND", "vulkan", 1);
  try {
    CreateOffscreenContext();
    FAIL() << "expected a RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("'vulkan'"), std::string::npos) << e.what();
  }
  ::unsetenv("ATLAS_GL_BACKEND");
  // Auto takes the first built backend (OSMesa where it is built).
  EXPECT_EQ(CreateOffscreenContext()->backend(), BuiltGlBackends().front());
}

TEST(OffscreenContext, BadOptionsAreClearErrors) {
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

TEST(OffscreenContext, BackendNamesRoundTrip) {
  for (GlBackend b : {GlBackend::kAuto, GlBackend::kOsMesa, GlBackend::kEglSurfaceless}) {
    EXPECT_EQ(ParseGlBackend(GlBackendName(b)), b);
  }
  EXPECT_EQ(ParseGlBackend("OSMesa"), std::nullopt);  // names are lower case
}

}  // namespace
}  // namespace atlas
