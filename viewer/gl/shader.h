// Compiling and linking GLSL programs; errors carry the driver's log.
#pragma once

#include <string>

#include "gl/gl_api.h"

namespace sss::gl {

// 0 with `error` set on failure.
GLuint link_program(const Api& api, const char* vertex, const char* fragment, std::string* error);

}  // namespace sss::gl
