// Measured materials of [JMLH01] (Jensen et al. 2001, Fig. 5), σs' and σa in mm^-1.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "medium.h"

namespace sss {

struct Material {
  const char* name;
  std::array<double, 3> sigma_s_per_mm;  // R, G, B
  std::array<double, 3> sigma_a_per_mm;
  double eta;

  Medium channel(int rgb_index) const {
    return {sigma_s_per_mm[rgb_index], sigma_a_per_mm[rgb_index], eta};
  }
};

const std::vector<Material>& jensen_materials();

// Case-insensitive lookup; nullptr if absent.
const Material* find_material(const std::string& name);

// "Apple, Chicken1, ..." for messages and --help.
std::string material_names();

}  // namespace sss
