// tests/data/halfspace_reference.csv (tests/data/make_halfspace_reference.py, mpmath): the
// total diffuse reflectance of a semi-infinite isotropically scattering medium under a
// normally incident beam, per unit incident power, the specular part excluded.
#pragma once

#include <vector>

namespace sss::test {

struct HalfSpaceReflectance {
  double albedo, eta, total_diffuse_reflectance, uncertainty;
};

// Every row; std::runtime_error when the file is missing or malformed.
std::vector<HalfSpaceReflectance> halfspace_reference();

}  // namespace sss::test
