// Environments for `env`, `render --env` and the window (issue #22): a built-in spec
// (lighting/environment.h) or an equirectangular radiance image, Radiance .hdr through
// Debian's stb_image or OpenEXR .exr through tinyexr, latitude-longitude with +z up, row 0
// at the top (+z) and column 0 at azimuth −180° (the image's centre faces +x).
#pragma once

#include <string>

#include "lighting/environment.h"

namespace sss {

// Throws EnvironmentError naming the spec or file and what is wrong (missing, unreadable,
// not HDR, bad pixels). `lmax`: the smooth part's order for images.
Environment load_environment(const std::string& spec, int lmax = 24);

}  // namespace sss
