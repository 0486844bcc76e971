// An offscreen OpenGL 3.3 core context through OSMesa (llvmpipe): the headless path
// renders with the very code the window uses.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "gl/gl_api.h"

namespace sss {

class OsMesaContext {
 public:
  // Null with `error` set when OSMesa cannot make a 3.3 core context of that size.
  static std::unique_ptr<OsMesaContext> create(int width, int height, std::string* error);
  ~OsMesaContext();

  const gl::Api& api() const { return api_; }
  int width() const { return width_; }
  int height() const { return height_; }
  std::string renderer() const;
  // RGBA8 rows, top row first (as image files want them), after glFinish.
  std::vector<unsigned char> read_rgba() const;

 private:
  OsMesaContext() = default;
  void* context_ = nullptr;
  std::vector<unsigned char> buffer_;
  int width_ = 0, height_ = 0;
  gl::Api api_;
};

}  // namespace sss
