// The distant light as one Legendre pipeline (issue #20): the moments' endpoint expansion,
// the kernels' Legendre coefficients from the Bessel blocks, and their tail bounds, each
// against an independent computation.
#include <catch2/catch.hpp>
#include <utility>
#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <vector>

#include "closed_forms.h"
#include "dipole.h"
#include "geometry.h"
#include "lighting/distant_light.h"
#include "lighting/entering_moments.h"
#include "lighting/kernel_coefficients.h"
#include "lighting/lit_beam.h"
#include "sphere/model_series.h"
#include "materials.h"
#include "numerics/quadrature.h"
#include "sphere_profile.h"

using namespace sss;

namespace {

// e_m = 2π ∫₀¹ t Ft(t) P_m(t) dt summed directly in long double on 20-point Gauss panels of
// 8 rad of phase (t = cos θ), the textbook Fresnel equations: about 1e-19 absolute.
std::vector<long double> direct_moments(double eta, const std::vector<std::size_t>& orders) {
  const QuadratureRule& rule = gauss_legendre(20);
  const std::size_t top = orders.back();
  const std::size_t panels = std::size_t(std::ceil(0.5 * M_PI * (top + 1) / 8));
  const long double width = 0.5L * M_PIl / panels;
  std::vector<long double> out(orders.size(), 0.0L);
  for (std::size_t p = 0; p < panels; ++p)
    for (std::size_t i = 0; i < rule.node.size(); ++i) {
      const long double theta = (p + 0.5L) * width + 0.5L * width * rule.node[i];
      const long double t = std::cos(theta);
      const long double w = 2 * M_PIl * 0.5L * width * rule.weight[i] * std::sin(theta) * t *
                            test::textbook_transmittance(eta, t);
      long double p0 = 1, p1 = t;
      std::size_t k = 0;
      for (; k < orders.size() && orders[k] < 2; ++k) out[k] += w * (orders[k] == 0 ? p0 : p1);
      for (std::size_t m = 2; m <= top; ++m) {
        const long double p2 = ((2 * m - 1) * t * p1 - (m - 1) * p0) / m;
        p0 = p1;
        p1 = p2;
        if (m == orders[k]) out[k++] += w * p2;
      }
    }
  return out;
}

// Σ a_m P_m(cos θ)/(4π) by the forward recurrence in long double.
long double legendre_value(const std::vector<double>& a, double theta) {
  const long double x = std::cos((long double)theta);
  long double p0 = 1, p1 = x, sum = a[0];
  if (a.size() > 1) sum += a[1] * x;
  for (std::size_t m = 2; m < a.size(); ++m) {
    const long double p2 = ((2 * m - 1) * x * p1 - (m - 1) * p0) / m;
    p0 = p1;
    p1 = p2;
    sum += a[m] * p2;
  }
  return sum / (4 * M_PIl);
}

double sum_abs(const std::vector<double>& a) {
  double s = 0;
  for (double v : a) s += std::fabs(v);
  return s;
}

}  // namespace

TEST_CASE("Moments past the quadrature orders follow the direct long-double sum",
          "[lighting][moments]") {
  // Orders on both sides of where the endpoint expansion takes over (256 or more; up to
  // 16384 for η close to 1), up to 3000.
  const std::vector<std::size_t> orders = {0, 1, 2, 100, 255, 256, 257, 511, 512, 1024, 3000};
  for (double eta : {1.0, 1.05, 1.3, 1.5, 2.0}) {
    const auto e = entering_moments(eta, 3001);
    const std::vector<long double> reference = direct_moments(eta, orders);
    for (std::size_t k = 0; k < orders.size(); ++k) {
      const std::size_t m = orders[k];
      INFO("eta " << eta << " m " << m << " e_m " << e->value[m] << " reference "
                  << double(reference[k]) << " error bound " << e->error[m]);
      // The moments' own bound plus the reference's ~1e-19 (long double, 20-point panels
      // of 8 rad resolve the integrand to that).
      CHECK(std::fabs(e->value[m] - double(reference[k])) <= e->error[m] + 1e-18);
      // And the bound is not vacuous: far below the moment itself at these orders.
      CHECK(e->error[m] <= 1e-9 * std::fabs(double(reference[k])) + 1e-17);
    }
  }
}

TEST_CASE("A moment's bits do not depend on how many were asked for", "[lighting][moments]") {
  for (double eta : {1.3, 1.05}) {
    const std::vector<double> small = entering_power_moments(eta, 700);
    const std::vector<double> large = entering_power_moments(eta, 70000);
    for (std::size_t m = 0; m < small.size(); ++m) REQUIRE(small[m] == large[m]);
  }
}

TEST_CASE("The moments' decay bound holds at every order", "[lighting][moments]") {
  for (double eta : {1.0, 1.02, 1.3, 2.0}) {
    const std::vector<double> e = entering_power_moments(eta, 40000);
    const MomentBound bound(eta);
    double worst = 0;  // the largest |e_m| / bound(m): must stay ≤ 1
    for (std::size_t m = 0; m < e.size(); ++m) worst = std::max(worst, std::fabs(e[m]) / bound(m));
    INFO("eta " << eta);
    CHECK(worst <= 1);
    // Tight enough to be useful: within 1e3 of the true size at high order (it decays like
    // m^-3.5 where the moments do).
    CHECK(bound(20000) <= 1e3 * std::fabs(e[20000]) + 1e3 * std::fabs(e[20001]));
  }
}

TEST_CASE("The dipoles' Legendre coefficients sum to their closed forms", "[lighting][kernels]") {
  const auto unit_weight = [](std::size_t) { return 1.0; };  // |P_m| ≤ 1
  for (const Medium& m : {Medium{1.0, 0.01, 1.3}, Medium{0.74, 0.032, 1.3}, Medium{1.0, 0.0, 1.3}}) {
    const MediumQuantities q = derive(m);
    for (double radius : {5.0, 30.0, 300.0}) {
      for (DipoleDistance distance : {DipoleDistance::sphere, DipoleDistance::chord}) {
        const double peak = sphere_dipole(q, radius, surface_point(0, radius));
        const double tol = 1e-13 * 4 * M_PI * peak;
        const KernelCoefficients c = dipole_kernel_coefficients(q, radius, distance, unit_weight, tol);
        for (double theta : {0.0, 1e-3, 0.05, 0.5, 2.0, 3.0}) {
          const SurfacePoint p = surface_point(theta * radius, radius);
          const double closed = distance == DipoleDistance::sphere ? sphere_dipole(q, radius, p)
                                                                   : chord_dipole(q, radius, p);
          INFO("sigma_a " << m.sigma_a_per_mm << " R0 " << radius << " chord "
                          << (distance == DipoleDistance::chord) << " theta " << theta);
          // The tail bound, plus the rounding of the coefficients (a few ε each, of either
          // sign) and of the closed form (relative, a few ε).
          const double allowed =
              (c.tail + 8 * DBL_EPSILON * sum_abs(c.a)) / (4 * M_PI) + 8 * DBL_EPSILON * closed;
          CHECK(std::fabs(double(legendre_value(c.a, theta)) - closed) <= allowed);
        }
      }
    }
  }
}

TEST_CASE("The exact point kernel's total series matches the free term plus correction",
          "[lighting][kernels]") {
  // Two formulations: `profile` sums the correction series and adds the closed-form free
  // term; here the free term's own Legendre coefficients are part of f_m (both checked
  // against mpmath elsewhere: tests/data/sphere_reference.csv, model_reference.csv).
  // Also the flux-and-fluence exitance (issue #21), whose total factor adds the fluence's
  // free term in Legendre form.
  const auto unit_weight = [](std::size_t) { return 1.0; };
  for (const auto& [boundary, exitance] :
       {std::pair{BoundaryModel::extrapolated, Exitance::flux},
        std::pair{BoundaryModel::robin, Exitance::flux},
        std::pair{BoundaryModel::extrapolated, Exitance::flux_fluence}}) {
    for (const Medium& m : {Medium{1.0, 0.01, 1.3}, Medium{2.19, 0.0021, 1.5}, Medium{1.0, 0.0, 1.3}}) {
      const MediumQuantities q = derive(m, DiffusionCoefficient::classical, exitance);
      for (double radius : {5.0, 50.0}) {
        ProfileOptions o;
        o.model.boundary = boundary;
        o.model.exitance = exitance;
        o.dipoles = false;
        const std::vector<double> distances = {1e-3 * radius, 0.05 * radius, 0.5 * radius,
                                               2.0 * radius, 3.0 * radius};
        const Profile p = sphere_profile(m, radius, distances, o);
        const double tol = 1e-13 * 4 * M_PI * p.peak;
        const KernelCoefficients c = point_kernel_coefficients(q, radius, boundary, unit_weight, tol);
        for (std::size_t i = 0; i < distances.size(); ++i) {
          INFO(boundary_name(boundary) << " " << exitance_name(exitance) << " sigma_s " << m.sigma_s_per_mm << " sigma_a "
                                       << m.sigma_a_per_mm << " R0 " << radius << " s "
                                       << distances[i]);
          const double allowed = (c.tail + 8 * DBL_EPSILON * sum_abs(c.a)) / (4 * M_PI) +
                                 p.exact_error[i];
          CHECK(std::fabs(double(legendre_value(c.a, distances[i] / radius)) - p.exact[i]) <= allowed);
        }
      }
    }
  }
}

TEST_CASE("The kernels' tail bounds cover what a much tighter cut adds", "[lighting][kernels]") {
  const MomentBound bound(1.3);
  const WeightBound weight = [&](std::size_t m) { return bound(m); };
  const MediumQuantities q = derive(Medium{0.74, 0.032, 1.3});
  for (double radius : {10.0, 1000.0}) {
    const double tol = 1e-9 / (radius * radius);  // in units of a_m e_m, at the 1e-9 level of B
    auto check = [&](const KernelCoefficients& loose, const KernelCoefficients& tight) {
      REQUIRE(tight.a.size() > loose.a.size());
      double rest = 0;  // what the tighter series has beyond the looser one's cut
      for (std::size_t m = loose.a.size(); m < tight.a.size(); ++m) rest += std::fabs(tight.a[m]) * weight(m);
      CHECK(rest <= loose.tail);
      CHECK(loose.tail <= tol);
    };
    for (BoundaryModel b : {BoundaryModel::extrapolated, BoundaryModel::robin}) {
      INFO("R0 " << radius << " " << boundary_name(b));
      check(point_kernel_coefficients(q, radius, b, weight, tol),
            point_kernel_coefficients(q, radius, b, weight, 1e-8 * tol));
    }
    for (DipoleDistance d : {DipoleDistance::sphere, DipoleDistance::chord}) {
      INFO("R0 " << radius << " chord " << (d == DipoleDistance::chord));
      check(dipole_kernel_coefficients(q, radius, d, weight, tol),
            dipole_kernel_coefficients(q, radius, d, weight, 1e-8 * tol));
    }
  }
}

TEST_CASE("The point models under the light resolve the dark side to 1e-12 of the peak",
          "[lighting]") {
  // Issue #20 item 7: what the window shows (B down to 1e-10 of its peak) must be above
  // the error bound. Skin1, every channel, the window's table angles.
  const Material* skin = find_material("Skin1");
  REQUIRE(skin != nullptr);
  for (double radius : {10.0, 30.0, 100.0}) {
    const std::vector<Medium> media = {skin->channel(0), skin->channel(1), skin->channel(2)};
    const std::vector<double> angles = lit_table_angles_deg(media, radius);
    for (BoundaryModel b : {BoundaryModel::extrapolated, BoundaryModel::robin}) {
      LitOptions o;
      o.model.boundary = b;
      const std::vector<LitProfile> lit = lit_profiles(media, radius, angles, o);
      for (const LitProfile& p : lit) {
        INFO("R0 " << radius << " " << boundary_name(b) << " sigma_tr " << p.quantities.sigma_tr_per_mm);
        double worst = 0;
        for (double e : p.exact_error) worst = std::max(worst, e / p.peak);
        CHECK(worst <= 1e-12);
        std::size_t below = 0;
        for (std::size_t i = 0; i < angles.size(); ++i)
          if (p.exact[i] >= 1e-10 * p.peak && !p.significant(i)) ++below;
        CHECK(below == 0);
      }
    }
  }
}

TEST_CASE("A preview without the dipoles' shadow refinement changes nothing else",
          "[lighting]") {
  // Skin1 blue at R0 = 100 mm: the dark side falls far below the series' absolute error,
  // so the refined run integrates some dipole samples in angle space.
  const Medium blue = find_material("Skin1")->channel(2);
  const std::vector<double> angles = lit_table_angles_deg({blue}, 100.0, 46);
  LitOptions refined, preview;
  preview.refine_dipole_shadow = false;
  const LitProfile a = lit_profile(blue, 100.0, angles, refined);
  const LitProfile b = lit_profile(blue, 100.0, angles, preview);
  REQUIRE(b.dipole_unrefined > 0);
  CHECK(a.dipole_unrefined == 0);
  std::size_t zeroed = 0;
  for (std::size_t i = 0; i < angles.size(); ++i) {
    INFO("gamma " << angles[i]);
    CHECK(a.exact[i] == b.exact[i]);
    CHECK(a.exact_error[i] == b.exact_error[i]);
    for (auto column : {&LitProfile::dipole, &LitProfile::chord_dipole}) {
      if ((b.*column)[i] == 0) {
        ++zeroed;
        // Only where the refined value is below the series' resolution (~3e-13 of the peak,
        // with a margin of 3).
        CHECK((a.*column)[i] <= 1e-12 * a.peak);
      } else {
        // The series' value, as accurate as its bound (~3e-13 of the peak) and the
        // preview's tolerance allow, where the refined run took the angle-space integral;
        // the same bits elsewhere.
        CHECK(std::fabs((b.*column)[i] - (a.*column)[i]) <=
              1e-12 * a.peak + 1e-5 * (a.*column)[i]);
      }
    }
  }
  CHECK(zeroed == b.dipole_unrefined);
}

TEST_CASE("The lit beam's truncation estimate bounds the rest at every angle",
          "[lighting][beam]") {
  // The estimate from n orders against the same coefficients summed to 2048 (whose own rest
  // is the estimate from 2048, some (2048/n)^3.5 times smaller): a check of the estimate's
  // premise (the rest at a given angle is of the order of the last terms), for both
  // boundaries, a small and a large sphere, the slowest and the fastest channel.
  struct Case {
    int channel;
    double radius;
    BoundaryModel boundary;
  };
  for (const Case& c : {Case{0, 30.0, BoundaryModel::extrapolated}, Case{2, 100.0, BoundaryModel::robin}}) {
    const MediumQuantities q = derive(find_material("Skin1")->channel(c.channel));
    const LitBeamSeries full = lit_beam_series(q, 1.3, c.radius, c.boundary, 1e-30, 2048);
    REQUIRE(full.d.c.size() == 2048);
    std::vector<double> angles;
    for (int a = 0; a <= 180; ++a) angles.push_back(a);
    const std::vector<double> full_rest = lit_beam_truncation(full, angles);
    for (std::size_t n : {256, 512}) {
      LitBeamSeries cut = full;
      cut.d.c.resize(n);
      cut.tail_estimate = INFINITY;  // the pointwise estimate alone, uncapped
      const std::vector<double> rest = lit_beam_truncation(cut, angles);
      std::size_t sharper = 0;
      for (std::size_t i = 0; i < angles.size(); ++i) {
        const double x = std::cos(angles[i] * M_PI / 180);
        long double p0 = 1, p1 = x, s_cut = 0, s_full = cut.d.c[0] + cut.d.c[1] * x;
        for (std::size_t m = 2; m < full.d.c.size(); ++m) {
          if (m == n) s_cut = s_full;
          const long double p2 = ((2 * m - 1) * x * p1 - (m - 1) * p0) / m;
          p0 = p1;
          p1 = p2;
          s_full += full.d.c[m] * p2;
        }
        INFO("channel " << c.channel << " R0 " << c.radius << " n " << n << " gamma " << angles[i]);
        CHECK(double(std::fabs(s_cut - s_full)) <= rest[i] + full_rest[i]);
        sharper += rest[i] <= 0.1 * full.tail_estimate * std::pow(2048.0 / n, 2.5);
      }
      // Not vacuous: at most angles the estimate is ten times below the uniform one,
      // Σ_{m ≥ n}|d_m| ~ (n/2048)^{-2.5} times the full series' tail estimate.
      CHECK(sharper >= angles.size() * 3 / 4);
    }
  }
}

TEST_CASE("The lit beam's moments by radius match the rays' quadrature at twice the nodes",
          "[lighting][beam]") {
  // lit_beam_moments (sources organised by radius) against lit_beam_moments_by_rays (the
  // former algorithm, every node its own U_m recurrence) with every panel halved: Skin1 red
  // and blue from a small to a large sphere, and σt' R0 ≈ 2, where most chords reach their
  // far end and the deepest points carry weight. Q_m does not depend on the boundary (only
  // f_m does), so one boundary's s_ν(kR0) serves both. The tolerance is the accuracy asked
  // of Q_m (issue #20: 1e-13 of Q_0 at every order); the two agree to ~2e-15 of Q_0, the
  // rounding of sums of ~1e6 terms, while dropping the rays' own nodes around their deepest
  // points moves Q_0 by up to 0.3 of itself (the small spheres), and taking the depth
  // cutoff's panels whole, 2e-12 to 5e-12 (the large red ones).
  struct Case {
    double sigma_s, sigma_a, radius;
    std::size_t count;
  };
  const Medium red = find_material("Skin1")->channel(0), blue = find_material("Skin1")->channel(2);
  const std::vector<Case> cases = {
      {red.sigma_s_per_mm, red.sigma_a_per_mm, 5.0, 512},
      {blue.sigma_s_per_mm, blue.sigma_a_per_mm, 5.0, 512},
      {red.sigma_s_per_mm, red.sigma_a_per_mm, 30.0, 1024},
      {blue.sigma_s_per_mm, blue.sigma_a_per_mm, 30.0, 1024},
      {red.sigma_s_per_mm, red.sigma_a_per_mm, 100.0, 1024},
      {blue.sigma_s_per_mm, blue.sigma_a_per_mm, 100.0, 1024},
      {red.sigma_s_per_mm, red.sigma_a_per_mm, 1000.0, 1024},
      {blue.sigma_s_per_mm, blue.sigma_a_per_mm, 1000.0, 1024},
      {1.0, 0.01, 2.0, 512},  // σt' R0 ≈ 2: the chord reaches its far end
  };
  for (const Case& c : cases) {
    Medium m = red;
    m.sigma_s_per_mm = c.sigma_s;
    m.sigma_a_per_mm = c.sigma_a;
    const MediumQuantities q = derive(m);
    const SurfaceFactors f = surface_factors(q, c.radius, BoundaryModel::extrapolated, c.count);
    const std::vector<double> fast = lit_beam_moments(q, 1.3, c.radius, f.s_surface, c.count);
    const std::vector<double> ref =
        lit_beam_moments_by_rays(q, 1.3, c.radius, f.s_surface, c.count, 2);
    double worst = 0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < c.count; ++i)
      if (std::fabs(fast[i] - ref[i]) > worst) {
        worst = std::fabs(fast[i] - ref[i]);
        at = i;
      }
    INFO("sigma_t " << q.sigma_t_per_mm << " R0 " << c.radius << " M " << c.count
                    << ": |dQ_m|/Q_0 " << worst / ref[0] << " at m " << at);
    CHECK(worst <= 1e-13 * ref[0]);
  }
}

// Hidden, `sss-tests "[lit-beam-timing]"`: the RGB lit table of the beam models (Skin1, the
// window's table angles, 1024 orders at most), medians of five, for the README's claims.
TEST_CASE("lit beam: time to an RGB table", "[.][lit-beam-timing]") {
  const Material* skin = find_material("Skin1");
  const std::vector<Medium> media = {skin->channel(0), skin->channel(1), skin->channel(2)};
  for (double radius : {10.0, 30.0, 100.0, 1000.0}) {
    const std::vector<double> angles = lit_table_angles_deg(media, radius);
    for (BoundaryModel b : {BoundaryModel::extrapolated, BoundaryModel::robin}) {
      LitOptions o;
      o.model.source = SourceModel::beam;
      o.model.boundary = b;
      std::vector<double> ms;
      for (int run = 0; run < 5; ++run) {
        const auto start = std::chrono::steady_clock::now();
        const std::vector<LitProfile> lit = lit_profiles(media, radius, angles, o);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        REQUIRE(lit.size() == 3);
      }
      std::sort(ms.begin(), ms.end());
      WARN("R0 " << radius << " " << boundary_name(b) << ": " << ms[2] << " ms (median of 5)");
    }
  }
}

TEST_CASE("The lit beam's moments match the independent mpmath reference",
          "[lighting][beam]") {
  // Q_m by nested mp.quad at 18 digits with mpmath's own besseli and legendre
  // (tests/data/make_lit_beam_moment_reference.py, its output pasted here): good to ~1e-17
  // of Q_0. Skin1 red on 5 and 30 mm spheres, the paper's medium on 2 mm (σt' R0 = 2).
  // The C++ is allowed 1e-13 of Q_0, its rounding over ~10^5 sources with margin (it
  // agrees with its own rays' quadrature at twice the nodes to 2e-15; here to ≤ 1e-15).
  struct Reference {
    double sigma_s, sigma_a, eta, radius;
    std::size_t m;
    double q;
  };
  const Reference references[] = {
      {0.74, 0.032, 1.3, 5, 0, 2.7072015587109667},
      {0.74, 0.032, 1.3, 5, 1, 1.2385065851548487},
      {0.74, 0.032, 1.3, 5, 7, -0.00082825037557319966},
      {0.74, 0.032, 1.3, 5, 40, -6.4306240334625929e-5},
      {0.74, 0.032, 1.3, 30, 0, 2.3511036406472835},
      {0.74, 0.032, 1.3, 30, 7, 0.0078130098359144717},
      {0.74, 0.032, 1.3, 30, 40, -4.3339857906023089e-5},
      {1, 0.01, 1.3, 2, 0, 2.8189852762955443},
      {1, 0.01, 1.3, 2, 3, -0.074327326610366768},
      {1, 0.01, 1.3, 2, 20, 3.5996918187910194e-5},
  };
  for (const Reference& r : references) {
    std::size_t count = 0;  // the case's highest order + 1
    for (const Reference& s : references)
      if (s.radius == r.radius && s.sigma_s == r.sigma_s) count = std::max(count, s.m + 1);
    const MediumQuantities q = derive(Medium{r.sigma_s, r.sigma_a, r.eta});
    const SurfaceFactors f = surface_factors(q, r.radius, BoundaryModel::extrapolated, count);
    const std::vector<double> moments = lit_beam_moments(q, r.eta, r.radius, f.s_surface, count);
    double q0 = 0;  // the case's Q_0, the scale of the tolerance
    for (const Reference& s : references)
      if (s.radius == r.radius && s.sigma_s == r.sigma_s && s.m == 0) q0 = s.q;
    REQUIRE(q0 > 0);
    INFO("sigma_s' " << r.sigma_s << " R0 " << r.radius << " m " << r.m << ": " << moments[r.m]
                     << " against " << r.q);
    CHECK(std::fabs(moments[r.m] - r.q) <= 1e-13 * q0);
  }
}

TEST_CASE("The lit beam's moments have the same bits in every run", "[lighting][beam]") {
  // Their sums are shared among the hardware threads; the work is dealt out so that the
  // order of the additions does not depend on which thread is faster. Five runs, every bit.
  const MediumQuantities q = derive(find_material("Skin1")->channel(0));
  const std::size_t count = 512;
  const SurfaceFactors f = surface_factors(q, 30.0, BoundaryModel::extrapolated, count);
  const std::vector<double> first = lit_beam_moments(q, 1.3, 30.0, f.s_surface, count);
  for (int run = 0; run < 4; ++run) {
    const std::vector<double> again = lit_beam_moments(q, 1.3, 30.0, f.s_surface, count);
    for (std::size_t m = 0; m < count; ++m) REQUIRE(again[m] == first[m]);
  }
}
