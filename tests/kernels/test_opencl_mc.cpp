// The Monte Carlo kernel against the CPU reference: the same walk on the same random
// numbers, so the same seed gives the same photons, up to the device's rounding.
#include <catch2/catch.hpp>

#include <cmath>

#include "opencl_mc.h"

using namespace sss;

namespace {

void check_same_photons(OpenClMonteCarlo& device, const McOptions& o) {
  const McResult cpu = mc_estimate(o, mc_run_cpu(o));
  const McResult gpu = mc_estimate(o, device.run(o));
  INFO("CPU " << cpu.reflected.value << ", OpenCL " << gpu.reflected.value);
  // Within statistical error (4 standard errors of the difference of two estimates) ...
  CHECK(std::fabs(cpu.reflected.value - gpu.reflected.value) <=
        4 * std::hypot(cpu.reflected.standard_error, gpu.reflected.standard_error));
  for (std::size_t i = 0; i < cpu.exitance.size(); ++i)
    CHECK(std::fabs(cpu.exitance[i].value - gpu.exitance[i].value) <=
          4 * std::hypot(cpu.exitance[i].standard_error, gpu.exitance[i].standard_error));
  // ... and in fact photon for photon: a rounding difference can move a rare photon
  // across a branch, so not bit for bit, but far inside the statistical error.
  CHECK(std::fabs(cpu.reflected.value - gpu.reflected.value) <= 0.01 * cpu.reflected.standard_error);
  for (std::size_t i = 0; i < cpu.exitance.size(); ++i)
    CHECK(std::fabs(cpu.exitance[i].value - gpu.exitance[i].value) <= 0.01 * cpu.exitance[i].standard_error);
  // The entry's Fresnel draw compares a uniform with a reflectance: only a draw within
  // rounding of it could differ, so the specular photons are the same ones.
  CHECK(gpu.specular.value == Approx(cpu.specular.value).epsilon(1e-12));
}

}  // namespace

TEST_CASE("OpenCL Monte Carlo agrees with the CPU for the same seed", "[opencl][mc]") {
  std::string why;
  auto device = OpenClMonteCarlo::create(-1, &why);
  INFO(why);
  REQUIRE(device);
  for (const double radius : {5.0, double(INFINITY)}) {
    McOptions o;
    o.radius_mm = radius;
    o.eta = 1.4;
    o.g = radius == 5.0 ? 0.0 : 0.8;  // isotropic, and Henyey–Greenstein
    o.photons = 30000;
    o.ring_edges_mm = {0, 0.5, 1, 2, 4, 8};
    INFO("pencil, radius " << radius);
    check_same_photons(*device, o);
  }
}

TEST_CASE("OpenCL Monte Carlo under a distant light agrees with the CPU for the same seed",
          "[opencl][mc][directional]") {
  std::string why;
  auto device = OpenClMonteCarlo::create(-1, &why);
  INFO(why);
  REQUIRE(device);
  for (const double g : {0.0, 0.8}) {  // isotropic, and Henyey–Greenstein
    McOptions o;
    o.light = McLight::directional;
    o.radius_mm = 5;
    o.eta = 1.4;
    o.g = g;
    o.photons = 30000;
    o.ring_angles_deg = {0, 30, 60, 90, 120, 150, 180};
    o.ring_width_deg = 40;  // overlapping rings
    INFO("directional, g " << g);
    check_same_photons(*device, o);
  }
}
