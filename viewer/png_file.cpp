#include "png_file.h"

#include <stb_image.h>
#include <stb_image_write.h>

namespace sss {

bool write_png(const std::string& path, int width, int height,
               const std::vector<unsigned char>& rgba) {
  return stbi_write_png(path.c_str(), width, height, 4, rgba.data(), width * 4) != 0;
}

std::vector<unsigned char> read_png(const std::string& path, int& width, int& height) {
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &width, &height, &channels, 4);
  if (!data) {
    width = height = 0;
    return {};
  }
  std::vector<unsigned char> out(data, data + static_cast<std::size_t>(width) * height * 4);
  stbi_image_free(data);
  return out;
}

}  // namespace sss
