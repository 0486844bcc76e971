// PNG files through stb (Debian's libstb), for renders, screenshots and golden images.
#pragma once

#include <string>
#include <vector>

namespace sss {

// RGBA8, top row first. False when the file cannot be written.
bool write_png(const std::string& path, int width, int height,
               const std::vector<unsigned char>& rgba);

// RGBA8, top row first; empty with width = height = 0 when unreadable.
std::vector<unsigned char> read_png(const std::string& path, int& width, int& height);

}  // namespace sss
