#include "draw/gl_api.h"

#include <string>

#include "draw/render_error.h"

namespace atlas::internal {

GlApi::GlApi(const OffscreenContext& context) {
#define ATLAS_GL_LOAD(upper, name)                                                 \
  name = reinterpret_cast<PFNGL##upper##PROC>(context.GetProcAddress("gl" #name)); \
  if (name == nullptr) {                                                           \
    throw RenderError("GL context: the driver has no gl" #name);                   \
  }
  ATLAS_GL_FUNCTIONS(ATLAS_GL_LOAD)
#undef ATLAS_GL_LOAD
}

}  // namespace atlas::internal
