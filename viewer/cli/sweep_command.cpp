// sss-explorer sweep: a dense grid over the whole domain, checking that every output is
// finite, that no value lies more than its error bound below zero, that every series
// converged within its stated truncation bound, and, on the σa = 0 subset, the error
// against the Kelvin-image closed form evaluated at 50 digits (Boost.Multiprecision).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "arguments.h"
#include "command_support.h"
#include "commands.h"
#include "kelvin_reference.h"
#include "parameter_error.h"
#include "sphere_profile.h"

namespace sss::cli {

const char* const kSweepHelp = R"(NAME
    sss-explorer sweep - the whole domain on a grid: NaN/Inf, bounds, and error

SYNOPSIS
    sss-explorer sweep [--points N] [--samples S] [--max-terms M]

DESCRIPTION
    sigma_s' log-spaced over [0.01, 100] and sigma_a over {0} and [1e-9, 10] (N values
    each, default 6), eta in {1, 1.5, 2}, R0 log-spaced from 1.01 z0 to 1e4 mm (N values),
    S distances from 0 to pi R0 (default 24, denser near the entry point). Profiles whose
    series would exceed M terms (default 2e6, estimated from R0/(z0 + 2 zb)) are skipped
    and counted. For every profile: outputs finite, exact >= -exact_error, series
    converged, truncation bound <= tolerance x peak. For sigma_a = 0 the error against the
    Kelvin closed form at 50 digits is scored like the reference table (relative above
    1e-3 of the peak, absolute over the peak below). Prints a summary and the worst
    points as Markdown; exit status 1 if any check fails.
)";

namespace {

struct Worst {
  double value = 0;
  std::string where;
  void offer(double v, const std::string& w) {
    if (v > value) value = v, where = w;
  }
};

}  // namespace

int run_sweep(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return guarded("sweep", err, [&] {
    const Arguments a(args, {"points", "samples", "max-terms"}, {"help"});
    if (a.has("help")) {
      out << kSweepHelp;
      return 0;
    }
    const long long n = a.integer("points").value_or(6);
    const long long samples = a.integer("samples").value_or(24);
    const double max_terms = a.number("max-terms").value_or(2e6);
    if (n < 2 || n > 40) throw ParameterError("points", double(n), "[2, 40]", "");
    if (samples < 2 || samples > 10000) throw ParameterError("samples", double(samples), "[2, 10000]", "");
    require_in_range("max-terms", max_terms, 1e3, 6.7e7, "");
    auto logspace = [](double lo, double hi, long long k, long long i) {
      return lo * std::pow(hi / lo, double(i) / double(k - 1));
    };
    const auto start = std::chrono::steady_clock::now();
    std::size_t profiles = 0, points = 0, skipped = 0, nonfinite = 0, negative = 0,
                unconverged = 0, over_bound = 0, below_error = 0, kelvin_points = 0;
    Worst rel, abs_peak, error_ratio;
    for (long long is = 0; is < n; ++is)
      for (long long ia = 0; ia <= n; ++ia)
        for (double eta : {1.0, 1.5, 2.0}) {
          const double sigma_s = logspace(0.01, 100, n, is);
          const double sigma_a = ia == 0 ? 0.0 : logspace(1e-9, 10, n, ia - 1);
          const Medium m{sigma_s, sigma_a, eta};
          const MediumQuantities q = derive(m);
          for (long long ir = 0; ir < n; ++ir) {
            const double lo = min_radius_mm(m);
            if (lo > 1e4) continue;
            const double radius = ir == 0 ? lo : logspace(lo, 1e4, n, ir);
            // Terms grow like R0/(z0 + 2zb) · ln(1/ε) (PHYSICS.md §5).
            if (radius / (q.z0_mm + 2 * q.zb_mm) * 40 > max_terms) {
              ++skipped;
              continue;
            }
            std::vector<double> s;
            for (long long i = 0; i < samples; ++i) {
              const double t = double(i) / double(samples - 1);
              s.push_back(max_distance_mm(radius) * t * t);
            }
            const Profile p = sphere_profile(m, radius, s);
            ++profiles;
            char where[200];
            std::snprintf(where, sizeof where, "sigma_s=%.4g sigma_a=%.3g eta=%g R0=%.4g", sigma_s,
                          sigma_a, eta, radius);
            unconverged += !p.converged;
            over_bound += p.truncation_bound > 1e-16 * p.peak * 1.000001;
            for (std::size_t i = 0; i < s.size(); ++i) {
              ++points;
              const bool finite = std::isfinite(p.exact[i]) && std::isfinite(p.exact_error[i]) &&
                                  std::isfinite(p.dipole[i]) && std::isfinite(p.planar_dipole[i]);
              nonfinite += !finite;
              negative += finite && p.exact[i] < -p.exact_error[i];
              below_error += !p.significant(i);
            }
            if (sigma_a != 0) continue;
            const double peak = double(kelvin_reference_reflectance(m, radius, 0.0));
            for (std::size_t i = 0; i < s.size(); ++i) {
              ++kelvin_points;
              const double truth = double(kelvin_reference_reflectance(m, radius, s[i]));
              const double e = std::abs(p.exact[i] - truth);
              char at[260];
              std::snprintf(at, sizeof at, "%s s=%.4g", where, s[i]);
              if (truth > 1e-3 * peak) rel.offer(e / truth, at);
              else abs_peak.offer(e / peak, at);
              error_ratio.offer(e / p.exact_error[i], at);
            }
          }
        }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::ostringstream md;
    md << "| check | result |\n|---|---|\n";
    md << "| profiles / points | " << profiles << " / " << points << " (" << skipped
       << " profiles over the term budget skipped), " << seconds << " s |\n";
    md << "| NaN or Inf | " << nonfinite << " |\n";
    md << "| exact below -exact_error | " << negative << " |\n";
    md << "| series not converged | " << unconverged << " |\n";
    md << "| truncation bound above 1e-16 of the peak | " << over_bound << " |\n";
    md << "| samples flagged below_error | " << below_error << " |\n";
    char line[400];
    std::snprintf(line, sizeof line,
                  "| sigma_a = 0 vs 50-digit closed form (%zu points): worst relative, above "
                  "1e-3 of the peak | %.2e at %s |\n",
                  kelvin_points, rel.value, rel.where.c_str());
    md << line;
    std::snprintf(line, sizeof line, "| ... worst absolute over the peak, below | %.2e at %s |\n",
                  abs_peak.value, abs_peak.where.c_str());
    md << line;
    std::snprintf(line, sizeof line, "| ... worst true error / exact_error | %.2e at %s |\n",
                  error_ratio.value, error_ratio.where.c_str());
    md << line;
    out << md.str();
    const bool ok = nonfinite == 0 && negative == 0 && unconverged == 0 && over_bound == 0 &&
                    rel.value <= 1e-12 && abs_peak.value <= 1e-15 && error_ratio.value <= 1;
    return ok ? 0 : 1;
  });
}

}  // namespace sss::cli
