// sss-explorer figure NAME: the paper's results and the curvature map, headless, each as
// PNG + CSV + JSON (parameters, findings, the command that regenerates it).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "app/figure_export.h"
#include "app/figures.h"
#include "arguments.h"
#include "command_support.h"
#include "commands.h"
#include "headless/plot_figure.h"
#include "materials.h"
#include "parameter_error.h"
#include "png_file.h"

namespace sss::cli {

const char* const kFigureHelp = R"(NAME
    sss-explorer figure - the paper's results and the curvature map as figures

SYNOPSIS
    sss-explorer figure NAME --out DIR [options]

FIGURES
    paper-profiles    reflectance against geodesic distance for sigma_s' = 1,
                      sigma_a = 0.01 mm^-1, eta = 1.3 at R0 = 2, 5, 10, 20, 50 mm and the
                      half-space, exact solid, dipole dashed, log scale (the paper's plot)
                      options: --sigma-s S --sigma-a A --eta E --radii LIST
                               --max-distance D (default 30 mm)
    paper-spheres     the paper's Fig. 1: potato and marble spheres of radius 1 cm, pencil
                      beam at the centre, left half exact, right half dipole, log tone mapping
                      options: --materials LIST (1 to 4 names, or give --sigma-s and
                               --sigma-a with three values each for one custom sphere)
                               --radius R (default 10 mm) --exposure EV
    curvature-map     exact/dipole as a colour map over radius (1 mm to 1 m, log) and
                      geodesic distance, contours at 1%, 5%, 10% and 50%, per channel
                      options: --material NAME (default Skin1) or --sigma-s/--sigma-a
                               (one or three values) [--eta E]; --max-distance D
                               (default 20 mm)
    radius-threshold  per [JMLH01] material and channel, the radius below which the dipole
                      is more than F off at distance D (a table and a chart)
                      options: --distance D (default 2 mm) --fraction F (default 0.05)
    mc-validation     Monte Carlo photon transport against the exact solution and the
                      dipole: the paper's case at R0 = 5, 10, 50 mm, Skin1 red and Marble
                      green at 10 mm, with relative differences
                      options: --photons N (default 1e6 per case) --seed K
    terminator        a sphere under a distant light: exitance against the angle from
                      the light, exact, dipole, the flat-surface value and photon
                      transport for the paper's case at R0 = 5, 10, 20, 50 mm and Skin1
                      RGB at 10 mm, with the colour across the terminator as swatches
                      options: --sigma-s S --sigma-a A --eta E (the paper's medium)
                               --photons N (default 1e6 per case) --seed K
    lit-spheres       Skin1, Marble and Potato spheres of radius 1 cm under a distant
                      light at 0, 60 and 90 degrees from the view, left half exact, right
                      half dipole; options: --radius R (default 10 mm) --exposure EV
    preintegrated-lut Penner's pre-integrated skin table for Skin1 from the exact kernel,
                      the dipole on the sphere and Penner's ring integral, and each
                      approximation's difference from the first (see also `lut`)
    model-scoreboard  which model: the four exact sphere solutions (point or beam
                      source, extrapolated or Robin boundary), the dipole and the
                      renderer models (pbd, burley and its variants, directional-dipole,
                      at the chord) against photon transport, mean and worst
                      abs(model/MC - 1) over the rings, pencil beam (s >= 1 mm) and
                      distant light, for the paper's medium at R0 = 5, 10, 20, 50 mm,
                      Skin1 RGB, Marble red and Potato red at 10 and 20 mm, and each of
                      them on the half-space (the planar check); and how much of the
                      exact solution's curvature effect (sphere over half-space) each
                      model captures. Rings count where the simulation's relative
                      standard error is below F. Minutes.
                      options: --photons N (default 1e6 per case and light) --seed K
                               --max-rel-stderr F (default 0.05)
    environment       Skin1 red on a sphere of radius --radius R (default 10 mm) under
                      RH01's Grace Cathedral, Eucalyptus Grove and St. Peter's and a
                      sun over a sky (sky:40,30): the paper's exact model, the best
                      model (beam/robin), the dipole, `local` and wrap shading over
                      `mc --light environment`, patch by patch (16 x 8 patches of
                      normals), where the simulation's relative standard error is below
                      F. Seconds.
                      options: --photons N (default 1e6 per environment) --seed K
                               --max-rel-stderr F (default 0.05) --radius R
    beyond-sphere     Skin1 red in ellipsoids 30:10:10 and 30:20:10 mm (issue #23): the
                      pencil beam at the pole and the distant light, the planar profile,
                      the sphere at the mean and at the directional curvature (the best
                      model, beam/robin) over `mc --shape`, along both principal
                      directions. Seconds.
                      options: --photons N (default 1e6 per case) --seed K
                               --max-rel-stderr F (default 0.05)
    all               every figure above, with its defaults and the options that apply

    Every figure writes DIR/NAME.png, DIR/NAME.csv (its data; '#' lines give the
    parameters) and DIR/NAME.json (parameters, findings with the measured numbers, and
    the command that regenerates it). "Dipole" is the dipole on the sphere, as in the
    explorer. --width W --height H set the image size (default 1400 x 900). With
    --readme FILE the figures, one sentence each, their findings and commands replace
    the text between <!-- figures:begin --> and <!-- figures:end --> in FILE;
    model-scoreboard's table goes between <!-- model-scoreboard:begin --> and
    <!-- model-scoreboard:end --> instead (the figures section only points to it).
)";

namespace {

const std::map<std::string, std::set<std::string>> kFigureOptions = {
    {"paper-profiles", {"sigma-s", "sigma-a", "eta", "radii", "max-distance"}},
    {"paper-spheres", {"materials", "sigma-s", "sigma-a", "eta", "radius", "exposure"}},
    {"curvature-map", {"material", "sigma-s", "sigma-a", "eta", "max-distance"}},
    {"radius-threshold", {"distance", "fraction"}},
    {"mc-validation", {"photons", "seed"}},
    {"terminator", {"sigma-s", "sigma-a", "eta", "photons", "seed"}},
    {"lit-spheres", {"radius", "exposure"}},
    {"preintegrated-lut", {}},
    {"model-scoreboard", {"photons", "seed", "max-rel-stderr"}},
    {"environment", {"photons", "seed", "max-rel-stderr", "radius"}},
    {"beyond-sphere", {"photons", "seed", "max-rel-stderr"}},
};

const std::map<std::string, std::string> kWhatItShows = {
    {"paper-profiles",
     "The paper's plot: the exact sphere solution against the dipole for σs' = 1, σa = 0.01 "
     "mm^-1, η = 1.3, at five radii and on the half-space."},
    {"paper-spheres",
     "The paper's Fig. 1: potato and marble spheres of radius 1 cm lit by a pencil beam, the "
     "left half shaded with the exact solution, the right half with the dipole."},
    {"curvature-map",
     "Where curvature matters for Skin1: exact/dipole over sphere radius and distance, per "
     "channel, with the contours where the dipole is 1%, 5%, 10% and 50% short."},
    {"radius-threshold",
     "The paper's conclusion made quantitative: for each [JMLH01] material and channel, the "
     "radius below which the dipole is more than 5% off at 2 mm from the entry point."},
    {"mc-validation",
     "Both diffusion models against Monte Carlo photon transport, for the paper's case at "
     "three radii and for Skin1 and Marble at 1 cm: the reflectance, and each model's "
     "relative difference from the simulation."},
    {"terminator",
     "The sphere under ordinary light: the exitance against the angle from the light, across "
     "the terminator where curvature shows most, each model against photon transport, and "
     "Skin1's colour there."},
    {"lit-spheres",
     "Skin1, marble and potato spheres of radius 1 cm under a distant light at 0°, 60° and "
     "90° from the view, the left half exact, the right half dipole."},
    {"preintegrated-lut",
     "Penner's pre-integrated skin table for Skin1 (N·L against curvature) made from the exact "
     "sphere kernel, from the dipole on the sphere and by Penner's ring integral, and how far "
     "the last two are from the first."},
    {"model-scoreboard",
     "Which model to trust: the exact sphere's point or beam source with the extrapolated or "
     "Robin boundary, the dipole, and the renderer models (photon beam diffusion, normalized "
     "diffusion, the directional dipole), each against photon transport ring by ring, under a "
     "pencil beam and a distant light, for the paper's medium, Skin1, Marble and Potato, on "
     "spheres and on the half-space."},
    {"environment",
     "The sphere under real lighting: Skin1 red at R0 = 10 mm in RH01's three environments "
     "and under a sun over a sky, the paper's exact model, the best model (beam/robin), the "
     "dipole, the flat surface and wrap shading, each over photon transport patch by patch."},
    {"beyond-sphere",
     "Beyond the sphere: Skin1 red in ellipsoids 30:10:10 and 30:20:10 mm under the pencil beam "
     "at the pole and the distant light, the planar profile, the sphere at the mean curvature "
     "and at the directional curvature, each over photon transport along the principal "
     "directions."},
};

std::string figure_list() {
  std::string names;
  for (const std::string& n : figure_names()) names += n + ", ";
  return names + "all";
}

std::vector<Medium> media_from(const Arguments& a, double default_eta) {
  const auto s = a.number_list("sigma-s"), ab = a.number_list("sigma-a");
  if (s.size() != ab.size() || (s.size() != 1 && s.size() != 3))
    throw UsageError("--sigma-s and --sigma-a take one value each or three each");
  const double eta = a.number("eta").value_or(default_eta);
  std::vector<Medium> out;
  for (std::size_t c = 0; c < s.size(); ++c) {
    out.push_back({s[c], ab[c], eta});
    validate(out.back());
  }
  return out;
}

FigureRequest request_for(const std::string& name, const Arguments& a, bool all) {
  if (!all)
    for (const char* option : {"sigma-s", "sigma-a", "eta", "radii", "max-distance",
                                      "materials", "radius", "exposure", "material", "distance",
                                      "fraction", "photons", "seed", "max-rel-stderr"})
      if (a.has(option) && !kFigureOptions.at(name).count(option))
        throw UsageError(std::string("--") + option + " does not apply to " + name);
  FigureRequest r;
  r.name = name;
  r.width = int(a.integer("width").value_or(1400));
  r.height = int(a.integer("height").value_or(900));
  if (a.has("sigma-s") != a.has("sigma-a"))
    throw UsageError("give both --sigma-s and --sigma-a, or neither");
  const bool custom = a.has("sigma-s");
  // paper-profiles and terminator: one medium, the paper's unless given.
  auto paper_medium = [&] {
    if (custom) {
      const auto m = media_from(a, 1.3);
      if (m.size() != 1) throw UsageError(name + " takes one --sigma-s and one --sigma-a");
      r.paper_medium = m[0];
    } else if (const auto eta = a.number("eta")) {
      r.paper_medium.eta = *eta;
      validate(r.paper_medium);
    }
  };
  if (name == "paper-profiles") {
    paper_medium();
    if (a.has("radii")) r.radii_mm = a.number_list("radii");
    if (r.radii_mm.empty() || r.radii_mm.size() > 10)
      throw ParameterError("radii", double(r.radii_mm.size()), "[1, 10] radii", "");
    r.max_distance_mm = a.number("max-distance").value_or(0);
  } else if (name == "paper-spheres") {
    if (custom) {
      r.channels = media_from(a, 1.3);
      if (r.channels.size() != 3) throw UsageError("a custom sphere takes three --sigma-s and --sigma-a values");
      r.sphere_materials = {"custom"};
    }
    if (const auto list = a.text("materials")) {
      if (custom) throw UsageError("give --materials or custom coefficients, not both");
      r.sphere_materials.clear();
      std::stringstream in(*list);
      for (std::string m; std::getline(in, m, ',');) {
        if (!find_material(m))
          throw UsageError("--materials: unknown material '" + m + "' (" + material_names() + ")");
        r.sphere_materials.push_back(find_material(m)->name);
      }
      if (r.sphere_materials.empty() || r.sphere_materials.size() > 4)
        throw ParameterError("materials", double(r.sphere_materials.size()), "[1, 4] names", "");
    }
    r.sphere_radius_mm = a.number("radius").value_or(10);
    r.exposure = float(a.number("exposure").value_or(0));
    require_in_range("exposure", r.exposure, -8, 8, "stops");
  } else if (name == "lit-spheres") {
    r.sphere_radius_mm = a.number("radius").value_or(10);
    r.exposure = float(a.number("exposure").value_or(0));
    require_in_range("exposure", r.exposure, -8, 8, "stops");
  } else if (name == "curvature-map") {
    if (custom) {
      if (a.has("material")) throw UsageError("give --material or custom coefficients, not both");
      r.channels = media_from(a, 1.3);
      r.channels_name = "custom coefficients";
    } else {
      const std::string material = a.text("material").value_or("Skin1");
      const Material* m = find_material(material);
      if (!m) throw UsageError("--material: unknown material '" + material + "' (" + material_names() + ")");
      r.channels_name = m->name;
      const double eta = a.number("eta").value_or(m->eta);
      for (int c = 0; c < 3; ++c) r.channels.push_back({m->sigma_s_per_mm[c], m->sigma_a_per_mm[c], eta});
      for (const Medium& medium : r.channels) validate(medium);
    }
    r.max_distance_mm = a.number("max-distance").value_or(0);
  } else if (name == "radius-threshold") {
    r.distance_mm = a.number("distance").value_or(2);
    r.fraction = a.number("fraction").value_or(0.05);
  } else {  // mc-validation, terminator, model-scoreboard, environment
    if (name == "terminator") paper_medium();
    if (name == "environment") {
      r.sphere_radius_mm = a.number("radius").value_or(10);
      validate_radius(find_material("Skin1")->channel(0), r.sphere_radius_mm);
      if (std::isinf(r.sphere_radius_mm)) throw UsageError("--radius: the environment figure needs a sphere");
    }
    const double photons = a.number("photons").value_or(1e6);
    if (!(photons >= 1e3 && photons <= 1e9 && photons == std::floor(photons)))
      throw ParameterError("photons", photons, "whole numbers in [1e3, 1e9]", "");
    r.mc_photons = std::uint64_t(photons);
    const long long seed = a.integer("seed").value_or(1);
    if (seed < 0) throw ParameterError("seed", double(seed), "[0, 2^63)", "");
    r.seed = std::uint64_t(seed);
    if (name == "model-scoreboard" || name == "environment" || name == "beyond-sphere") {
      r.max_rel_stderr = a.number("max-rel-stderr").value_or(0.05);
      require_in_range("max-rel-stderr", r.max_rel_stderr, 1e-4, 1, "");
    }
  }
  return r;
}

// One figure's "### NAME" subsection put in place of its old one in the README's figures
// section (or appended), the other figures' kept: what `figure NAME --readme` writes.
std::string merged_figures_section(const std::string& readme, const std::string& name,
                                   const std::string& subsection) {
  std::ifstream in(readme);
  std::stringstream all;
  all << in.rdbuf();
  const std::string text = all.str(), begin = "<!-- figures:begin -->", end = "<!-- figures:end -->";
  const std::size_t b = text.find(begin), e = text.find(end);
  if (b == std::string::npos || e == std::string::npos || e < b) return subsection;
  std::string body = text.substr(b + begin.size(), e - b - begin.size());
  while (!body.empty() && body.front() == '\n') body.erase(body.begin());
  const std::string heading = "### " + name + "\n";
  const std::size_t at = body.rfind(heading, 0) == 0 ? 0 : body.find("\n" + heading);
  if (at == std::string::npos) return body + subsection;
  const std::size_t start = at == 0 ? 0 : at + 1;
  std::size_t next = body.find("\n### ", start + heading.size());
  next = next == std::string::npos ? body.size() : next + 1;
  return body.substr(0, start) + subsection + body.substr(next);
}

// The command that regenerates one figure: this command line with the figure's name in
// place of NAME (or 'all') and without --readme.
std::string command_for(const std::string& name, const std::vector<std::string>& args) {
  std::vector<std::string> words = {name};
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--readme") {
      ++i;
      continue;
    }
    if (args[i].rfind("--readme=", 0) == 0) continue;
    words.push_back(args[i]);
  }
  return "sss-explorer figure " + quote_command_line(words);
}

}  // namespace

int run_figure(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return guarded("figure", err, [&] {
    if (args.empty())
      throw UsageError("missing NAME (" + figure_list() + "); see sss-explorer help figure");
    if (args[0] == "--help" || args[0] == "help") {
      out << kFigureHelp;
      return 0;
    }
    const std::string name = args[0];
    const bool all = name == "all";
    if (!all && !kFigureOptions.count(name))
      throw UsageError("unknown figure '" + name + "' (" + figure_list() + ")");
    const Arguments a(std::vector<std::string>(args.begin() + 1, args.end()),
                      {"out", "width", "height", "sigma-s", "sigma-a", "eta", "radii",
                       "max-distance", "materials", "radius", "exposure", "material", "distance",
                       "fraction", "readme", "photons", "seed", "max-rel-stderr"},
                      {"help"});
    if (a.has("help")) {
      out << kFigureHelp;
      return 0;
    }
    const auto dir = a.text("out");  // (validated after the options)
    if (!dir || dir->empty()) throw UsageError("missing --out DIR");
    const std::vector<std::string> names =
        all ? figure_names() : std::vector<std::string>{name};
    std::vector<FigureRequest> requests;  // all validated before anything is computed
    for (const std::string& n : names) requests.push_back(request_for(n, a, all));
    std::filesystem::create_directories(*dir);
    std::ostringstream section;
    bool figures_section = false;
    std::vector<std::pair<std::string, std::string>> own_sections;  // (name, body)
    for (FigureRequest& r : requests) {
      r.log = &err;
      const Figure f = make_figure(r);
      const std::string base = *dir + "/" + r.name;
      if (!write_png(base + ".png", f.image.width, f.image.height, f.image.rgba))
        throw std::runtime_error("cannot write " + base + ".png");
      const std::string command = command_for(r.name, args);
      std::ofstream(base + ".csv") << "# " << command << "\n" << f.csv;
      std::ofstream(base + ".json")
          << "{\n  \"figure\": " << json_string(r.name) << ",\n  \"command\": "
          << json_string(command) << ",\n  \"parameters\": " << f.parameters_json
          << ",\n  \"image\": {\"width\": " << f.image.width << ", \"height\": " << f.image.height
          << ", \"font\": " << json_string(figure_font_description()) << ", \"gl\": "
          << json_string(f.image.renderer) << "},\n  \"findings\": " << json_string(f.findings)
          << "\n}\n";
      err << "sss-explorer figure: wrote " << base << ".png, .csv, .json\n";
      out << "## " << r.name << "\n\n" << f.findings << "\n";
      const std::string image = "![" + r.name + "](FIGURE_DIR/" + r.name + ".png)\n\n";
      if (!f.readme_section.empty()) {
        // A section of its own; the figures section (`figure all`) points to it.
        own_sections.push_back({f.readme_section, kWhatItShows.at(r.name) + "\n\n" + image +
                                                      f.findings + "\nRegenerate: `" + command +
                                                      "`\n"});
        section << "### " << r.name << "\n\n" << kWhatItShows.at(r.name)
                << " Its table and image are in the README's `" << f.readme_section
                << "` section below.\n\nRegenerate: `" << command << "`\n\n";
        continue;
      }
      figures_section = true;
      section << "### " << r.name << "\n\n" << kWhatItShows.at(r.name) << "\n\n" << image
              << f.findings << "\nRegenerate: `" << command << "`\n\n";
    }
    if (const auto readme = a.text("readme")) {
      // Image paths relative to the README's folder.
      const auto base = std::filesystem::absolute(*readme).parent_path();
      const std::string relative = std::filesystem::relative(std::filesystem::absolute(*dir), base).string();
      auto with_paths = [&](std::string body) {
        for (std::size_t at; (at = body.find("FIGURE_DIR")) != std::string::npos;)
          body.replace(at, 10, relative);
        return body;
      };
      if (figures_section)
        rewrite_readme_section(*readme, "figures",
                               all ? with_paths(section.str())
                                   : merged_figures_section(*readme, name, with_paths(section.str())));
      for (const auto& [section_name, body] : own_sections)
        rewrite_readme_section(*readme, section_name, with_paths(body));
    }
    return 0;
  });
}

}  // namespace sss::cli
