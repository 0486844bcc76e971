// The split shaded sphere: left half the exact solution, right half the paper's dipole
// (split in screen space), Drago et al. 2003 adaptive logarithmic tone mapping, through
// an orthographic SphereCamera. Two sources:
// - the pencil beam of the paper's Fig. 1, entering at the world +z pole (SphereTable);
// - a distant light (LitTable, PHYSICS.md §7), its direction in world coordinates.
// The same code draws in the window and headless. Moving the camera or the light only
// sets uniforms: the tables are uploaded once per computation.
#pragma once

#include <string>

#include "gl/gl_api.h"
#include "gl/sphere_camera.h"
#include "sphere_table.h"

namespace sss::gl {

class SphereRenderer {
 public:
  // Compiles the shaders; false with a message (the GLSL log) on failure.
  bool init(const Api& api, std::string* error);
  void upload(const SphereTable& table);
  void upload(const LitTable& table);
  // The pencil-beam sphere into the viewport rectangle (pixels, origin bottom left).
  // exposure in stops. The default camera is the paper's view.
  void draw(int x, int y, int width, int height, float exposure,
            const SphereCamera& camera = {}) const;
  // The sphere lit from `towards_light` (world coordinates, unit).
  void draw_lit(int x, int y, int width, int height, float exposure, const SphereCamera& camera,
                const Vec3& towards_light) const;
  void destroy();
  ~SphereRenderer() { destroy(); }

 private:
  // What both programs share: the viewport, the camera's framing and the tone mapper.
  struct ViewUniforms {
    GLint table = -1, aspect = -1, centre = -1, scale = -1, l_max = -1;
  };
  void begin(GLuint program, const ViewUniforms& u, GLuint texture, int x, int y, int width,
             int height, float exposure, double peak_luminance,
             const SphereCamera& camera) const;
  void finish() const;

  const Api* api_ = nullptr;
  GLuint vao_ = 0;
  GLuint pencil_program_ = 0, pencil_texture_ = 0;
  ViewUniforms pencil_;
  GLint u_samples_ = -1, u_hemispheres_ = -1, u_head_on_ = -1, u_beam_ = -1;
  double pencil_peak_ = 1, pencil_hemispheres_ = 1;
  int pencil_samples_ = 0;
  GLuint lit_program_ = 0, lit_texture_ = 0;
  ViewUniforms lit_;
  GLint u_lit_samples_ = -1, u_light_ = -1;
  double lit_peak_ = 1;
  int lit_samples_ = 0;
};

}  // namespace sss::gl
