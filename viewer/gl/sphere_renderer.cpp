#include "gl/sphere_renderer.h"

#include <algorithm>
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
uniform int tone;         // 0 Drago, 1 ACES filmic (Narkowicz 2015), 2 linear
vec4 tonemap(vec3 lw) {
  if (tone == 0) return drago(lw);
  vec3 x = lw / l_max;  // the peak at 1 at 0 EV
  if (tone == 1) x = x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14);
  return vec4(pow(clamp(x, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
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
  color = tonemap(max(shade(q, r2), vec3(0.0)) * scale);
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

// Environment (issue #22): the smooth part Σ c_lm Y_lm(n) from the SH texture (row 0 exact,
// row 1 dipole: c = β_l L_lm; row 2 the radiance L_lm for the specular layer), Y_lm by the
// normalised recurrences of lighting/spherical_harmonics.cpp at the normal in the
// environment's frame; each sun E_s B(γ_s) from the lit table (as kLitMain); then the
// optional specular layer.
const char* const kEnvMain = R"(
uniform sampler2D sh;
uniform int sh_lmax;       // the specular layer's orders (the radiance)
uniform int diffuse_lmax;  // the diffuse response's (EnvironmentShading::diffuse_lmax)
uniform mat3 env_from_camera;
uniform int lit_samples;
uniform int suns;
uniform vec3 sun_dir[8];  // towards each sun, camera coordinates
uniform vec3 sun_e[8];    // irradiance per channel
uniform float roughness;  // < 0: no specular layer
uniform float eta;
vec3 lit_lookup(vec3 n, vec3 l, int row) {
  float past = degrees(atan(-dot(n, l), length(cross(n, l))));
  int lo = 0, hi = lit_samples - 1;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (texelFetch(table, ivec2(mid, 0), 0).a <= past) lo = mid; else hi = mid;
  }
  vec4 a = texelFetch(table, ivec2(lo, row), 0), b = texelFetch(table, ivec2(hi, row), 0);
  float f = b.a > a.a ? clamp((past - a.a) / (b.a - a.a), 0.0, 1.0) : 0.0;
  return mix(a.rgb, b.rgb, f);
}
// Σ_lm att_l c_lm Y_lm(d) for l ≤ lmax, att_l = exp(−(w l)²/2).
vec3 sh_sum(vec3 d, int row, float w, int lmax) {
  vec3 sum = vec3(0.0);
  float pmm = 0.28209479177387814, re = 1.0, im = 0.0;
  for (int m = 0; m <= lmax; ++m) {
    if (m > 0) {
      pmm *= sqrt((2.0 * float(m) + 1.0) / (2.0 * float(m)));
      float r = re * d.x - im * d.y;
      im = re * d.y + im * d.x;
      re = r;
    }
    float prev = 0.0, pl = pmm;
    for (int l = m; l <= lmax; ++l) {
      float fl = float(l), fm = float(m);
      if (l == m + 1) {
        prev = pl;
        pl = sqrt(2.0 * fm + 3.0) * d.z * pmm;
      } else if (l > m + 1) {
        float a = sqrt((4.0 * fl * fl - 1.0) / (fl * fl - fm * fm));
        float b = sqrt(((fl - 1.0) * (fl - 1.0) - fm * fm) / (4.0 * (fl - 1.0) * (fl - 1.0) - 1.0));
        float next = a * (d.z * pl - b * prev);
        prev = pl;
        pl = next;
      }
      float att = exp(-0.5 * w * w * fl * fl);
      int k = l * l + l;
      if (m == 0) {
        sum += att * pl * texelFetch(sh, ivec2(k, row), 0).rgb;
      } else {
        sum += att * 1.4142135623730951 * pl *
               (re * texelFetch(sh, ivec2(k + m, row), 0).rgb + im * texelFetch(sh, ivec2(k - m, row), 0).rgb);
      }
    }
  }
  return sum;
}
// Unpolarised Fresnel reflectance from air into eta at the cosine c.
float fresnel(float c) {
  float s2 = (1.0 - c * c) / (eta * eta);
  if (s2 >= 1.0) return 1.0;
  float t = sqrt(1.0 - s2);
  float rs = (c - eta * t) / (c + eta * t), rp = (eta * c - t) / (eta * c + t);
  return 0.5 * (rs * rs + rp * rp);
}
float smith_g1(float c, float a2) { return 2.0 * c / (c + sqrt(a2 + (1.0 - a2) * c * c)); }
vec3 shade(vec2 q, float r2) {
  vec3 n = vec3(q, sqrt(1.0 - r2));
  int row = p.x < 0.0 ? 0 : 1;
  vec3 out_rgb = sh_sum(env_from_camera * n, row, 0.0, diffuse_lmax);
  for (int s = 0; s < suns; ++s) out_rgb += sun_e[s] * lit_lookup(n, sun_dir[s], row);
  if (roughness >= 0.0) {
    vec3 v = vec3(0.0, 0.0, 1.0);
    float nv = max(dot(n, v), 1e-4), alpha = max(roughness * roughness, 1e-3), a2 = alpha * alpha;
    for (int s = 0; s < suns; ++s) {
      vec3 l = sun_dir[s];
      float nl = dot(n, l);
      if (nl <= 0.0) continue;
      vec3 h = normalize(l + v);
      float nh = max(dot(n, h), 0.0), dd = nh * nh * (a2 - 1.0) + 1.0;
      float d = a2 / (3.141592653589793 * dd * dd);
      float g = smith_g1(nl, a2) * smith_g1(nv, a2);
      out_rgb += 3.141592653589793 * sun_e[s] * d * g * fresnel(max(dot(v, h), 0.0)) / (4.0 * nv);
    }
    vec3 r = reflect(-v, n);
    out_rgb += 3.141592653589793 * fresnel(nv) * max(sh_sum(env_from_camera * r, 2, alpha, sh_lmax), vec3(0.0));
  }
  return out_rgb;
}
)";

// An ellipsoid x²/A² + y²/B² + z²/C² = 1 seen along −z (issue #23), the image plane in units
// of max(A, B); each point shaded from tables as an engine would, the left half with the
// curvature-aware model, the right half with the planar one (κ = 0):
// - pencil (mode 0), entering at the pole (0, 0, C): α' R_plane(s) C(s, κ(φ)), s the section
//   arc length from the pole (8-point Gauss–Legendre), κ(φ) = (C/A²) cos²φ + (C/B²) sin²φ;
//   the table's row 0 is R_plane over s, rows 1..K C(s, κ_j), κ_j = j κ_max/(K − 1);
// - distant light (mode 1): B/E0 of the lit sphere at the point's γ and its normal curvature
//   along the light's gradient; the table's rows are κ_j, its columns γ = 0..180°.
const char* const kShapeMain = R"(
uniform vec3 axes;
uniform int mode;
uniform int columns, rows;   // the table's width, and its curvature rows K
uniform float s_max, k_max;
uniform vec3 light;          // towards the light, world coordinates (mode 1)
vec3 row_at(float u, int row) {  // linear along the row, at its texel centre
  return texture(table, vec2(u, (float(row) + 0.5) / float(textureSize(table, 0).y))).rgb;
}
vec3 by_curvature(float u, float kappa, int first_row) {
  float f = clamp(kappa / k_max, 0.0, 1.0) * float(rows - 1);
  int j = min(int(floor(f)), rows - 2);
  return mix(row_at(u, first_row + j), row_at(u, first_row + j + 1), f - float(j));
}
vec3 shade(vec2 q, float r2) {
  float m = max(axes.x, axes.y);
  vec2 xy = q * m;
  float e = xy.x * xy.x / (axes.x * axes.x) + xy.y * xy.y / (axes.y * axes.y);
  if (e >= 1.0) return vec3(0.0);
  vec3 pt = vec3(xy, axes.z * sqrt(1.0 - e));
  bool right = p.x >= 0.0;
  if (mode == 0) {
    float phi = atan(pt.y, pt.x), c = cos(phi), s = sin(phi);
    float rp = 1.0 / sqrt(c * c / (axes.x * axes.x) + s * s / (axes.y * axes.y));
    float t = atan(length(pt.xy) / rp, pt.z / axes.z);
    const float node[4] = float[4](0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363);
    const float weight[4] = float[4](0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763);
    float arc = 0.0;
    for (int k = 0; k < 8; ++k) {
      float x = k < 4 ? -node[3 - k] : node[k - 4], w = k < 4 ? weight[3 - k] : weight[k - 4];
      float tau = 0.5 * t * (x + 1.0);
      arc += 0.5 * t * w * sqrt(rp * rp * cos(tau) * cos(tau) + axes.z * axes.z * sin(tau) * sin(tau));
    }
    if (arc >= s_max) return vec3(0.0);
    float u = arc / s_max;
    vec3 plane = row_at(u, 0);
    if (right) return plane;
    float kappa = axes.z / (axes.x * axes.x) * c * c + axes.z / (axes.y * axes.y) * s * s;
    return plane * by_curvature(u, kappa, 1);
  }
  vec3 g = vec3(pt.x / (axes.x * axes.x), pt.y / (axes.y * axes.y), pt.z / (axes.z * axes.z));
  vec3 n = normalize(g);
  float gamma = degrees(atan(length(cross(n, light)), dot(n, light)));
  float u = (gamma / 180.0 * float(columns - 1) + 0.5) / float(columns);
  if (right) return row_at(u, 0);
  vec3 tangent = light - dot(light, n) * n;
  tangent = length(tangent) > 1e-6 ? normalize(tangent) : vec3(1.0, 0.0, 0.0);
  vec3 h = 2.0 / (axes * axes);
  float kappa = dot(h, tangent * tangent) / (2.0 * length(g));
  return by_curvature(u, kappa, 0);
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
  const std::string env = std::string(kFragmentCommon) + kEnvMain;
  env_program_ = link_program(api, kVertexShader, env.c_str(), error);
  if (!env_program_) return false;
  const std::string shape = std::string(kFragmentCommon) + kShapeMain;
  shape_program_ = link_program(api, kVertexShader, shape.c_str(), error);
  if (!shape_program_) return false;
  for (auto [program, u] : {std::pair{pencil_program_, &pencil_}, std::pair{lit_program_, &lit_},
                            std::pair{env_program_, &env_}, std::pair{shape_program_, &shape_}}) {
    u->table = api.GetUniformLocation(program, "table");
    u->aspect = api.GetUniformLocation(program, "aspect");
    u->centre = api.GetUniformLocation(program, "centre");
    u->scale = api.GetUniformLocation(program, "scale");
    u->l_max = api.GetUniformLocation(program, "l_max");
    u->tone = api.GetUniformLocation(program, "tone");
  }
  u_env_sh_ = api.GetUniformLocation(env_program_, "sh");
  u_env_lmax_ = api.GetUniformLocation(env_program_, "sh_lmax");
  u_env_diffuse_lmax_ = api.GetUniformLocation(env_program_, "diffuse_lmax");
  u_env_from_camera_ = api.GetUniformLocation(env_program_, "env_from_camera");
  u_env_lit_samples_ = api.GetUniformLocation(env_program_, "lit_samples");
  u_env_suns_ = api.GetUniformLocation(env_program_, "suns");
  u_env_sun_dir_ = api.GetUniformLocation(env_program_, "sun_dir");
  u_env_sun_e_ = api.GetUniformLocation(env_program_, "sun_e");
  u_env_roughness_ = api.GetUniformLocation(env_program_, "roughness");
  u_env_eta_ = api.GetUniformLocation(env_program_, "eta");
  env_texture_ = make_texture(api);
  env_lit_texture_ = make_texture(api);
  shape_pencil_texture_ = make_texture(api);
  shape_lit_texture_ = make_texture(api);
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

namespace {

// The lit table's texels: RGBA, B/E0 per channel then the key γ − 90°, rows exact, dipole.
std::vector<float> lit_texels(const LitTable& table) {
  std::vector<float> texels;
  texels.reserve(8 * table.samples());
  for (const std::vector<float>* row : {&table.exact_rgb, &table.dipole_rgb})
    for (std::size_t i = 0; i < table.samples(); ++i)
      texels.insert(texels.end(), {(*row)[3 * i], (*row)[3 * i + 1], (*row)[3 * i + 2],
                                   static_cast<float>(table.angle_deg[i] - 90.0)});
  return texels;
}

}  // namespace

const char* tone_map_name(ToneMap t) {
  switch (t) {
    case ToneMap::drago: return "drago";
    case ToneMap::aces: return "aces";
    case ToneMap::linear: return "linear";
  }
  return "?";
}

Vec3 world_from_environment(const Vec3& e) { return {e.y, e.z, e.x}; }

void SphereRenderer::upload(const EnvironmentShading& shading) {
  const Api& gl = *api_;
  env_peak_ = shading.peak_luminance > 0 ? shading.peak_luminance : 1;
  env_lmax_ = shading.lmax;
  env_diffuse_lmax_ = shading.diffuse_lmax;
  env_suns_.assign(shading.suns.begin(),
                   shading.suns.begin() + std::min<std::size_t>(8, shading.suns.size()));
  const int count = (shading.lmax + 1) * (shading.lmax + 1);
  std::vector<float> texels(shading.sh_rgb[0]);
  texels.insert(texels.end(), shading.sh_rgb[1].begin(), shading.sh_rgb[1].end());
  texels.insert(texels.end(), shading.radiance_rgb.begin(), shading.radiance_rgb.end());
  gl.BindTexture(GL_TEXTURE_2D, env_texture_);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, count, 3, 0, GL_RGB, GL_FLOAT, texels.data());
  set_texture_parameters(gl, GL_NEAREST);
  env_lit_samples_ = static_cast<int>(shading.lit.samples());
  if (env_lit_samples_ > 0) {
    const std::vector<float> lit = lit_texels(shading.lit);
    gl.BindTexture(GL_TEXTURE_2D, env_lit_texture_);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, env_lit_samples_, 2, 0, GL_RGBA, GL_FLOAT, lit.data());
    set_texture_parameters(gl, GL_NEAREST);
  }
}

void SphereRenderer::draw_environment(int x, int y, int width, int height, float exposure,
                                      const SphereCamera& camera, double rotation_deg,
                                      const Specular& specular) const {
  begin(env_program_, env_, env_lit_texture_, x, y, width, height, exposure, env_peak_, camera);
  const Api& gl = *api_;
  gl.ActiveTexture(GL_TEXTURE1);
  gl.BindTexture(GL_TEXTURE_2D, env_texture_);
  gl.Uniform1i(u_env_sh_, 1);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.Uniform1i(u_env_lmax_, env_lmax_);
  gl.Uniform1i(u_env_diffuse_lmax_, env_diffuse_lmax_);
  gl.Uniform1i(u_env_lit_samples_, env_lit_samples_);
  // env = Rz(−α) · (environment from world) · (world from camera), columns of the matrix
  // the images of the camera's axes.
  const double a = rotation_deg * M_PI / 180, c = std::cos(a), s = std::sin(a);
  float m[9];
  const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int k = 0; k < 3; ++k) {
    const Vec3 w = camera.to_world(axes[k]);
    const Vec3 e = {w.z, w.x, w.y};  // environment from world (world_from_environment⁻¹)
    m[3 * k + 0] = static_cast<float>(c * e.x + s * e.y);
    m[3 * k + 1] = static_cast<float>(-s * e.x + c * e.y);
    m[3 * k + 2] = static_cast<float>(e.z);
  }
  gl.UniformMatrix3fv(u_env_from_camera_, 1, GL_FALSE, m);
  std::vector<float> dirs, irradiance;
  for (const EnvironmentSun& sun : env_suns_) {
    const double th = sun.theta_deg * M_PI / 180, ph = sun.phi_deg * M_PI / 180 + a;
    const Vec3 d = camera.to_camera(world_from_environment(
        {std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)}));
    dirs.insert(dirs.end(), {float(d.x), float(d.y), float(d.z)});
    irradiance.insert(irradiance.end(), {float(sun.irradiance[0]), float(sun.irradiance[1]),
                                         float(sun.irradiance[2])});
  }
  const int suns = env_lit_samples_ > 0 ? static_cast<int>(env_suns_.size()) : 0;
  gl.Uniform1i(u_env_suns_, suns);
  if (suns > 0) {
    gl.Uniform3fv(u_env_sun_dir_, suns, dirs.data());
    gl.Uniform3fv(u_env_sun_e_, suns, irradiance.data());
  }
  gl.Uniform1f(u_env_roughness_, specular.on ? static_cast<float>(specular.roughness) : -1.0f);
  gl.Uniform1f(u_env_eta_, static_cast<float>(specular.eta));
  finish();
}

namespace {

void upload_rgb_table(const Api& gl, GLuint texture, int width, int height, const float* rgb) {
  gl.BindTexture(GL_TEXTURE_2D, texture);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, width, height, 0, GL_RGB, GL_FLOAT, rgb);
  set_texture_parameters(gl, GL_LINEAR);
}

}  // namespace

void SphereRenderer::upload(const ShapePencilTable& table) {
  std::vector<float> texels(table.plane_rgb);  // row 0 R_plane, rows 1..K C(s, κ_j)
  texels.insert(texels.end(), table.correction_rgb.begin(), table.correction_rgb.end());
  upload_rgb_table(*api_, shape_pencil_texture_, int(table.distances), int(table.curvatures + 1), texels.data());
  shape_pencil_ = {int(table.distances), int(table.curvatures), table.max_distance_mm,
                   table.max_curvature_per_mm, table.peak_luminance > 0 ? table.peak_luminance : 1};
}

void SphereRenderer::upload(const ShapeLitTable& table) {
  upload_rgb_table(*api_, shape_lit_texture_, int(table.angles), int(table.curvatures), table.rgb.data());
  shape_lit_ = {int(table.angles), int(table.curvatures), 0, table.max_curvature_per_mm,
                table.peak_luminance > 0 ? table.peak_luminance : 1};
}

void SphereRenderer::draw_shape(GLuint texture, const ShapeUniforms& u, int mode, int x, int y,
                                int width, int height, float exposure, const double axes_mm[3],
                                const Vec3& light) const {
  begin(shape_program_, shape_, texture, x, y, width, height, exposure, u.peak, SphereCamera{});
  const Api& gl = *api_;
  const GLuint p = shape_program_;
  gl.Uniform3f(gl.GetUniformLocation(p, "axes"), float(axes_mm[0]), float(axes_mm[1]), float(axes_mm[2]));
  gl.Uniform1i(gl.GetUniformLocation(p, "mode"), mode);
  gl.Uniform1i(gl.GetUniformLocation(p, "columns"), u.columns);
  gl.Uniform1i(gl.GetUniformLocation(p, "rows"), u.rows);
  gl.Uniform1f(gl.GetUniformLocation(p, "s_max"), float(u.s_max));
  gl.Uniform1f(gl.GetUniformLocation(p, "k_max"), float(u.k_max));
  gl.Uniform3f(gl.GetUniformLocation(p, "light"), float(light.x), float(light.y), float(light.z));
  finish();
}

void SphereRenderer::draw_ellipsoid(int x, int y, int width, int height, float exposure,
                                    const double axes_mm[3]) const {
  draw_shape(shape_pencil_texture_, shape_pencil_, 0, x, y, width, height, exposure, axes_mm, {0, 0, 1});
}

void SphereRenderer::draw_ellipsoid_lit(int x, int y, int width, int height, float exposure,
                                        const double axes_mm[3], const Vec3& towards_light) const {
  draw_shape(shape_lit_texture_, shape_lit_, 1, x, y, width, height, exposure, axes_mm, towards_light);
}

void SphereRenderer::upload(const LitTable& table) {
  const Api& gl = *api_;
  lit_samples_ = static_cast<int>(table.samples());
  lit_peak_ = table.peak_luminance > 0 ? table.peak_luminance : 1;
  const std::vector<float> texels = lit_texels(table);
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
  gl.Uniform1i(u.tone, static_cast<int>(tone_));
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
  for (GLuint* texture : {&pencil_texture_, &lit_texture_, &env_texture_, &env_lit_texture_, &shape_pencil_texture_,
                          &shape_lit_texture_})
    if (*texture) api_->DeleteTextures(1, texture);
  if (vao_) api_->DeleteVertexArrays(1, &vao_);
  for (GLuint* program : {&pencil_program_, &lit_program_, &env_program_, &shape_program_})
    if (*program) api_->DeleteProgram(*program);
  pencil_texture_ = lit_texture_ = env_texture_ = env_lit_texture_ = vao_ = 0;
  shape_pencil_texture_ = shape_lit_texture_ = 0;
  pencil_program_ = lit_program_ = env_program_ = shape_program_ = 0;
}

}  // namespace sss::gl
