// Dear ImGui's draw lists rendered with our own GL 3.3 core loader, so that the UI draws
// the same in the GLFW window and under OSMesa (Debian's prebuilt imgui_impl_opengl3
// loads GL through GLX and fails under OSMesa).
#pragma once

#include <string>

#include "gl/gl_api.h"

struct ImDrawData;

namespace sss::gl {

class ImGuiRenderer {
 public:
  // Builds the font atlas texture of the current ImGui context.
  bool init(const Api& api, std::string* error);
  void render(const ImDrawData* data, int framebuffer_width, int framebuffer_height) const;
  void destroy();
  ~ImGuiRenderer() { destroy(); }

 private:
  const Api* api_ = nullptr;
  GLuint program_ = 0, vao_ = 0, vbo_ = 0, ebo_ = 0, font_ = 0;
  GLint u_projection_ = -1, u_texture_ = -1;
};

}  // namespace sss::gl
