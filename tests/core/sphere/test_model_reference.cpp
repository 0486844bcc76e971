// The four exact-sphere models (source × boundary, core/sphere/sphere_model.h; issue #12)
// against the independent mpmath reference tests/data/model_reference.csv
// (tests/data/make_model_reference.py): the value to issue #12's relative accuracy at
// s ≥ 0.5 mm, and the program's own error estimate honest everywhere.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "csv_rows.h"
#include "medium.h"
#include "sphere/sphere_model.h"
#include "sphere_profile.h"
#include "tolerances.h"

using namespace sss;
using namespace sss::test;

namespace {

struct ModelReferenceRow {
  std::string label;  // "beam/robin", ...
  SphereModel model;
  Medium medium;
  double radius_mm = 0;  // +inf: half-space
  double distance_mm = 0;
  long double value = 0;
  double est_rel_err = 0;
};

// `variant`: the diffusion coefficient and exitance every row's model takes.
std::vector<ModelReferenceRow> load_model_reference(const std::string& file,
                                                    const SphereModel& variant) {
  const std::string path = std::string(SSS_TEST_DATA_DIR) + "/" + file;
  std::vector<ModelReferenceRow> rows;
  for (const auto& f :
       csv_rows(path, "model,sigma_s,sigma_a,eta,radius_mm,distance_mm,value,est_rel_err", 8)) {
    ModelReferenceRow r;
    r.label = f[0];
    const auto slash = r.label.find('/');
    REQUIRE(slash != std::string::npos);
    const auto source = source_from_name(r.label.substr(0, slash));
    const auto boundary = boundary_from_name(r.label.substr(slash + 1));
    INFO("model " << r.label);
    REQUIRE(source.has_value());
    REQUIRE(boundary.has_value());
    r.model = {*source, *boundary};
    r.model.diffusion = variant.diffusion;
    r.model.exitance = variant.exitance;
    r.medium = {std::strtod(f[1].c_str(), nullptr), std::strtod(f[2].c_str(), nullptr),
                std::strtod(f[3].c_str(), nullptr)};
    r.radius_mm = std::strtod(f[4].c_str(), nullptr);  // "inf" reads as +inf
    r.distance_mm = std::strtod(f[5].c_str(), nullptr);
    r.value = std::strtold(f[6].c_str(), nullptr);
    r.est_rel_err = std::strtod(f[7].c_str(), nullptr);
    rows.push_back(r);
  }
  return rows;
}

struct Worst {
  std::size_t rows = 0;
  double relative = 0;           // max |exact − ref|/ref over s ≥ kModelReferenceMinDistanceMm
  std::string relative_where;
  double error_over_allowed = 0;  // max |exact − ref| / (the honesty allowance)
  std::string allowed_where;
};

std::string where(const ModelReferenceRow& r) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "σs'=%g σa=%g η=%g R0=%g s=%.17g", r.medium.sigma_s_per_mm,
                r.medium.sigma_a_per_mm, r.medium.eta, r.radius_mm, r.distance_mm);
  return buf;
}

SphereModel variant(DiffusionCoefficient diffusion, Exitance exitance) {
  SphereModel m;
  m.diffusion = diffusion;
  m.exitance = exitance;
  return m;
}

// Every row of `file` against sphere_profile with the row's model in `variant`: the
// error estimate honest at every row, and the relative contract where the reference is at
// least `relative_from` of its case's largest value (0: every row at s ≥ 0.5 mm).
void check_models_against(const std::string& file, const SphereModel& variant,
                          std::size_t min_rows, double relative_from) {
  const std::vector<ModelReferenceRow> rows = load_model_reference(file, variant);
  REQUIRE(rows.size() >= min_rows);

  // One profile per (model, medium, radius): the rows of a case in file order.
  std::map<std::string, Worst> worst;
  for (const SphereModel& m : all_sphere_models()) worst[model_label(m)];
  std::size_t begin = 0;
  while (begin < rows.size()) {
    const ModelReferenceRow& first = rows[begin];
    std::size_t end = begin;
    std::vector<double> distances;
    while (end < rows.size() && rows[end].label == first.label &&
           rows[end].medium.sigma_s_per_mm == first.medium.sigma_s_per_mm &&
           rows[end].medium.sigma_a_per_mm == first.medium.sigma_a_per_mm &&
           rows[end].medium.eta == first.medium.eta && rows[end].radius_mm == first.radius_mm) {
      distances.push_back(rows[end].distance_mm);
      ++end;
    }
    INFO(first.label << " " << to_string(first.medium) << " R0 = " << first.radius_mm);
    long double case_peak = 0;
    for (std::size_t i = begin; i < end; ++i) case_peak = std::max(case_peak, rows[i].value);
    ProfileOptions options;
    options.model = first.model;
    Profile p;
    bool ok = true;
    try {
      p = sphere_profile(first.medium, first.radius_mm, distances, options);
    } catch (const std::exception& e) {
      ok = false;
      FAIL_CHECK("sphere_profile threw: " << e.what());
    }
    if (ok) {
      REQUIRE(p.exact.size() == distances.size());
      REQUIRE(p.exact_error.size() == distances.size());
      Worst& w = worst[first.label];
      for (std::size_t i = 0; i < distances.size(); ++i) {
        const ModelReferenceRow& r = rows[begin + i];
        INFO("s = " << r.distance_mm << " mm: exact " << p.exact[i] << " ± " << p.exact_error[i]
                    << ", reference " << static_cast<double>(r.value) << " (est. rel. err "
                    << r.est_rel_err << ")");
        REQUIRE(std::isfinite(p.exact[i]));
        REQUIRE(r.value > 0);
        const long double error = std::fabs(static_cast<long double>(p.exact[i]) - r.value);
        const double relative = static_cast<double>(error / r.value);
        // The program's estimate must cover its error, with the reference's own error
        // (4× its estimate) and the final rounding to double allowed for.
        const double allowed = p.exact_error[i] +
                               static_cast<double>(r.value) *
                                   (kModelReferenceErrorSafety * r.est_rel_err +
                                    kModelReferenceRoundingRelative);
        CHECK(static_cast<double>(error) <= allowed);
        if (r.distance_mm >= kModelReferenceMinDistanceMm && r.value >= relative_from * case_peak) {
          CHECK(relative <= kModelReferenceRelative);
          if (relative >= w.relative) {
            w.relative = relative;
            w.relative_where = where(r);
          }
        }
        const double over = static_cast<double>(error) / allowed;
        if (over >= w.error_over_allowed) {
          w.error_over_allowed = over;
          w.allowed_where = where(r);
        }
        ++w.rows;
      }
    }
    begin = end;
  }

  std::printf("%-20s %5s %12s %14s  %s\n", "model", "rows", "max rel", "err/allowed", "worst at");
  for (const auto& [label, w] : worst) {
    std::printf("%-20s %5zu %12.3g %14.3g  %s\n", label.c_str(), w.rows, w.relative,
                w.error_over_allowed, w.relative_where.c_str());
    INFO(label << ": worst relative error " << w.relative << " at " << w.relative_where
               << "; worst error/allowance " << w.error_over_allowed << " at " << w.allowed_where);
    CAPTURE(w.rows);
    CHECK(w.rows > 0);  // every model has reference rows
    CHECK(w.relative <= kModelReferenceRelative);
    CHECK(w.error_over_allowed <= 1.0);
  }
}

}  // namespace

TEST_CASE("source and boundary models match the independent mpmath reference",
          "[core][sphere][reference][model]") {
  check_models_against("model_reference.csv", SphereModel{}, 100, 0);
}

// Issue #21: the same four models with Grosjean's diffusion coefficient, against the same
// script run with --diffusion grosjean (paper medium, and σa = 0.5 where D differs by 25 %).
// The absorbing medium's far side lies at 1e-13 of the peak, where the profiles' contract
// is absolute (a fraction of the peak: the robin beam's series stop at 1e-10 of it): the
// relative contract applies down to 1e-8 of the case's largest value, the honesty check
// everywhere.
TEST_CASE("the models with Grosjean's diffusion coefficient match the independent mpmath "
          "reference",
          "[core][sphere][reference][model][grosjean]") {
  check_models_against("model_reference_grosjean.csv",
                       variant(DiffusionCoefficient::grosjean, Exitance::flux), 80, 1e-8);
}

// Issue #21: the flux-and-fluence exitance ((1 − 3C2)/2 J + (1 − 2C1)/4 Φ, A from the same
// Fresnel moments) against the script run with --exitance flux-fluence (its fluence series
// and moments computed independently), on the same media and with the same contracts.
TEST_CASE("the models with the flux-and-fluence exitance match the independent mpmath "
          "reference",
          "[core][sphere][reference][model][flux-fluence]") {
  check_models_against("model_reference_ff.csv",
                       variant(DiffusionCoefficient::classical, Exitance::flux_fluence), 80, 1e-8);
}
