#include "gl_api.h"

namespace sss::gl {

std::string load(ProcLoader loader, Api& api) {
#define SSS_GL_LOAD(type, name)                                         \
  api.name = reinterpret_cast<type>(loader("gl" #name));                \
  if (!api.name) return "gl" #name;
  SSS_GL_FUNCTIONS(SSS_GL_LOAD)
#undef SSS_GL_LOAD
  return "";
}

}  // namespace sss::gl
