#include "headless/osmesa_context.h"

#include <GL/osmesa.h>

#include <cstring>

namespace sss {
namespace {

void* osmesa_proc(const char* name) {
  return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
}

}  // namespace

std::unique_ptr<OsMesaContext> OsMesaContext::create(int width, int height,
                                                     std::string* error) {
  std::unique_ptr<OsMesaContext> c(new OsMesaContext);
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0,
                            OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION, 3,
                            OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  c->context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!c->context_) {
    *error = "OSMesa could not create an OpenGL 3.3 core context";
    return nullptr;
  }
  c->width_ = width;
  c->height_ = height;
  c->buffer_.assign(static_cast<std::size_t>(width) * height * 4, 0);
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(c->context_), c->buffer_.data(),
                         GL_UNSIGNED_BYTE, width, height)) {
    *error = "OSMesaMakeCurrent failed for " + std::to_string(width) + "x" +
             std::to_string(height);
    return nullptr;
  }
  const std::string missing = gl::load(&osmesa_proc, c->api_);
  if (!missing.empty()) {
    *error = "OpenGL entry point " + missing + " is missing under OSMesa";
    return nullptr;
  }
  return c;
}

OsMesaContext::~OsMesaContext() {
  if (context_) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

std::string OsMesaContext::renderer() const {
  return reinterpret_cast<const char*>(api_.GetString(GL_RENDERER));
}

std::vector<unsigned char> OsMesaContext::read_rgba() const {
  api_.Finish();
  // OSMesa's buffer is bottom row first; flip to top first.
  std::vector<unsigned char> out(buffer_.size());
  const std::size_t row = static_cast<std::size_t>(width_) * 4;
  for (int y = 0; y < height_; ++y)
    std::memcpy(&out[y * row], &buffer_[(height_ - 1 - y) * row], row);
  return out;
}

}  // namespace sss
