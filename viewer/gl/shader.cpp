#include "gl/shader.h"

namespace sss::gl {
namespace {

GLuint compile(const Api& gl, GLenum type, const char* source, std::string* error) {
  const GLuint shader = gl.CreateShader(type);
  gl.ShaderSource(shader, 1, &source, nullptr);
  gl.CompileShader(shader);
  GLint ok = 0;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
    *error = std::string("shader compile failed: ") + log;
    gl.DeleteShader(shader);
    return 0;
  }
  return shader;
}

}  // namespace

GLuint link_program(const Api& gl, const char* vertex, const char* fragment, std::string* error) {
  const GLuint vs = compile(gl, GL_VERTEX_SHADER, vertex, error);
  if (!vs) return 0;
  const GLuint fs = compile(gl, GL_FRAGMENT_SHADER, fragment, error);
  if (!fs) {
    gl.DeleteShader(vs);
    return 0;
  }
  const GLuint program = gl.CreateProgram();
  gl.AttachShader(program, vs);
  gl.AttachShader(program, fs);
  gl.LinkProgram(program);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  GLint ok = 0;
  gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
    *error = std::string("shader link failed: ") + log;
    gl.DeleteProgram(program);
    return 0;
  }
  return program;
}

}  // namespace sss::gl
