// The renderer models on the sphere and under the distant light (renderer/renderer_models.h):
// the geometry and the integrals over the entry points, checked against closed forms and
// against the lit module's own, independent quadrature of zonal kernels.
#include <catch2/catch.hpp>

#include <cmath>

#include "geometry.h"
#include "lighting/distant_light.h"
#include "parameter_error.h"
#include "renderer/directional_dipole.h"
#include "renderer/normalized_diffusion.h"
#include "renderer/photon_beam_diffusion.h"
#include "renderer/renderer_models.h"

using namespace sss;

namespace {

const Medium kPaper{1.0, 0.01, 1.3};
const Medium kSkinBlue{1.01, 0.48, 1.3};  // Skin1's blue channel, [JMLH01] table 2

double column(const std::vector<NamedColumn>& cols, RendererColumn c, std::size_t i) {
  for (const NamedColumn& n : cols)
    if (n.column == c) return n.values[i];
  FAIL("column missing");
  return NAN;
}

}  // namespace

TEST_CASE("renderer columns are named after their models, variants after the model's name",
          "[renderer][models]") {
  CHECK(std::string(renderer_model_name(RendererModel::pbd)) == "pbd");
  CHECK(std::string(renderer_model_name(RendererModel::directional_dipole)) ==
        "directional-dipole");
  for (RendererModel m : all_renderer_models()) {
    CHECK(renderer_model_from_name(renderer_model_name(m)) == m);
    for (RendererColumn c : renderer_columns(m)) {
      CHECK(model_of(c) == m);
      CHECK(std::string(renderer_column_name(c)).rfind(renderer_model_name(m), 0) == 0);
    }
  }
  CHECK_FALSE(renderer_model_from_name("Burley").has_value());
  // Each model once, in the order asked.
  const auto cols = renderer_columns({RendererModel::burley, RendererModel::pbd, RendererModel::burley});
  REQUIRE(cols.size() == 5);
  CHECK(cols[0] == RendererColumn::burley);
  CHECK(cols[3] == RendererColumn::pbd);
}

TEST_CASE("on the flat surface the lit integral of normalized diffusion is h(cos γ) A",
          "[renderer][models][lit]") {
  // ∫ R dA = A in closed form ([CB15] eq. 3's normalisation), whatever the fit: the flat
  // surface's B/E0 is the entering power density times A. 1e-6 is the integral's tolerance.
  const RendererMedium m = renderer_medium(kPaper);
  const std::vector<double> angles = {0, 30, 60, 89, 90, 120};
  const auto cols = renderer_lit_columns(kPaper, INFINITY, angles, renderer_columns(RendererModel::burley));
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const double h = entering_power_density(kPaper.eta, std::cos(angles[i] * M_PI / 180));
    for (const NamedColumn& c : cols) {
      INFO(c.name << " at " << angles[i]);
      if (angles[i] >= 90) {
        CHECK(c.values[i] == 0);
      } else {
        CHECK(c.values[i] == Approx(h * m.burley_albedo).epsilon(1e-6));
      }
    }
  }
}

TEST_CASE("at normal incidence on the flat surface photon beam diffusion's oblique form "
          "integrates to pbrt's rho_eff",
          "[renderer][models][lit][pbd]") {
  // The plane integral of the oblique form (polar about the exit) with pbrt's depth rule
  // against the total of the normal form (pbd_total_reflectance, a radial integral): two
  // quadratures of one quantity; 1e-5 covers both tolerances with room.
  LitColumnOptions pbrt;
  pbrt.pbd_depth = PbdDepthRule::pbrt;
  for (const Medium& medium : {kPaper, kSkinBlue}) {
    const auto cols = renderer_lit_columns(medium, INFINITY, {0}, {RendererColumn::pbd}, pbrt);
    CHECK(cols[0].values[0] == Approx(entering_power_density(medium.eta, 1) *
                                      pbd_total_reflectance(medium))
                                   .epsilon(1e-5));
  }
}

TEST_CASE("with the converged depth rule the flat surface's lit pbd is mpmath's exact total",
          "[renderer][models][lit][pbd]") {
  // The default depth rule is the integral itself: at normal incidence the plane integral
  // is h(1) × (ρ_ms + ρ_ss) of the exact depth integral, which tests/data/pbd_reference.csv
  // holds from mpmath (case "paper", rho_ms_exact and rho_ss_exact, ~1e-20). The lit
  // integral runs at its default 1e-6; 2e-6 is that plus the depth rule's ~1e-7.
  const double exact = 6.1308893563330655655e-1 + 7.4970488123457796041e-2;
  const auto cols = renderer_lit_columns(kPaper, INFINITY, {0}, {RendererColumn::pbd});
  CHECK(cols[0].values[0] ==
        Approx(entering_power_density(kPaper.eta, 1) * exact).epsilon(2e-6));
  // pbrt's rule misses the same total by its midpoint error, 1.3e-4 here (the file's
  // rho_ms100 + rho_ss100 against the exact totals): the two variants differ by about that.
  LitColumnOptions pbrt;
  pbrt.pbd_depth = PbdDepthRule::pbrt;
  const double with_pbrt = renderer_lit_columns(kPaper, INFINITY, {0}, {RendererColumn::pbd}, pbrt)[0].values[0];
  const double gap = std::fabs(with_pbrt / cols[0].values[0] - 1);
  CHECK(gap > 1e-5);
  CHECK(gap < 1e-3);
}

TEST_CASE("on a sphere the oblique columns converge: the default tolerance against a far "
          "tighter one", "[renderer][models][lit]") {
  // Both the angle between entry and exit (adaptive Kronrod) and each ring's azimuth (the
  // trapezoidal rule doubled, or Kronrod on a clipped arc) are integrated to the
  // tolerance: at 1e-5 (the window's) the values must be within 1e-5 of those at 1e-9
  // where B ≥ 1e-3 of its peak, and within 1e-8 of the peak elsewhere (measured: ≤ 7.7e-7
  // relative for every column, Skin1 red and blue, R0 = 5, 10, 100 mm). Both share the
  // depth rule, which the pbd tests check against mpmath on its own.
  const std::vector<double> angles = {0, 40, 80, 90, 100, 130};
  const std::vector<RendererColumn> columns = {RendererColumn::pbd, RendererColumn::directional_dipole};
  for (const Medium& medium : {Medium{0.74, 0.032, 1.3}, kSkinBlue})
    for (double radius : {5.0, 30.0}) {
      LitColumnOptions window, tight;
      window.tolerance = 1e-5;
      tight.tolerance = 1e-9;
      const auto a = renderer_lit_columns(medium, radius, angles, columns, window);
      const auto b = renderer_lit_columns(medium, radius, angles, columns, tight);
      for (std::size_t k = 0; k < columns.size(); ++k) {
        double peak = 0;
        for (double v : b[k].values) peak = std::max(peak, v);
        for (std::size_t i = 0; i < angles.size(); ++i) {
          INFO(a[k].name << " sigma_a " << medium.sigma_a_per_mm << " R0 " << radius << " at "
                         << angles[i] << ": " << a[k].values[i] << " vs " << b[k].values[i]);
          if (b[k].values[i] >= 1e-3 * peak)
            CHECK(a[k].values[i] == Approx(b[k].values[i]).epsilon(1e-5));
          else
            CHECK(std::fabs(a[k].values[i] - b[k].values[i]) <= 1e-8 * peak);
        }
      }
    }
}

TEST_CASE("on a sphere the lit integral of a zonal model agrees with the lit module's "
          "quadrature",
          "[renderer][models][lit]") {
  // lit_kernel_integral integrates a kernel of the angle θ between entry and exit against
  // the azimuth-integrated entering power H(γ, θ) (its own breaks and azimuth rule); the
  // renderer integral works in (θ, φ) with Gauss–Legendre in φ. Both target 1e-6 or
  // better: 1e-5 relative where B is at least 1e-3 of its peak.
  const double radius = 10;
  const RendererMedium m = renderer_medium(kPaper);
  const std::vector<double> angles = {0, 45, 80, 90, 100, 120};
  const auto cols = renderer_lit_columns(kPaper, radius, angles, {RendererColumn::burley});
  const double ell = burley_length_mm(kPaper, BurleyFit::searchlight_mfp);
  const double peak = entering_power_density(kPaper.eta, 1) * m.burley_albedo;
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const KernelIntegral k = lit_kernel_integral(
        [&](double theta) {
          return burley_profile(m.burley_albedo, ell, BurleyFit::searchlight_mfp,
                                2 * radius * std::sin(theta / 2));
        },
        kPaper.eta, angles[i], derive(kPaper).z0_mm / radius, 1e-9);
    const double reference = radius * radius * k.value;
    INFO("γ = " << angles[i] << ": " << cols[0].values[i] << " vs " << reference);
    if (reference > 1e-3 * peak)
      CHECK(cols[0].values[i] == Approx(reference).epsilon(1e-5));
    else
      CHECK(std::fabs(cols[0].values[i] - reference) < 1e-8 * peak);
  }
}

TEST_CASE("a large sphere is locally flat for every renderer column", "[renderer][models]") {
  // At R0 = 10⁴ mm the chord differs from s by s³/(24 R0²), below 1e-9 relative at s ≤ 5 mm
  // (1e-6 leaves room for the profiles' slopes); the exit normal tilts by s/R0, which the
  // directional dipole sees to first order (μ0 = −n_o·ω12 and the modified tangent plane):
  // s/R0 for it, a first-order effect with a coefficient below one.
  const std::vector<double> s = {0.5, 1, 2, 5};
  const auto columns = renderer_columns(all_renderer_models());
  const auto sphere = renderer_pencil_columns(kPaper, 1e4, s, columns);
  const auto plane = renderer_pencil_columns(kPaper, INFINITY, s, columns);
  for (std::size_t k = 0; k < columns.size(); ++k)
    for (std::size_t i = 0; i < s.size(); ++i) {
      INFO(sphere[k].name << " at " << s[i]);
      const double tol = columns[k] == RendererColumn::directional_dipole ? s[i] / 1e4 : 1e-6;
      CHECK(sphere[k].values[i] == Approx(plane[k].values[i]).epsilon(tol));
      CHECK(std::isfinite(sphere[k].values[i]));
    }
  // Under the distant light, facing it: the flat surface's value, to the sphere's
  // first-order correction ~ z0/R0 = 1e-4 (1e-3 with room).
  const auto lit_sphere = renderer_lit_columns(kPaper, 1e4, {0}, columns);
  const auto lit_plane = renderer_lit_columns(kPaper, INFINITY, {0}, columns);
  for (std::size_t k = 0; k < columns.size(); ++k) {
    INFO(lit_sphere[k].name);
    CHECK(lit_sphere[k].values[0] == Approx(lit_plane[k].values[0]).epsilon(1e-3));
  }
}

TEST_CASE("the pencil columns are each model's exitance per unit power entering over alpha', "
          "at the chord",
          "[renderer][models]") {
  // The conversion of renderer_models.h: α' × column = the model file's value, the chord
  // 2 R0 sin(s/2R0) for the planar ones; the directional dipole with the sphere's normals.
  const double radius = 5, s = 3;
  const MediumQuantities q = derive(kPaper);
  const double chord = chord_mm(surface_point(s, radius), radius);
  const RendererMedium m = renderer_medium(kPaper);
  const auto cols = renderer_pencil_columns(kPaper, radius, {s}, renderer_columns(all_renderer_models()));
  CHECK(q.albedo * column(cols, RendererColumn::pbd_multiple, 0) ==
        Approx(pbd_multiple_scattering(kPaper, chord)).epsilon(1e-15));
  CHECK(q.albedo * column(cols, RendererColumn::burley_dmfp, 0) ==
        Approx(burley_profile(m.burley_albedo, burley_length_mm(kPaper, BurleyFit::searchlight_dmfp),
                              BurleyFit::searchlight_dmfp, chord))
            .epsilon(1e-15));
  const double t = s / radius;
  const Vec3 x_o{radius * std::sin(t), 0, radius * std::cos(t)};
  CHECK(q.albedo * column(cols, RendererColumn::directional_dipole, 0) ==
        Approx(directional_dipole(kPaper, {0, 0, radius}, {0, 0, 1}, {0, 0, -1}, x_o,
                                  (1 / radius) * x_o))
            .epsilon(1e-9));
}

TEST_CASE("renderer columns refuse what the sphere refuses", "[renderer][models][errors]") {
  const auto cols = renderer_columns(all_renderer_models());
  CHECK_THROWS_AS(renderer_pencil_columns(kPaper, 10, {-1}, cols), ParameterError);
  CHECK_THROWS_AS(renderer_pencil_columns(kPaper, 10, {40}, cols), ParameterError);
  CHECK_THROWS_AS(renderer_pencil_columns(kPaper, 0.5, {0.1}, cols), ParameterError);
  CHECK_THROWS_AS(renderer_lit_columns(kPaper, 10, {181}, cols), ParameterError);
  CHECK_THROWS_AS(renderer_lit_columns({1, -1, 1.3}, 10, {0}, cols), ParameterError);
}

TEST_CASE("pencil columns compute pbrt's rho_eff only for normalized diffusion, which needs it",
          "[renderer][models]") {
  using C = RendererColumn;
  CHECK(!uses_burley_albedo({C::pbd, C::pbd_multiple, C::directional_dipole}));
  CHECK(uses_burley_albedo({C::pbd, C::burley_dmfp}));
  CHECK(std::isnan(renderer_medium(kPaper, false).burley_albedo));
  // The other models do not read A: their columns are the same bits without it.
  const RendererMedium with = renderer_medium(kPaper), without = renderer_medium(kPaper, false);
  for (C c : {C::pbd, C::pbd_multiple, C::directional_dipole})
    for (double s : {0.0, 0.5, 3.0, 12.0}) {
      INFO(renderer_column_name(c) << " at s = " << s);
      CHECK(renderer_pencil(with, c, 10.0, s) == renderer_pencil(without, c, 10.0, s));
    }
  const auto columns = renderer_pencil_columns(kPaper, 10.0, {0.5, 3.0}, {C::pbd, C::burley});
  REQUIRE(columns.size() == 2);
  CHECK(columns[1].values[0] == renderer_pencil(with, C::burley, 10.0, 0.5));
}
