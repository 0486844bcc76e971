// Headless renders through OSMesa with the window's renderers.
#pragma once

#include <string>
#include <vector>

#include "sphere_table.h"

namespace sss {

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgba;  // top row first
  std::string renderer;             // GL_RENDERER, e.g. llvmpipe
};

// The split sphere alone. Throws std::runtime_error when no GL context can be made.
Image render_sphere_headless(const SphereTable& table, int width, int height, float exposure);

}  // namespace sss
