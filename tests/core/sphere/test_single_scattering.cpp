// The single-scattering term of the sphere model (core/sphere/single_scattering.h, issue
// #21) against the independent mpmath reference tests/data/single_scattering_reference.csv
// (tests/data/make_single_scattering_reference.py), its half-space limit (pbrt-v4's
// BeamDiffusionSS integrand, core/renderer), and energy: the surface integral of the
// pencil profile against the mpmath total computed from the scattering points' side.
#include <catch2/catch.hpp>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "csv_rows.h"
#include "lighting/entering_moments.h"
#include "medium.h"
#include "numerics/quadrature.h"
#include "parameter_error.h"
#include "renderer/photon_beam_diffusion.h"
#include "sphere/single_scattering.h"

using namespace sss;
using namespace sss::test;

namespace {

struct Row {
  std::string name, quantity;
  Medium medium;
  double radius_mm = 0, distance_mm = 0;
  double value = 0, est_rel_err = 0;
};

std::vector<Row> load() {
  std::vector<Row> rows;
  for (const auto& f : csv_rows(std::string(SSS_TEST_DATA_DIR) + "/single_scattering_reference.csv",
                                "case,sigma_s,sigma_a,eta,g,radius_mm,quantity,distance_mm,value", 10)) {
    Row r;
    r.name = f[0];
    auto num = [&](int i) { return std::strtod(f[i].c_str(), nullptr); };
    r.medium = {num(1), num(2), num(3), num(4)};
    r.radius_mm = num(5);  // "inf" reads as +inf
    r.quantity = f[6];
    r.distance_mm = num(7);
    r.value = num(8);
    r.est_rel_err = num(9);
    rows.push_back(r);
  }
  return rows;
}

// ∫ E(s) dA over the sphere: 2π R0 ∫₀^{πR0} E(s) sin(s/R0) ds. E ~ 1/s at the entry and
// ~1/(πR0 − s) at the far pole, where the area element vanishes as fast: the integrand is
// finite at both ends; panels graded geometrically towards them.
double surface_total(const Medium& m, double radius_mm) {
  const double end = M_PI * radius_mm;
  std::vector<double> edges = {0.0};
  for (double k = 1e-6; k < 0.5; k *= 4) edges.push_back(k * end);
  edges.push_back(0.5 * end);
  for (double k = 0.25; k > 1e-6; k /= 4) edges.push_back((1 - k) * end);
  edges.push_back(end);
  const AdaptiveValue v = adaptive_kronrod(
      [&](double s) {
        if (s <= 0 || s >= end) return 0.0;
        return 2 * M_PI * radius_mm * std::sin(s / radius_mm) *
               pencil_single_scattering(m, radius_mm, s, 1e-11).value;
      },
      edges, 1e-10);
  REQUIRE(v.converged);
  return v.value;
}

}  // namespace

TEST_CASE("single scattering on the sphere matches the independent mpmath reference",
          "[single-scattering][models]") {
  const auto rows = load();
  REQUIRE(rows.size() >= 30);
  int pencil = 0;
  for (const Row& r : rows) {
    if (r.quantity != "pencil") continue;
    ++pencil;
    INFO(r.name << " s = " << r.distance_mm << " mm, reference " << r.value);
    // The reference resolves itself to 1e-17 or better on every row kept (its script
    // prints the estimate); the rows are meant to be values that matter.
    REQUIRE(r.est_rel_err < 1e-12);
    const SingleScatteringValue v = pencil_single_scattering(r.medium, r.radius_mm, r.distance_mm);
    // The C++ target is 1e-10 relative (its default); 1e-9 leaves a decade for the
    // Kronrod estimate's own uncertainty, and a wrong factor, angle or phase cannot hide.
    CHECK(std::fabs(v.value / r.value - 1) < 1e-9);
    // The estimate is honest: the true error is within it (plus a few roundings).
    CHECK(std::fabs(v.value - r.value) <= v.error + 64 * DBL_EPSILON * r.value);
  }
  CHECK(pencil >= 30);
}

TEST_CASE("single scattering: the half-space limit is pbrt-v4's BeamDiffusionSS integral",
          "[single-scattering][models]") {
  // g = 0 (pbrt's SS is isotropic in this program): both are the same integral; pbd's
  // reference depth rule is adaptive to ~1e-13, this one to 1e-10 by default, asked 1e-12.
  for (const Medium& m : {Medium{1, 0.01, 1.3}, Medium{2.74, 0.21, 1.5}, Medium{0.5, 0.5, 1.0}}) {
    const PbdConstants c = pbd_constants(m);
    for (double r : {0.05, 0.3, 1.0, 4.0}) {
      INFO("sigma_s' " << m.sigma_s_per_mm << " eta " << m.eta << " r " << r);
      const double pbd =
          pbd_oblique_parts(c, Vec3{0, 0, -1}, Vec3{r, 0, 0}, PbdDepthRule::reference, false, true)
              .single;
      const double ours = pencil_single_scattering(m, INFINITY, r, 1e-12).value;
      CHECK(std::fabs(ours / pbd - 1) < 1e-10);
    }
  }
}

TEST_CASE("single scattering conserves energy: the profile's surface integral is the mpmath "
          "escape total",
          "[single-scattering][models]") {
  int totals = 0;
  for (const Row& r : load()) {
    if (r.quantity != "total") continue;
    ++totals;
    INFO(r.name << ", reference " << r.value << " (relative " << r.est_rel_err << ")");
    REQUIRE(r.est_rel_err < 1e-12);
    // Nested adaptive integrals, inner 1e-11 and outer 1e-10: 1e-8 is two decades above.
    CHECK(std::fabs(surface_total(r.medium, r.radius_mm) / r.value - 1) < 1e-8);
  }
  // At σa = 0 among them (albedo_one_*): the once-scattered light that escapes.
  CHECK(totals >= 3);
}

TEST_CASE("single scattering: the phase function and the exit's transmittance",
          "[single-scattering]") {
  CHECK(henyey_greenstein(0, 0.3) == Approx(1 / (4 * M_PI)).epsilon(1e-15));
  for (double g : {0.0, 0.5, 0.9, 0.99}) {
    // ∫ p dω = 1: 2π ∫ p dμ on panels graded towards the forward peak.
    const AdaptiveValue v =
        adaptive_kronrod([&](double mu) { return 2 * M_PI * henyey_greenstein(g, mu); },
                         {-1, 0, 0.9, 0.99, 0.999, 1}, 1e-13);
    CHECK(v.value == Approx(1).epsilon(1e-12));
  }
  for (double eta : {1.0, 1.3, 2.0}) {
    CHECK(exit_transmittance(eta, 1.0) == Approx(normal_transmittance(eta)).epsilon(1e-15));
    const double mu_c = eta > 1 ? std::sqrt(1 - 1 / (eta * eta)) : 0;
    CHECK(exit_transmittance(eta, mu_c * (1 - 1e-12)) == 0);
    CHECK(exit_transmittance(eta, -0.5) == 0);
  }
}

TEST_CASE("single scattering refuses the distances and media where it is undefined",
          "[single-scattering][errors]") {
  auto name_of = [](auto&& f) {
    try {
      f();
    } catch (const ParameterError& e) {
      return e.parameter();
    }
    return std::string("none");
  };
  const Medium paper{1, 0.01, 1.3};
  CHECK(name_of([&] { pencil_single_scattering(paper, 10, 0); }) == "distance");
  CHECK(name_of([&] { pencil_single_scattering(paper, 10, M_PI * 10); }) == "distance");
  CHECK(name_of([&] { pencil_single_scattering(Medium{1, 0.01, 1.3, 1.0}, 10, 1); }) == "g");
  CHECK(name_of([&] { pencil_single_scattering(Medium{1, 0.01, 1.3, -0.1}, 10, 1); }) == "g");
}
