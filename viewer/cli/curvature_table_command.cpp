// sss-explorer curvature-table (issue #23): the curvature correction C(s, κ) a renderer
// multiplies its planar profile by, per channel over distance and curvature, as CSV or EXR,
// and a JSON beside it with the axes, the model and the rules that pick κ.
#include <tinyexr.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "arguments.h"
#include "command_support.h"
#include "command_tables.h"
#include "commands.h"
#include "lut_file.h"
#include "materials.h"
#include "parameter_error.h"
#include "sphere/curvature_correction.h"
#include "sphere/first_order_curvature.h"
#include "text_quoting.h"

namespace sss::cli {

const char* const kCurvatureTableHelp = R"(NAME
    sss-explorer curvature-table - the curvature correction of the planar profile

SYNOPSIS
    sss-explorer curvature-table (--material NAME | --sigma-s S --sigma-a A) [--eta E]
                     [--model paper|best | --source point|beam --boundary extrapolated|robin]
                     [--distances N --max-distance D] [--curvatures K --max-curvature KM]
                     [--first-order] --out FILE.csv|FILE.exr

DESCRIPTION
    C(s, kappa) = R_sphere(s; R0 = 1/kappa) / R_plane(s): the factor by which curvature
    changes the exitance at geodesic distance s from the entry, the same exact model on
    the sphere and on the half-space (so C = 1 at kappa = 0), per channel. A renderer
    multiplies its planar profile by C at the curvature a rule gives for the surface's
    principal curvatures kappa1, kappa2 and the direction phi from entry to exit (phi
    from kappa1's principal direction):
      mean         kappa = (kappa1 + kappa2)/2
      directional  kappa(phi) = kappa1 cos^2 phi + kappa2 sin^2 phi (Euler)
      first order  J = J0 (1 + (H A(s) + D cos 2phi B(s))/J0), H = (kappa1 + kappa2)/2,
                   D = (kappa1 - kappa2)/2: the paper's model to first order in curvature
                   (docs/first_order_curvature.md); with --first-order the JSON holds
                   A/J0 and B/J0 per channel at the table's distances (seconds per channel)
    On ellipsoids the directional rule is the closer to photon transport (README,
    bench/ellipsoid_scoreboard.sh). Concave points (kappa < 0) are not covered: a cavity is
    another boundary-value problem. Cells beyond the antipode (s > pi/kappa) or where the
    sphere's value is not above its error estimate are written as 0 and counted.

AXES
    column i: s = (i + 1/2) D/N mm (cell centres); row j: kappa = j KM/(K - 1) mm^-1
    (row 0: kappa = 0, C = 1). Defaults N = 64, D = 20 mm, K = 33, KM = 0.2 mm^-1 (at most
    1/(1.01 z0) of every channel).

OUTPUT
    FILE.csv: rows kappa_per_mm,distance_mm, then a column per channel (r,g,b for a
    material); FILE.exr: N x K, RGB (a material); FILE.json beside it: axes, medium,
    model, rules, undefined cells and the command.

EXIT STATUS
    0 on success; 2 on invalid input, with a message naming the option; 1 when a file
    cannot be written.
)";

namespace {

const std::vector<std::string> kOptions = {"material", "sigma-s", "sigma-a", "eta", "model",
                                           "source", "boundary", "distances", "max-distance",
                                           "curvatures", "max-curvature", "out"};
const std::vector<std::string> kFlags = {"help", "first-order"};

std::size_t count_option(const Arguments& a, const char* name, std::size_t fallback) {
  const auto v = a.integer(name);
  if (!v) return fallback;
  if (*v < 2 || *v > 4096) throw ParameterError(name, double(*v), "[2, 4096]", "");
  return static_cast<std::size_t>(*v);
}

struct ResolvedCurvature {
  std::vector<Medium> channels;
  std::string material;
  CurvatureTableSpec spec;
};

ResolvedCurvature resolve_curvature(const Arguments& a) {
  ResolvedCurvature r;
  std::vector<Medium>& channels = r.channels;
  std::string& material = r.material;
  CurvatureTableSpec& spec = r.spec;
  if (const auto name = a.text("material")) {
    const Material* m = find_material(*name);
    if (!m) throw UsageError("--material: unknown material '" + *name + "' (known: " + material_names() + ")");
    if (a.has("sigma-s") || a.has("sigma-a")) throw UsageError("give --material or --sigma-s/--sigma-a, not both");
    for (int c = 0; c < 3; ++c) channels.push_back(m->channel(c));
    material = m->name;
  } else {
    if (!a.has("sigma-s") || !a.has("sigma-a")) throw UsageError("give --material NAME, or --sigma-s and --sigma-a");
    channels.push_back({*a.number("sigma-s"), *a.number("sigma-a"), 1.3});
  }
  if (const auto eta = a.number("eta"))
    for (Medium& m : channels) m.eta = *eta;
  if (const auto model = a.text("model")) {
    if (a.has("source") || a.has("boundary")) throw UsageError("give --model or --source/--boundary, not both");
    const auto preset = preset_from_name(*model);
    if (!preset) throw UsageError("--model: '" + *model + "' is not one of paper, best");
    spec.model = preset_model(*preset);
  } else {
    spec.model = resolve_model(a);
  }
  spec.distances = count_option(a, "distances", spec.distances);
  spec.curvatures = count_option(a, "curvatures", spec.curvatures);
  spec.max_distance_mm = a.number("max-distance").value_or(spec.max_distance_mm);
  spec.max_curvature_per_mm = a.number("max-curvature").value_or(spec.max_curvature_per_mm);
  return r;
}

}  // namespace

const std::vector<std::string>& curvature_table_options() {
  static const std::vector<std::string> options = {"material", "sigma-s", "sigma-a", "eta", "model",
                                                   "source", "boundary", "distances", "max-distance",
                                                   "curvatures", "max-curvature"};
  return options;
}

CommandTable curvature_table_table(const std::vector<std::string>& args, const Arguments& a,
                                   const TableContext&) {
  const ResolvedCurvature rc = resolve_curvature(a);
  const CurvatureTable t = curvature_table(rc.channels, rc.spec);
  CommandTable out;
  out.add("command", "sss-explorer curvature-table " + quote_command_line(args));
  out.add("model", "model: " + model_label(rc.spec.model));
  out.add("undefined", "undefined cells (beyond the antipode or below the error estimate, 0): " +
                           std::to_string(t.undefined), {{"cells", double(t.undefined)}});
  std::vector<double> kappa, distance;
  std::vector<std::vector<double>> c(rc.channels.size());
  for (std::size_t j = 0; j < rc.spec.curvatures; ++j)
    for (std::size_t i = 0; i < rc.spec.distances; ++i) {
      kappa.push_back(t.curvature_per_mm[j]);
      distance.push_back(t.distance_mm[i]);
      for (std::size_t k = 0; k < c.size(); ++k) c[k].push_back(t.at(j, i, k));
    }
  out.add_numbers("kappa_per_mm", kappa);
  out.add_numbers("distance_mm", distance);
  for (std::size_t k = 0; k < c.size(); ++k)
    out.add_numbers(c.size() == 3 ? std::string(1, "rgb"[k]) : "c0", c[k]);
  return out;
}

int run_curvature_table(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return guarded("curvature-table", err, [&] {
    const Arguments a(args, kOptions, kFlags);
    if (a.has("help")) {
      out << kCurvatureTableHelp;
      return 0;
    }
    const ResolvedCurvature rc = resolve_curvature(a);
    const std::vector<Medium>& channels = rc.channels;
    const std::string& material = rc.material;
    const CurvatureTableSpec& spec = rc.spec;
    const auto path = a.text("out");
    if (!path || path->empty()) throw UsageError("missing --out FILE.csv|FILE.exr");
    const auto format = lut_format_for(*path);
    if (!format || *format == LutFormat::png) throw UsageError("--out: '" + *path + "' does not end in .csv or .exr");
    if (*format == LutFormat::exr && channels.size() != 3) throw UsageError("--out FILE.exr needs a material (three channels)");
    const auto start = std::chrono::steady_clock::now();
    const CurvatureTable t = curvature_table(channels, spec);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string command = "sss-explorer curvature-table " + quote_command_line(args);
    const std::size_t nc = channels.size();
    bool ok = true;
    if (*format == LutFormat::csv) {
      std::ofstream f(*path, std::ios::binary);
      f << "# sss-explorer curvature-table: C(s, kappa) = R_sphere(s; 1/kappa)/R_plane(s)\n# command: "
        << command << "\n# model: " << model_label(spec.model) << "\n# undefined cells (beyond the "
        << "antipode or below the error estimate, written as 0): " << t.undefined << "\nkappa_per_mm,distance_mm";
      for (std::size_t c = 0; c < nc; ++c) f << ',' << (nc == 3 ? std::string(1, "rgb"[c]) : "c0");
      f << '\n';
      for (std::size_t j = 0; j < spec.curvatures; ++j)
        for (std::size_t i = 0; i < spec.distances; ++i) {
          f << format_number(t.curvature_per_mm[j]) << ',' << format_number(t.distance_mm[i]);
          for (std::size_t c = 0; c < nc; ++c) f << ',' << format_number(t.at(j, i, c));
          f << '\n';
        }
      f.close();
      ok = static_cast<bool>(f);
    } else {
      std::vector<float> rgb(t.value.begin(), t.value.end());
      const char* message = nullptr;
      ok = SaveEXR(rgb.data(), int(spec.distances), int(spec.curvatures), 3, 0, path->c_str(), &message) ==
           TINYEXR_SUCCESS;
      if (message) FreeEXRErrorMessage(message);
    }
    const std::string json = lut_json_path(*path);
    std::ofstream j(json, std::ios::binary);
    j << "{\n  \"command\": " << json_string(command) << ",\n  \"table\": " << json_string(*path)
      << ",\n  \"value\": \"C(s, kappa) = R_sphere(s; R0 = 1/kappa) / R_plane(s), the same exact model\""
      << ",\n  \"model\": " << json_string(model_label(spec.model)) << ",\n  \"material\": "
      << json_string(material.empty() ? "custom" : material)
      << ",\n  \"axes\": {\"distance_mm\": {\"count\": " << spec.distances << ", \"max\": "
      << format_number(spec.max_distance_mm) << ", \"sampling\": \"cell centres (i + 1/2) max/N, column i\"}, "
      << "\"kappa_per_mm\": {\"count\": " << spec.curvatures << ", \"max\": "
      << format_number(spec.max_curvature_per_mm) << ", \"sampling\": \"j max/(K - 1), row j; row 0 kappa = 0\"}}"
      << ",\n  \"rules\": {\"mean\": \"kappa = (kappa1 + kappa2)/2\", \"directional\": \"kappa(phi) = "
         "kappa1 cos^2 phi + kappa2 sin^2 phi, phi from kappa1's principal direction to the exit\", "
         "\"concave\": \"kappa < 0 is not covered (a cavity): refused\"}"
      << ",\n  \"undefined_cells\": " << t.undefined << ",\n  \"undefined_written_as\": 0";
    if (a.has("first-order")) {  // rule (c): A/J0 and B/J0 of the paper's model per channel
      j << ",\n  \"first_order\": {\"model\": \"point/extrapolated\", \"value\": \"J = J0 (1 + (H "
           "A + D cos 2phi B)/J0), H = (kappa1 + kappa2)/2, D = (kappa1 - kappa2)/2\", \"distance_mm\": [";
      for (std::size_t i = 0; i < t.distance_mm.size(); ++i) j << (i ? ", " : "") << format_number(t.distance_mm[i]);
      j << "]";
      for (std::size_t c = 0; c < nc; ++c) {
        const FirstOrderCurvature fo = first_order_curvature(channels[c], t.distance_mm);
        j << ", \"" << (nc == 3 ? std::string(1, "rgb"[c]) : "c0") << "\": {\"A_over_J0\": [";
        for (std::size_t i = 0; i < fo.mean.size(); ++i) j << (i ? ", " : "") << format_number(fo.mean[i] / fo.plane[i]);
        j << "], \"B_over_J0\": [";
        for (std::size_t i = 0; i < fo.deviator.size(); ++i)
          j << (i ? ", " : "") << format_number(fo.deviator[i] / fo.plane[i]);
        j << "]}";
      }
      j << "}";
    }
    j
      << ",\n  \"compute_seconds\": " << format_number(seconds) << "\n}\n";
    j.close();
    if (!ok || !j) {
      err << "sss-explorer curvature-table: cannot write " << *path << " or " << json << "\n";
      return 1;
    }
    err << "sss-explorer curvature-table: wrote " << *path << " and " << json << " ("
        << spec.distances << " distances x " << spec.curvatures << " curvatures, model "
        << model_label(spec.model) << ", " << t.undefined << " undefined cells, "
        << format_number(std::round(seconds * 1000) / 1000) << " s)\n";
    return 0;
  });
}

}  // namespace sss::cli
