// The OpenGL 3.3 core entry points the viewer uses, loaded through whatever the context
// offers (OSMesaGetProcAddress headless, glfwGetProcAddress in the window), so that the
// same renderer runs in both.
#pragma once

#include <GL/glcorearb.h>

#include <string>

namespace sss::gl {

using ProcLoader = void* (*)(const char* name);

#define SSS_GL_FUNCTIONS(X)                                                       \
  X(PFNGLGETSTRINGPROC, GetString)                                                \
  X(PFNGLGETERRORPROC, GetError)                                                  \
  X(PFNGLVIEWPORTPROC, Viewport)                                                  \
  X(PFNGLCLEARCOLORPROC, ClearColor)                                              \
  X(PFNGLCLEARPROC, Clear)                                                        \
  X(PFNGLENABLEPROC, Enable)                                                      \
  X(PFNGLDISABLEPROC, Disable)                                                    \
  X(PFNGLBLENDFUNCPROC, BlendFunc)                                                \
  X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate)                                \
  X(PFNGLBLENDEQUATIONPROC, BlendEquation)                                        \
  X(PFNGLSCISSORPROC, Scissor)                                                    \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                                            \
  X(PFNGLREADPIXELSPROC, ReadPixels)                                              \
  X(PFNGLFINISHPROC, Finish)                                                      \
  X(PFNGLCREATESHADERPROC, CreateShader)                                          \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                                          \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                                        \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                            \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                                  \
  X(PFNGLDELETESHADERPROC, DeleteShader)                                          \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                        \
  X(PFNGLATTACHSHADERPROC, AttachShader)                                          \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                            \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                          \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                                \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                        \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                              \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                              \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                                \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                                                \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                                                \
  X(PFNGLUNIFORM3FPROC, Uniform3f)                                                \
  X(PFNGLUNIFORM4FPROC, Uniform4f)                                                \
  X(PFNGLUNIFORM3FVPROC, Uniform3fv)                                              \
  X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv)                                  \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                                  \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                                    \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                                    \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                              \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                              \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                              \
  X(PFNGLBUFFERDATAPROC, BufferData)                                              \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                        \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)                    \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                            \
  X(PFNGLDRAWARRAYSPROC, DrawArrays)                                              \
  X(PFNGLDRAWELEMENTSPROC, DrawElements)                                          \
  X(PFNGLDRAWELEMENTSBASEVERTEXPROC, DrawElementsBaseVertex)                      \
  X(PFNGLGENTEXTURESPROC, GenTextures)                                            \
  X(PFNGLBINDTEXTUREPROC, BindTexture)                                            \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                                        \
  X(PFNGLTEXIMAGE2DPROC, TexImage2D)                                              \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri)                                        \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures)

struct Api {
#define SSS_GL_DECLARE(type, name) type name = nullptr;
  SSS_GL_FUNCTIONS(SSS_GL_DECLARE)
#undef SSS_GL_DECLARE
};

// Loads every entry point; returns the name of the first missing one, or "" on success.
std::string load(ProcLoader loader, Api& api);

}  // namespace sss::gl
