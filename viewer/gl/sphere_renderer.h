// The split shaded sphere of the paper's Fig. 1: a pencil beam entering at the image
// centre along the view direction, left half the exact solution, right half the dipole,
// Drago et al. 2003 adaptive logarithmic tone mapping. The same code draws in the window
// and headless.
#pragma once

#include <string>

#include "gl/gl_api.h"
#include "sphere_table.h"

namespace sss::gl {

class SphereRenderer {
 public:
  // Compiles the shaders; false with a message (the GLSL log) on failure.
  bool init(const Api& api, std::string* error);
  void upload(const SphereTable& table);
  // Draws into the viewport rectangle (pixels, origin bottom left). exposure in stops.
  void draw(int x, int y, int width, int height, float exposure) const;
  void destroy();
  ~SphereRenderer() { destroy(); }

 private:
  const Api* api_ = nullptr;
  GLuint program_ = 0, vao_ = 0, texture_ = 0;
  GLint u_table_ = -1, u_aspect_ = -1, u_scale_ = -1, u_lmax_ = -1, u_samples_ = -1;
  double peak_luminance_ = 1;
  int samples_ = 0;
};

}  // namespace sss::gl
