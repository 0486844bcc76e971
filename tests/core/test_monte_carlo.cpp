// The Monte Carlo reference: its random numbers, its bookkeeping, and its physics against
// radiative-transport results and, where diffusion holds, the diffusion solutions.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "cli/arguments.h"
#include "cli/commands.h"
#include "lighting/distant_light.h"
#include "halfspace_reference.h"
#include "lit_reference.h"
#include "monte_carlo.h"
#include "parameter_error.h"

using namespace sss;

namespace {

// Statistical checks: |estimate − truth| ≤ 4 standard errors (4σ: a 6e-5 chance for a
// correct code with a fresh seed; the seeds are fixed, so a pass is reproducible).
constexpr double kSigmas = 4;

McOptions half_space(double albedo, double eta, std::uint64_t photons) {
  McOptions o;
  o.sigma_s_per_mm = albedo;  // σt = 1 mm^-1
  o.sigma_a_per_mm = 1 - albedo;
  o.eta = eta;
  o.radius_mm = INFINITY;
  o.photons = photons;
  o.ring_edges_mm = {0, 1, 2, 5, 10};
  return o;
}

McOptions distant_light(double radius, std::vector<double> angles_deg, double width_deg,
                        std::uint64_t photons) {
  McOptions o;
  o.light = McLight::directional;
  o.radius_mm = radius;
  o.ring_angles_deg = std::move(angles_deg);
  o.ring_width_deg = width_deg;
  o.photons = photons;
  return o;
}

// The fraction of the incident power leaving through ring i (distant light: of the power
// on the projected disk, π R0² per unit irradiance).
double ring_fraction(const McOptions& o, const McResult& r, std::size_t i) {
  const double power = o.light == McLight::directional ? M_PI * o.radius_mm * o.radius_mm : 1;
  return r.exitance[i].value * ring_area_mm2(o.radius_mm, r.ring_inner_mm[i], r.ring_outer_mm[i]) / power;
}

// For rings that tile the whole sphere, and no interaction cap reached.
void check_energy_and_tiling(const McOptions& o, const McResult& r) {
  CHECK(r.photons == o.photons);
  CHECK(r.lost.value == 0);
  const double total = r.reflected.value + r.absorbed.value + r.specular.value + r.lost.value;
  // Roulette is unbiased: only its fluctuation separates the sum from 1.
  CHECK(std::fabs(total - 1) <= kSigmas * r.roulette_balance.standard_error + 1e-12);
  CHECK(std::fabs(r.roulette_balance.value) <= kSigmas * r.roulette_balance.standard_error);
  // Every exit lies in one ring: ring weights add up to the reflectance (sums in other orders).
  double rings = 0;
  for (std::size_t i = 0; i < r.exitance.size(); ++i) rings += ring_fraction(o, r, i);
  CHECK(rings == Approx(r.reflected.value).epsilon(1e-12));
}

// Unpolarised Fresnel reflectance from air into η at incidence cosine μ, written out from
// PHYSICS.md §7 independently of the walk's.
double fresnel_reflectance_into(double eta, double mu) {
  const double sin_t = std::sqrt(1 - mu * mu) / eta, cos_t = std::sqrt(1 - sin_t * sin_t);
  const double rs = (mu - eta * cos_t) / (mu + eta * cos_t);
  const double rp = (eta * mu - cos_t) / (eta * mu + cos_t);
  return 0.5 * (rs * rs + rp * rp);
}

// The specular fraction of a collimated beam filling a sphere's projected disk: the disk
// point at radius R0 sqrt(1 − μ²) meets the surface at incidence cosine μ, and the disk's
// area element is 2μ dμ, so it is ∫₀¹ 2μ Fr(μ) dμ (0.061132 at η = 1.3). Composite Simpson:
// Fr is analytic on [0, 1] for η > 1, and 2000 intervals leave an error near 1e-13.
double disk_averaged_fresnel(double eta) {
  const int n = 2000;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double mu = double(i) / n, f = 2 * mu * fresnel_reflectance_into(eta, mu);
    sum += f * (i == 0 || i == n ? 1 : i % 2 ? 4 : 2);
  }
  return sum / (3.0 * n);
}

// What tests/data/lit_mc_reference.csv says in its '#' lines (the shared reader reads its
// rows): each case's medium and sphere, and its diffuse and absorbed fractions.
struct LitMcHeader {
  McOptions options;
  McEstimate diffuse, absorbed;
};

std::map<std::string, LitMcHeader> lit_mc_headers(const std::string& path) {
  std::ifstream in(path);
  std::map<std::string, LitMcHeader> headers;
  LitMcHeader* current = nullptr;
  for (std::string line; std::getline(in, line) && line.rfind("#", 0) == 0;) {
    char name[64];
    double sigma_s, sigma_a, eta, radius;
    if (std::sscanf(line.c_str(), "# %63[^:]: sigma_s=%lf (isotropic, g=0) sigma_a=%lf eta=%lf R0=%lf mm",
                    name, &sigma_s, &sigma_a, &eta, &radius) == 5) {
      current = &headers[name];
      McOptions& o = current->options;
      o.light = McLight::directional;
      o.sigma_s_per_mm = sigma_s;
      o.sigma_a_per_mm = sigma_a;
      o.eta = eta;
      o.radius_mm = radius;
    } else if (const std::size_t at = line.find("diffuse "); current && at != std::string::npos) {
      McEstimate &d = current->diffuse, &a = current->absorbed;
      REQUIRE(std::sscanf(line.c_str() + at, "diffuse %lf +- %lf, absorbed %lf +- %lf", &d.value,
                          &d.standard_error, &a.value, &a.standard_error) == 4);
    }
  }
  return headers;
}
struct CliRun {
  int status;
  std::string out, err;
};

CliRun run_mc_command(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  std::vector<std::string> all = {"mc", "--sigma-s", "1", "--sigma-a", "0.01", "--photons", "2000"};
  all.insert(all.end(), args.begin(), args.end());
  const int status = cli::run(all, out, err);
  return {status, out.str(), err.str()};
}

}  // namespace

TEST_CASE("Philox4x32-10 gives Random123's known answers", "[mc]") {
  sss_u32 out[4];
  sss_philox4x32_10(0, 0, 0, 0, 0, 0, out);
  CHECK(out[0] == 0x6627e8d5u);
  CHECK(out[1] == 0xe169c58du);
  CHECK(out[2] == 0xbc57ac4cu);
  CHECK(out[3] == 0x9b00dbd8u);
  sss_philox4x32_10(~0u, ~0u, ~0u, ~0u, ~0u, ~0u, out);
  CHECK(out[0] == 0x408f276du);
  CHECK(out[3] == 0x6d5451fdu);
  sss_philox4x32_10(0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u, 0xa4093822u, 0x299f31d0u, out);
  CHECK(out[0] == 0xd16cfe09u);
  CHECK(out[1] == 0x94fdccebu);
  CHECK(out[2] == 0x5001e420u);
  CHECK(out[3] == 0x24126ea1u);
}

TEST_CASE("Monte Carlo: uniforms lie in (0, 1) with the right mean", "[mc]") {
  sss_rng r;
  sss_rng_init(&r, 12345, 1, 0);
  double sum = 0, lo = 1, hi = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = sss_uniform(&r);
    sum += u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  CHECK(lo > 0);
  CHECK(hi < 1);
  CHECK(std::fabs(sum / n - 0.5) < kSigmas * std::sqrt(1.0 / 12 / n));
}

TEST_CASE("Monte Carlo: energy is conserved and a run is reproducible", "[mc]") {
  McOptions o;
  o.radius_mm = 5;
  o.photons = 40000;
  o.ring_edges_mm = {0, 1, 3, 5, 10, M_PI * 5};
  const McResult r = mc_estimate(o, mc_run_cpu(o));
  check_energy_and_tiling(o, r);
  // The same photons in two runs, merged, are the same photons in one.
  McOptions a = o, b = o;
  a.photons = 15000;
  b.first_photon = 15000;
  b.photons = o.photons - 15000;
  McTally split = mc_run_cpu(a);
  split.merge(mc_run_cpu(b));
  const McResult s = mc_estimate(o, split);
  CHECK(s.reflected.value == Approx(r.reflected.value).epsilon(1e-12));  // sums in other orders
  CHECK(s.exitance[1].value == Approx(r.exitance[1].value).epsilon(1e-12));
}

TEST_CASE("Monte Carlo: ring areas tile the sphere and the plane", "[mc]") {
  CHECK(ring_area_mm2(3, 0, M_PI * 3) == Approx(4 * M_PI * 9).epsilon(1e-14));
  CHECK(ring_area_mm2(INFINITY, 1, 2) == Approx(3 * M_PI).epsilon(1e-15));
  // A thin ring far from the pole: 2π R0 sin(θ) ds.
  CHECK(ring_area_mm2(10, 10, 10.001) == Approx(2 * M_PI * 10 * std::sin(1.00005) * 0.001).epsilon(1e-9));
}

TEST_CASE("Monte Carlo: half-space diffuse reflectance against radiative transport",
          "[mc][reference]") {
  // tests/data/halfspace_reference.csv (tests/data/make_halfspace_reference.py, mpmath):
  // Chandrasekhar's plane albedo 1 − H(1)√(1−ϖ) for the matched boundary, and the
  // half-space coupled to an unpolarised Fresnel interface for η = 1.33, 1.4, 1.5, each
  // checked there against a discrete-ordinates solution. Diffuse only, as our `reflected`.
  int checked = 0;
  for (const test::HalfSpaceReflectance& ref : test::halfspace_reference()) {
    const double a = ref.albedo;
    if (a != 0.5 && a != 0.9 && a != 0.99) continue;  // a low, a middle, a high albedo
    const McOptions o = half_space(a, ref.eta, 100000);
    const McResult r = mc_estimate(o, mc_run_cpu(o));
    INFO("albedo " << a << " eta " << ref.eta << ": MC " << r.reflected.value << " +- "
                   << r.reflected.standard_error << ", reference " << ref.total_diffuse_reflectance);
    CHECK(std::fabs(r.reflected.value - ref.total_diffuse_reflectance) <=
          kSigmas * r.reflected.standard_error + ref.uncertainty);
    ++checked;
  }
  CHECK(checked == 12);  // three albedos for each of four indices
}

TEST_CASE("Monte Carlo: Giovanelli's half-space reflectance for eta = 1.5", "[mc][reference]") {
  // Giovanelli 1955 (Optica Acta 2, 153), as tabulated in the MCML manual (Wang & Jacques
  // 1992, Table 6.2): semi-infinite medium, μa = 10, μs = 90 cm^-1, isotropic scattering,
  // n = 1.5, normal incidence: total reflectance 0.2600, the specular 0.04 included.
  const McOptions o = half_space(0.9, 1.5, 200000);
  const McResult r = mc_estimate(o, mc_run_cpu(o));
  INFO("MC " << r.reflected.value + r.specular.value << " +- " << r.reflected.standard_error);
  CHECK(r.specular.value == Approx(0.04).epsilon(1e-12));
  // 0.2600 is given to four digits: ±5e-5 of rounding beside the statistics.
  CHECK(std::fabs(r.reflected.value + r.specular.value - 0.2600) <= kSigmas * r.reflected.standard_error + 5e-5);
}

TEST_CASE("Monte Carlo: far from the source at high albedo, diffusion is within a few percent",
          "[mc]") {
  // σs' = 1, σa = 0.01 mm^-1 (albedo 0.99): at s ≥ 4 mm = 4 transport lengths the
  // diffusion approximation is good; the exact sphere solution is the diffusion answer
  // for the sphere, and a few percent is what diffusion theory promises there.
  McOptions o;
  o.radius_mm = 20;
  o.photons = 400000;
  o.ring_edges_mm = {4, 6, 8, 10, 14};
  const McResult r = mc_estimate(o, mc_run_cpu(o));
  const DiffusionRings d = diffusion_rings(o);
  for (std::size_t i = 0; i < r.exitance.size(); ++i) {
    INFO("ring " << i << ": MC " << r.exitance[i].value << " +- " << r.exitance[i].standard_error
                 << ", exact " << d.exact[i] << ", dipole " << d.dipole[i]);
    CHECK(std::fabs(r.exitance[i].value / d.exact[i] - 1) <=
          0.06 + kSigmas * r.exitance[i].standard_error / d.exact[i]);
  }
}

TEST_CASE("Monte Carlo: bad options name themselves", "[mc]") {
  McOptions o;
  o.ring_edges_mm = {0, 1};
  o.batches = 1;
  CHECK_THROWS_AS(validate(o), ParameterError);
  o.batches = 10;
  o.ring_edges_mm = {0, 100};  // past π R0 = 31.4 mm
  CHECK_THROWS_WITH(validate(o), Catch::Contains("distance"));
  o.ring_edges_mm = {0, 1};
  o.radius_mm = INFINITY;
  o.sigma_a_per_mm = 0;
  CHECK_THROWS_WITH(validate(o), Catch::Contains("no finite mean"));
}

TEST_CASE("Monte Carlo under a distant light: the entry is uniform on the disk and obeys Snell",
          "[mc][directional]") {
  // The entry routine alone, on its own random numbers: a uniform disk point (so the
  // entries are symmetric about the axis), the sphere point above it, a refracted ray.
  const double radius = 3, eta = 1.4;
  const int n = 100000;
  int entered = 0;
  double sum_x = 0, sum_y = 0, sum_x2_minus_y2 = 0, worst = 0, lowest_nz = 1, lowest_cos_t = 1;
  for (int i = 0; i < n; ++i) {
    sss_rng rng;
    sss_rng_init(&rng, std::uint64_t(i), 7, 0);
    sss_mc_ray ray;
    if (!sss_mc_directional_entry(radius, eta, &rng, &ray)) continue;
    ++entered;
    const double nx = ray.x / radius, ny = ray.y / radius, nz = ray.z / radius;
    // Snell: sin θt = sin θi / η, sin θi = |n × z|, and u in the plane of n and z.
    const double sin_t = std::hypot(ray.uy * nz - ray.uz * ny, ray.uz * nx - ray.ux * nz,
                                    ray.ux * ny - ray.uy * nx);
    for (const double e : {std::hypot(ray.x, ray.y, ray.z) / radius - 1,
                           std::hypot(ray.ux, ray.uy, ray.uz) - 1, sin_t - std::hypot(nx, ny) / eta,
                           ray.ux * ny - ray.uy * nx})
      worst = std::max(worst, std::fabs(e));
    lowest_nz = std::min(lowest_nz, nz);
    lowest_cos_t = std::min(lowest_cos_t, -(ray.ux * nx + ray.uy * ny + ray.uz * nz));
    sum_x += ray.x;
    sum_y += ray.y;
    sum_x2_minus_y2 += ray.x * ray.x - ray.y * ray.y;
  }
  CHECK(worst < 1e-14);  // on the sphere, unit length, Snell's law: rounding only
  CHECK(lowest_nz >= 0);  // on the lit hemisphere ...
  // ... heading in, at least as steeply as the critical angle: cos θt ≥ sqrt(1 − 1/η²).
  CHECK(lowest_cos_t >= std::sqrt(1 - 1 / (eta * eta)) - 1e-12);
  // Symmetry about the axis: ⟨x⟩ = ⟨y⟩ = ⟨x² − y²⟩ = 0 within kSigmas standard errors.
  // The entries are the disk's uniform points thinned towards the rim by Fresnel, so
  // Var x ≤ R0²/4 (the uniform disk's), and |x² − y²| ≤ R0².
  const double root_n = std::sqrt(double(entered));
  CHECK(std::fabs(sum_x / entered) < kSigmas * 0.5 * radius / root_n);
  CHECK(std::fabs(sum_y / entered) < kSigmas * 0.5 * radius / root_n);
  CHECK(std::fabs(sum_x2_minus_y2 / entered) < kSigmas * radius * radius / root_n);
  CHECK(entered > 0.9 * n);  // η = 1.4 reflects about 7 % of a filled disk
  // At η = 1 nothing reflects or bends: every photon enters along −z, and the entries are
  // the disk's uniform points, ρ²/R0² uniform on (0, 1): mean 1/2, variance 1/12.
  double sum_rho2 = 0, bent = 0;
  int reflected = 0;
  for (int i = 0; i < n; ++i) {
    sss_rng rng;
    sss_rng_init(&rng, std::uint64_t(i), 7, 0);
    sss_mc_ray ray{};
    reflected += !sss_mc_directional_entry(radius, 1.0, &rng, &ray);
    sum_rho2 += (ray.x * ray.x + ray.y * ray.y) / (radius * radius);
    bent = std::max(bent, std::hypot(ray.ux, ray.uy, ray.uz + 1));
  }
  CHECK(reflected == 0);
  CHECK(bent < 1e-15);
  CHECK(std::fabs(sum_rho2 / n - 0.5) < kSigmas * std::sqrt(1.0 / 12 / n));
}

TEST_CASE("Monte Carlo under a distant light: the sampled specular reflection is the "
          "disk-averaged Fresnel reflectance",
          "[mc][directional]") {
  for (const double eta : {1.3, 1.5}) {
    // Strong absorption (albedo 0.01) ends the walks within a few steps: many photons fast.
    McOptions o = distant_light(5, {90}, 180, 1000000);
    o.sigma_s_per_mm = 0.1;
    o.sigma_a_per_mm = 10;
    o.eta = eta;
    const McResult r = mc_estimate(o, mc_run_cpu(o));
    const double exact = disk_averaged_fresnel(eta);
    INFO("eta " << eta << ": sampled " << r.specular.value << " +- " << r.specular.standard_error
                << ", exact " << exact);
    // Against the normal-incidence value the sampled mean is several times larger: a walk
    // that ignored the incidence angle would fail this by tens of standard errors.
    CHECK(std::fabs(r.specular.value - exact) <= kSigmas * r.specular.standard_error);
    CHECK(r.specular.standard_error < 0.01 * exact);  // so the check means something
  }
}

TEST_CASE("Monte Carlo under a distant light: energy is conserved per photon on the disk",
          "[mc][directional]") {
  McOptions o = distant_light(5, {}, 2, 40000);
  for (int i = 0; i <= 90; ++i) o.ring_angles_deg.push_back(2.0 * i);  // rings tile [0, 180]
  o.eta = 1.4;
  o.sigma_a_per_mm = 0.05;
  const McResult r = mc_estimate(o, mc_run_cpu(o));
  check_energy_and_tiling(o, r);  // half rings at the poles: π R0²/area is the normalisation
  // Photon by photon, what enters is reflected, absorbed, lost or rouletted: to rounding
  // (a few ε per interaction over at most a few thousand interactions).
  const sss_mc_setup setup = mc_setup(o);
  for (std::uint64_t i = 0; i < 2000; ++i) {
    const sss_mc_photon p = sss_mc_trace(&setup, i);
    CHECK(p.exit_weight + p.absorbed + p.lost + p.specular - p.roulette == Approx(1).margin(1e-12));
  }
  // Without absorption nothing is lost and there is no roulette: all that enters leaves,
  // photon by photon, so reflected = 1 − specular to rounding, not just statistically.
  o.sigma_a_per_mm = 0;
  const McResult lossless = mc_estimate(o, mc_run_cpu(o));
  CHECK(lossless.absorbed.value == 0);
  CHECK(lossless.reflected.value + lossless.specular.value == Approx(1).epsilon(1e-12));
  CHECK(lossless.specular.value > 0.05);  // η = 1.4 reflects about 7 %: the split is real
}

TEST_CASE("Monte Carlo under a distant light: overlapping rings count an exit in each",
          "[mc][directional]") {
  // The same seed gives the same photons: rings [0, 10] against [0, 5] + [5, 10], and the
  // overlapping [0, 5], [2.5, 7.5], [5, 10] against both.
  const McOptions wide = distant_light(5, {5}, 10, 20000);
  const McOptions halves = distant_light(5, {2.5, 7.5}, 5, 20000);
  const McOptions overlapping = distant_light(5, {2.5, 5, 7.5}, 5, 20000);
  const McResult w = mc_estimate(wide, mc_run_cpu(wide));
  const McResult h = mc_estimate(halves, mc_run_cpu(halves));
  const McResult v = mc_estimate(overlapping, mc_run_cpu(overlapping));
  const double h0 = ring_fraction(halves, h, 0), h1 = ring_fraction(halves, h, 1);
  CHECK(h0 > 0);
  CHECK(h1 > 0);
  // Rounding only: the same sums in other orders and normalisations.
  CHECK(ring_fraction(wide, w, 0) == Approx(h0 + h1).epsilon(1e-12));
  CHECK(ring_fraction(overlapping, v, 0) == Approx(h0).epsilon(1e-12));
  CHECK(ring_fraction(overlapping, v, 2) == Approx(h1).epsilon(1e-12));
  const double middle = ring_fraction(overlapping, v, 1);
  CHECK(middle > 0);
  CHECK(middle < h0 + h1);
  // Rings clip at the poles: around 0 and 180 degrees only half a width lies on the sphere.
  CHECK(v.ring_inner_mm[0] == 0);
  const McOptions poles = distant_light(5, {0, 180}, 4, 1);
  const McRings rings = mc_rings(poles);
  CHECK(rings.inner_mm[0] == 0);
  CHECK(rings.outer_mm[0] == Approx(5 * 2 * M_PI / 180).epsilon(1e-15));
  CHECK(rings.inner_mm[1] == Approx(5 * 178 * M_PI / 180).epsilon(1e-15));
  CHECK(rings.outer_mm[1] == Approx(5 * M_PI).epsilon(1e-15));
}

TEST_CASE("Monte Carlo under a distant light: the dark side gets little", "[mc][directional]") {
  // σs' = 1, σa = 0.01 mm^-1, η = 1.3, R0 = 10 mm (the paper's medium; 10 transport lengths).
  const McOptions o = distant_light(10, {0, 45, 90, 135, 180}, 20, 100000);
  const McResult r = mc_estimate(o, mc_run_cpu(o));
  std::ostringstream rings;
  for (std::size_t i = 0; i < r.exitance.size(); ++i)
    rings << o.ring_angles_deg[i] << ": " << r.exitance[i].value << " +- " << r.exitance[i].standard_error << "\n";
  INFO(rings.str());
  // Exitance falls from the lit pole to the dark one, each step far beyond the statistics.
  for (std::size_t i = 0; i + 1 < r.exitance.size(); ++i)
    CHECK(r.exitance[i].value - r.exitance[i + 1].value >
          kSigmas * std::hypot(r.exitance[i].standard_error, r.exitance[i + 1].standard_error));
  // Light reaches the dark pole only by diffusing half way round: the exact diffusion
  // solution puts 1.3 % of the lit pole's exitance there; 3 % allows for transport's
  // surplus near the terminator (grazing entries) and the statistics, and is still far
  // from a sphere lit from the wrong side or at the pole only.
  CHECK(r.exitance.back().value < 0.03 * r.exitance.front().value);
  // The dark hemisphere's share of the reflected power: 6.8 % for the exact diffusion
  // solution; under 15 % (twice that) whatever transport adds past the terminator.
  const McOptions halves = distant_light(10, {45, 135}, 90, 100000);
  const McResult s = mc_estimate(halves, mc_run_cpu(halves));
  CHECK(ring_fraction(halves, s, 1) < 0.15 * s.reflected.value);
  CHECK(ring_fraction(halves, s, 0) + ring_fraction(halves, s, 1) == Approx(s.reflected.value).epsilon(1e-12));
}

TEST_CASE("Monte Carlo under a distant light: the diffusion columns are B/E0 averaged over rings",
          "[mc][directional]") {
  // A narrow ring's average is the profile at its centre, to the ring's curvature term:
  // the relative second difference over a width w is about (w/2)²/6 · B''/B.
  McOptions o = distant_light(10, {30, 60, 120}, 0.01, 1);
  const DiffusionRings d = diffusion_rings(o);
  const LitProfile p = lit_profile({1, 0.01, 1.3}, 10, o.ring_angles_deg);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(d.exact[i] == Approx(p.exact[i]).epsilon(1e-7));
    CHECK(d.dipole[i] == Approx(p.dipole[i]).epsilon(1e-7));
  }
  // g ≠ 0: the diffusion models see only σs' (the options' sigma_s), not g.
  McOptions g = o;
  g.g = 0.5;
  const DiffusionRings dg = diffusion_rings(g);
  for (std::size_t i = 0; i < 3; ++i) CHECK(dg.exact[i] == Approx(d.exact[i]).epsilon(1e-12));
}

TEST_CASE("Monte Carlo under a distant light: bad options name themselves", "[mc][directional]") {
  McOptions o = distant_light(INFINITY, {0, 90}, 2, 100);
  CHECK_THROWS_WITH(validate(o), Catch::Contains("radius = inf") && Catch::Contains("half-space"));
  o.radius_mm = 10;
  CHECK_NOTHROW(validate(o));
  o.ring_angles_deg = {0, 190};
  CHECK_THROWS_WITH(validate(o), Catch::Contains("angles = 190 degrees") && Catch::Contains("[0, 180 degrees]"));
  o.ring_angles_deg = {90, 45};
  CHECK_THROWS_WITH(validate(o), Catch::Contains("increasing"));
  o.ring_angles_deg = {};
  CHECK_THROWS_WITH(validate(o), Catch::Contains("angles"));
  o.ring_angles_deg = {90};
  o.ring_width_deg = 0;
  CHECK_THROWS_WITH(validate(o), Catch::Contains("ring-width = 0 degrees"));
}

TEST_CASE("mc --light directional: bad input exits 2 naming the option", "[mc][directional][cli]") {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--radius", "10", "--light", "sideways", "--samples", "3"}, "--light: 'sideways' is not one of pencil, directional"},
      {{"--radius", "inf", "--light", "directional", "--samples", "3"}, "radius = inf mm is outside the valid range"},
      {{"--radius", "10", "--light", "directional", "--samples", "3", "--ring-width", "0"}, "ring-width = 0 degrees is outside the valid range [0.001, 180 degrees] (--ring-width)"},
      {{"--radius", "10", "--light", "directional", "--samples", "3", "--ring-width", "200"}, "ring-width = 200 degrees"},
      {{"--radius", "10", "--light", "directional", "--angles", "0,90,190"}, "angles = 190 degrees is outside the valid range [0, 180 degrees] (--angles)"},
      {{"--radius", "10", "--light", "directional", "--angles", "-1,90"}, "angles = -1 degrees"},
      {{"--radius", "10", "--light", "directional", "--angles", "90,45"}, "increasing angles"},
      {{"--radius", "10", "--light", "directional", "--samples", "1"}, "samples = 1 is outside the valid range [2, 1e5]"},
      {{"--radius", "10", "--light", "directional"}, "give either --angles or --samples"},
      {{"--radius", "10", "--light", "directional", "--samples", "3", "--max-distance", "5"}, "not --distances or --max-distance"},
      {{"--radius", "10", "--angles", "0,90"}, "--angles and --ring-width go with --light directional"},
  };
  for (const auto& [args, message] : cases) {
    const CliRun r = run_mc_command(args);
    INFO("args: " << cli::quote_command_line(args) << "\nstderr: " << r.err);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK_THAT(r.err, Catch::StartsWith("sss-explorer mc: ") && Catch::Contains(message));
  }
}

TEST_CASE("mc --light directional prints rings of gamma with the diffusion columns",
          "[mc][directional][cli]") {
  const CliRun r = run_mc_command({"--radius", "10", "--light", "directional", "--samples", "7",
                                   "--ring-width", "4"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  std::istringstream in(r.out);
  std::vector<std::string> comments, rows;
  std::string header;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) == 0) comments.push_back(line);
    else if (header.empty()) header = line;
    else rows.push_back(line);
  }
  CHECK(header == "angle_deg,mc,mc_stderr,exact,dipole,model");
  REQUIRE(rows.size() == 7);
  const char* angles[] = {"0", "30", "60", "90", "120", "150", "180"};
  for (std::size_t i = 0; i < 7; ++i) {
    INFO(rows[i]);
    CHECK(rows[i].rfind(std::string(angles[i]) + ",", 0) == 0);
    CHECK(rows[i].find(",,") == std::string::npos);  // every column filled
  }
  const std::string all = r.out;
  CHECK_THAT(all, Catch::Contains("# light: directional") && Catch::Contains("ring width = 4 degrees") &&
                      Catch::Contains("fraction of the power on the disk") &&
                      Catch::Contains("specular reflection at entry (Fresnel, sampled) = ") &&
                      Catch::Contains("absorbed fraction = ") && Catch::Contains("photons/s"));
  // The default light is the pencil beam, its columns as before.
  const CliRun pencil = run_mc_command({"--radius", "10", "--samples", "2", "--max-distance", "4"});
  REQUIRE(pencil.status == 0);
  CHECK_THAT(pencil.out, Catch::Contains("\ndistance_mm,mc,mc_stderr,exact,dipole,model\n") &&
                             Catch::Contains("(Fresnel, exact)") && !Catch::Contains("light:"));
}

TEST_CASE("Monte Carlo under a distant light against an independent numpy Monte Carlo",
          "[mc][directional][reference]") {
  // tests/data/lit_mc_reference.csv (tests/data/make_lit_mc_reference.py): the same physics
  // in numpy, sharing no code, 2e7 and 1e7 photons. Ours with 1e6 a case; combined standard
  // errors of two independent estimates: |z| < 4.5 per ring (1 in 15 000 for a Gaussian;
  // errors from 40 and 20 batches have slightly heavier tails), and Σ z² under the 99.9 %
  // point of χ² for the rings (≈ n + 3.1 √(2n) + 4), so many small shifts cannot hide.
  const std::string path = test::default_lit_mc_reference_path();
  const std::vector<test::LitMonteCarloCase> cases = test::load_lit_mc_reference(path);
  const std::map<std::string, LitMcHeader> headers = lit_mc_headers(path);
  REQUIRE(cases.size() == 2);  // the paper's medium and Skin1's red channel
  for (const test::LitMonteCarloCase& c : cases) {
    REQUIRE(headers.count(c.name));
    REQUIRE(c.mc.size() == 19);  // 0, 10, ..., 180 degrees
    McOptions o = headers.at(c.name).options;
    o.photons = 1000000;
    o.batches = 40;
    o.ring_angles_deg = c.angle_deg;
    o.ring_width_deg = c.ring_hi_deg[1] - c.ring_lo_deg[1];
    const McResult r = mc_estimate(o, mc_run_cpu(o));
    double chi2 = 0;
    for (std::size_t i = 0; i < c.mc.size(); ++i) {
      // The same rings: ours, clipped at the poles, in degrees.
      CHECK(r.ring_inner_mm[i] / o.radius_mm * (180 / M_PI) == Approx(c.ring_lo_deg[i]).margin(1e-12));
      CHECK(r.ring_outer_mm[i] / o.radius_mm * (180 / M_PI) == Approx(c.ring_hi_deg[i]).margin(1e-12));
      const McEstimate& e = r.exitance[i];
      const double z = (e.value - c.mc[i]) / std::hypot(e.standard_error, c.mc_stderr[i]);
      INFO(c.name << " ring " << c.angle_deg[i] << ": ours " << e.value << " +- " << e.standard_error
                  << ", reference " << c.mc[i] << " +- " << c.mc_stderr[i] << ", z = " << z);
      CHECK(std::fabs(z) < 4.5);
      chi2 += z * z;
    }
    const double n = double(c.mc.size());
    INFO(c.name << ": chi-square " << chi2 << " over " << n << " rings");
    CHECK(chi2 < n + 3.1 * std::sqrt(2 * n) + 4);
    const LitMcHeader& h = headers.at(c.name);
    for (const auto& [ours, theirs] : {std::pair{r.reflected, h.diffuse}, std::pair{r.absorbed, h.absorbed}}) {
      INFO(c.name << ": ours " << ours.value << " +- " << ours.standard_error << ", reference "
                  << theirs.value << " +- " << theirs.standard_error);
      CHECK(std::fabs(ours.value - theirs.value) < 4.5 * std::hypot(ours.standard_error, theirs.standard_error));
    }
  }
}
