// The sphere under a distant light (issue #11): its building blocks against closed forms
// and independent quadratures, and the whole against energy, the flat limit and validation.
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/legendre.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "dipole.h"
#include "geometry.h"
#include "lighting/distant_light.h"
#include "numerics/quadrature.h"
#include "parameter_error.h"
#include "sphere_profile.h"
#include "lit_reference.h"
#include "closed_forms.h"
#include "tolerances.h"

using namespace sss;
using sss::test::kEps;

namespace {

LitOptions tolerance_of(double tolerance) {
  LitOptions o;
  o.tolerance = tolerance;
  return o;
}

// ∫₀¹ f by adaptive 61-point Gauss–Kronrod in long double (Boost), a rule this project's
// code does not use.
template <class F>
long double integrate_unit(F f) {
  return boost::math::quadrature::gauss_kronrod<long double, 61>::integrate(f, 0.0L, 1.0L, 10,
                                                                            1e-18L);
}

// Entering power per unit irradiance over the whole sphere, per R0²: 2π ∫₀¹ μ Ft dμ.
long double entering_power(double eta) {
  return 2 * M_PIl * integrate_unit([&](long double mu) {
           return mu * test::textbook_transmittance(eta, mu);
         });
}

// ∫₀^π B(γ) sin γ dγ by 20-point Gauss–Legendre on panels that shrink towards the
// terminator, where B changes on the kernel's scale.
double exitance_over_sphere(const Medium& m, double radius, double width_deg,
                            bool dipole = false) {
  std::vector<double> edges = {0};
  for (double d = 90; d > width_deg / 8; d *= 0.5) edges.push_back(90 - d / 2);
  const std::size_t left = edges.size();
  edges.push_back(90);
  for (std::size_t i = left; i-- > 1;) edges.push_back(180 - edges[i]);
  edges.push_back(180);
  const QuadratureRule& rule = gauss_legendre(20);
  std::vector<double> angles, weights;
  for (std::size_t p = 0; p + 1 < edges.size(); ++p) {
    const double mid = 0.5 * (edges[p] + edges[p + 1]), half = 0.5 * (edges[p + 1] - edges[p]);
    for (std::size_t i = 0; i < rule.node.size(); ++i) {
      const double g = mid + half * rule.node[i];
      angles.push_back(g);
      weights.push_back(half * M_PI / 180 * rule.weight[i] * std::sin(g * M_PI / 180));
    }
  }
  const LitProfile p = lit_profile(m, radius, angles);
  double total = 0;
  for (std::size_t i = 0; i < angles.size(); ++i)
    total += weights[i] * (dipole ? p.dipole[i] : p.exact[i]);
  return total;
}


}  // namespace

TEST_CASE("Fresnel transmittance into the medium matches the textbook equations",
          "[lighting]") {
  for (double eta : {1.0, 1.01, 1.3, 1.5, 2.0}) {
    CHECK(fresnel_transmittance_in(eta, 1.0) ==
          Approx(4 * eta / ((1 + eta) * (1 + eta))).epsilon(4 * kEps));
    CHECK(fresnel_transmittance_in(eta, 0.0) == 0.0);
    double previous = 0;
    for (int i = 1; i <= 1000; ++i) {
      const double mu = i / 1000.0;
      const double ft = fresnel_transmittance_in(eta, mu);
      // The textbook form cancels near grazing (1 − r², r → 1): a few ε absolutely.
      if (eta > 1) CHECK(std::fabs(ft - double(test::textbook_transmittance(eta, mu))) <= 8 * kEps);
      // The tail bound of the correction series needs h = μ Ft increasing (its variation
      // is then Ft(η, 1)).
      const double h = entering_power_density(eta, mu);
      CHECK(h > previous);
      previous = h;
    }
  }
  CHECK(entering_power_density(1.3, -0.5) == 0.0);
}

TEST_CASE("Funk-Hecke moments match closed forms and an independent quadrature",
          "[lighting]") {
  SECTION("eta = 1: h(t) = t, e_m = 2π ∫₀¹ t P_m from P_n(0)") {
    const std::size_t terms = 3000;
    const std::vector<double> e = entering_power_moments(1.0, terms);
    // ∫₀¹ P_n = (P_{n−1}(0) − P_{n+1}(0))/(2n + 1), t P_m = ((m+1) P_{m+1} + m P_{m−1})/(2m+1).
    std::vector<long double> p0(terms + 2);
    p0[0] = 1;
    p0[1] = 0;
    for (std::size_t n = 1; n + 1 < p0.size(); ++n) p0[n + 1] = -(long double)n / (n + 1) * p0[n - 1];
    auto integral = [&](std::size_t n) -> long double {
      return n == 0 ? 1.0L : (p0[n - 1] - p0[n + 1]) / (2 * n + 1);
    };
    double worst = 0;
    for (std::size_t m = 0; m + 1 < terms; ++m) {
      const long double exact =
          2 * M_PIl *
          (m == 0 ? 0.5L : ((m + 1) * integral(m + 1) + m * integral(m - 1)) / (2 * m + 1));
      worst = std::max(worst, double(std::fabs(e[m] - exact)));
    }
    // The rounding model allows 2(√m + 32 + nodes/64) ε·2π; 128 ε·2π is inside it at every
    // m here, and far below any quadrature failure (which shows at 1e-8 or more).
    CHECK(worst <= 128 * kEps * 2 * M_PI);
  }
  SECTION("eta = 1.3 and 1.05: Boost's Legendre polynomials and adaptive Gauss-Kronrod") {
    for (double eta : {1.3, 1.05}) {
      const std::vector<double> e = entering_power_moments(eta, 200);
      for (unsigned m : {0u, 1u, 2u, 7u, 50u, 151u, 199u}) {
        const long double ref = 2 * M_PIl * integrate_unit([&](long double t) {
                                  return t * test::textbook_transmittance(eta, t) *
                                         boost::math::legendre_p(int(m), t);
                                });
        // The reference is good to ~1e-18 (long double, adaptive); the moments to
        // ~100 ε·2π by their rounding model.
        CHECK(std::fabs(e[m] - double(ref)) <= 128 * kEps * 2 * M_PI);
      }
    }
  }
}

TEST_CASE("The angle-space integral: constant and delta kernels", "[lighting]") {
  for (double eta : {1.0, 1.3, 2.0}) {
    const double total = double(entering_power(eta));
    for (double width : {0.3, 1e-3, 1e-6}) {
      for (double gamma : {0.0, 30.0, 89.0, 89.999, 90.0, 90.001, 91.0, 135.0, 180.0}) {
        // A constant kernel sees all the entering power, wherever the exit point is:
        // π R0² r0 at η = 1 (issue #11), 2π ∫₀¹ μ Ft dμ in general.
        const KernelIntegral c = lit_kernel_integral([](double) { return 1.0; }, eta, gamma, width);
        INFO("eta " << eta << " width " << width << " gamma " << gamma);
        CHECK(c.value == Approx(total).epsilon(1e-11));  // quadrature at tolerance 1e-9 × 1e-2
        CHECK(c.error <= 1e-9 * total);
      }
    }
    if (eta == 1.0) CHECK(total == Approx(M_PI).epsilon(1e-15));
  }
  // A narrow normalised kernel (σ = 1e-4 rad) gives Lambert's law with Fresnel,
  // μ Ft(μ), up to its O(σ²) smoothing away from the terminator.
  const double sigma = 1e-4;
  auto gaussian = [&](double theta) {
    return std::exp(-theta * theta / (2 * sigma * sigma)) / (2 * M_PI * sigma * sigma);
  };
  for (double gamma : {0.0, 30.0, 60.0, 85.0, 95.0, 150.0}) {
    const double mu = std::cos(gamma * M_PI / 180);
    const KernelIntegral d = lit_kernel_integral(gaussian, 1.3, gamma, sigma);
    INFO("gamma " << gamma);
    // O(σ²) = 1e-8 relative smoothing plus the sin θ ≈ θ of the normalisation.
    CHECK(d.value == Approx(entering_power_density(1.3, mu)).margin(1e-7));
  }
}

TEST_CASE("Lit sphere energy: what enters leaves at sigma_a = 0, alpha' F of it in general",
          "[lighting]") {
  for (double radius : {5.0, 20.0, 100.0}) {
    for (double sigma_a : {0.0, 0.01}) {
      const Medium m{1.0, sigma_a, 1.3};
      const MediumQuantities q = derive(m);
      const double width_deg = (q.z0_mm + 2 * q.zb_mm) / radius * 180 / M_PI;
      // 2π R0² ∫ B sin γ dγ = α' F (2π R0² ∫₀¹ μ Ft dμ)/(2π): per R0², ∫ B sin γ dγ =
      // α' F ∫₀¹ μ Ft dμ.
      const double expected =
          q.albedo * double(test::closed_form_flux(m, radius) * entering_power(m.eta)) / (2 * M_PI);
      INFO("R0 " << radius << " sigma_a " << sigma_a);
      // The γ quadrature is good to ~1e-11 (doubling its panels changes the 11th digit);
      // lit's values to its 1e-9 tolerance.
      CHECK(exitance_over_sphere(m, radius, width_deg) == Approx(expected).epsilon(1e-8));
    }
  }
  SECTION("the dipole on the sphere: alpha' times its own integral over the sphere") {
    const Medium m{1.0, 0.01, 1.3};
    const double radius = 10;
    const MediumQuantities q = derive(m);
    // ∫ R_dipole dA by Gauss-Kronrod in θ (Boost), independent of lit's quadrature.
    const long double dipole_flux =
        2 * M_PIl * radius * radius *
        boost::math::quadrature::gauss_kronrod<long double, 61>::integrate(
            [&](long double theta) {
              const SurfacePoint p = surface_point(double(theta * radius), radius);
              return sphere_dipole(q, radius, p) * std::sin(theta);
            },
            0.0L, M_PIl, 20, 1e-16L);
    const double expected =
        q.albedo * double(dipole_flux * entering_power(m.eta)) / (2 * M_PI);
    const double width_deg = (q.z0_mm + 2 * q.zb_mm) / radius * 180 / M_PI;
    CHECK(exitance_over_sphere(m, radius, width_deg, true) == Approx(expected).epsilon(1e-8));
  }
}

TEST_CASE("Large spheres tend to the flat surface away from the terminator", "[lighting]") {
  const Medium m{1.0, 0.01, 1.3};
  const MediumQuantities q = derive(m);
  const std::vector<double> angles = {0, 30, 60, 75};
  for (double radius : {1000.0, 10000.0}) {
    const LitProfile p = lit_profile(m, radius, angles);
    for (std::size_t i = 0; i < angles.size(); ++i) {
      INFO("R0 " << radius << " gamma " << angles[i]);
      // Curvature changes the exitance by O((z0 + 2zb)/R0): 4.2e-3 at 1 m, 4.2e-4 at 10 m.
      const double curvature = (q.z0_mm + 2 * q.zb_mm) / radius;
      CHECK(p.exact[i] == Approx(p.local[i]).epsilon(2 * curvature));
      CHECK(p.dipole[i] == Approx(p.local[i]).epsilon(2 * curvature));
    }
  }
  const LitProfile flat = lit_profile(m, INFINITY, angles);
  for (std::size_t i = 0; i < angles.size(); ++i) {
    CHECK(flat.exact[i] == flat.local[i]);
    CHECK(flat.dipole[i] == flat.local[i]);
  }
  // local = Ft(cos γ) cos γ × Jensen's R_d = (α'/2)(1 + e^{−(4/3)A√(3(1−α'))}) e^{−√(3(1−α'))}.
  const double a = q.albedo, root = std::sqrt(3 * (1 - a));
  const double jensen = 0.5 * a * (1 + std::exp(-4.0 / 3 * q.mismatch * root)) * std::exp(-root);
  CHECK(flat.local[0] == Approx(fresnel_transmittance_in(1.3, 1.0) * jensen).epsilon(1e-14));
}

TEST_CASE("The error estimate covers the change to a much tighter tolerance", "[lighting]") {
  const std::vector<double> angles = {0, 45, 80, 89.5, 90, 90.5, 100, 135, 180};
  for (double radius : {2.0, 10.0, 300.0}) {
    for (double eta : {1.0, 1.3, 2.0}) {
      const Medium m{1.0, 0.01, eta};
      const LitProfile loose = lit_profile(m, radius, angles, tolerance_of(1e-6));
      const LitProfile tight = lit_profile(m, radius, angles, tolerance_of(1e-10));
      for (std::size_t i = 0; i < angles.size(); ++i) {
        INFO("R0 " << radius << " eta " << eta << " gamma " << angles[i]);
        CHECK(std::fabs(loose.exact[i] - tight.exact[i]) <=
              loose.exact_error[i] + tight.exact_error[i]);
        // Tolerance 1e-6 promises that much where B is 1e-3 of its peak; the target is
        // set from the flat surface's peak, within a factor 2 of the sphere's here.
        CHECK(loose.exact_error[i] <= 2 * 1e-6 * 1e-3 * tight.peak);
      }
    }
  }
}

TEST_CASE("lit refuses bad input, naming the parameter", "[lighting]") {
  const Medium m{1.0, 0.01, 1.3};
  auto parameter_of = [](auto call) {
    try {
      call();
    } catch (const ParameterError& e) {
      return e.parameter();
    }
    return std::string("none");
  };
  CHECK(parameter_of([&] { lit_profile(m, 10, {-1}); }) == "angle");
  CHECK(parameter_of([&] { lit_profile(m, 10, {180.5}); }) == "angle");
  CHECK(parameter_of([&] { lit_profile(m, 10, {NAN}); }) == "angle");
  CHECK(parameter_of([&] { lit_profile(m, 0.5, {0}); }) == "radius");
  CHECK(parameter_of([&] { lit_profile({1, 0.01, 2.5}, 10, {0}); }) == "eta");
  CHECK(parameter_of([&] { lit_profiles({m, {1, 0.01, 1.4}}, 10, {0}); }) == "eta");
  CHECK(parameter_of([&] { lit_profile(m, 10, {0}, tolerance_of(1e-20)); }) == "tolerance");
}

TEST_CASE("lit agrees with the independent light-centred quadrature", "[lighting][reference]") {
  const auto cases = test::load_lit_reference(test::default_lit_reference_path());
  REQUIRE(cases.size() >= 6);
  for (const test::LitReferenceCase& c : cases) {
    const LitProfile p = lit_profile(c.medium, c.radius_mm, c.angle_deg);
    double peak = 0;
    for (double v : c.exact)
      if (!std::isnan(v)) peak = std::max(peak, v);
    std::size_t scored = 0;
    for (std::size_t i = 0; i < c.angle_deg.size(); ++i) {
      INFO(c.name << " gamma " << c.angle_deg[i]);
      // Rows the generator itself resolves to 1e-8 or better, where B is at least 1e-3 of
      // its peak: issue #11's contract there is 1e-6 relative (lit's own target 1e-7).
      if (!(c.estimated_relative_error[i] <= 1e-8)) continue;
      const std::vector<std::pair<double, double>> columns = {
          {c.exact[i], p.exact[i]}, {c.dipole[i], p.dipole[i]},
          {c.chord_dipole[i], p.chord_dipole[i]}, {c.local[i], p.local[i]}};
      for (const auto& [reference, value] : columns) {
        if (std::isnan(reference) || reference < 1e-3 * peak) continue;
        CHECK(std::fabs(value - reference) <= 1e-6 * reference);
        ++scored;
      }
      // The error estimate is honest where the reference is far more accurate than it.
      if (!std::isnan(c.exact[i]))
        CHECK(std::fabs(p.exact[i] - c.exact[i]) <=
              p.exact_error[i] + 2 * c.estimated_relative_error[i] * c.exact[i]);
    }
    CHECK(scored >= c.angle_deg.size());
  }
}
