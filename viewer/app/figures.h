// The paper's results and the curvature question as figures (issue #6), drawn headlessly
// with the explorer's own plot, colour-map and sphere code: each one an image, the CSV of
// its data, its parameters, and one or two sentences of what it measured.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "headless/headless_render.h"
#include "medium.h"

namespace sss {

struct FigureRequest {
  std::string name;  // one of figure_names()
  // paper-profiles: the medium and radii (the half-space is always added).
  Medium paper_medium{1.0, 0.01, 1.3};
  std::vector<double> radii_mm = {2, 5, 10, 20, 50};
  double max_distance_mm = 0;  // 0: each figure's default (30 mm profiles, 20 mm map)
  // curvature-map: the channels and their name (a [JMLH01] material or "custom").
  std::vector<Medium> channels;
  std::string channels_name = "Skin1";
  // paper-spheres: the materials shown and their radius.
  std::vector<std::string> sphere_materials = {"Potato", "Marble"};
  double sphere_radius_mm = 10;
  float exposure = 0;
  // radius-threshold: the distance and the difference that counts as "not good enough".
  double distance_mm = 2;
  double fraction = 0.05;
  // mc-validation, terminator, model-scoreboard: photons per case (and channel), the seed.
  std::uint64_t mc_photons = 1'000'000;
  std::uint64_t seed = 1;
  // model-scoreboard: rings count where the simulation's relative standard error is below this.
  double max_rel_stderr = 0.05;
  int width = 1400, height = 900;
  // Progress of the long figures (model-scoreboard), or nullptr for none.
  std::ostream* log = nullptr;
};

struct Figure {
  Image image;
  std::string csv;              // the data, '#' lines with the parameters first
  std::string parameters_json;  // a JSON object of the parameters
  std::string findings;         // Markdown: what the figure shows, with measured numbers
  // Non-empty: the README section of its own (<!-- NAME:begin/end -->) that --readme
  // rewrites with it, instead of giving it a place in the figures section.
  std::string readme_section;
};

const std::vector<std::string>& figure_names();

// Throws ParameterError for invalid parameters, std::runtime_error without GL.
Figure make_figure(const FigureRequest& request);

}  // namespace sss
