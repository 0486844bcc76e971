#include "headless/headless_render.h"

#include <stdexcept>

#include "gl/sphere_renderer.h"
#include "headless/osmesa_context.h"

namespace sss {

Image render_sphere_headless(const SphereTable& table, int width, int height, float exposure) {
  std::string error;
  const auto context = OsMesaContext::create(width, height, &error);
  if (!context) throw std::runtime_error(error);
  const gl::Api& gl = context->api();
  gl::SphereRenderer renderer;
  if (!renderer.init(gl, &error)) throw std::runtime_error(error);
  renderer.upload(table);
  gl.ClearColor(0, 0, 0, 1);
  gl.Clear(GL_COLOR_BUFFER_BIT);
  renderer.draw(0, 0, width, height, exposure);
  Image image;
  image.width = width;
  image.height = height;
  image.rgba = context->read_rgba();
  image.renderer = context->renderer();
  renderer.destroy();
  return image;
}

}  // namespace sss
