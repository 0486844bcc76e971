// The Monte Carlo kernel against the CPU reference: the same walk on the same random
// numbers, so the same seed gives the same photons, up to the device's rounding.
#include <catch2/catch.hpp>

#include <cmath>

#include "monte_carlo_ellipsoid.h"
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

TEST_CASE("OpenCL ellipsoid walk: the same photons as the CPU's", "[opencl][mc][ellipsoid]") {
  std::string why;
  auto device = OpenClMonteCarlo::create(-1, &why);
  INFO(why);
  REQUIRE(device);
  for (const McLight light : {McLight::pencil, McLight::directional}) {
    McEllipsoidOptions o;
    o.walk.photons = 20000;
    o.walk.light = light;
    o.shape = {20, 10, 7};
    if (light == McLight::pencil) {
      for (int i = 0; i <= 6; ++i) o.walk.ring_edges_mm.push_back(1.5 * i);
    } else {
      o.walk.ring_angles_deg = {10, 50, 90, 120};
      o.walk.ring_width_deg = 10;
      o.sector_deg = {0, 90};
    }
    EllipsoidTally tally(o);
    const sss_mc_setup setup = tally.setup();
    std::size_t moved = 0;
    device->trace(setup, 0, o.walk.photons, [&](const sss_mc_photon& p, std::uint64_t id) {
      tally.add(p, id);
      const sss_mc_photon c = sss_mc_trace(&setup, id);
      moved += std::fabs(c.exit_weight - p.exit_weight) > 1e-12 || std::fabs(c.exit_x - p.exit_x) > 1e-9 ||
               std::fabs(c.exit_y - p.exit_y) > 1e-9 || std::fabs(c.exit_z - p.exit_z) > 1e-9;
    });
    INFO((light == McLight::pencil ? "pencil" : "distant light") << ": " << moved << " photons differ");
    // A rounding difference can move a rare photon across a branch (as for the sphere).
    CHECK(moved <= o.walk.photons / 1000);
    const McEllipsoidResult gpu = tally.result(), cpu = mc_ellipsoid_cpu(o);
    for (std::size_t k = 0; k < cpu.exitance.size(); ++k)
      for (std::size_t r = 0; r < cpu.exitance[k].size(); ++r)
        CHECK(std::fabs(cpu.exitance[k][r].value - gpu.exitance[k][r].value) <=
              0.05 * cpu.exitance[k][r].standard_error);
  }
}
