#include "materials.h"

#include <cctype>

namespace sss {

const std::vector<Material>& jensen_materials() {
  static const std::vector<Material> table = {
      {"Apple", {2.29, 2.39, 1.97}, {0.0030, 0.0034, 0.046}, 1.3},
      {"Chicken1", {0.15, 0.21, 0.38}, {0.015, 0.077, 0.19}, 1.3},
      {"Chicken2", {0.19, 0.25, 0.32}, {0.018, 0.088, 0.20}, 1.3},
      {"Cream", {7.38, 5.47, 3.15}, {0.0002, 0.0028, 0.0163}, 1.3},
      {"Ketchup", {0.18, 0.07, 0.03}, {0.061, 0.97, 1.45}, 1.3},
      {"Marble", {2.19, 2.62, 3.00}, {0.0021, 0.0041, 0.0071}, 1.5},
      {"Potato", {0.68, 0.70, 0.55}, {0.0024, 0.0090, 0.12}, 1.3},
      {"Skimmilk", {0.70, 1.22, 1.90}, {0.0014, 0.0025, 0.0142}, 1.3},
      {"Skin1", {0.74, 0.88, 1.01}, {0.032, 0.17, 0.48}, 1.3},
      {"Skin2", {1.09, 1.59, 1.79}, {0.013, 0.070, 0.145}, 1.3},
      {"Spectralon", {11.6, 20.4, 14.9}, {0.0, 0.0, 0.0}, 1.3},
      {"Wholemilk", {2.55, 3.21, 3.77}, {0.0011, 0.0024, 0.014}, 1.3},
  };
  return table;
}

const Material* find_material(const std::string& name) {
  auto lower = [](std::string s) {
    for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return s;
  };
  const std::string wanted = lower(name);
  for (const Material& m : jensen_materials())
    if (lower(m.name) == wanted) return &m;
  return nullptr;
}

std::string material_names() {
  std::string out;
  for (const Material& m : jensen_materials()) {
    if (!out.empty()) out += ", ";
    out += m.name;
  }
  return out;
}

}  // namespace sss
