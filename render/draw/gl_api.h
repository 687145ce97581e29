// The OpenGL 3.3 core entry points the drawing code uses, loaded by name
// through OffscreenContext::GetProcAddress (never linked directly, so that the
// same drawing code runs on any backend). The list is an X-macro: one line per
// function, its glcorearb.h pointer type derived from its name.
//
//   atlas::internal::GlApi gl(context);   // throws RenderError if one is missing
//   gl.ClearColor(1, 1, 1, 1);
//   gl.Clear(GL_COLOR_BUFFER_BIT);
#ifndef ATLAS_DRAW_GL_API_H_
#define ATLAS_DRAW_GL_API_H_

#include <GL/glcorearb.h>

#include "draw/offscreen_context.h"

namespace atlas::internal {

#define ATLAS_GL_FUNCTIONS(X)                                       \
  X(GETERROR, GetError)                                             \
  X(GETINTEGERV, GetIntegerv)                                       \
  X(VIEWPORT, Viewport)                                             \
  X(CLEARCOLOR, ClearColor)                                         \
  X(CLEAR, Clear)                                                   \
  X(ENABLE, Enable)                                                 \
  X(DISABLE, Disable)                                               \
  X(BLENDFUNCSEPARATE, BlendFuncSeparate)                           \
  X(GENFRAMEBUFFERS, GenFramebuffers)                               \
  X(BINDFRAMEBUFFER, BindFramebuffer)                               \
  X(DELETEFRAMEBUFFERS, DeleteFramebuffers)                         \
  X(FRAMEBUFFERRENDERBUFFER, FramebufferRenderbuffer)               \
  X(CHECKFRAMEBUFFERSTATUS, CheckFramebufferStatus)                 \
  X(GENRENDERBUFFERS, GenRenderbuffers)                             \
  X(BINDRENDERBUFFER, BindRenderbuffer)                             \
  X(RENDERBUFFERSTORAGEMULTISAMPLE, RenderbufferStorageMultisample) \
  X(DELETERENDERBUFFERS, DeleteRenderbuffers)                       \
  X(BLITFRAMEBUFFER, BlitFramebuffer)                               \
  X(READPIXELS, ReadPixels)                                         \
  X(PIXELSTOREI, PixelStorei)                                       \
  X(CREATESHADER, CreateShader)                                     \
  X(SHADERSOURCE, ShaderSource)                                     \
  X(COMPILESHADER, CompileShader)                                   \
  X(GETSHADERIV, GetShaderiv)                                       \
  X(GETSHADERINFOLOG, GetShaderInfoLog)                             \
  X(CREATEPROGRAM, CreateProgram)                                   \
  X(ATTACHSHADER, AttachShader)                                     \
  X(BINDATTRIBLOCATION, BindAttribLocation)                         \
  X(LINKPROGRAM, LinkProgram)                                       \
  X(GETPROGRAMIV, GetProgramiv)                                     \
  X(GETPROGRAMINFOLOG, GetProgramInfoLog)                           \
  X(DELETESHADER, DeleteShader)                                     \
  X(DELETEPROGRAM, DeleteProgram)                                   \
  X(USEPROGRAM, UseProgram)                                         \
  X(GETUNIFORMLOCATION, GetUniformLocation)                         \
  X(UNIFORM1I, Uniform1i)                                           \
  X(UNIFORM2F, Uniform2f)                                           \
  X(UNIFORM4F, Uniform4f)                                           \
  X(GENVERTEXARRAYS, GenVertexArrays)                               \
  X(BINDVERTEXARRAY, BindVertexArray)                               \
  X(DELETEVERTEXARRAYS, DeleteVertexArrays)                         \
  X(GENBUFFERS, GenBuffers)                                         \
  X(BINDBUFFER, BindBuffer)                                         \
  X(BUFFERDATA, BufferData)                                         \
  X(DELETEBUFFERS, DeleteBuffers)                                   \
  X(ENABLEVERTEXATTRIBARRAY, EnableVertexAttribArray)               \
  X(VERTEXATTRIBPOINTER, VertexAttribPointer)                       \
  X(DRAWARRAYS, DrawArrays)                                         \
  X(GENTEXTURES, GenTextures)                                       \
  X(BINDTEXTURE, BindTexture)                                       \
  X(ACTIVETEXTURE, ActiveTexture)                                   \
  X(TEXIMAGE2D, TexImage2D)                                         \
  X(TEXPARAMETERI, TexParameteri)                                   \
  X(DELETETEXTURES, DeleteTextures)                                 \
  X(FINISH, Finish)

struct GlApi {
  // Loads every entry point; throws RenderError naming the first one missing.
  explicit GlApi(const OffscreenContext& context);

#define ATLAS_GL_MEMBER(upper, name) PFNGL##upper##PROC name = nullptr;
  ATLAS_GL_FUNCTIONS(ATLAS_GL_MEMBER)
#undef ATLAS_GL_MEMBER
};

}  // namespace atlas::internal

#endif  // ATLAS_DRAW_GL_API_H_
