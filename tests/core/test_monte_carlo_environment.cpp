// Photon transport under an environment (issue #22): at sigma_a = 0 uniform radiance comes
// out as pi Tbar (mpmath) at every patch; a sun at +z puts each row of patches on the
// directional walk's ring, photon for photon.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "lighting/environment.h"
#include "monte_carlo.h"
#include "monte_carlo_environment.h"

using namespace sss;

namespace {

double uniform_reference(const std::string& eta) {
  std::ifstream in(std::string(SSS_TEST_DATA_DIR) + "/environment_reference.csv");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("uniform," + eta + ",", 0) == 0) return std::stod(line.substr(line.rfind(',') + 1));
  return NAN;
}

McOptions walk(double sigma_a, std::uint64_t photons) {
  McOptions o;
  o.sigma_s_per_mm = 1;
  o.sigma_a_per_mm = sigma_a;
  o.eta = 1.3;
  o.radius_mm = 6;
  o.photons = photons;
  return o;
}

}  // namespace

TEST_CASE("Environment MC: uniform radiance at sigma_a = 0 leaves as pi Tbar everywhere",
          "[mc][environment]") {
  McEnvironmentOptions o;
  o.walk = walk(0, 200000);
  o.environment = parse_environment_spec("uniform");
  o.width = 4;
  o.height = 3;
  const McEnvironmentResult r = mc_environment_cpu(o);
  const double expected = uniform_reference("1.3");
  REQUIRE(std::isfinite(expected));
  REQUIRE(r.exitance.size() == 12);
  for (const McEstimate& e : r.exitance) {
    INFO(e.value << " +- " << e.standard_error);
    CHECK(e.standard_error < 0.02 * expected);  // the run resolves the comparison
    CHECK(std::fabs(e.value - expected) < 4 * e.standard_error);  // 4 sigma of the batches
  }
  // Nothing is absorbed: all the power entering leaves, the specular part does not.
  CHECK(r.reflected.value == Approx(expected / M_PI).margin(4 * r.reflected.standard_error));
}

TEST_CASE("Environment MC: a sun at +z puts each row of patches on the walk's ring",
          "[mc][environment]") {
  McEnvironmentOptions o;
  o.walk = walk(0.02, 50000);
  o.environment = parse_environment_spec("sun:0,0");
  o.width = 6;
  o.height = 9;
  const McEnvironmentResult env = mc_environment_cpu(o);
  McOptions d = o.walk;
  d.light = McLight::directional;
  for (std::size_t j = 0; j < o.height; ++j) d.ring_angles_deg.push_back((j + 0.5) * 20);
  d.ring_width_deg = 20;
  const McResult rings = mc_estimate(d, mc_run_cpu(d));
  for (std::size_t j = 0; j < o.height; ++j) {
    // Patches of one row have equal areas: the row's mean is the ring's exitance.
    double row = 0;
    for (std::size_t i = 0; i < o.width; ++i) row += env.exitance[j * o.width + i].value / 6;
    INFO("row " << j);
    CHECK(row == Approx(rings.exitance[j].value).epsilon(1e-12));  // the same photons
  }
}
