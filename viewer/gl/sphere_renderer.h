// The split shaded sphere: left half the exact solution, right half the paper's dipole
// (split in screen space), Drago et al. 2003 adaptive logarithmic tone mapping, through
// an orthographic SphereCamera. Two sources:
// - the pencil beam of the paper's Fig. 1, entering at the world +z pole (SphereTable);
// - a distant light (LitTable, PHYSICS.md §7), its direction in world coordinates.
// The same code draws in the window and headless. Moving the camera or the light only
// sets uniforms: the tables are uploaded once per computation.
#pragma once

#include <string>
#include <vector>

#include "gl/gl_api.h"
#include "gl/sphere_camera.h"
#include "shape_table.h"
#include "sphere_table.h"

namespace sss::gl {

// How world luminance becomes a pixel: Drago et al. 2003 (the default, every golden image),
// ACES filmic (Narkowicz's 2015 fit) or linear, each after the exposure and normalised so
// that the peak maps to 1 (Drago: to its L_d,max) at 0 EV, then gamma 2.2.
enum class ToneMap { drago = 0, aces = 1, linear = 2 };
const char* tone_map_name(ToneMap t);  // "drago", "aces", "linear"

// The environment view's frame: the environment's +z (up) is the world's +y (up on screen
// in the home view) and its +x, the centre of a latitude-longitude image, the world's +z
// (towards the home camera); its +y the world's +x. A rotation turns it about its +z.
Vec3 world_from_environment(const Vec3& env);

// An optional specular layer on both halves (issue #22): GGX (Walter et al. 2007, Smith
// shadowing) with the exact unpolarised Fresnel reflectance of the medium's η, for each sun
// exactly; for the environment's smooth part, its radiance at the mirror direction with
// band l attenuated by exp(−(α l)²/2), α = roughness² (the GGX lobe's width), times the
// Fresnel reflectance at n·v. Shown in the units of B (π times the radiance).
struct Specular {
  bool on = false;
  double roughness = 0.3, eta = 1.3;
};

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
  // The sphere under an environment turned by `rotation_deg` about its +z.
  void upload(const EnvironmentShading& shading);
  void draw_environment(int x, int y, int width, int height, float exposure,
                        const SphereCamera& camera, double rotation_deg,
                        const Specular& specular = {}) const;
  void set_tone_map(ToneMap t) { tone_ = t; }
  // An ellipsoid of semi-axes A, B, C (mm) seen along −z (issue #23), left half the
  // curvature-aware profile, right half the planar one: under the pencil beam at the pole,
  // and under a distant light (towards_light in world coordinates). Each table is uploaded
  // once; a draw sets uniforms only.
  void upload(const ShapePencilTable& table);
  void upload(const ShapeLitTable& table);
  void draw_ellipsoid(int x, int y, int width, int height, float exposure,
                      const double axes_mm[3]) const;
  void draw_ellipsoid_lit(int x, int y, int width, int height, float exposure,
                          const double axes_mm[3], const Vec3& towards_light) const;
  void destroy();
  ~SphereRenderer() { destroy(); }

 private:
  // What both programs share: the viewport, the camera's framing and the tone mapper.
  struct ViewUniforms {
    GLint table = -1, aspect = -1, centre = -1, scale = -1, l_max = -1, tone = -1;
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
  GLuint env_program_ = 0, env_texture_ = 0, env_lit_texture_ = 0;
  ViewUniforms env_;
  GLint u_env_sh_ = -1, u_env_lmax_ = -1, u_env_from_camera_ = -1, u_env_lit_samples_ = -1,
        u_env_suns_ = -1, u_env_sun_dir_ = -1, u_env_sun_e_ = -1, u_env_roughness_ = -1,
        u_env_eta_ = -1, u_env_diffuse_lmax_ = -1;
  double env_peak_ = 1;
  int env_lmax_ = 0, env_diffuse_lmax_ = 0, env_lit_samples_ = 0;
  std::vector<EnvironmentSun> env_suns_;
  ToneMap tone_ = ToneMap::drago;
  // The shape's two tables and what its draws need of them.
  struct ShapeUniforms {
    int columns = 0, rows = 0;
    double s_max = 0, k_max = 0, peak = 1;
  };
  void draw_shape(GLuint texture, const ShapeUniforms& u, int mode, int x, int y, int width,
                  int height, float exposure, const double axes_mm[3], const Vec3& light) const;
  GLuint shape_program_ = 0, shape_pencil_texture_ = 0, shape_lit_texture_ = 0;
  ViewUniforms shape_;
  ShapeUniforms shape_pencil_, shape_lit_;
};

}  // namespace sss::gl
