#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "materials.h"
#include "medium.h"
#include "parameter_error.h"

using namespace sss;

namespace {

// The message must name the parameter and say the valid range.
void require_refused(const Medium& m, const std::string& name, const std::string& value_text) {
  try {
    validate(m);
    FAIL("accepted " << to_string(m));
  } catch (const ParameterError& e) {
    CHECK(e.parameter() == name);
    const std::string what = e.what();
    CHECK_THAT(what, Catch::Contains(name));
    CHECK_THAT(what, Catch::Contains(value_text));
    CHECK_THAT(what, Catch::Contains("valid range"));
  }
}

}  // namespace

TEST_CASE("derived quantities follow PHYSICS.md §1", "[core][medium]") {
  const MediumQuantities q = derive({1.0, 0.01, 1.3});
  CHECK(q.sigma_t_per_mm == 1.01);
  CHECK(q.diffusion_mm * 3 * q.sigma_t_per_mm == Approx(1.0).epsilon(1e-15));
  CHECK(q.z0_mm * q.sigma_t_per_mm == Approx(1.0).epsilon(1e-15));
  CHECK(q.sigma_tr_per_mm == Approx(std::sqrt(q.sigma_t_per_mm * 0.01 * 3)).epsilon(1e-15));
  CHECK(q.zb_mm == Approx(2 * q.mismatch * q.diffusion_mm).epsilon(1e-15));
  CHECK(q.albedo == Approx(1.0 / 1.01).epsilon(1e-15));
  // Fdr(1) = −1.44 + 0.71 + 0.668 + 0.0636 = 0.0016: the fit's value for a matched boundary.
  CHECK(derive({1.0, 0.0, 1.0}).fresnel_diffuse == Approx(0.0016).epsilon(1e-12));
  CHECK(derive({1.0, 0.0, 1.0}).sigma_tr_per_mm == 0.0);
}

TEST_CASE("parameters outside the domain are refused by name, value and range",
          "[core][medium][errors]") {
  require_refused({0.001, 0.01, 1.3}, "sigma_s", "0.001");
  require_refused({101, 0.01, 1.3}, "sigma_s", "101");
  require_refused({1, -1e-9, 1.3}, "sigma_a", "-1e-09");
  require_refused({1, 10.5, 1.3}, "sigma_a", "10.5");
  require_refused({1, 0.01, 0.99}, "eta", "0.99");
  require_refused({1, 0.01, 2.01}, "eta", "2.01");
  require_refused({NAN, 0.01, 1.3}, "sigma_s", "not a number");
  require_refused({1, INFINITY, 1.3}, "sigma_a", "inf");
  // The ends of the domain are inside it.
  CHECK_NOTHROW(validate({0.01, 0.0, 1.0}));
  CHECK_NOTHROW(validate({100, 10, 2.0}));
}

TEST_CASE("radius must exceed 1.01 z0 and stay below 1e4 mm; inf is the half-space",
          "[core][medium][errors]") {
  const Medium m{0.99, 0.01, 1.3};  // σt' = 1, z0 = 1 mm
  CHECK_NOTHROW(validate_radius(m, 1.01));
  CHECK_NOTHROW(validate_radius(m, 1e4));
  CHECK_NOTHROW(validate_radius(m, INFINITY));
  CHECK_THROWS_WITH(validate_radius(m, 1.0),
                    Catch::Contains("radius = 1 mm") && Catch::Contains("[1.01, 10000 mm]"));
  CHECK_THROWS_AS(validate_radius(m, 1.0001e4), ParameterError);
  CHECK_THROWS_AS(validate_radius(m, NAN), ParameterError);
  CHECK_THROWS_AS(validate_radius(m, -INFINITY), ParameterError);
}

TEST_CASE("the [JMLH01] materials are found case-insensitively and are in the domain",
          "[core][materials]") {
  REQUIRE(jensen_materials().size() == 12);
  const Material* skin = find_material("sKiN1");
  REQUIRE(skin != nullptr);
  CHECK(std::string(skin->name) == "Skin1");
  CHECK(skin->channel(2).sigma_a_per_mm == 0.48);
  CHECK(find_material("skin3") == nullptr);
  for (const Material& m : jensen_materials())
    for (int c = 0; c < 3; ++c) CHECK_NOTHROW(validate(m.channel(c)));
}
