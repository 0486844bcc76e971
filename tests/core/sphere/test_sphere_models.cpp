// The exact sphere models beyond the paper's (issue #12): flux conservation at σa = 0,
// the half-space limits, the closed forms of the beam's Kummer sums, the beam's depth
// moments and tabulated free term, its resolution (issue #20), the refused inputs, and
// the lit sphere's energy and flat limit. The independent mpmath reference is in
// test_model_reference.cpp.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "geometry.h"
#include "lighting/distant_light.h"
#include "numerics/quadrature.h"
#include "parameter_error.h"
#include "sphere/model_series.h"
#include "sphere/sphere_model.h"
#include "sphere_profile.h"

using namespace sss;

namespace {

constexpr SphereModel kPointRobin{SourceModel::point, BoundaryModel::robin};
constexpr SphereModel kBeamExtrapolated{SourceModel::beam, BoundaryModel::extrapolated};
constexpr SphereModel kBeamRobin{SourceModel::beam, BoundaryModel::robin};

// ∫ J dA = 2π R0² ∫₀^π J(θ) sin θ dθ by Gauss–Legendre on panels graded geometrically
// towards both poles (where the beams' profiles diverge like 1/θ, an integrable
// singularity once multiplied by sin θ), from θ = 1e-9 on: the part left out is below
// 1e-9 of the total.
double surface_integral(const Medium& m, double radius, const SphereModel& model) {
  std::vector<double> edges{1e-9};
  for (double t = 2e-9; t < 0.5; t *= 2) edges.push_back(t);
  for (double t = 0.5; t < M_PI - 0.5; t += 0.25) edges.push_back(t);
  for (double t = 0.5; t > 1e-9; t /= 2) edges.push_back(M_PI - t);
  const QuadratureRule& gl = gauss_legendre(20);
  std::vector<double> s, w;
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    const double a = edges[i], b = edges[i + 1];
    for (std::size_t j = 0; j < gl.node.size(); ++j) {
      const double t = 0.5 * (a + b) + 0.5 * (b - a) * gl.node[j];
      s.push_back(t * radius);
      w.push_back(0.5 * (b - a) * gl.weight[j] * std::sin(t));
    }
  }
  ProfileOptions o;
  o.model = model;
  o.dipoles = false;
  const Profile p = sphere_profile(m, radius, s, o);
  double total = 0;
  for (std::size_t i = 0; i < s.size(); ++i) total += w[i] * p.exact[i];
  return 2 * M_PI * radius * radius * total;
}

}  // namespace

TEST_CASE("Every source and boundary conserves flux at sigma_a = 0", "[models]") {
  // At σa = 0 nothing is absorbed: a point source's exitance integrates to 1, a beam's to
  // the fraction of its sources inside, 1 − e^{−σt' 2R0}. The profiles' own errors are
  // below 1e-9; the graded quadrature's is far smaller; 1e-7 leaves room for both.
  constexpr double kFluxRelative = 1e-7;
  const Medium m{1.0, 0.0, 1.3};
  for (const SphereModel& model : all_sphere_models()) {
    for (double radius : {5.0, 20.0}) {
      const double expected =
          model.source == SourceModel::beam ? -std::expm1(-2 * radius * derive(m).sigma_t_per_mm) : 1.0;
      const double flux = surface_integral(m, radius, model);
      INFO(model_label(model) << " R0 = " << radius << " flux = " << flux);
      CHECK(std::fabs(flux / expected - 1) < kFluxRelative);
    }
  }
}

TEST_CASE("Every model tends to its half-space limit like 1/R0", "[models]") {
  // The exact/planar gap of the paper's model shrinks like 1/R0 (PHYSICS.md §4.3); the
  // other models share the curvature, so their gaps must too: ten times the radius, a
  // tenth of the gap, to within 30 % (the next order, 1/R0², and the gap's own
  // dependence on s/R0 at these radii).
  const Medium m{1.0, 0.01, 1.3};
  const std::vector<double> s{1.0, 2.0, 5.0};
  for (const SphereModel& model : all_sphere_models()) {
    ProfileOptions o;
    o.model = model;
    o.dipoles = false;
    const double small = model == kBeamRobin ? 50 : 100;
    const Profile flat = sphere_profile(m, INFINITY, s, o);
    const Profile near = sphere_profile(m, small, s, o);
    const Profile far = sphere_profile(m, 10 * small, s, o);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double gap_near = near.exact[i] / flat.exact[i] - 1;
      const double gap_far = far.exact[i] / flat.exact[i] - 1;
      INFO(model_label(model) << " s = " << s[i] << " gaps " << gap_near << ", " << gap_far);
      CHECK(std::fabs(gap_near) < 0.2);
      CHECK(gap_far / gap_near > 0.07);
      CHECK(gap_far / gap_near < 0.13);
    }
  }
}

TEST_CASE("The beam refuses the points where its profile diverges", "[models]") {
  ProfileOptions o;
  o.model = kBeamRobin;
  const Medium m{1.0, 0.01, 1.3};
  for (double s : {0.0, 10 * M_PI}) {
    try {
      sphere_profile(m, 10.0, {1.0, s}, o);
      FAIL("distance " << s << " accepted");
    } catch (const ParameterError& e) {
      CHECK(e.parameter() == "distance");
      CHECK(std::string(e.what()).find("beam") != std::string::npos);
    }
  }
  // The half-space: s = 0 only.
  CHECK_THROWS_AS(sphere_profile(m, INFINITY, {0.0}, o), ParameterError);
  CHECK_NOTHROW(sphere_profile(m, INFINITY, {1e-3}, o));
}

TEST_CASE("The Kummer sums of the robin beam match direct Legendre sums", "[models]") {
  // Σ_{m≥1} P_m(x)/(m(m+1)) and Σ P_m(x)/(m(m+1)(m+2)), and their alternating forms,
  // summed directly (Bonnet's recurrence for P_m, in long double) to M = 20000: the tails are below
  // Σ_{m>M} m^-2 ≈ 5e-5 (pair) and M^-2/2 ≈ 1.3e-9 (triple) with |P_m| ≤ 1, and with
  // Bernstein's √(2/(π m sin θ)) factor below 2/3 M^{-1.5} √(2/(π sin θ)) ≈ 4e-7 at the
  // angles used. The closed forms must agree to those bounds.
  constexpr int kTerms = 20000;
  for (double theta : {0.3, 1.0, 2.0, 2.9}) {
    const SurfacePoint p = surface_point(theta, 1.0);
    double pair = 0, pair_alt = 0, triple = 0, triple_alt = 0;
    const long double x = std::cos(static_cast<long double>(theta));
    long double p_prev = 1, p_cur = x;  // P_0, P_1
    for (int m = 1; m <= kTerms; ++m) {
      const double pm = static_cast<double>(p_cur);
      const long double p_next = ((2 * m + 1) * x * p_cur - m * p_prev) / (m + 1);
      p_prev = p_cur;
      p_cur = p_next;
      const double sign = (m & 1) ? -1.0 : 1.0, md = m;
      pair += pm / (md * (md + 1));
      pair_alt += sign * pm / (md * (md + 1));
      triple += pm / (md * (md + 1) * (md + 2));
      triple_alt += sign * pm / (md * (md + 1) * (md + 2));
    }
    const double bernstein = 2.0 / 3 * std::pow(kTerms, -1.5) * std::sqrt(2 / (M_PI * std::sin(theta)));
    INFO("theta = " << theta);
    CHECK(std::fabs(legendre_inverse_pair_sum(p, false) - pair) < bernstein);
    CHECK(std::fabs(legendre_inverse_pair_sum(p, true) - pair_alt) < bernstein);
    CHECK(std::fabs(legendre_inverse_triple_sum(p, false) - triple) < bernstein / kTerms);
    CHECK(std::fabs(legendre_inverse_triple_sum(p, true) - triple_alt) < bernstein / kTerms);
  }
}

TEST_CASE("The rising-factorial Kummer sums match direct Legendre sums", "[models]") {
  // Σ_{m≥1} P_m(x)/(m)_j, j = 2..5, and the alternating forms, summed directly (Bonnet's
  // recurrence in long double) to M = 4000: the tails are below Bernstein's
  // √(2/(π sin θ)) M^{½−j}/(j − ½) (≤ 2e-5 for j = 2, 5e-15 for j = 5), plus the direct
  // sum's rounding (M long double steps, ≤ 1e-16). j = 2, 3 must also agree with the
  // closed forms above to 1e-15 (a few roundings of logarithms of size ≤ 3).
  constexpr int kTerms = 4000;
  for (double theta : {0.01, 0.3, 1.0, 2.0, 2.9, 3.13}) {
    const SurfacePoint p = surface_point(theta, 1.0);
    long double direct[2][6] = {};
    const long double x = std::cos(static_cast<long double>(theta));
    long double p_prev = 1, p_cur = x;
    for (int m = 1; m <= kTerms; ++m) {
      long double rising = m;
      for (int j = 2; j <= 5; ++j) {
        rising *= m + j - 1;
        direct[0][j] += p_cur / rising;
        direct[1][j] += ((m & 1) ? -p_cur : p_cur) / rising;
      }
      const long double p_next = ((2 * m + 1) * x * p_cur - m * p_prev) / (m + 1);
      p_prev = p_cur;
      p_cur = p_next;
    }
    INFO("theta = " << theta);
    for (int far = 0; far < 2; ++far) {
      for (int j = 2; j <= 5; ++j) {
        INFO("j = " << j << (far ? " (alternating)" : ""));
        const double tail = std::sqrt(2 / (M_PI * std::sin(theta))) *
                            std::pow(kTerms, 0.5 - j) / (j - 0.5);
        CHECK(std::fabs(static_cast<double>(legendre_inverse_rising_sum(p, far, j) -
                                            direct[far][j])) < tail + 1e-16);
      }
      CHECK(std::fabs(static_cast<double>(legendre_inverse_rising_sum(p, far, 2)) -
                      legendre_inverse_pair_sum(p, far)) < 1e-15);
      CHECK(std::fabs(static_cast<double>(legendre_inverse_rising_sum(p, far, 3)) -
                      legendre_inverse_triple_sum(p, far)) < 1e-15);
    }
  }
}

TEST_CASE("The beam's depth moments match an independent mpmath quadrature", "[models]") {
  // tests/data/make_beam_moment_reference.py (mpmath's besseli, 30 digits): Marble red at
  // R0 = 10 mm, where the beam reaches the far pole. A moment sums ~10³ positive node
  // terms, each a product of m recurrence steps (relative error ≲ m ε ≈ 6e-13 at m = 2600
  // in the worst case, ~√m ε typically): 1e-13 is what the measured 1.2e-14 leaves room
  // for, and P_m(±1) by Bonnet's recurrence instead of ±1 exactly misses it (3e-12 at m =
  // 2600).
  const MediumQuantities q = derive(Medium{2.19, 0.0021, 1.5});
  const double radius = 10;
  const std::size_t count = 2601;
  const SurfaceFactors f = surface_factors(q, radius, BoundaryModel::robin, count);
  const std::vector<double> u = beam_depth_moments(q, radius, f.s_surface, count);
  const std::pair<std::size_t, double> reference[] = {{100, 0.17858204300494235185},
                                                      {1000, 0.021430241503954101147},
                                                      {2600, 0.0083575020386874870029}};
  for (const auto& [m, value] : reference) {
    INFO("m = " << m);
    CHECK(std::fabs(u[m] / value - 1) < 1e-13);
  }
}

TEST_CASE("The beam's tabulated free term agrees with the quadrature at every sample",
          "[models]") {
  // beam_free_terms (Chebyshev in ln θ) against beam_free_term at 1e-13 at each of 1023
  // samples over (0, πR0) and 16 more near either pole: the difference must be inside the
  // two estimates, and the table's own estimate within 1e-9 of the value (the target is
  // 1e-10; the quadrature's estimates are conservative by ~10²) wherever F is normal.
  for (const Medium& m : {Medium{0.74, 0.032, 1.3}, Medium{1.01, 0.48, 1.3},
                          Medium{1.0, 0.0, 1.3}, Medium{2.19, 0.0021, 1.5}}) {
    const MediumQuantities q = derive(m);
    for (double radius : {1.5, 10.0, 30.0, 100.0, 1000.0}) {
      std::vector<SurfacePoint> points;
      for (int i = 1; i < 1024; ++i)
        points.push_back(surface_point(M_PI * radius * (1 - 1e-3) * i / 1023, radius));
      for (int k = 1; k <= 8; ++k) {
        points.push_back(surface_point(M_PI * radius * std::pow(10.0, -k), radius));
        points.push_back(surface_point(M_PI * radius * (1 - std::pow(10.0, -k)), radius));
      }
      for (BoundaryModel b : {BoundaryModel::extrapolated, BoundaryModel::robin}) {
        const std::vector<FreeTermValue> table =
            beam_free_terms(q, radius, b, points, 1e-10);
        int bad = 0, loose = 0;
        for (std::size_t i = 0; i < points.size(); ++i) {
          const FreeTermValue direct = beam_free_term(q, radius, b, points[i], 1e-13);
          const double difference = std::fabs(table[i].value - direct.value);
          bad += !(difference <= table[i].error + direct.error);
          loose += direct.value > 1e-280 && !(table[i].error <= 1e-9 * direct.value);
        }
        INFO(to_string(m) << " R0 = " << radius << " " << boundary_name(b));
        CHECK(bad == 0);
        CHECK(loose == 0);
      }
    }
  }
}

TEST_CASE("Every beam model resolves its profile down to 1e-10 of the peak", "[models]") {
  // Issue #20: no sample shown black where the physics is not. Skin1's three channels,
  // 1023 samples over (0, πR0(1 − 1e-3)): every sample within 1e-10 of the largest must
  // exceed its error estimate, as the point source's do.
  const std::vector<Medium> skin1 = {
      {0.74, 0.032, 1.3}, {0.88, 0.17, 1.3}, {1.01, 0.48, 1.3}};
  for (const SphereModel& model : {kBeamExtrapolated, kBeamRobin})
    for (double radius : {10.0, 30.0, 100.0}) {
      std::vector<double> s;
      for (int i = 1; i < 1024; ++i) s.push_back(M_PI * radius * (1 - 1e-3) * i / 1023);
      ProfileOptions o;
      o.model = model;
      o.dipoles = false;
      const std::vector<Profile> p = sphere_profiles(skin1, radius, s, o);
      for (std::size_t ch = 0; ch < p.size(); ++ch) {
        double peak = 0;
        for (double v : p[ch].exact) peak = std::max(peak, v);
        int unresolved = 0;
        for (std::size_t i = 0; i < s.size(); ++i)
          unresolved += p[ch].exact[i] >= 1e-10 * peak && !p[ch].significant(i);
        INFO(model_label(model) << " R0 = " << radius << " channel " << ch);
        CHECK(unresolved == 0);
      }
    }
}

TEST_CASE("The point series on the surface factors: the tail bound covers what it leaves out",
          "[models]") {
  // Truncated at a loose tolerance, the series' tail bound must exceed the part a much
  // longer run adds (the bounds of sphere/model_series.h, with the same assumption on the
  // step ratio as the paper's series): the robin boundary, and the extrapolated one with
  // the flux-and-fluence exitance (issue #21).
  for (const auto& [boundary, exitance] :
       {std::pair{BoundaryModel::robin, Exitance::flux},
        std::pair{BoundaryModel::extrapolated, Exitance::flux_fluence}}) {
    for (const Medium& m : {Medium{1.0, 0.01, 1.3}, Medium{0.74, 0.032, 1.3},
                            Medium{2.19, 0.0021, 1.5}, Medium{1.0, 0.0, 2.0}}) {
      const MediumQuantities q = derive(m, DiffusionCoefficient::classical, exitance);
      for (double radius : {5.0, 50.0}) {
        const SeriesCoefficients loose = point_surface_coefficients(q, radius, boundary, 1e-6, 1u << 22);
        const SeriesCoefficients tight = point_surface_coefficients(q, radius, boundary, 1e-30, 1u << 22);
        double left_out = 0;
        for (std::size_t i = loose.c.size(); i < tight.c.size(); ++i) left_out += std::fabs(tight.c[i]);
        INFO(boundary_name(boundary) << " " << exitance_name(exitance) << " " << to_string(m)
                                     << " R0 = " << radius);
        CHECK(loose.converged);
        CHECK(loose.tail_bound <= 1e-6);
        CHECK(left_out <= loose.tail_bound);
        CHECK(left_out > 1e-3 * loose.tail_bound);  // and the bound is not absurdly loose
      }
    }
  }
}

TEST_CASE("Under the distant light every model conserves energy and has its flat limit", "[models][lit]") {
  // At σa = 0 all the power that enters a point source leaves: ∫ B dA = E0 R0² 2π ∫ h dμ
  // (PHYSICS.md §7); a beam keeps the fraction of each chord's sources that lies inside
  // the 20.7 mean free paths it carries (lighting/lit_beam.cpp). ∫ B dA by Gauss–Legendre
  // in γ; B's error estimate is ≤ 1e-5 of the peak for the beams (their floor), 1e-7 for
  // point sources, so 2e-4 and 1e-6 bound the comparison.
  const Medium m{1.0, 0.0, 1.3};
  const double radius = 10, eta = m.eta, st = derive(m).sigma_t_per_mm;
  const QuadratureRule& gl = gauss_legendre(8);
  std::vector<double> gamma, weight;
  for (int panel = 0; panel < 36; ++panel) {
    for (std::size_t j = 0; j < gl.node.size(); ++j) {
      const double g = (panel + 0.5 + 0.5 * gl.node[j]) * 5;
      gamma.push_back(g);
      weight.push_back(2.5 * M_PI / 180 * gl.weight[j] * std::sin(g * M_PI / 180));
    }
  }
  for (const SphereModel& model : all_sphere_models()) {
    LitOptions o;
    o.model = model;
    const LitProfile p = lit_profile(m, radius, gamma, o);
    double out = 0;
    for (std::size_t i = 0; i < gamma.size(); ++i) out += weight[i] * p.exact[i];
    out *= 2 * M_PI;  // per R0² and E0
    double in = 0;
    for (int panel = 0; panel < 64; ++panel) {
      for (std::size_t j = 0; j < gl.node.size(); ++j) {
        const double mu = (panel + 0.5 + 0.5 * gl.node[j]) / 64;
        double kept = 1;
        if (model.source == SourceModel::beam) {
          const double sin_t = std::sqrt(1 - mu * mu) / eta;
          kept = -std::expm1(-std::min(2 * radius * std::sqrt(1 - sin_t * sin_t) * st, 20.7));
        }
        in += 0.5 / 64 * gl.weight[j] * entering_power_density(eta, mu) * kept;
      }
    }
    in *= 2 * M_PI;
    INFO(model_label(model) << ": out " << out << ", in " << in);
    CHECK(std::fabs(out / in - 1) < (model.source == SourceModel::beam ? 2e-4 : 1e-6));
  }
  // The flat surface: the models' closed forms (total flux out per unit strength times the
  // entering power), against a large sphere at the lit pole, where curvature is ~z0/R0.
  const Medium absorbing{1.0, 0.01, 1.3};
  SphereModel point_ff, beam_ff;
  point_ff.exitance = beam_ff.exitance = Exitance::flux_fluence;
  beam_ff.source = SourceModel::beam;
  for (const SphereModel& model : {SphereModel{}, kPointRobin, point_ff, beam_ff}) {
    LitOptions o;
    o.model = model;
    const LitProfile flat = lit_profile(absorbing, INFINITY, {0.0, 40.0}, o);
    const LitProfile big = lit_profile(absorbing, 2000.0, {0.0, 40.0}, o);
    for (std::size_t i = 0; i < 2; ++i) {
      INFO(model_label(model) << " gamma " << flat.angle_deg[i]);
      CHECK(std::fabs(big.exact[i] / flat.exact[i] - 1) < 5e-3);
    }
  }
}

TEST_CASE("The named models: paper the default, best beam/robin, names both ways", "[models]") {
  CHECK(preset_model(ModelPreset::paper) == SphereModel{});
  CHECK(model_label(preset_model(ModelPreset::best)) == "beam/robin");
  for (ModelPreset p : {ModelPreset::paper, ModelPreset::best}) {
    CHECK(preset_from_name(preset_name(p)) == p);
    CHECK(preset_of(preset_model(p)) == p);
  }
  CHECK_FALSE(preset_from_name("Best"));
  SphereModel custom = preset_model(ModelPreset::best);
  custom.single_scattering = true;  // any other option makes it no named model
  CHECK_FALSE(preset_of(custom));
}
