#include "headless/headless_render.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <stdexcept>

#include "gl/sphere_renderer.h"
#include "headless/osmesa_context.h"

namespace sss {
namespace {

// A context and a renderer for `draw`, then the frame read back.
Image render_with(int width, int height,
                  const std::function<void(const gl::Api&, gl::SphereRenderer&)>& draw) {
  std::string error;
  const auto context = OsMesaContext::create(width, height, &error);
  if (!context) throw std::runtime_error(error);
  const gl::Api& gl = context->api();
  gl::SphereRenderer renderer;
  if (!renderer.init(gl, &error)) throw std::runtime_error(error);
  gl.ClearColor(0, 0, 0, 1);
  gl.Clear(GL_COLOR_BUFFER_BIT);
  draw(gl, renderer);
  Image image;
  image.width = width;
  image.height = height;
  image.rgba = context->read_rgba();
  image.renderer = context->renderer();
  renderer.destroy();
  return image;
}

}  // namespace

Image render_sphere_headless(const SphereTable& table, int width, int height, float exposure) {
  return render_with(width, height, [&](const gl::Api&, gl::SphereRenderer& renderer) {
    renderer.upload(table);
    renderer.draw(0, 0, width, height, exposure);
  });
}

Image render_lit_sphere_headless(const LitTable& table, int width, int height, float exposure,
                                 double light_polar_deg) {
  return render_with(width, height, [&](const gl::Api&, gl::SphereRenderer& renderer) {
    renderer.upload(table);
    renderer.draw_lit(0, 0, width, height, exposure, gl::SphereCamera{},
                      gl::light_direction(light_polar_deg, 0.0));
  });
}

Image render_environment_sphere_headless(const EnvironmentShading& shading, int width, int height,
                                         float exposure, double rotation_deg, int tone_map,
                                         bool specular, double roughness, double eta) {
  return render_with(width, height, [&](const gl::Api&, gl::SphereRenderer& renderer) {
    renderer.upload(shading);
    renderer.set_tone_map(static_cast<gl::ToneMap>(tone_map));
    gl::Specular layer;
    layer.on = specular;
    layer.roughness = roughness;
    layer.eta = eta;
    renderer.draw_environment(0, 0, width, height, exposure, gl::SphereCamera{}, rotation_deg, layer);
  });
}

namespace {

double median_ms(std::vector<double> times) {
  std::sort(times.begin(), times.end());
  const std::size_t n = times.size();
  return n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
}

}  // namespace

Image render_ellipsoid_headless(const double axes_mm[3], const ShapePencilTable* pencil,
                                const ShapeLitTable* lit, int width, int height, float exposure,
                                double light_polar_deg) {
  return render_with(width, height, [&](const gl::Api&, gl::SphereRenderer& renderer) {
    if (lit) {
      renderer.upload(*lit);
      renderer.draw_ellipsoid_lit(0, 0, width, height, exposure, axes_mm,
                                  gl::light_direction(light_polar_deg, 0.0));
    } else {
      renderer.upload(*pencil);
      renderer.draw_ellipsoid(0, 0, width, height, exposure, axes_mm);
    }
  });
}

double environment_frame_milliseconds(const EnvironmentShading& shading, int width, int height,
                                      int frames) {
  std::vector<double> times;
  render_with(width, height, [&](const gl::Api& gl, gl::SphereRenderer& renderer) {
    renderer.upload(shading);
    for (int f = 0; f < std::max(frames, 1); ++f) {
      const auto start = std::chrono::steady_clock::now();
      gl.Clear(GL_COLOR_BUFFER_BIT);
      renderer.draw_environment(0, 0, width, height, 0.0f, gl::SphereCamera{},
                                360.0 * f / std::max(frames, 1));
      gl.Finish();
      times.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() * 1e3);
    }
  });
  return median_ms(times);
}

double lit_frame_milliseconds(const LitTable& table, int width, int height, int frames) {
  std::vector<double> times;
  render_with(width, height, [&](const gl::Api& gl, gl::SphereRenderer& renderer) {
    renderer.upload(table);
    for (int f = 0; f < std::max(frames, 1); ++f) {
      const double polar = 180.0 * f / std::max(frames - 1, 1);
      const auto start = std::chrono::steady_clock::now();
      gl.Clear(GL_COLOR_BUFFER_BIT);
      renderer.draw_lit(0, 0, width, height, 0.0f, gl::SphereCamera{},
                        gl::light_direction(polar, 0.0));
      gl.Finish();
      times.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() * 1e3);
    }
  });
  return median_ms(times);
}

}  // namespace sss
