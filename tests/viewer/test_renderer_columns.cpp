// --models on profile, lit and mc (issue #13): the columns, their names and values, the
// metadata, the errors, and the default output left as it was.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "viewer/cli_run.h"
#include "cli/arguments.h"
#include "cli/commands.h"
#include "monte_carlo.h"
#include "renderer/renderer_models.h"

using namespace sss;

namespace {

using testing::Run;
Run run(const std::vector<std::string>& args) { return testing::run_cli(args); }

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string comments;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

Table parse(const std::string& text) {
  Table t;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) == 0)
      t.comments += line + "\n";
    else if (t.header.empty())
      t.header = split(line);
    else
      t.rows.push_back(split(line));
  }
  return t;
}

std::size_t index_of(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  FAIL("no column " << name);
  return 0;
}

const std::vector<std::string> kProfile = {"profile", "--sigma-s", "1", "--sigma-a", "0.01",
                                           "--radius", "10", "--distances", "0,0.5,3,20"};

}  // namespace

TEST_CASE("profile --models adds one column per variant, exact to the last bit",
          "[cli][renderer]") {
  std::vector<std::string> args = kProfile;
  args.insert(args.end(), {"--models", "burley,pbd,directional-dipole"});
  const Run r = run(args);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Table t = parse(r.out);
  const std::vector<std::string> expected = {
      "distance_mm", "exact", "dipole", "planar_dipole", "chord_dipole", "exact_error",
      "exact_status", "burley", "burley_diffuse", "burley_dmfp", "pbd", "pbd_multiple",
      "directional-dipole"};
  CHECK(t.header == expected);
  for (const char* name : {"burley", "burley_diffuse", "burley_dmfp", "pbd", "pbd_multiple",
                           "directional-dipole"})
    CHECK_THAT(t.comments, Catch::Contains(std::string("# column ") + name + ": "));
  const std::vector<double> s = {0, 0.5, 3, 20};
  const auto cols = renderer_pencil_columns(
      {1, 0.01, 1.3}, 10, s,
      renderer_columns({RendererModel::burley, RendererModel::pbd,
                        RendererModel::directional_dipole}));
  REQUIRE(t.rows.size() == 4);
  for (std::size_t i = 0; i < 4; ++i)
    for (const NamedColumn& c : cols) {
      const std::string cell = t.rows[i][index_of(t.header, c.name)];
      INFO(c.name << " at s = " << s[i] << ": " << cell);
      if (std::isinf(c.values[i])) {
        CHECK(cell == "inf");  // normalized diffusion's 1/r at s = 0
      } else {
        CHECK(std::stod(cell) == c.values[i]);  // the CSV's 17 digits read back exactly
      }
      CHECK(cell != "nan");
    }
  // "all" is every model; the first columns are unchanged by --models.
  args.back() = "all";
  const Table all = parse(run(args).out);
  CHECK(all.header.size() == 7 + 6);
  const Table plain = parse(run(kProfile).out);
  CHECK(plain.header.size() == 7);
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 7; ++j) CHECK(all.rows[i][j] == plain.rows[i][j]);
  CHECK_THAT(plain.comments, !Catch::Contains("# column "));
}

TEST_CASE("lit --models adds B/E0 of each renderer model", "[cli][renderer][lit]") {
  const Run r = run({"lit", "--sigma-s", "1", "--sigma-a", "0.01", "--radius", "10", "--angles",
                     "0,90,150", "--models", "burley"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Table t = parse(r.out);
  REQUIRE(t.rows.size() == 3);
  const auto cols = renderer_lit_columns({1, 0.01, 1.3}, 10, {0, 90, 150},
                                         renderer_columns(RendererModel::burley),
                                         LitColumnOptions{1e-6, nullptr});
  for (const NamedColumn& c : cols)
    for (std::size_t i = 0; i < 3; ++i)
      CHECK(std::stod(t.rows[i][index_of(t.header, c.name)]) == c.values[i]);
}

TEST_CASE("lit --pbd-depth picks pbd's depth rule and says which", "[cli][renderer][lit]") {
  const std::vector<std::string> base = {"lit", "--sigma-s", "1", "--sigma-a", "0.01", "--radius",
                                         "10", "--angles", "0,60", "--models", "pbd"};
  const Run converged = run(base);
  std::vector<std::string> args = base;
  args.insert(args.end(), {"--pbd-depth", "pbrt"});
  const Run pbrt = run(args);
  REQUIRE(converged.status == 0);
  REQUIRE(pbrt.status == 0);
  CHECK_THAT(converged.out, Catch::Contains("# pbd_depth: converged"));
  CHECK_THAT(pbrt.out, Catch::Contains("# pbd_depth: pbrt"));
  const Table a = parse(converged.out), b = parse(pbrt.out);
  LitColumnOptions o{1e-6, nullptr};
  o.pbd_depth = PbdDepthRule::pbrt;
  const auto cols = renderer_lit_columns({1, 0.01, 1.3}, 10, {0, 60}, {RendererColumn::pbd}, o);
  for (std::size_t i = 0; i < 2; ++i) {
    const double x = std::stod(a.rows[i][index_of(a.header, "pbd")]);
    const double y = std::stod(b.rows[i][index_of(b.header, "pbd")]);
    CHECK(y == cols[0].values[i]);
    // The variants differ by pbrt's midpoint error, 1e-4..1e-3 of the integral.
    CHECK(std::fabs(x / y - 1) < 1e-3);
    CHECK(x != y);
  }
  args.back() = "midpoint";
  const Run bad = run(args);
  CHECK(bad.status != 0);
  CHECK_THAT(bad.err, Catch::Contains("--pbd-depth") && Catch::Contains("converged, pbrt"));
}

TEST_CASE("mc --models prints the renderer columns beside its tally", "[cli][renderer][mc]") {
  const Run r = run({"mc", "--sigma-s", "1", "--sigma-a", "0.01", "--radius", "10", "--photons",
                     "2000", "--samples", "3", "--max-distance", "6", "--models", "pbd"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Table t = parse(r.out);
  CHECK(t.header.back() == "pbd_multiple");
  CHECK(t.header[t.header.size() - 2] == "pbd");
  McOptions o;
  o.radius_mm = 10;
  o.ring_edges_mm = {0, 2, 4, 6};
  const DiffusionRings d = diffusion_rings(o, {}, renderer_columns(RendererModel::pbd));
  REQUIRE(t.rows.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    // mc prints 10 significant digits.
    CHECK(std::stod(t.rows[i][index_of(t.header, "pbd")]) ==
          Approx(d.renderer[0].values[i]).epsilon(1e-9));
    CHECK(std::stod(t.rows[i][index_of(t.header, "pbd_multiple")]) <
          std::stod(t.rows[i][index_of(t.header, "pbd")]));
  }
}

TEST_CASE("a bad --models list is refused, naming the option and the names", "[cli][renderer][errors]") {
  for (const std::string command : {"profile", "lit", "mc"}) {
    std::vector<std::string> args = {command, "--sigma-s", "1", "--sigma-a", "0.01", "--radius",
                                     "10", "--models", "pbd,jensen"};
    if (command == "profile") args.insert(args.end(), {"--distances", "1"});
    if (command == "lit") args.insert(args.end(), {"--angles", "0"});
    if (command == "mc") args.insert(args.end(), {"--photons", "100", "--distances", "1"});
    const Run r = run(args);
    INFO(command << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK_THAT(r.err, Catch::Contains("--models: 'jensen' is not one of pbd, burley, "
                                      "directional-dipole, all"));
    CHECK_THAT(run({command, "--help"}).out, Catch::Contains("--models"));
  }
}
