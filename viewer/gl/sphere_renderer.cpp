#include "gl/sphere_renderer.h"

#include <cmath>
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

// Orthographic view along the beam: a pixel at distance r (in sphere radii) from the
// centre sees the surface point at θ = asin(r). Table row 0 is the exact solution, row 1
// the dipole, at t = sqrt(θ/(π/2)).
const char* const kFragmentShader = R"(#version 330 core
in vec2 p;
out vec4 color;
uniform sampler2D table;
uniform vec2 aspect;      // scales p so that the disk is round and fills 92% of the short side
uniform float scale;      // 100 · 2^exposure / peak luminance: the peak maps to 100 · 2^EV
uniform float l_max;      // the tone mapper's L_w,max: 100, the peak at exposure 0
uniform float samples;    // table width
void main() {
  vec2 q = p * aspect;
  float r2 = dot(q, q);
  if (r2 >= 1.0) {
    color = vec4(0.0, 0.0, 0.0, 1.0);
    return;
  }
  float theta = asin(sqrt(r2));
  float t = sqrt(theta / 1.5707963267948966);
  float u = (t * (samples - 1.0) + 0.5) / samples;
  vec3 lw = max(texture(table, vec2(u, q.x < 0.0 ? 0.25 : 0.75)).rgb, vec3(0.0)) * scale;
  float y = dot(lw, vec3(0.2126, 0.7152, 0.0722));
  // Drago et al. 2003, eq. 4, bias b = 0.85, L_d,max = 100 cd/m²: L_d in [0, 1].
  float ld = log(10.0) * log(y + 1.0) /
             (log(l_max + 1.0) * log(2.0 + 8.0 * pow(y / l_max, log(0.85) / log(0.5))));
  vec3 c = y > 0.0 ? lw * (ld / y) : vec3(0.0);
  color = vec4(pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
)";

}  // namespace

bool SphereRenderer::init(const Api& api, std::string* error) {
  api_ = &api;
  program_ = link_program(api, kVertexShader, kFragmentShader, error);
  if (!program_) return false;
  u_table_ = api.GetUniformLocation(program_, "table");
  u_aspect_ = api.GetUniformLocation(program_, "aspect");
  u_scale_ = api.GetUniformLocation(program_, "scale");
  u_lmax_ = api.GetUniformLocation(program_, "l_max");
  u_samples_ = api.GetUniformLocation(program_, "samples");
  api.GenVertexArrays(1, &vao_);
  api.GenTextures(1, &texture_);
  return true;
}

void SphereRenderer::upload(const SphereTable& table) {
  const Api& gl = *api_;
  samples_ = static_cast<int>(table.samples);
  peak_luminance_ = table.peak_luminance > 0 ? table.peak_luminance : 1;
  std::vector<float> texels(table.exact_rgb);
  texels.insert(texels.end(), table.dipole_rgb.begin(), table.dipole_rgb.end());
  gl.BindTexture(GL_TEXTURE_2D, texture_);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, samples_, 2, 0, GL_RGB, GL_FLOAT, texels.data());
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

void SphereRenderer::draw(int x, int y, int width, int height, float exposure) const {
  const Api& gl = *api_;
  gl.Viewport(x, y, width, height);
  gl.UseProgram(program_);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D, texture_);
  gl.Uniform1i(u_table_, 0);
  const float shortest = static_cast<float>(std::min(width, height));
  constexpr float kFill = 0.92f;  // sphere diameter over the viewport's short side
  gl.Uniform2f(u_aspect_, width / (shortest * kFill), height / (shortest * kFill));
  constexpr double kWorldMax = 100.0;  // the peak's world luminance at exposure 0
  gl.Uniform1f(u_scale_, static_cast<float>(kWorldMax * std::exp2(exposure) / peak_luminance_));
  gl.Uniform1f(u_lmax_, static_cast<float>(kWorldMax));
  gl.Uniform1f(u_samples_, static_cast<float>(samples_));
  gl.BindVertexArray(vao_);
  gl.DrawArrays(GL_TRIANGLES, 0, 3);
  gl.BindVertexArray(0);
}

void SphereRenderer::destroy() {
  if (!api_) return;
  if (texture_) api_->DeleteTextures(1, &texture_);
  if (vao_) api_->DeleteVertexArrays(1, &vao_);
  if (program_) api_->DeleteProgram(program_);
  texture_ = vao_ = program_ = 0;
}

}  // namespace sss::gl
