#include "draw/canvas.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "draw/gl_api.h"
#include "draw/render_error.h"

namespace atlas {
namespace {

// Pixel coordinates (origin top-left, y down) to clip space.
constexpr const char* kFlatVertexShader = R"(#version 330 core
uniform vec2 u_size;
layout(location = 0) in vec2 a_position;
layout(location = 1) in vec4 a_colour;
out vec4 v_colour;
void main() {
  gl_Position = vec4(2.0 * a_position.x / u_size.x - 1.0, 1.0 - 2.0 * a_position.y / u_size.y, 0.0, 1.0);
  v_colour = a_colour;
}
)";

constexpr const char* kFlatFragmentShader = R"(#version 330 core
in vec4 v_colour;
out vec4 f_colour;
void main() { f_colour = v_colour; }
)";

constexpr const char* kTextVertexShader = R"(#version 330 core
uniform vec2 u_size;
layout(location = 0) in vec2 a_position;
layout(location = 1) in vec2 a_uv;
out vec2 v_uv;
void main() {
  gl_Position = vec4(2.0 * a_position.x / u_size.x - 1.0, 1.0 - 2.0 * a_position.y / u_size.y, 0.0, 1.0);
  v_uv = a_uv;
}
)";

// The glyph coverage (red channel of an R8 texture) scales the alpha.
constexpr const char* kTextFragmentShader = R"(#version 330 core
uniform sampler2D u_coverage;
uniform vec4 u_colour;
in vec2 v_uv;
out vec4 f_colour;
void main() { f_colour = vec4(u_colour.rgb, u_colour.a * texture(u_coverage, v_uv).r); }
)";

// An RGBA image, straight alpha, sampled nearest.
constexpr const char* kImageFragmentShader = R"(#version 330 core
uniform sampler2D u_image;
in vec2 v_uv;
out vec4 f_colour;
void main() { f_colour = texture(u_image, v_uv); }
)";

struct FlatVertex {
  float x, y, r, g, b, a;
};

}  // namespace

namespace {

// The six (x, y, u, v) vertices of a textured quad over `box`; texture row 0
// is the bitmap's top row. Vertical: turned 90° anticlockwise, the bitmap's
// top-left corner at the box's bottom-left.
void TexturedQuad(const Rect& box, bool vertical, float quad[6][4]) {
  const float x0 = box.x, y0 = box.y, x1 = box.right(), y1 = box.bottom();
  const float upright[4][4] = {{x0, y0, 0, 0}, {x1, y0, 1, 0}, {x1, y1, 1, 1}, {x0, y1, 0, 1}};
  const float turned[4][4] = {{x0, y1, 0, 0}, {x0, y0, 1, 0}, {x1, y0, 1, 1}, {x1, y1, 0, 1}};
  const int order[6] = {0, 1, 2, 0, 2, 3};
  for (int k = 0; k < 6; ++k) std::copy_n((vertical ? turned : upright)[order[k]], 4, quad[k]);
}

}  // namespace

struct Canvas::Impl {
  explicit Impl(OffscreenContext& context) : gl(context) {}

  internal::GlApi gl;
  GLuint multisample_fbo = 0, resolve_fbo = 0;
  GLuint colour_rb = 0, depth_rb = 0, resolve_rb = 0;
  GLuint flat_program = 0, text_program = 0, image_program = 0;
  GLuint flat_vao = 0, flat_vbo = 0, text_vao = 0, text_vbo = 0, texture = 0;

  GLuint Compile(GLenum kind, const char* source) {
    GLuint shader = gl.CreateShader(kind);
    gl.ShaderSource(shader, 1, &source, nullptr);
    gl.CompileShader(shader);
    GLint ok = 0;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[1024] = {};
      gl.GetShaderInfoLog(shader, sizeof(log), nullptr, log);
      gl.DeleteShader(shader);
      throw RenderError(std::string("GL: shader does not compile: ") + log);
    }
    return shader;
  }

  GLuint Link(const char* vertex_source, const char* fragment_source) {
    GLuint vertex = Compile(GL_VERTEX_SHADER, vertex_source);
    GLuint fragment = Compile(GL_FRAGMENT_SHADER, fragment_source);
    GLuint program = gl.CreateProgram();
    gl.AttachShader(program, vertex);
    gl.AttachShader(program, fragment);
    gl.LinkProgram(program);
    gl.DeleteShader(vertex);
    gl.DeleteShader(fragment);
    GLint ok = 0;
    gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[1024] = {};
      gl.GetProgramInfoLog(program, sizeof(log), nullptr, log);
      gl.DeleteProgram(program);
      throw RenderError(std::string("GL: program does not link: ") + log);
    }
    return program;
  }

  void Release() {
    if (texture != 0) gl.DeleteTextures(1, &texture);
    if (flat_vbo != 0) gl.DeleteBuffers(1, &flat_vbo);
    if (text_vbo != 0) gl.DeleteBuffers(1, &text_vbo);
    if (flat_vao != 0) gl.DeleteVertexArrays(1, &flat_vao);
    if (text_vao != 0) gl.DeleteVertexArrays(1, &text_vao);
    if (flat_program != 0) gl.DeleteProgram(flat_program);
    if (text_program != 0) gl.DeleteProgram(text_program);
    if (image_program != 0) gl.DeleteProgram(image_program);
    GLuint buffers[] = {colour_rb, depth_rb, resolve_rb};
    gl.DeleteRenderbuffers(3, buffers);
    GLuint framebuffers[] = {multisample_fbo, resolve_fbo};
    gl.DeleteFramebuffers(2, framebuffers);
  }

  // Uploads a w × h texture (nearest sampling) and draws it over `box` with
  // the program in use.
  void DrawTexture(GLint internal_format, GLenum format, int w, int h, const void* pixels,
                   const Rect& box, bool vertical) {
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, texture);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.TexImage2D(GL_TEXTURE_2D, 0, internal_format, w, h, 0, format, GL_UNSIGNED_BYTE, pixels);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    float quad[6][4];
    TexturedQuad(box, vertical, quad);
    gl.BindVertexArray(text_vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, text_vbo);
    gl.BufferData(GL_ARRAY_BUFFER, sizeof(quad), quad, GL_STREAM_DRAW);
    gl.DrawArrays(GL_TRIANGLES, 0, 6);
  }

  void DrawFlat(const std::vector<FlatVertex>& vertices) {
    if (vertices.empty()) return;
    gl.UseProgram(flat_program);
    gl.BindVertexArray(flat_vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, flat_vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(FlatVertex)),
                  vertices.data(), GL_STREAM_DRAW);
    gl.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices.size()));
  }
};

Canvas::Canvas(OffscreenContext& context, int width, int height, int samples)
    : width_(width), height_(height), samples_(0) {
  if (width <= 0 || height <= 0) {
    throw RenderError("canvas: size " + std::to_string(width) + "×" + std::to_string(height) +
                      " is not positive");
  }
  context.MakeCurrent();
  impl_ = std::make_unique<Impl>(context);
  internal::GlApi& gl = impl_->gl;
  GLint max_size = 0, max_samples = 0;
  gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (width > max_size || height > max_size) {
    throw RenderError("canvas: " + std::to_string(width) + "×" + std::to_string(height) +
                      " exceeds the driver's limit of " + std::to_string(max_size) + " pixels");
  }
  samples_ = std::clamp(samples, 0, static_cast<int>(max_samples));

  gl.GenRenderbuffers(1, &impl_->colour_rb);
  gl.BindRenderbuffer(GL_RENDERBUFFER, impl_->colour_rb);
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, width, height);
  gl.GenRenderbuffers(1, &impl_->depth_rb);
  gl.BindRenderbuffer(GL_RENDERBUFFER, impl_->depth_rb);
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH_COMPONENT24, width, height);
  gl.GenFramebuffers(1, &impl_->multisample_fbo);
  gl.BindFramebuffer(GL_FRAMEBUFFER, impl_->multisample_fbo);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                             impl_->colour_rb);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, impl_->depth_rb);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    impl_->Release();
    throw RenderError("canvas: the multisampled framebuffer is incomplete");
  }
  gl.GenRenderbuffers(1, &impl_->resolve_rb);
  gl.BindRenderbuffer(GL_RENDERBUFFER, impl_->resolve_rb);
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_RGBA8, width, height);
  gl.GenFramebuffers(1, &impl_->resolve_fbo);
  gl.BindFramebuffer(GL_FRAMEBUFFER, impl_->resolve_fbo);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                             impl_->resolve_rb);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    impl_->Release();
    throw RenderError("canvas: the resolve framebuffer is incomplete");
  }

  try {
    impl_->flat_program = impl_->Link(kFlatVertexShader, kFlatFragmentShader);
    impl_->text_program = impl_->Link(kTextVertexShader, kTextFragmentShader);
    impl_->image_program = impl_->Link(kTextVertexShader, kImageFragmentShader);
  } catch (...) {
    impl_->Release();
    throw;
  }
  for (GLuint program : {impl_->flat_program, impl_->text_program, impl_->image_program}) {
    gl.UseProgram(program);
    gl.Uniform2f(gl.GetUniformLocation(program, "u_size"), static_cast<float>(width),
                 static_cast<float>(height));
  }
  gl.UseProgram(impl_->text_program);
  gl.Uniform1i(gl.GetUniformLocation(impl_->text_program, "u_coverage"), 0);
  gl.UseProgram(impl_->image_program);
  gl.Uniform1i(gl.GetUniformLocation(impl_->image_program, "u_image"), 0);

  gl.GenVertexArrays(1, &impl_->flat_vao);
  gl.BindVertexArray(impl_->flat_vao);
  gl.GenBuffers(1, &impl_->flat_vbo);
  gl.BindBuffer(GL_ARRAY_BUFFER, impl_->flat_vbo);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(FlatVertex), nullptr);
  gl.EnableVertexAttribArray(1);
  gl.VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(FlatVertex),
                         reinterpret_cast<const void*>(2 * sizeof(float)));
  gl.GenVertexArrays(1, &impl_->text_vao);
  gl.BindVertexArray(impl_->text_vao);
  gl.GenBuffers(1, &impl_->text_vbo);
  gl.BindBuffer(GL_ARRAY_BUFFER, impl_->text_vbo);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  gl.EnableVertexAttribArray(1);
  gl.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 4 * sizeof(float),
                         reinterpret_cast<const void*>(2 * sizeof(float)));
  gl.GenTextures(1, &impl_->texture);

  gl.BindFramebuffer(GL_FRAMEBUFFER, impl_->multisample_fbo);
  gl.Viewport(0, 0, width, height);
  gl.Disable(GL_DEPTH_TEST);
  gl.Enable(GL_BLEND);
  // Straight alpha over an opaque background keeps the background opaque.
  gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  if (samples_ > 0) gl.Enable(GL_MULTISAMPLE);
}

Canvas::~Canvas() {
  if (impl_) impl_->Release();
}

void Canvas::Clear(const Colour& colour) {
  impl_->gl.ClearColor(colour.r, colour.g, colour.b, colour.a);
  impl_->gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void Canvas::FillTriangles(std::span<const Point> vertices, const Colour& colour) {
  std::vector<FlatVertex> data;
  data.reserve(vertices.size());
  for (const Point& p : vertices)
    data.push_back({p.x, p.y, colour.r, colour.g, colour.b, colour.a});
  impl_->DrawFlat(data);
}

void Canvas::FillTriangles(std::span<const Point> vertices, std::span<const Colour> colours) {
  if (vertices.size() != colours.size()) {
    throw RenderError("canvas: " + std::to_string(vertices.size()) + " vertices but " +
                      std::to_string(colours.size()) + " colours");
  }
  std::vector<FlatVertex> data;
  data.reserve(vertices.size());
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    const Colour& c = colours[k];
    data.push_back({vertices[k].x, vertices[k].y, c.r, c.g, c.b, c.a});
  }
  impl_->DrawFlat(data);
}

void Canvas::FillRect(const Rect& r, const Colour& colour) {
  const Point corners[] = {
      {r.x, r.y}, {r.right(), r.y}, {r.right(), r.bottom()}, {r.x, r.bottom()}};
  FillConvexPolygon(corners, colour);
}

void Canvas::FillConvexPolygon(std::span<const Point> corners, const Colour& colour) {
  if (corners.size() < 3) return;
  std::vector<Point> triangles;
  for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
    triangles.insert(triangles.end(), {corners[0], corners[k], corners[k + 1]});
  }
  FillTriangles(triangles, colour);
}

namespace {

// Enough segments that the chord error stays below a twentieth of a pixel.
int CircleSegments(float radius) {
  const double step = 2.0 * std::acos(std::max(0.0, 1.0 - 0.05 / std::max(radius, 0.5f)));
  return std::clamp(static_cast<int>(std::ceil(2.0 * std::numbers::pi / step)), 12, 256);
}

}  // namespace

void Canvas::FillCircle(Point centre, float radius, const Colour& colour) {
  const int n = CircleSegments(radius);
  std::vector<Point> ring;
  for (int k = 0; k < n; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / n;
    ring.push_back({centre.x + radius * static_cast<float>(std::cos(angle)),
                    centre.y + radius * static_cast<float>(std::sin(angle))});
  }
  FillConvexPolygon(ring, colour);
}

void Canvas::StrokeCircle(Point centre, float radius, float width, const Colour& colour) {
  const int n = CircleSegments(radius + width / 2);
  std::vector<Point> triangles;
  const float inner = radius - width / 2, outer = radius + width / 2;
  for (int k = 0; k < n; ++k) {
    const double a0 = 2.0 * std::numbers::pi * k / n, a1 = 2.0 * std::numbers::pi * (k + 1) / n;
    const Point i0{centre.x + inner * static_cast<float>(std::cos(a0)),
                   centre.y + inner * static_cast<float>(std::sin(a0))};
    const Point o0{centre.x + outer * static_cast<float>(std::cos(a0)),
                   centre.y + outer * static_cast<float>(std::sin(a0))};
    const Point i1{centre.x + inner * static_cast<float>(std::cos(a1)),
                   centre.y + inner * static_cast<float>(std::sin(a1))};
    const Point o1{centre.x + outer * static_cast<float>(std::cos(a1)),
                   centre.y + outer * static_cast<float>(std::sin(a1))};
    triangles.insert(triangles.end(), {i0, o0, o1, i0, o1, i1});
  }
  FillTriangles(triangles, colour);
}

void Canvas::StrokePolyline(std::span<const Point> points, float width, const Colour& colour,
                            std::span<const float> dash) {
  std::vector<Point> triangles;
  auto segment = [&](Point a, Point b) {
    const float dx = b.x - a.x, dy = b.y - a.y;
    const float length = std::hypot(dx, dy);
    if (length <= 0) return;
    const float nx = -dy / length * width / 2, ny = dx / length * width / 2;
    const Point p0{a.x + nx, a.y + ny}, p1{b.x + nx, b.y + ny};
    const Point p2{b.x - nx, b.y - ny}, p3{a.x - nx, a.y - ny};
    triangles.insert(triangles.end(), {p0, p1, p2, p0, p2, p3});
  };
  // Walk the polyline, switching the pen on and off along the dash pattern.
  std::size_t dash_index = 0;
  float dash_left = dash.empty() ? 0 : dash[0];
  bool pen_down = true;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    Point a = points[k];
    const Point b = points[k + 1];
    float remaining = std::hypot(b.x - a.x, b.y - a.y);
    if (dash.empty()) {
      segment(a, b);
      continue;
    }
    while (remaining > 0) {
      const float step = std::min(remaining, dash_left);
      const float t = step / remaining;
      const Point next{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
      if (pen_down) segment(a, next);
      a = next;
      remaining -= step;
      dash_left -= step;
      if (dash_left <= 0) {
        dash_index = (dash_index + 1) % dash.size();
        dash_left = dash[dash_index];
        pen_down = !pen_down;
      }
    }
  }
  FillTriangles(triangles, colour);
}

void Canvas::StrokeLine(Point a, Point b, float width, const Colour& colour,
                        std::span<const float> dash) {
  const Point points[] = {a, b};
  StrokePolyline(points, width, colour, dash);
}

void Canvas::DrawCoverage(const TextBitmap& bitmap, Point top_left, const Colour& colour,
                          bool vertical) {
  if (bitmap.width <= 0 || bitmap.height <= 0) return;
  const Point p{std::round(top_left.x), std::round(top_left.y)};
  const Rect box =
      vertical
          ? Rect{p.x, p.y, static_cast<float>(bitmap.height), static_cast<float>(bitmap.width)}
          : Rect{p.x, p.y, static_cast<float>(bitmap.width), static_cast<float>(bitmap.height)};
  internal::GlApi& gl = impl_->gl;
  gl.UseProgram(impl_->text_program);
  gl.Uniform4f(gl.GetUniformLocation(impl_->text_program, "u_colour"), colour.r, colour.g, colour.b,
               colour.a);
  impl_->DrawTexture(GL_R8, GL_RED, bitmap.width, bitmap.height, bitmap.coverage.data(), box,
                     vertical);
}

void Canvas::DrawImage(const Image& image, const Rect& dest) {
  if (image.empty()) return;
  impl_->gl.UseProgram(impl_->image_program);
  impl_->DrawTexture(GL_RGBA8, GL_RGBA, image.width(), image.height(), image.bytes().data(), dest,
                     false);
}

Image Canvas::ReadImage() {
  internal::GlApi& gl = impl_->gl;
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, impl_->multisample_fbo);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, impl_->resolve_fbo);
  gl.BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, impl_->resolve_fbo);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  Image image(width_, height_);
  std::vector<std::uint8_t> bottom_up(image.bytes().size());
  gl.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  const GLenum status = gl.GetError();
  gl.BindFramebuffer(GL_FRAMEBUFFER, impl_->multisample_fbo);
  if (status != GL_NO_ERROR) {
    throw RenderError("GL: reading the picture back failed (GL error " + std::to_string(status) +
                      ")");
  }
  const std::size_t row = static_cast<std::size_t>(width_) * 4;
  for (int y = 0; y < height_; ++y) {
    std::copy_n(bottom_up.begin() + static_cast<std::ptrdiff_t>((height_ - 1 - y) * row), row,
                image.bytes().begin() + static_cast<std::ptrdiff_t>(y * row));
  }
  return image;
}

}  // namespace atlas
