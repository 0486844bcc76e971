#include "environment_file.h"

#include <cstdlib>
#include <fstream>

#include <stb_image.h>
#include <tinyexr.h>

namespace sss {
namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

LatLongImage read_hdr(const std::string& path) {
  if (!stbi_is_hdr(path.c_str()))
    throw EnvironmentError("--env " + path + ": not a Radiance HDR file");
  int w = 0, h = 0, n = 0;
  float* data = stbi_loadf(path.c_str(), &w, &h, &n, 3);
  if (!data)
    throw EnvironmentError("--env " + path + ": cannot read it (" + stbi_failure_reason() + ")");
  LatLongImage image;
  image.width = static_cast<std::size_t>(w);
  image.height = static_cast<std::size_t>(h);
  image.rgb.assign(data, data + 3 * image.width * image.height);
  stbi_image_free(data);
  return image;
}

LatLongImage read_exr(const std::string& path) {
  float* rgba = nullptr;
  int w = 0, h = 0;
  const char* message = nullptr;
  if (LoadEXR(&rgba, &w, &h, path.c_str(), &message) != TINYEXR_SUCCESS) {
    const std::string why = message ? message : "unknown error";
    if (message) FreeEXRErrorMessage(message);
    throw EnvironmentError("--env " + path + ": cannot read it as OpenEXR (" + why + ")");
  }
  LatLongImage image;
  image.width = static_cast<std::size_t>(w);
  image.height = static_cast<std::size_t>(h);
  image.rgb.resize(3 * image.width * image.height);
  for (std::size_t p = 0; p < image.width * image.height; ++p)
    for (int c = 0; c < 3; ++c) image.rgb[3 * p + c] = rgba[4 * p + c];
  std::free(rgba);
  return image;
}

}  // namespace

Environment load_environment(const std::string& spec, int lmax) {
  if (is_builtin_environment(spec)) return parse_environment_spec(spec);
  const bool hdr = ends_with(spec, ".hdr"), exr = ends_with(spec, ".exr");
  if (!hdr && !exr)
    throw EnvironmentError("--env " + spec + ": not a built-in and not a .hdr or .exr file (" +
                           environment_spec_help() + ")");
  if (!std::ifstream(spec))
    throw EnvironmentError("--env " + spec + ": no such file, or it cannot be opened");
  const LatLongImage image = hdr ? read_hdr(spec) : read_exr(spec);
  if (image.width < 2 || image.height < 1)
    throw EnvironmentError("--env " + spec + ": the image is " + std::to_string(image.width) +
                           "x" + std::to_string(image.height) + "; at least 2x1 pixels");
  return image_environment(image, spec, lmax);
}

}  // namespace sss
