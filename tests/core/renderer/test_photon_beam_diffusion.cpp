// Photon beam diffusion (core/renderer/photon_beam_diffusion.h) against references that
// do not come from the code under test: an independent mpmath evaluation of pbrt-v4's
// formulas (tests/data/make_pbd_reference.py -> pbd_reference.csv), radiative-transport
// tables for the half-space (tests/data/halfspace_reference.csv; Giovanelli 1955),
// Chandrasekhar's first-order albedo, the exact Fresnel equations, and properties of the
// model derived below (symmetries, scaling, far-field asymptotes).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "halfspace_reference.h"
#include "numerics/quadrature.h"
#include "parameter_error.h"
#include "renderer/photon_beam_diffusion.h"

using namespace sss;

namespace {

// ---- Tolerances, each with its reason ----

// C++ double against the 30-digit mpmath evaluation of the same 100 terms: a few ε per
// term (measured ≤ 2.5e-13 on every profile row but two), and exp(−x) turns the rounding
// of x into x·ε. The two exceptions are single scattering at 85° incidence with the exit
// upstream of the beam (values 1e-130 and 1e-199): the scatter points then sit just
// inside the escape cone, where the Fresnel transmission has its square-root edge, so the
// result's sensitivity to the rounding of t1 and cos θo is amplified (measured 2.6e-12
// and 6.4e-12). 2e-11 covers them with a factor of 3.
constexpr double kSameFormulaRelative = 2e-11;
// The totals: our adaptive Kronrod runs at 1e-12 and mpmath's nested quadratures at 18
// digits (est_rel_err ≤ 1e-15 in the file); the Kronrod estimate is not a bound, so
// 1e-10.
constexpr double kTotalRelative = 1e-10;
// Oblique form at normal incidence against the normal form: the same operations except
// the escape root t1 = sqrt(k r²) (oblique) vs r sqrt(k) (normal) and r² assembled as
// x² + y² after a rotation; an ulp of t1 becomes σt·t1·ε ≈ 100ε after exp. 1e-13.
constexpr double kNormalVsObliqueRelative = 1e-13;
// pbrt's FresnelMoment fits against the exact moments: the fits' own error, measured on
// η ∈ [1, 2] (step 0.01) as at most 2.17e-3 (FM1) and 2.21e-3 (FM2), both at η = 1.
constexpr double kFresnelFitAbsolute = 2.5e-3;
// The converged depth rule (PbdDepthRule::converged) against the exact integral: its
// 8-point panels and 16/24-point Laguerre tails were tuned to ~2e-8 (MS) on 1500 random
// geometries at η = 1.3..1.5 (8e-8 at η = 1, where the beam grazes the exit); single
// scattering's sqrt onset at the escape depth leaves ~1e-6 of the total next to the entry
// (1e-5 at η = 1). Bounds ~3× those.
constexpr double kConvergedMultipleRelative = 3e-7;
constexpr double kConvergedSingleRelative = 3e-5;

constexpr double kPi = 3.14159265358979323846;

double rel_diff(double a, double b) { return std::fabs(a / b - 1); }

// The exact unpolarised Fresnel reflectance for light inside a medium of index eta at
// incidence cosine mu going out into index 1 (Born & Wolf's rs, rp), written here apart
// from pbrt's FrDielectric.
double fresnel_inside(double mu, double eta) {
  const double sin_t = eta * std::sqrt(std::fmax(0.0, 1 - mu * mu));
  if (sin_t >= 1) return 1;
  const double cos_t = std::sqrt(1 - sin_t * sin_t);
  const double rs = (eta * mu - cos_t) / (eta * mu + cos_t);
  const double rp = (mu - eta * cos_t) / (mu + eta * cos_t);
  return (rs * rs + rp * rp) / 2;
}

double escape_cosine(double eta) { return eta > 1 ? std::sqrt(1 - 1 / (eta * eta)) : 0; }

// Chandrasekhar's first-order (single-scattering) albedo of a half-space with isotropic
// scattering for a collimated beam refracted in at cosine mu0, here with the exit's
// Fresnel transmission and total internal reflection: a photon scattered at depth z
// escapes along μ with probability (1/(4π)) e^{−σt z/μ} dΩ (1 − R(μ)), and the first
// scatterings lie at t with density σs e^{−σt t}, z = μ0 t, so
//   A1(μ0) = (ρ/2) ∫_{μc}^1 (1 − R(μ)) μ/(μ + μ0) dμ.
// (Matched boundary: (ρ/2)(1 − μ0 ln((1 + μ0)/μ0)), Chandrasekhar, Radiative Transfer
// (1950), the first approximation of diffuse reflection; van de Hulst, Multiple Light
// Scattering (1980).)
double first_order_albedo(double rho, double eta, double mu0) {
  const auto f = [&](double mu) {
    return (1 - fresnel_inside(mu, eta)) * mu / (mu + mu0);
  };
  return rho / 2 * adaptive_kronrod(f, {escape_cosine(eta), 1}, 1e-14).value;
}

// ---- The mpmath reference file ----

struct RefRow {
  std::string name, quantity;
  Medium medium;
  Vec3 w, exit;
  double value = 0, est_rel_err = 0;
};

std::vector<RefRow> load_pbd_reference() {
  std::ifstream in(std::string(SSS_TEST_DATA_DIR) + "/pbd_reference.csv");
  REQUIRE(in);
  std::vector<RefRow> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("case,", 0) == 0) continue;
    std::stringstream ss(line);
    std::vector<std::string> f;
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    REQUIRE(f.size() == 12);
    RefRow r;
    r.name = f[0];
    r.medium = Medium{std::stod(f[1]), std::stod(f[2]), std::stod(f[3])};
    r.quantity = f[4];
    r.w = Vec3{std::stod(f[5]), std::stod(f[6]), std::stod(f[7])};
    r.exit = Vec3{std::stod(f[8]), std::stod(f[9]), 0};
    r.value = std::stod(f[10]);
    r.est_rel_err = std::stod(f[11]);
    rows.push_back(r);
  }
  return rows;
}

const RefRow& find_row(const std::vector<RefRow>& rows, const std::string& name,
                       const std::string& quantity, double r = 0) {
  for (const RefRow& row : rows)
    if (row.name == name && row.quantity == quantity && row.exit.x == r) return row;
  FAIL("no reference row " << name << " " << quantity << " r=" << r);
  return rows.front();
}

}  // namespace

TEST_CASE("pbd: profiles equal an independent mpmath evaluation of pbrt's formulas",
          "[renderer][pbd]") {
  const std::vector<RefRow> rows = load_pbd_reference();
  int checked = 0;
  for (const RefRow& row : rows) {
    double value;
    if (row.quantity == "ms100") {
      value = pbd_multiple_scattering(row.medium, row.exit.x);
    } else if (row.quantity == "ss100") {
      value = pbd_single_scattering(row.medium, row.exit.x);
    } else if (row.quantity == "ms100_oblique") {
      value = pbd_oblique_multiple_scattering(row.medium, row.w, row.exit);
    } else if (row.quantity == "ss100_oblique") {
      value = pbd_oblique_single_scattering(row.medium, row.w, row.exit);
    } else {
      continue;
    }
    INFO(row.name << " " << row.quantity << " w=(" << row.w.x << ", " << row.w.y << ", "
                  << row.w.z << ") exit=(" << row.exit.x << ", " << row.exit.y
                  << "): " << value << " vs " << row.value);
    REQUIRE(row.value > 0);
    CHECK(rel_diff(value, row.value) <= kSameFormulaRelative);
    ++checked;
  }
  // 6 media × 8 distances × 2 parts, and 3 media × 4 incidences × 6 exits × 2 parts.
  CHECK(checked == 96 + 144);
}

TEST_CASE("pbd: rho_eff equals the mpmath totals of the same profiles",
          "[renderer][pbd]") {
  const std::vector<RefRow> rows = load_pbd_reference();
  for (const char* name :
       {"paper", "matched", "low_albedo", "marble_r", "no_absorption", "dense"}) {
    const RefRow& ms = find_row(rows, name, "rho_ms100");
    const RefRow& ss = find_row(rows, name, "rho_ss100");
    INFO(name << ": ms " << pbd_total_multiple_scattering(ms.medium) << " vs " << ms.value
              << ", ss " << pbd_total_single_scattering(ss.medium) << " vs " << ss.value);
    CHECK(rel_diff(pbd_total_multiple_scattering(ms.medium), ms.value) <= kTotalRelative);
    CHECK(rel_diff(pbd_total_single_scattering(ss.medium), ss.value) <= kTotalRelative);
    CHECK(rel_diff(pbd_total_reflectance(ms.medium), ms.value + ss.value) <=
          kTotalRelative);
  }
}

TEST_CASE("pbd: pbrt's 100-sample depth quadrature against the exact depth integral",
          "[renderer][pbd]") {
  // The model itself integrates the dipoles over depth; pbrt's 100 midpoint samples in
  // the exponential's CDF are a quadrature of it. The mpmath file holds both. Measured
  // (worst row over the six media): at σt r = 0.01, next to the entry, where the exact
  // integrands have integrable singularities at t → 0 that midpoints miss, MS 1.02e-2
  // and SS 6.1e-2 (η = 1; 6.5e-3 to 9.9e-3 with a Fresnel boundary) relative; at
  // 0.1 ≤ σt r ≤ 30, MS 8.9e-4 and SS 4.6e-3 (1.3e-3 beyond σt r = 1); the totals
  // MS 2.5e-4 and SS 5.0e-3 (η = 2; 8.4e-5 at η = 1). Bounds about 1.5× these; a wrong
  // weight or rule misses them by far more.
  const std::vector<RefRow> rows = load_pbd_reference();
  int unresolved = 0;
  for (const RefRow& row : rows) {
    if (row.quantity != "ms_exact" && row.quantity != "ss_exact") continue;
    const bool ms = row.quantity == "ms_exact";
    const double sr =
        row.exit.x * (row.medium.sigma_s_per_mm + row.medium.sigma_a_per_mm);
    const double pbrt = ms ? pbd_multiple_scattering(row.medium, row.exit.x)
                           : pbd_single_scattering(row.medium, row.exit.x);
    const double err = rel_diff(pbrt, row.value);
    INFO(row.name << " " << row.quantity << " sigma_t r=" << sr << ": " << pbrt << " vs "
                  << row.value << " (reference error " << row.est_rel_err << ")");
    // The reference must resolve what is measured here (errors down to ~1e-5, a quarter of
    // the finest one below). Single scattering at σt r = 30 (values ~e^{−60}) does not:
    // mpmath's quad reports up to 1e-3 there; those rows are left out, and no other may be.
    if (row.est_rel_err > 1e-9) {
      WARN("reference too coarse, row left out: " << row.name << " " << row.quantity
                                                  << " sigma_t r=" << sr);
      CHECK((!ms && sr > 29));
      ++unresolved;
      continue;
    }
    if (sr < 0.05)
      CHECK(err <= (ms ? 1.5e-2 : 9e-2));
    else
      CHECK(err <= (ms ? 1.3e-3 : 7e-3));
    // More samples approach the exact value: the midpoint rule converges, by at least
    // 7× from 100 to 10^4 samples on every row (measured; not monotonically in n: at
    // σt r = 30, 1000 samples happen to be no better than 100).
    const double finer = ms ? pbd_multiple_scattering(row.medium, row.exit.x, 10000)
                            : pbd_single_scattering(row.medium, row.exit.x, 10000);
    CHECK(rel_diff(finer, row.value) <= err / 4);
  }
  CHECK(unresolved <= 6);  // one σt r = 30 single-scattering row per medium at most
  for (const char* name :
       {"paper", "matched", "low_albedo", "marble_r", "no_absorption", "dense"}) {
    const RefRow& ms = find_row(rows, name, "rho_ms_exact");
    const RefRow& ss = find_row(rows, name, "rho_ss_exact");
    INFO(name);
    CHECK(rel_diff(pbd_total_multiple_scattering(ms.medium), ms.value) <= 4e-4);
    CHECK(rel_diff(pbd_total_single_scattering(ss.medium), ss.value) <= 7.5e-3);
  }
}

TEST_CASE("pbd: the converged depth rule equals mpmath's exact depth integral",
          "[renderer][pbd][converged]") {
  // PbdDepthRule::converged (graded Gauss–Legendre and Gauss–Laguerre in σt' t) against
  // the mpmath file's exact integrals at normal incidence, every row it resolves.
  const std::vector<RefRow> rows = load_pbd_reference();
  double worst_ms = 0, worst_ss = 0;
  int checked = 0;
  for (const RefRow& row : rows) {
    if (row.quantity != "ms_exact" && row.quantity != "ss_exact") continue;
    if (row.est_rel_err > 1e-9) continue;  // the σt r = 30 single-scattering rows
    const bool ms = row.quantity == "ms_exact";
    const PbdParts p =
        pbd_oblique_parts(pbd_constants(row.medium), row.w, row.exit, PbdDepthRule::converged, ms, !ms);
    const double err = rel_diff(ms ? p.multiple : p.single, row.value);
    INFO(row.name << " " << row.quantity << " r=" << row.exit.x << ": " << (ms ? p.multiple : p.single)
                  << " vs " << row.value);
    CHECK(err <= (ms ? kConvergedMultipleRelative : kConvergedSingleRelative));
    (ms ? worst_ms : worst_ss) = std::max(ms ? worst_ms : worst_ss, err);
    ++checked;
  }
  CHECK(checked >= 78);
  WARN("converged depth rule against mpmath: worst MS " << worst_ms << ", SS " << worst_ss);
}

TEST_CASE("pbd: the converged depth rule against the adaptive one at oblique incidence",
          "[renderer][pbd][converged]") {
  // No mpmath rows exist for oblique beams: there the reference is the same integral by
  // adaptive Gauss–Kronrod to 1e-13 (PbdDepthRule::reference), over beams towards, across
  // and away from the exit, from next to the entry (σt' r = 1e-3) to 20 mean free paths,
  // with a Fresnel boundary and without (η = 1 lets the beam graze the surface).
  const std::vector<Medium> media = {{1, 0.01, 1.3}, {1.01, 0.48, 1.3}, {1, 0.1, 1.5}, {1, 0.01, 1.0}};
  for (const Medium& medium : media) {
    const PbdConstants c = pbd_constants(medium);
    for (double mu : {0.9, 0.3}) {  // incidence cosines outside
      const double sin_t = std::sqrt(1 - mu * mu) / medium.eta;
      for (double azimuth : {0.0, 0.5 * kPi, kPi}) {
        const Vec3 w{sin_t * std::cos(azimuth), sin_t * std::sin(azimuth), -std::sqrt(1 - sin_t * sin_t)};
        for (double sr : {1e-3, 0.1, 1.5, 20.0}) {
          const Vec3 exit{sr / c.sigma_t, 0, 0};
          const PbdParts fast = pbd_oblique_parts(c, w, exit, PbdDepthRule::converged, true, true);
          const PbdParts ref = pbd_oblique_parts(c, w, exit, PbdDepthRule::reference, true, true);
          INFO("eta " << medium.eta << " sigma_a " << medium.sigma_a_per_mm << " mu " << mu << " azimuth "
                      << azimuth << " sigma_t r " << sr);
          CHECK(rel_diff(fast.multiple, ref.multiple) <= kConvergedMultipleRelative);
          CHECK(std::fabs(fast.single - ref.single) <=
                kConvergedSingleRelative * (ref.single + ref.multiple));
        }
      }
    }
  }
}

TEST_CASE("pbd: pbrt's rule approaches the converged one as its samples grow",
          "[renderer][pbd][converged]") {
  // pbrt's midpoint rule is another quadrature of the same integral: at 10^5 samples it
  // meets the converged rule to 1e-7 (MS) and 3.5e-7 (SS) here (measured), where at 100
  // samples the two differ by 8e-5..5e-3; 1e-5 leaves the midpoint rule's slow end
  // ((1 − u)^{σtr/σt'} at u → 1) room and still fails a wrong weight or node by far.
  const Medium medium{1, 0.01, 1.3};
  const PbdConstants c = pbd_constants(medium);
  const Vec3 w{0.3, 0.2, -std::sqrt(1 - 0.13)};
  for (double sr : {0.1, 1.0, 5.0}) {
    const Vec3 exit{0, sr / c.sigma_t, 0};
    const PbdParts p = pbd_oblique_parts(c, w, exit, PbdDepthRule::converged, true, true);
    INFO("sigma_t r " << sr);
    CHECK(rel_diff(pbd_oblique_multiple_scattering(medium, w, exit, 100000), p.multiple) <= 1e-5);
    CHECK(rel_diff(pbd_oblique_single_scattering(medium, w, exit, 100000), p.single) <= 1e-5);
    // and the 100-sample rule is pbd_oblique_parts' pbrt rule, bit for bit.
    const PbdParts q = pbd_oblique_parts(c, w, exit, PbdDepthRule::pbrt, true, true);
    CHECK(q.multiple == pbd_oblique_multiple_scattering(medium, w, exit));
    CHECK(q.single == pbd_oblique_single_scattering(medium, w, exit));
  }
}

TEST_CASE("pbd: single scattering integrates to Chandrasekhar's first-order albedo",
          "[renderer][pbd]") {
  // ∫ SS dA over the plane is exactly the first-order albedo of transport theory once the
  // depth integral is exact; the midpoint rule converges to it (measured errors at
  // n = 100 / 1000 / 10000: 8.4e-5 / 1.2e-6 / 1.5e-8 at η = 1, 3.3e-3 / 1.4e-4 / 4.8e-6
  // at η = 1.33, 3.8e-3 / 1.6e-4 at 1.5, 5.0e-3 / 2.2e-4 / 8.0e-6 at η = 2; bounds 1.5×
  // the worst). This checks the exit Fresnel's orientation (light inside going out), the
  // critical-angle cut and the weights.
  for (const double eta : {1.0, 1.33, 1.5, 2.0}) {
    const Medium m{0.9, 0.1, eta};
    const double exact = first_order_albedo(0.9, eta, 1);
    INFO("eta " << eta << ": exact " << exact);
    if (eta == 1) CHECK(exact == Approx(0.9 * (1 - std::log(2.0)) / 2).epsilon(1e-13));
    CHECK(rel_diff(pbd_total_single_scattering(m, 100), exact) <= 7.5e-3);
    CHECK(rel_diff(pbd_total_single_scattering(m, 1000), exact) <= 3.3e-4);
    CHECK(pbd_total_single_scattering(m, 100) < pbd_total_single_scattering(m, 1000));
    CHECK(pbd_total_single_scattering(m, 1000) < exact);
  }
}

TEST_CASE("pbd: rho_eff against radiative transport for the half-space",
          "[renderer][pbd]") {
  // tests/data/halfspace_reference.csv (tests/data/make_halfspace_reference.py, mpmath):
  // total diffuse reflectance of a semi-infinite isotropically scattering medium under a
  // normally incident beam, per unit INCIDENT power without the specular part:
  // Chandrasekhar's 1 − H(1)√(1 − ϖ) for η = 1, the half-space coupled to an unpolarised
  // Fresnel interface for η = 1.33, 1.4, 1.5 (each checked there by discrete ordinates).
  // PBD's ρ_eff is per unit power ENTERING, so the reference is divided by 1 − R_sp.
  // [HCJ13] report PBD within a few per cent of transport; measured here: PBD is always
  // above transport, by 7.5–14.3 % at η = 1, 3.7–9.8 % at η = 1.33, 3.1–9.7 % at 1.4 and
  // 1.4–9.7 % at 1.5, the excess largest at albedos 0.5–0.9 and smallest at high albedo
  // with a mismatched boundary, where it is 1.4–5.5 % (albedo ≥ 0.9, η ≥ 1.33). The
  // bounds are the model's error (not numerics): above, within 15 %, and within 6 % for
  // ϖ ≥ 0.9, η ≥ 1.33.
  int checked = 0;
  for (const test::HalfSpaceReflectance& ref : test::halfspace_reference()) {
    const double a = ref.albedo, eta = ref.eta;
    const double r_sp = std::pow((eta - 1) / (eta + 1), 2);
    const double transport = ref.total_diffuse_reflectance / (1 - r_sp);
    const double pbd = pbd_total_reflectance(Medium{a, 1 - a, eta});
    const double excess = pbd / transport - 1;
    INFO("albedo " << a << " eta " << eta << ": PBD " << pbd << ", transport "
                   << transport << ", excess " << 100 * excess << " %");
    CHECK(excess > 0);
    CHECK(excess < 0.15);
    if (a >= 0.9 && eta >= 1.33) CHECK(excess < 0.06);
    ++checked;
  }
  CHECK(checked == 40);
}

TEST_CASE("pbd: Giovanelli's half-space reflectance for eta = 1.5", "[renderer][pbd]") {
  // Giovanelli 1955 (Optica Acta 2, 153), as tabulated in the MCML manual (Wang & Jacques
  // 1992, Table 6.2): semi-infinite medium, μa = 10, μs = 90 cm^-1, isotropic scattering,
  // n = 1.5, normal incidence: total reflectance 0.2600, the specular 0.04 included.
  // Per unit power entering: (0.2600 − 0.04)/0.96. PBD is 1.9 % above it (measured);
  // the bound, 3 %, is the model's error at this albedo (see the test above).
  const double transport = (0.2600 - 0.04) / 0.96;
  const double pbd = pbd_total_reflectance(Medium{9.0, 1.0, 1.5});  // mm^-1: ×10 of cm^-1
  INFO("PBD " << pbd << ", Giovanelli " << transport);
  CHECK(pbd > transport);
  CHECK(pbd / transport - 1 < 0.03);
}

TEST_CASE("pbd: without absorption", "[renderer][pbd]") {
  // Transport: with σa = 0 everything that enters re-emerges, ρ_eff = 1. The diffusion
  // dipole with this boundary condition and exitance also carries exactly unit flux per
  // source (∫ cPhi φ + cE n·E dA = (1 + 3 FM2)/2 + (1 − 3 FM2)/2 = 1), but PBD adds
  // single scattering on top and κ removes less than that: ρ_eff exceeds 1,
  // measured 1.093 (η = 1), 1.035 (1.3), 1.023 (1.5). A property of the model as pbrt
  // evaluates it.
  for (const double eta : {1.0, 1.3, 1.5}) {
    const Medium m{1.0, 0.0, eta};
    const double rho_eff = pbd_total_reflectance(m);
    INFO("eta " << eta << ": rho_eff " << rho_eff);
    CHECK(rho_eff > 1);
    CHECK(rho_eff < 1.1);
    CHECK(std::isfinite(pbd_multiple_scattering(m, 0)));
    CHECK(std::isfinite(pbd_single_scattering(m, 0)));
  }
  // The far field is the dipole's: with σtr = 0 and κ → 1, each source at depth z gives
  // φ → 2h(z + h)/(4π D r³) and n·E → 2(z + h)/(4π r³), so cPhi φ + cE n·E → (z + h)/(2π
  // r³) (the bracket is cPhi h/D + cE = 1), and r³ MS → ρ'² (⟨z⟩ + h)/(2π) with ⟨z⟩ the
  // mean of pbrt's 100 sample depths. Corrections are O((z/r)²): 2e-5 at r = 1000/σt,
  // 2e-7 at 10^4/σt (measured); 1e-6 at 10^4.
  const Medium m{1.0, 0.0, 1.3};
  const double fm1 = pbrt::fresnel_moment1(1.3), fm2 = pbrt::fresnel_moment2(1.3);
  const double d_g = 1.0 / 3, h = 2 * d_g * (1 + 3 * fm2) / (1 - 2 * fm1);
  double mean_z = 0;
  for (int i = 0; i < 100; ++i) mean_z -= std::log(1 - (i + 0.5) / 100) / 100;
  const double r = 1e4;
  CHECK(rel_diff(r * r * r * pbd_multiple_scattering(m, r), (mean_z + h) / (2 * kPi)) <=
        1e-6);
}

TEST_CASE("pbd: far from the entry the profile decays with Grosjean's sigma_tr",
          "[renderer][pbd]") {
  // Every pole decays like e^{−σtr d}(1 + σtr d)/d³ at large d (PBR eq. 15.27 with the
  // dipole's separation), so d/dr ln MS → −σtr − 3/r + σtr/(1 + σtr r) + O(1/r²), with
  // σtr = sqrt(σa/D_G), D_G = (2σa + σs')/(3σt'²) (Grosjean), not the classical
  // sqrt(3σa σt'). Measured at r = 80/σtr: within 4e-5 (paper medium) and 8e-4 (σa = σs')
  // of Grosjean's; classical is 0.5 % and 22 % away.
  struct Case {
    Medium m;
    double tolerance;
  };
  for (const Case& c :
       {Case{Medium{1, 0.01, 1.3}, 2e-4}, Case{Medium{0.5, 0.5, 1.0}, 3e-3}}) {
    const double sa = c.m.sigma_a_per_mm, st = c.m.sigma_s_per_mm + sa;
    const double sigma_tr =
        std::sqrt(sa / ((2 * sa + c.m.sigma_s_per_mm) / (3 * st * st)));
    const double r = 80 / sigma_tr, dr = 1e-3 * r;
    const double slope = -(std::log(pbd_multiple_scattering(c.m, r + dr)) -
                           std::log(pbd_multiple_scattering(c.m, r - dr))) /
                         (2 * dr);
    const double estimate = slope - 3 / r + sigma_tr / (1 + sigma_tr * r);
    INFO("sigma_tr " << sigma_tr << ", from the profile " << estimate << ", classical "
                     << std::sqrt(3 * sa * st));
    CHECK(rel_diff(estimate, sigma_tr) <= c.tolerance);
    // Single scattering falls much faster: the shortest path entry → scatter point → exit
    // with the exit inside the escape cone is r(η + sqrt(η² − 1)), so SS decays at least
    // like e^{−σt r (η + sqrt(η² − 1))}, times algebraic factors (measured slope ratio
    // 1.03–1.07 at r = 40/σt).
    const double r2 = 40 / st, eta = c.m.eta;
    const double rate = st * (eta + std::sqrt(eta * eta - 1));
    const double ss_slope = -(std::log(pbd_single_scattering(c.m, r2 + 1e-3)) -
                              std::log(pbd_single_scattering(c.m, r2 - 1e-3))) /
                            2e-3;
    CHECK(ss_slope / rate > 1);
    CHECK(ss_slope / rate < 1.1);
    // Where that rate is far above σtr, single scattering is negligible there.
    if (rate > 2 * sigma_tr)
      CHECK(pbd_single_scattering(c.m, r2) < 1e-10 * pbd_multiple_scattering(c.m, r2));
  }
}

TEST_CASE("pbd: similarity and monotonicity", "[renderer][pbd]") {
  // Scaling all coefficients by s and lengths by 1/s scales exitance per area by s²
  // (the model has no other length). By 2, every operation scales exactly in binary.
  const Medium m{1, 0.01, 1.3}, m2{2, 0.02, 1.3};
  for (const double r : {0.0, 0.05, 0.7, 3.0, 20.0}) {
    CHECK(pbd_multiple_scattering(m2, r / 2) ==
          Approx(4 * pbd_multiple_scattering(m, r)).epsilon(1e-15));
    CHECK(pbd_single_scattering(m2, r / 2) ==
          Approx(4 * pbd_single_scattering(m, r)).epsilon(1e-15));
  }
  CHECK(pbd_total_reflectance(m2) == Approx(pbd_total_reflectance(m)).epsilon(1e-13));
  // The profile falls with distance; ρ_eff grows with albedo.
  double last_ms = INFINITY, last_ss = INFINITY;
  for (double r = 0; r < 30; r = 1.5 * r + 0.01) {
    const double ms = pbd_multiple_scattering(m, r), ss = pbd_single_scattering(m, r);
    CHECK(ms > 0);
    CHECK(ss > 0);
    CHECK(ms < last_ms);
    CHECK(ss < last_ss);
    last_ms = ms;
    last_ss = ss;
  }
  double last = 0;
  for (const double a : {0.1, 0.5, 0.9, 0.99, 1.0}) {
    const double rho = pbd_total_reflectance(Medium{a, 1 - a, 1.3});
    CHECK(rho > last);
    last = rho;
  }
  // One depth sample is a valid (crude) quadrature.
  CHECK(pbd_multiple_scattering(m, 1, 1) > 0);
}

TEST_CASE("pbd: the oblique form equals the normal form at normal incidence",
          "[renderer][pbd]") {
  for (const Medium& m :
       {Medium{1, 0.01, 1.3}, Medium{0.9, 0.1, 1.0}, Medium{20, 2, 2.0}}) {
    for (const double r : {0.0, 0.01, 0.3, 1.0, 4.0}) {
      for (const double phi : {0.0, 1.0, 2.5, -2.0}) {
        const Vec3 exit{r * std::cos(phi), r * std::sin(phi), 0};
        const Vec3 down{0, 0, -1};
        INFO("r " << r << " phi " << phi);
        CHECK(rel_diff(pbd_oblique_multiple_scattering(m, down, exit),
                       pbd_multiple_scattering(m, r)) <= kNormalVsObliqueRelative);
        CHECK(rel_diff(pbd_oblique_single_scattering(m, down, exit),
                       pbd_single_scattering(m, r)) <= kNormalVsObliqueRelative);
        CHECK(rel_diff(pbd_oblique_multiple_scattering(m, down, exit, 7),
                       pbd_multiple_scattering(m, r, 7)) <= kNormalVsObliqueRelative);
      }
    }
  }
}

TEST_CASE("pbd: oblique symmetries", "[renderer][pbd]") {
  // The half-space is symmetric under mirror images in any vertical plane and rotations
  // about the normal: reflecting (or rotating) the beam and the exit together leaves the
  // exitance unchanged. The mirror in y = 0 maps every operation to itself (y only enters
  // squared or in products with the other y), so it is exact; a rotation is rounding.
  const Medium m{1, 0.01, 1.3};
  const double s = std::sin(0.6) / 1.3;  // refracted from 0.6 rad incidence
  const Vec3 w{s * std::cos(0.4), s * std::sin(0.4), -std::sqrt(1 - s * s)};
  const Vec3 w_mirror{w.x, -w.y, w.z};
  for (const Vec3 e : {Vec3{0.3, 0.2, 0}, Vec3{-1.5, 0.7, 0}, Vec3{2, -3, 0}}) {
    const Vec3 e_mirror{e.x, -e.y, 0};
    CHECK(pbd_oblique_multiple_scattering(m, w, e) ==
          pbd_oblique_multiple_scattering(m, w_mirror, e_mirror));
    CHECK(pbd_oblique_single_scattering(m, w, e) ==
          pbd_oblique_single_scattering(m, w_mirror, e_mirror));
    const double a = 2.2, c = std::cos(a), sn = std::sin(a);
    const Vec3 w_rot{c * w.x - sn * w.y, sn * w.x + c * w.y, w.z};
    const Vec3 e_rot{c * e.x - sn * e.y, sn * e.x + c * e.y, 0};
    CHECK(rel_diff(pbd_oblique_multiple_scattering(m, w_rot, e_rot),
                   pbd_oblique_multiple_scattering(m, w, e)) <= 1e-12);
    CHECK(rel_diff(pbd_oblique_single_scattering(m, w_rot, e_rot),
                   pbd_oblique_single_scattering(m, w, e)) <= 1e-12);
  }
  // The beam runs towards +x under the surface: exitance is larger downstream than at the
  // mirror point upstream.
  const Vec3 wx{s, 0, -std::sqrt(1 - s * s)};
  CHECK(pbd_oblique_multiple_scattering(m, wx, Vec3{1, 0, 0}) >
        pbd_oblique_multiple_scattering(m, wx, Vec3{-1, 0, 0}));
  CHECK(pbd_oblique_single_scattering(m, wx, Vec3{1, 0, 0}) >
        pbd_oblique_single_scattering(m, wx, Vec3{-1, 0, 0}));
}

namespace {

// ∫ over the plane of the oblique single scattering for a beam refracted at cosine mu0
// in the x–z plane: polar coordinates about the entry, 2∫₀^π (mirror symmetry in y = 0)
// with composite Gauss–Legendre in φ (4 panels × 8 nodes, graded towards φ = 0 where the
// beam runs) and adaptive Kronrod in r on geometric panels. Against the exact E2 sum
// below it is good to 1e-12 (measured; 16 nodes × 8 panels agree to 3e-14).
double oblique_ss_area_integral(const Medium& m, double mu0, int depth_samples) {
  const Vec3 w{std::sqrt(1 - mu0 * mu0), 0, -mu0};
  const QuadratureRule& gl = gauss_legendre(8);
  const double st = m.sigma_s_per_mm + m.sigma_a_per_mm;
  std::vector<double> edges{0};
  for (double r = 1e-5 / st; r < 200 / st; r *= 3) edges.push_back(r);
  edges.push_back(200 / st);
  const std::vector<double> phi_edges{0, kPi / 8, kPi / 4, kPi / 2, kPi};
  double total = 0;
  for (std::size_t p = 0; p + 1 < phi_edges.size(); ++p) {
    const double mid = 0.5 * (phi_edges[p] + phi_edges[p + 1]);
    const double half = 0.5 * (phi_edges[p + 1] - phi_edges[p]);
    for (std::size_t k = 0; k < gl.node.size(); ++k) {
      const double phi = mid + half * gl.node[k];
      const double c = std::cos(phi), s = std::sin(phi);
      const auto f = [&](double r) {
        return r *
               pbd_oblique_single_scattering(m, w, Vec3{r * c, r * s, 0}, depth_samples);
      };
      total += half * gl.weight[k] * adaptive_kronrod(f, edges, 1e-10).value;
    }
  }
  return 2 * total;
}

}  // namespace

TEST_CASE("pbd: oblique single scattering integrates to the first-order albedo",
          "[renderer][pbd]") {
  // Matched boundary, beam at μ0 = 0.5 inside: each depth sample t_i's exitance
  // integrates over the plane to the fraction of isotropic emission at depth z = μ0 t_i
  // that escapes uncollided, E2(σt z)/2 (E2 the exponential integral), so the area
  // integral of the n-sample form is exactly (ρ/n) Σ E2(σt μ0 t_i)/2; and as n grows it
  // tends to Chandrasekhar's (ρ/2)(1 − μ0 ln((1 + μ0)/μ0)). The 2-D quadrature is good
  // to 1e-12 here; 1e-9 leaves room for the Kronrod estimates, which are not bounds.
  const Medium m{0.9, 0.1, 1.0};
  const double mu0 = 0.5, st = 1.0;
  const int n = 100;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double x = st * mu0 * -std::log(1 - (i + 0.5) / n) / st;
    const double e1 = -std::expint(-x);  // E1(x) = −Ei(−x)
    sum += (std::exp(-x) - x * e1) / 2;  // E2(x) = e^{−x} − x E1(x)
  }
  const double expected = 0.9 * sum / n;
  const double area = oblique_ss_area_integral(m, mu0, n);
  INFO("area integral " << area << ", E2 sum " << expected);
  CHECK(rel_diff(area, expected) <= 1e-9);
  const double chandrasekhar = 0.9 / 2 * (1 - mu0 * std::log((1 + mu0) / mu0));
  CHECK(rel_diff(first_order_albedo(0.9, 1.0, mu0), chandrasekhar) <= 1e-13);
  // 100 midpoint samples against the exact depth integral: 1.04e-7 (measured; at η = 1
  // the integrand in the CDF variable is smooth but for the far end).
  CHECK(rel_diff(expected, chandrasekhar) <= 2e-7);
}

TEST_CASE("pbd: oblique single scattering with a Fresnel boundary", "[renderer][pbd]") {
  // η = 1.4, μ0 = cos θt for 60° incidence: the exit's critical-angle cut now depends on
  // the exit point (t1 of the .cpp). With enough depth samples the area integral must
  // approach the first-order albedo with the Fresnel exit, (ρ/2)∫_{μc}^1 (1 − R)μ/(μ +
  // μ0)dμ. Measured: 100 samples 3.2e-3 below, 400 samples 4.8e-4 below (1000: 1.3e-4);
  // bounds 1.5× those. A wrong t1 (e.g. the normal-incidence r sqrt(η² − 1)) cuts or
  // admits a wedge of scatter points and misses by more than 1e-2.
  const double eta = 1.4, sin_t = std::sin(kPi / 3) / eta;
  const double mu0 = std::sqrt(1 - sin_t * sin_t);
  const Medium m{0.9, 0.1, eta};
  const double exact = first_order_albedo(0.9, eta, mu0);
  const double a100 = oblique_ss_area_integral(m, mu0, 100);
  const double a400 = oblique_ss_area_integral(m, mu0, 400);
  INFO("exact " << exact << ", 100 samples " << a100 << ", 400 samples " << a400);
  CHECK(rel_diff(a100, exact) <= 5e-3);
  CHECK(rel_diff(a400, exact) <= 7.5e-4);
  CHECK(a100 < a400);
  CHECK(a400 < exact);
}

TEST_CASE("pbd: pbrt's Fresnel helpers against the Fresnel equations",
          "[renderer][pbd]") {
  // Normal incidence from outside: ((η − 1)/(η + 1))²; from inside the same; beyond the
  // critical angle from inside, 1.
  for (const double eta : {1.0, 1.33, 1.5, 2.0}) {
    const double r0 = std::pow((eta - 1) / (eta + 1), 2);
    CHECK(pbrt::fr_dielectric(1, eta) == Approx(r0).margin(1e-16));
    CHECK(pbrt::fr_dielectric(-1, eta) == Approx(r0).margin(1e-16));
    for (const double mu : {0.05, 0.3, 0.6, 0.9}) {
      CHECK(pbrt::fr_dielectric(-mu, eta) ==
            Approx(fresnel_inside(mu, eta)).margin(1e-15));
    }
  }
  CHECK(pbrt::fr_dielectric(-0.5, 1.5) == 1);  // cos 60° < cos θc = 0.745
  // The moment fits: FM_i(η) ≈ ∫₀¹ R_inside(μ) μ^i dμ (measured fit error ≤ 2.21e-3).
  for (double eta = 1.0; eta <= 2.0 + 1e-9; eta += 0.05) {
    const double mc = escape_cosine(eta);
    const auto m1 = [&](double mu) { return fresnel_inside(mu, eta) * mu; };
    const auto m2 = [&](double mu) { return fresnel_inside(mu, eta) * mu * mu; };
    const double e1 = adaptive_kronrod(m1, {0, mc, 1}, 1e-13).value;
    const double e2 = adaptive_kronrod(m2, {0, mc, 1}, 1e-13).value;
    INFO("eta " << eta << ": FM1 " << pbrt::fresnel_moment1(eta) << " vs " << e1
                << ", FM2 " << pbrt::fresnel_moment2(eta) << " vs " << e2);
    CHECK(std::fabs(pbrt::fresnel_moment1(eta) - e1) <= kFresnelFitAbsolute);
    CHECK(std::fabs(pbrt::fresnel_moment2(eta) - e2) <= kFresnelFitAbsolute);
  }
  // 2 FM1 is the internal diffuse reflectance, which [JMLH01]'s Fdr fit (Egan & Hilgeman,
  // PHYSICS.md §1) also approximates: they agree within 7.4e-4 (measured, η ∈ [1.1, 2]).
  for (double eta = 1.1; eta <= 2.0 + 1e-9; eta += 0.1) {
    const double fdr = -1.440 / (eta * eta) + 0.710 / eta + 0.668 + 0.0636 * eta;
    CHECK(std::fabs(2 * pbrt::fresnel_moment1(eta) - fdr) <= 1e-3);
  }
}

TEST_CASE("pbd: bad input throws ParameterError naming it", "[renderer][pbd]") {
  const Medium m{1, 0.01, 1.3};
  const auto name_of = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const ParameterError& e) {
      return e.parameter();
    }
    return "";
  };
  CHECK(name_of([&] { pbd_multiple_scattering(m, -1); }) == "distance");
  CHECK(name_of([&] { pbd_single_scattering(m, NAN); }) == "distance");
  CHECK(name_of([&] { pbd_single_scattering(m, INFINITY); }) == "distance");
  CHECK(name_of([&] { pbd_multiple_scattering(m, 1, 0); }) == "depth_samples");
  CHECK(name_of([&] { pbd_single_scattering(m, 1, -3); }) == "depth_samples");
  CHECK(name_of([&] { pbd_multiple_scattering(Medium{0, 0.01, 1.3}, 1); }) == "sigma_s");
  CHECK(name_of([&] { pbd_single_scattering(Medium{1, -0.1, 1.3}, 1); }) == "sigma_a");
  CHECK(name_of([&] { pbd_total_reflectance(Medium{1, 0.01, 2.5}); }) == "eta");
  CHECK(name_of([&] { pbd_total_single_scattering(m, 0); }) == "depth_samples");
  const Vec3 down{0, 0, -1}, exit{1, 0, 0};
  CHECK(name_of([&] {
          pbd_oblique_multiple_scattering(m, Vec3{0, 0, 1}, exit);
        }) == "refracted");
  CHECK(name_of([&] {
          pbd_oblique_multiple_scattering(m, Vec3{0, 0, -2}, exit);
        }) == "refracted");
  // sin θ = 0.9 > 1/1.3: no light from outside refracts there.
  CHECK(name_of([&] {
          pbd_oblique_single_scattering(m, Vec3{0.9, 0, -std::sqrt(1 - 0.81)}, exit);
        }) == "refracted");
  CHECK(name_of([&] {
          pbd_oblique_single_scattering(m, down, Vec3{1, 0, 0.1});
        }) == "exit");
  CHECK(name_of([&] {
          pbd_oblique_single_scattering(m, down, Vec3{NAN, 0, 0});
        }) == "exit");
  CHECK(name_of([&] { pbd_oblique_multiple_scattering(m, down, exit, 0); }) ==
        "depth_samples");
  CHECK(name_of([&] { pbd_multiple_scattering(m, 0); }).empty());  // r = 0 is valid
}
