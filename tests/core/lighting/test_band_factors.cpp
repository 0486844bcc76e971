// lut --sh's band factors (issue #22): Lambert's closed form against the projection of the
// clamped cosine, wrap shading's first bands by hand, and the flat limit of the factors.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "lighting/band_factors.h"
#include "lighting/environment_response.h"
#include "materials.h"

using namespace sss;

TEST_CASE("Lambert's bands in closed form are the clamped cosine's projection", "[sh-lut]") {
  const ZonalColumnsFn clamped = [](const std::vector<double>& angles) {
    ZonalColumns z;
    z.names = {"lambert"};
    z.values.resize(1);
    for (double a : angles) z.values[0].push_back(std::max(0.0, std::cos(a * M_PI / 180)));
    z.errors = {std::vector<double>(angles.size(), 0.0)};
    return z;
  };
  const ZonalCoefficients z = zonal_coefficients(clamped, 20);
  for (int l = 0; l <= 20; ++l) {
    INFO("l = " << l);
    // Gauss on the panels is exact for the piecewise polynomial t P_l(t) (degree 21 < 95).
    CHECK(lambert_band(l) == Approx(z.beta[0][l]).margin(1e-13));
  }
  CHECK(lambert_band(4) == Approx(-M_PI / 24));
}

TEST_CASE("Band factors: wrap shading's bands and the flat limit", "[sh-lut]") {
  const Material* skin = find_material("Skin1");
  const std::vector<Medium> rgb = {skin->channel(0), skin->channel(1), skin->channel(2)};
  BandFactorSpec spec;
  spec.order = 6;
  spec.height = 2;
  spec.min_radius_mm = 5000;  // rows near 6700 and 5700 mm: nearly flat
  spec.max_radius_mm = 10000;
  const BandFactors t = band_factors(rgb, spec);
  // ∫ max(0, t + ½) P_l(t) dt/(3/2)² by hand: β_0 = π (energy conserving), β_1 = π/2.
  CHECK(t.wrap_beta[0] == Approx(M_PI).epsilon(1e-13));
  CHECK(t.wrap_beta[1] == Approx(M_PI / 2).epsilon(1e-13));
  for (std::size_t row = 0; row < 2; ++row)
    for (int l = 0; l <= 6; ++l)
      for (std::size_t c = 0; c < 3; ++c) {
        INFO("row " << row << " l " << l << " channel " << c);
        if (t.ill_conditioned[l * 3 + c]) continue;
        // The exact sphere tends to the flat surface like (z0 + 2 zb)/R0 ~ 1e-3 here; the
        // bands l ≤ 6 vary on the scale R0/l, slower still.
        CHECK(t.at(row, l, c) == Approx(1).epsilon(5e-3));
      }
  spec.model = LutModel::penner;
  CHECK_THROWS_WITH(band_factors(rgb, spec), Catch::Contains("penner is not zonal"));
}
