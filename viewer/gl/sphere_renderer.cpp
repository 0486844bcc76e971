#include "gl/sphere_renderer.h"

#include <cmath>
#include <string>
#include <vector>

#include "gl/shader.h"

namespace sss::gl {
namespace {

// A triangle that covers the viewport; p in [-1, 1]².
const char* const kVertexShader = R"(#version 330 core
out vec2 p;
void main() {
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  p = corner * 2.0 - 1.0;
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

// Both fragment shaders: the orthographic framing, the tone mapper, and main(); each
// source adds its shade().
const char* const kFragmentCommon = R"(#version 330 core
in vec2 p;
out vec4 color;
uniform sampler2D table;
uniform vec2 aspect;      // p · aspect + centre: the image plane in sphere radii
uniform vec2 centre;
uniform float scale;      // 100 · 2^exposure / peak luminance: the peak maps to 100 · 2^EV
uniform float l_max;      // the tone mapper's L_w,max: 100, the peak at exposure 0
// Drago et al. 2003, eq. 4, bias b = 0.85, L_d,max = 100 cd/m²: L_d in [0, 1], then sRGB-ish
// gamma 2.2. lw: world luminance per channel.
vec4 drago(vec3 lw) {
  float y = dot(lw, vec3(0.2126, 0.7152, 0.0722));
  float ld = log(10.0) * log(y + 1.0) /
             (log(l_max + 1.0) * log(2.0 + 8.0 * pow(y / l_max, log(0.85) / log(0.5))));
  vec3 c = y > 0.0 ? lw * (ld / y) : vec3(0.0);
  return vec4(pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
// Each source's world luminance per channel (before `scale`) at the image point q on the
// disk, r2 = |q|² < 1.
vec3 shade(vec2 q, float r2);
void main() {
  vec2 q = p * aspect + centre;
  float r2 = dot(q, q);
  if (r2 >= 1.0) {
    color = vec4(0.0, 0.0, 0.0, 1.0);
    return;
  }
  color = drago(max(shade(q, r2), vec3(0.0)) * scale);
}
)";

// Pencil beam: the surface point seen at image point q has the camera-space normal
// n = (q, sqrt(1 − |q|²)); its polar angle θ from the entry point (the beam's direction
// `beam` in camera coordinates) indexes the table at t = sqrt(θ/θ_max), θ_max = (π/2) ·
// hemispheres. Row 0 is the exact solution, row 1 the dipole. Seen head-on, θ = asin|q|
// directly (the paper's view, and the arithmetic of the golden image).
const char* const kPencilMain = R"(
uniform float samples;      // table width
uniform float hemispheres;  // θ_max/(π/2): 1 or 2
uniform int head_on;        // the camera looks along the beam
uniform vec3 beam;          // towards the entry point, camera coordinates
vec3 shade(vec2 q, float r2) {
  float theta;
  if (head_on != 0) {
    theta = asin(sqrt(r2));
  } else {
    vec3 n = vec3(q, sqrt(1.0 - r2));
    theta = atan(length(cross(n, beam)), dot(n, beam));  // accurate at small θ, unlike acos
  }
  float t = sqrt(theta / 1.5707963267948966 / hemispheres);
  float u = (t * (samples - 1.0) + 0.5) / samples;
  return texture(table, vec2(u, p.x < 0.0 ? 0.25 : 0.75)).rgb;
}
)";

// Distant light: γ is the angle between the normal and the direction towards the light.
// The table holds B/E0 per channel at the core's non-uniform angles (rgb, row 0 exact,
// row 1 dipole) and each column's key γ − 90° (alpha): a binary search finds the bracket
// and the value is interpolated linearly in γ, exactly the interpolation the angles were
// chosen for (lit_table_angles_deg). The key counts from the terminator so that float
// keeps its digits where the table is densest.
//
// Exit factor: the shown quantity is B/E0 itself, i.e. the outgoing radiance
// L = B E0/π of a Lambertian exit per unit irradiance, up to the constant 1/π that the
// tone mapper's normalisation absorbs; the same for both halves. (The angular Fresnel
// exit factor of [JMLH01]'s BSSRDF is left out, as the pencil-beam view leaves it out.)
const char* const kLitMain = R"(
uniform int lit_samples;    // table width
uniform vec3 light;         // towards the light, camera coordinates, unit
vec3 shade(vec2 q, float r2) {
  vec3 n = vec3(q, sqrt(1.0 - r2));
  // γ − 90° from atan2: well conditioned at every γ, unlike acos near 0° and 180°.
  float past = degrees(atan(-dot(n, light), length(cross(n, light))));
  int row = p.x < 0.0 ? 0 : 1;
  int lo = 0, hi = lit_samples - 1;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (texelFetch(table, ivec2(mid, 0), 0).a <= past) lo = mid; else hi = mid;
  }
  vec4 a = texelFetch(table, ivec2(lo, row), 0), b = texelFetch(table, ivec2(hi, row), 0);
  float f = b.a > a.a ? clamp((past - a.a) / (b.a - a.a), 0.0, 1.0) : 0.0;
  return mix(a.rgb, b.rgb, f);
}
)";

constexpr double kWorldMax = 100.0;  // the peak's world luminance at exposure 0

GLuint make_texture(const Api& gl) {
  GLuint texture = 0;
  gl.GenTextures(1, &texture);
  return texture;
}

void set_texture_parameters(const Api& gl, GLint filter) {
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

}  // namespace

bool SphereRenderer::init(const Api& api, std::string* error) {
  api_ = &api;
  const std::string pencil = std::string(kFragmentCommon) + kPencilMain;
  const std::string lit = std::string(kFragmentCommon) + kLitMain;
  pencil_program_ = link_program(api, kVertexShader, pencil.c_str(), error);
  if (!pencil_program_) return false;
  lit_program_ = link_program(api, kVertexShader, lit.c_str(), error);
  if (!lit_program_) return false;
  for (auto [program, u] : {std::pair{pencil_program_, &pencil_}, std::pair{lit_program_, &lit_}}) {
    u->table = api.GetUniformLocation(program, "table");
    u->aspect = api.GetUniformLocation(program, "aspect");
    u->centre = api.GetUniformLocation(program, "centre");
    u->scale = api.GetUniformLocation(program, "scale");
    u->l_max = api.GetUniformLocation(program, "l_max");
  }
  u_samples_ = api.GetUniformLocation(pencil_program_, "samples");
  u_hemispheres_ = api.GetUniformLocation(pencil_program_, "hemispheres");
  u_head_on_ = api.GetUniformLocation(pencil_program_, "head_on");
  u_beam_ = api.GetUniformLocation(pencil_program_, "beam");
  u_lit_samples_ = api.GetUniformLocation(lit_program_, "lit_samples");
  u_light_ = api.GetUniformLocation(lit_program_, "light");
  api.GenVertexArrays(1, &vao_);
  pencil_texture_ = make_texture(api);
  lit_texture_ = make_texture(api);
  return true;
}

void SphereRenderer::upload(const SphereTable& table) {
  const Api& gl = *api_;
  pencil_samples_ = static_cast<int>(table.samples);
  pencil_peak_ = table.peak_luminance > 0 ? table.peak_luminance : 1;
  pencil_hemispheres_ = table.theta_max_rad / (0.5 * M_PI);
  std::vector<float> texels(table.exact_rgb);
  texels.insert(texels.end(), table.dipole_rgb.begin(), table.dipole_rgb.end());
  gl.BindTexture(GL_TEXTURE_2D, pencil_texture_);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, pencil_samples_, 2, 0, GL_RGB, GL_FLOAT, texels.data());
  set_texture_parameters(gl, GL_LINEAR);
}

void SphereRenderer::upload(const LitTable& table) {
  const Api& gl = *api_;
  lit_samples_ = static_cast<int>(table.samples());
  lit_peak_ = table.peak_luminance > 0 ? table.peak_luminance : 1;
  std::vector<float> texels;  // RGBA: B/E0 per channel, then the key γ − 90°
  texels.reserve(8 * table.samples());
  for (const std::vector<float>* row : {&table.exact_rgb, &table.dipole_rgb})
    for (std::size_t i = 0; i < table.samples(); ++i)
      texels.insert(texels.end(), {(*row)[3 * i], (*row)[3 * i + 1], (*row)[3 * i + 2],
                                   static_cast<float>(table.angle_deg[i] - 90.0)});
  gl.BindTexture(GL_TEXTURE_2D, lit_texture_);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, lit_samples_, 2, 0, GL_RGBA, GL_FLOAT, texels.data());
  set_texture_parameters(gl, GL_NEAREST);  // read with texelFetch only
}

void SphereRenderer::begin(GLuint program, const ViewUniforms& u, GLuint texture, int x, int y,
                           int width, int height, float exposure, double peak_luminance,
                           const SphereCamera& camera) const {
  const Api& gl = *api_;
  gl.Viewport(x, y, width, height);
  gl.UseProgram(program);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D, texture);
  gl.Uniform1i(u.table, 0);
  // At zoom 1 the disk is round and fills kFill of the short side.
  const float shortest = static_cast<float>(std::min(width, height));
  const float fill = SphereCamera::kFill * static_cast<float>(camera.zoom);
  gl.Uniform2f(u.aspect, width / (shortest * fill), height / (shortest * fill));
  gl.Uniform2f(u.centre, static_cast<float>(camera.centre[0]), static_cast<float>(camera.centre[1]));
  gl.Uniform1f(u.scale, static_cast<float>(kWorldMax * std::exp2(exposure) / peak_luminance));
  gl.Uniform1f(u.l_max, static_cast<float>(kWorldMax));
}

void SphereRenderer::finish() const {
  const Api& gl = *api_;
  gl.BindVertexArray(vao_);
  gl.DrawArrays(GL_TRIANGLES, 0, 3);
  gl.BindVertexArray(0);
}

void SphereRenderer::draw(int x, int y, int width, int height, float exposure,
                          const SphereCamera& camera) const {
  begin(pencil_program_, pencil_, pencil_texture_, x, y, width, height, exposure, pencil_peak_,
        camera);
  const Api& gl = *api_;
  gl.Uniform1f(u_samples_, static_cast<float>(pencil_samples_));
  gl.Uniform1f(u_hemispheres_, static_cast<float>(pencil_hemispheres_));
  gl.Uniform1i(u_head_on_, camera.home_orientation() ? 1 : 0);
  const Vec3 beam = camera.to_camera({0, 0, 1});
  gl.Uniform3f(u_beam_, float(beam.x), float(beam.y), float(beam.z));
  finish();
}

void SphereRenderer::draw_lit(int x, int y, int width, int height, float exposure,
                              const SphereCamera& camera, const Vec3& towards_light) const {
  begin(lit_program_, lit_, lit_texture_, x, y, width, height, exposure, lit_peak_, camera);
  const Api& gl = *api_;
  gl.Uniform1i(u_lit_samples_, lit_samples_);
  const Vec3 light = camera.to_camera(towards_light);
  gl.Uniform3f(u_light_, float(light.x), float(light.y), float(light.z));
  finish();
}

void SphereRenderer::destroy() {
  if (!api_) return;
  for (GLuint* texture : {&pencil_texture_, &lit_texture_})
    if (*texture) api_->DeleteTextures(1, texture);
  if (vao_) api_->DeleteVertexArrays(1, &vao_);
  for (GLuint* program : {&pencil_program_, &lit_program_})
    if (*program) api_->DeleteProgram(*program);
  pencil_texture_ = lit_texture_ = vao_ = pencil_program_ = lit_program_ = 0;
}

}  // namespace sss::gl
