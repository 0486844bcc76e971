// (d) bad input refused with the right message; (e) the profile command end to end.
#include <catch2/catch.hpp>
#include <cfloat>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "viewer/cli_run.h"
#include "cli/arguments.h"
#include "cli/commands.h"
#include "reference_table.h"
#include "lighting/distant_light.h"
#include "sphere_profile.h"
#include "sphere/single_scattering.h"
#include "optics/fresnel.h"
#include "parameter_error.h"
#include "tolerances.h"

using namespace sss;

namespace {

using testing::Run;
using testing::run_command;
Run run_profile(const std::vector<std::string>& args) { return run_command("profile", args); }

struct Csv {
  std::vector<std::string> comments;
  std::string header;
  std::vector<std::vector<std::string>> rows;
};

Csv parse(const std::string& text) {
  Csv csv;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) == 0) {
      csv.comments.push_back(line);
    } else if (csv.header.empty()) {
      csv.header = line;
    } else {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
      csv.rows.push_back(cells);
    }
  }
  return csv;
}

void require_refusal(const std::vector<std::string>& args, const std::string& message) {
  const Run r = run_profile(args);
  INFO("args: " << cli::quote_command_line(args) << "\nstderr: " << r.err);
  CHECK(r.status == 2);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Catch::Contains(message));
}

const std::vector<std::string> kGood = {"--sigma-s", "1", "--sigma-a", "0.01", "--radius", "10"};

std::vector<std::string> with(std::vector<std::string> base, const std::vector<std::string>& more) {
  base.insert(base.end(), more.begin(), more.end());
  return base;
}

}  // namespace

TEST_CASE("profile prints the contract's CSV", "[cli][profile]") {
  const Run r = run_profile(with(kGood, {"--distances", "0,1,2.5,31.41"}));
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  const Csv csv = parse(r.out);
  CHECK(csv.header.rfind("distance_mm,exact,dipole,", 0) == 0);
  REQUIRE(csv.rows.size() == 4);
  CHECK(csv.rows[2][0] == "2.5");
  // The same numbers as the core, to the last digit (%.17g round-trips).
  const Profile p = sphere_profile({1.0, 0.01, 1.3}, 10.0, {0, 1, 2.5, 31.41});
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(std::stod(csv.rows[i][1]) == p.exact[i]);
    CHECK(std::stod(csv.rows[i][2]) == p.dipole[i]);
    CHECK(csv.rows[i].back() == "ok");
  }
  bool has_command = false, has_terms = false;
  for (const auto& c : csv.comments) {
    has_command |= c.find("# command: sss-explorer profile --sigma-s 1") == 0;
    has_terms |= c.find("terms=" + std::to_string(p.terms)) != std::string::npos;
  }
  CHECK(has_command);
  CHECK(has_terms);
}

TEST_CASE("profile agrees with the mpmath reference end to end", "[cli][profile][reference]") {
  for (const auto& c : test::load_reference(test::default_reference_path())) {
    if (c.name != "paper_R10" && c.name != "skin1_red") continue;
    std::string list;
    for (double d : c.distance_mm) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", d);
      list += (list.empty() ? "" : ",") + std::string(buf);
    }
    char s[40], a[40], e[40], rad[40];
    std::snprintf(s, sizeof s, "%.17g", c.medium.sigma_s_per_mm);
    std::snprintf(a, sizeof a, "%.17g", c.medium.sigma_a_per_mm);
    std::snprintf(e, sizeof e, "%.17g", c.medium.eta);
    std::snprintf(rad, sizeof rad, "%.17g", c.radius_mm);
    const Run r = run_profile({"--sigma-s", s, "--sigma-a", a, "--eta", e, "--radius", rad,
                               "--distances", list});
    REQUIRE(r.status == 0);
    const Csv csv = parse(r.out);
    REQUIRE(csv.rows.size() == c.exact.size());
    for (std::size_t i = 0; i < c.exact.size(); ++i) {
      if (c.exact[i] < test::kSignificantFractionOfPeak * c.peak()) continue;
      CHECK(std::abs(std::stold(csv.rows[i][1]) / c.exact[i] - 1) < test::kReferenceRelative);
    }
  }
}

TEST_CASE("materials are resolved by name and channel", "[cli][profile]") {
  const Run r = run_profile({"--material", "skin1", "--channel", "b", "--radius", "5",
                             "--samples", "3", "--max-distance", "2"});
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("sigma_s=1.01 mm^-1, sigma_a=0.48 mm^-1, eta=1.3") &&
                        Catch::Contains("(Skin1 channel b)"));
  const Csv csv = parse(r.out);
  REQUIRE(csv.rows.size() == 3);
  CHECK(csv.rows[0][0] == "0");
  CHECK(csv.rows[1][0] == "1");
  CHECK(csv.rows[2][0] == "2");
  // An explicit coefficient overrides the material's.
  const Run o = run_profile({"--material", "Skin1", "--sigma-a", "0", "--radius", "5",
                             "--distances", "1"});
  CHECK_THAT(o.out, Catch::Contains("sigma_a=0 mm^-1"));
}

TEST_CASE("bad input is refused with a message naming parameter, value and range",
          "[cli][profile][errors]") {
  require_refusal(with(kGood, {"--sigma-a", "-1", "--distances", "1"}), "given twice");
  require_refusal({"--sigma-s", "1", "--sigma-a", "-1", "--radius", "10", "--distances", "1"},
                  "sigma_a = -1 mm^-1 is outside the valid range [0, 10 mm^-1]");
  require_refusal({"--sigma-s", "abc", "--sigma-a", "0", "--radius", "10", "--distances", "1"},
                  "--sigma-s: 'abc' is not a number");
  require_refusal({"--sigma-s", "nan", "--sigma-a", "0", "--radius", "10", "--distances", "1"},
                  "--sigma-s: 'nan' is not a number");
  require_refusal({"--sigma-s", "200", "--sigma-a", "0", "--radius", "10", "--distances", "1"},
                  "sigma_s = 200 mm^-1 is outside the valid range [0.01, 100 mm^-1]");
  require_refusal({"--sigma-s", "1", "--sigma-a", "0", "--eta", "2.5", "--radius", "10",
                   "--distances", "1"},
                  "eta = 2.5 is outside the valid range [1, 2]");
  require_refusal({"--sigma-s", "1", "--sigma-a", "0", "--radius", "0.5", "--distances", "0"},
                  "radius = 0.5 mm is outside the valid range [1.01, 10000 mm]");
  require_refusal(with(kGood, {"--distances", "1,40"}),
                  "distance = 40 mm is outside the valid range [0, 31.41592653589793 mm]");
  require_refusal(with(kGood, {"--distances", "1,,2"}), "--distances: '' is not a number");
  require_refusal(with(kGood, {"--samples", "1", "--max-distance", "2"}),
                  "samples = 1 is outside the valid range [2, 1000000]");
  require_refusal(with(kGood, {"--samples", "10", "--max-distance", "0"}), "max-distance");
  require_refusal(with(kGood, {"--samples", "10"}), "--samples and --max-distance go together");
  require_refusal(kGood, "give either --distances or --samples");
  require_refusal(with(kGood, {"--distances", "1", "--tolerance", "0"}),
                  "tolerance = 0 is outside the valid range [1e-16, 0.01]");
  require_refusal(with(kGood, {"--distances", "1", "--backend", "gpu"}),
                  "--backend: 'gpu' is not one of cpu, opencl");
  require_refusal(with(kGood, {"--distances", "1", "--backend", "opencl", "--precision", "half"}),
                  "--precision: 'half' is not one of double, float");
  require_refusal(with(kGood, {"--distances", "1", "--precision", "float"}),
                  "--precision float needs --backend opencl");
  require_refusal(with(kGood, {"--distances", "1", "--backend", "opencl", "--device", "-1"}),
                  "device = -1 is outside the valid range [0, 1000]");
  require_refusal(with(kGood, {"--distances", "1", "--colour", "red"}), "unknown option --colour");
  require_refusal({"--sigma-s", "1", "--radius", "10", "--distances", "1"}, "missing --sigma-a");
  require_refusal({"--material", "jelly", "--radius", "10", "--distances", "1"},
                  "unknown material 'jelly'");
  require_refusal({"--material", "Skin1", "--channel", "x", "--radius", "10", "--distances", "1"},
                  "--channel: 'x' is not one of r, g, b");
  require_refusal({"--sigma-s", "1", "--sigma-a", "1e-400", "--radius", "10", "--distances", "1"},
                  "--sigma-a: '1e-400' is too small to represent");
  require_refusal({"--sigma-s", " 1", "--sigma-a", "0", "--radius", "10", "--distances", "1"},
                  "--sigma-s: ' 1' is not a number");
  require_refusal({"--sigma-s", "1", "--sigma-a", "0", "--radius", "inf", "--distances", "2e6"},
                  "distance = 2e+06 mm is outside the valid range [0, 1e+06 mm] (--distances)");
  // Parameter errors name the option that set them, and the radius says where 1.01 z0 is.
  require_refusal({"--sigma-s", "1", "--sigma-a", "1", "--radius", "0.3", "--distances", "0"},
                  "z0 = 1/(sigma_s + sigma_a) = 0.5 mm");
  require_refusal({"--sigma-s", "1", "--sigma-a", "11", "--radius", "3", "--distances", "0"},
                  "(--sigma-a)");
}

TEST_CASE("help for an unknown command is an error", "[cli]") {
  std::ostringstream out, err;
  CHECK(cli::run({"help", "frobnicate"}, out, err) == 2);
  CHECK(out.str().empty());
  CHECK_THAT(err.str(), Catch::Contains("unknown command 'frobnicate'"));
  CHECK(cli::run({"help", "profile"}, out, err) == 0);
  CHECK_THAT(out.str(), Catch::Contains("--max-distance"));
}

TEST_CASE("--help documents every option with its unit", "[cli][profile]") {
  const Run r = run_profile({"--help"});
  REQUIRE(r.status == 0);
  for (const char* option : {"--sigma-s", "--sigma-a", "--eta", "--radius", "--distances",
                             "--samples", "--max-distance", "--material", "--channel",
                             "--backend", "--tolerance"})
    CHECK_THAT(r.out, Catch::Contains(option));
  CHECK_THAT(r.out, Catch::Contains("mm^-1") && Catch::Contains("mm^-2"));
}

TEST_CASE("the half-space and the domain's corners print finite numbers", "[cli][profile]") {
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"--sigma-s", "1", "--sigma-a", "0.01", "--radius", "inf", "--distances", "0,1,1000"},
           {"--sigma-s", "100", "--sigma-a", "10", "--radius", "1e4", "--samples", "5",
            "--max-distance", "31415"},
           {"--sigma-s", "0.01", "--sigma-a", "0", "--eta", "1", "--radius", "1e4",
            "--samples", "5", "--max-distance", "31415"}}) {
    const Run r = run_profile(args);
    INFO(cli::quote_command_line(args) << "\n" << r.err);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.out, !Catch::Contains("nan") && !Catch::Contains("inf,"));
  }
}

TEST_CASE("sweep: a coarse grid over the domain passes every check", "[cli][sweep]") {
  std::ostringstream out, err;
  // Every affordable sigma_a > 0 profile against the 50-digit series, on a small budget.
  const int status = cli::run({"sweep", "--points", "3", "--samples", "8", "--reference-every",
                               "1", "--reference-terms", "300"},
                              out, err);
  INFO(out.str() << err.str());
  CHECK(status == 0);
  CHECK_THAT(out.str(), Catch::Contains("| NaN or Inf | 0 |") &&
                            Catch::Contains("| series not converged | 0 |") &&
                            Catch::Contains("(sigma_a > 0, series; one in 1 of the") &&
                            !Catch::Contains(" + 0 in 0 profiles"));
  // Grids of other sizes end exactly on the domain's edges (a rounded 1e4·(1 + ε) radius
  // was refused at 10 points); a cheap pass without references.
  for (const char* points : {"4", "7", "10"}) {
    std::ostringstream o, e;
    INFO("points " << points << ": " << e.str());
    CHECK(cli::run({"sweep", "--points", points, "--samples", "2", "--max-terms", "1e4",
                    "--reference-every", "0"},
                   o, e) == 0);
  }
  std::ostringstream o2, e2;
  CHECK(cli::run({"sweep", "--points", "1"}, o2, e2) == 2);
  CHECK_THAT(e2.str(), Catch::Contains("points = 1 is outside the valid range [2, 40]"));
}

namespace {


// Everything after the line that echoes the command (which differs by the options).
std::string after_command_line(const std::string& out, const std::string& echo) {
  const auto at = out.find(echo);
  REQUIRE(at != std::string::npos);
  return out.substr(out.find('\n', at) + 1);
}

std::string model_line(const std::string& out) {
  const auto at = out.find("\n# model: ");
  return at == std::string::npos ? "" : out.substr(at + 1, out.find('\n', at + 1) - at - 1);
}

const std::vector<std::string> kMc = {"--sigma-s", "1", "--sigma-a", "0.01", "--radius", "10",
                                      "--photons", "2000", "--samples", "3", "--max-distance", "6"};
const std::vector<std::string> kLit = {"--sigma-s", "1", "--sigma-a", "0.01", "--radius", "10",
                                       "--samples", "5"};

}  // namespace

TEST_CASE("The model options: bad --source and --boundary values are refused for profile, lit and mc",
          "[cli][profile][model][errors]") {
  const std::vector<std::pair<std::string, std::vector<std::string>>> commands = {
      {"profile", with(kGood, {"--distances", "1"})}, {"lit", kLit}, {"mc", kMc}};
  for (const auto& [command, base] : commands) {
    for (const auto& [extra, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
             {{"--source", "laser"}, "--source: 'laser' is not one of point, beam"},
             {{"--source", "Beam"}, "--source: 'Beam' is not one of point, beam"},
             {{"--boundary", "dirichlet"}, "--boundary: 'dirichlet' is not one of extrapolated, robin"},
             {{"--source", "beam", "--source", "point"}, "given twice"},
             {{"--boundary"}, "--boundary"}}) {
      const Run r = run_command(command, with(base, extra));
      INFO(command << " " << cli::quote_command_line(extra) << "\nstderr: " << r.err);
      CHECK(r.status == 2);
      CHECK(r.out.empty());
      CHECK_THAT(r.err, Catch::StartsWith("sss-explorer " + command + ": ") &&
                            Catch::Contains(message));
    }
    const Run help = run_command(command, {"--help"});
    CHECK_THAT(help.out, Catch::Contains("--source") && Catch::Contains("--boundary") &&
                             Catch::Contains("point") && Catch::Contains("robin"));
  }
}

TEST_CASE("The model options: the default output is the paper's, unchanged",
          "[cli][profile][model]") {
  const std::vector<std::string> explicit_model = {"--source", "point", "--boundary",
                                                   "extrapolated"};
  for (const auto& [command, base] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"profile", with(kGood, {"--samples", "5", "--max-distance", "4"})},
           {"lit", kLit},
           {"mc", kMc}}) {
    INFO(command);
    const Run plain = run_command(command, base);
    const Run named = run_command(command, with(base, explicit_model));
    REQUIRE(plain.status == 0);
    REQUIRE(named.status == 0);
    const std::string echo = command == "mc" ? "# sss-explorer mc " : "# command: ";
    std::string a = after_command_line(plain.out, echo), b = after_command_line(named.out, echo);
    if (command == "mc") {  // the throughput line is a timing
      auto drop_timing = [](std::string s) {
        const auto at = s.find("\n# cpu: ");
        return s.erase(at + 1, s.find('\n', at + 1) - at);
      };
      a = drop_timing(a);
      b = drop_timing(b);
    }
    CHECK(a == b);
  }
  // profile and lit say nothing of the paper's model (their output is as before); mc has a
  // `model` column, and says which model it is.
  CHECK(model_line(run_command("profile", with(kGood, {"--distances", "1"})).out).empty());
  CHECK(model_line(run_command("lit", kLit).out).empty());
  const Run mc = run_command("mc", kMc);
  CHECK(model_line(mc.out) ==
        "# model: point/extrapolated (" + model_description(SphereModel{}) + ")");
  const Csv csv = parse(mc.out);
  CHECK(csv.header == "distance_mm,mc,mc_stderr,exact,dipole,model");
  REQUIRE(csv.rows.size() == 3);
  for (const auto& row : csv.rows) {
    REQUIRE(row.size() == 6);
    CHECK(row[5] == row[3]);  // the paper's model is `exact`
  }
}

TEST_CASE("The model options: beam/robin prints the # model: line and the chosen exact column",
          "[cli][profile][model]") {
  const SphereModel beam_robin{SourceModel::beam, BoundaryModel::robin};
  const std::string line =
      "# model: beam/robin (" + model_description(beam_robin) + ")";
  const std::vector<std::string> options = {"--source", "beam", "--boundary", "robin"};
  const Run profile = run_command("profile", with(kGood, with({"--distances", "1,2.5"}, options)));
  REQUIRE(profile.status == 0);
  CHECK(model_line(profile.out) == line);
  const Csv csv = parse(profile.out);
  CHECK(csv.header.rfind("distance_mm,exact,dipole,", 0) == 0);  // `exact` keeps its name
  REQUIRE(csv.rows.size() == 2);
  ProfileOptions o;
  o.model = beam_robin;
  const Profile p = sphere_profile({1.0, 0.01, 1.3}, 10.0, {1, 2.5}, o);
  for (std::size_t i = 0; i < 2; ++i) CHECK(std::stod(csv.rows[i][1]) == p.exact[i]);
  // Only the source, or only the boundary: the other stays the paper's.
  const Run robin = run_command("profile", with(kGood, {"--distances", "1", "--boundary", "robin"}));
  CHECK_THAT(model_line(robin.out), Catch::StartsWith("# model: point/robin ("));
  // lit: point/robin (the lit beam's series is the costly one; the option reaches the
  // core alike).
  const Run lit = run_command("lit", with(kLit, {"--boundary", "robin"}));
  REQUIRE(lit.status == 0);
  CHECK(model_line(lit.out) ==
        "# model: point/robin (" +
            model_description({SourceModel::point, BoundaryModel::robin}) + ")");
  CHECK(parse(lit.out).header.rfind("angle_deg,exact,dipole,", 0) == 0);
  LitOptions lo;
  lo.model = {SourceModel::point, BoundaryModel::robin};
  const LitProfile lp = lit_profile({1.0, 0.01, 1.3}, 10.0, {0, 45, 90, 135, 180}, lo);
  const Csv lit_csv = parse(lit.out);
  REQUIRE(lit_csv.rows.size() == 5);
  for (std::size_t i = 0; i < 5; ++i) CHECK(std::stod(lit_csv.rows[i][1]) == lp.exact[i]);
  const Run mc = run_command("mc", with(kMc, options));
  REQUIRE(mc.status == 0);
  CHECK(model_line(mc.out) == line);
}

TEST_CASE("profile --source beam: no s = 0 row on the uniform grid, and s = 0 listed is refused",
          "[cli][profile][model]") {
  const std::vector<std::string> grid = with(kGood, {"--samples", "5", "--max-distance", "4"});
  const Csv point = parse(run_command("profile", grid).out);
  const Run r = run_command("profile", with(grid, {"--source", "beam"}));
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Csv beam = parse(r.out);
  REQUIRE(point.rows.size() == 5);
  REQUIRE(beam.rows.size() == 4);  // the point source's distances but s = 0
  CHECK(point.rows[0][0] == "0");
  for (std::size_t i = 0; i < 4; ++i) CHECK(beam.rows[i][0] == point.rows[i + 1][0]);
  CHECK_THAT(r.out, Catch::Contains("# below_error samples: 0 of 4"));
  // Where the beam diverges, s = 0 and the antipode s = pi R0, the core refuses the
  // distance; a grid ending at the antipode is refused naming --max-distance.
  require_refusal(with(kGood, {"--distances", "0,1", "--source", "beam"}), "distance = 0 mm");
  require_refusal(with(kGood, {"--distances", "0,1", "--source", "beam"}), "(--distances)");
  require_refusal(with(kGood, {"--samples", "3", "--max-distance", "31.415926535897931",
                               "--source", "beam"}),
                  "max-distance = 31.41592653589793 mm is outside the valid range");
}

// ---- issue #21: the anisotropy g, single scattering, Grosjean's diffusion coefficient ----

namespace {

std::vector<double> column(const Csv& csv, std::size_t index) {
  std::vector<double> v;
  for (const auto& row : csv.rows) v.push_back(std::stod(row.at(index)));
  return v;
}

std::string drop_mc_timing(std::string s) {
  const auto at = s.find("\n# cpu: ");
  return at == std::string::npos ? s : s.erase(at + 1, s.find('\n', at + 1) - at);
}

}  // namespace

TEST_CASE("the anisotropy option g: 0 changes nothing, the diffusion columns ignore it, and it is validated",
          "[cli][profile][anisotropy]") {
  for (const auto& [command, base] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"profile", with(kGood, {"--samples", "5", "--max-distance", "4"})},
           {"lit", kLit},
           {"mc", kMc}}) {
    INFO(command);
    const std::string echo = command == "mc" ? "# sss-explorer mc " : "# command: ";
    const Run plain = run_command(command, base);
    const Run zero = run_command(command, with(base, {"--g", "0"}));
    REQUIRE(plain.status == 0);
    REQUIRE(zero.status == 0);
    CHECK(drop_mc_timing(after_command_line(plain.out, echo)) ==
          drop_mc_timing(after_command_line(zero.out, echo)));
    const Run bad = run_command(command, with(base, {"--g", "1"}));
    CHECK(bad.status == 2);
    CHECK(bad.out.empty());
    CHECK_THAT(bad.err, Catch::Contains("g = 1 is outside the valid range [0, 0.99] (--g)"));
  }
  // A diffusion model sees only sigma_s': the same exact and dipole columns at g = 0.9, and
  // the medium line records g.
  const std::vector<std::string> grid = with(kGood, {"--distances", "0.5,2,6"});
  const Run iso = run_profile(grid), forward = run_profile(with(grid, {"--g", "0.9"}));
  REQUIRE(forward.status == 0);
  CHECK_THAT(forward.out, Catch::Contains("eta=1.3, g=0.9; radius=10 mm"));
  CHECK(column(parse(forward.out), 1) == column(parse(iso.out), 1));
  CHECK(column(parse(forward.out), 2) == column(parse(iso.out), 2));
}

TEST_CASE("mc --sigma-s is sigma_s' with --g too: the walk scatters with sigma_s'/(1 - g)",
          "[cli][mc][anisotropy]") {
  const Run forward = run_command("mc", with(kMc, {"--g", "0.8"}));
  INFO(forward.err);
  REQUIRE(forward.status == 0);
  CHECK_THAT(forward.out, Catch::Contains("(g=0.8, sigma_s'=1), sigma_a=0.01 mm^-1"));
  // sigma_s = 1/(1 − 0.8), printed in its shortest exact form.
  CHECK_THAT(forward.out, Catch::Contains("# sigma_s=" + format_number(1 / (1 - 0.8)) + " mm^-1"));
  // The diffusion columns are those of sigma_s' = 1, as at g = 0.
  const Csv g08 = parse(forward.out), g0 = parse(run_command("mc", kMc).out);
  CHECK(column(g08, 3) == column(g0, 3));  // exact
  CHECK(column(g08, 4) == column(g0, 4));  // dipole
  // ...and the photons see the anisotropy: within 0.2 mm of the entry, where once-scattered
  // light dominates, the isotropic medium sends back about twice as much (0.43 against
  // 0.21 mm^-2; the standard errors are 2 %).
  const std::vector<std::string> near = {"--sigma-s", "1",       "--sigma-a", "0.01",   "--radius", "10",
                                         "--photons", "20000",   "--samples", "3", "--max-distance", "0.6"};
  const Csv n0 = parse(run_command("mc", near).out), n8 = parse(run_command("mc", with(near, {"--g", "0.8"})).out);
  const double a = column(n0, 1)[0], b = column(n8, 1)[0];
  const double se = std::hypot(column(n0, 2)[0], column(n8, 2)[0]);
  CHECK(a - b > 10 * se);
}

TEST_CASE("the single-scattering option adds the term to exact, and is refused where it "
          "diverges and where it is not computed yet",
          "[cli][profile][single-scattering]") {
  const std::vector<std::string> grid =
      with(kGood, {"--distances", "0.5,2,6", "--source", "beam", "--boundary", "robin", "--g", "0.5"});
  const Run without = run_profile(grid), with_ss = run_profile(with(grid, {"--single-scattering"}));
  INFO(with_ss.err);
  REQUIRE(with_ss.status == 0);
  CHECK_THAT(model_line(with_ss.out), Catch::StartsWith("# model: beam/robin+ss ("));
  const std::vector<double> base = column(parse(without.out), 1), sum = column(parse(with_ss.out), 1);
  const Medium m{1, 0.01, 1.3, 0.5};
  const double albedo = 1 / 1.01;
  const std::vector<double> s = {0.5, 2, 6};
  REQUIRE(sum.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    const double term = pencil_single_scattering(m, 10, s[i], kSingleScatteringTolerance).value / albedo;
    // One addition and the CSV's shortest round-trip form: a few ulps of the sum.
    CHECK(std::fabs(sum[i] - base[i] - term) <= 8 * DBL_EPSILON * sum[i]);
    CHECK(term > 0);
  }
  // With the point source too; s = 0 diverges and is refused, and so is the grid's.
  require_refusal(with(kGood, {"--distances", "0,1", "--single-scattering"}), "distance = 0 mm");
  const Csv point_grid = parse(
      run_profile(with(kGood, {"--samples", "5", "--max-distance", "4", "--single-scattering"})).out);
  CHECK(point_grid.rows.size() == 4);
  // Under the distant light it is not computed yet: refused, naming the option.
  for (const auto& [command, args] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"lit", with(kLit, {"--single-scattering"})},
           {"mc", {"--sigma-s", "1", "--sigma-a", "0.01", "--radius", "10", "--photons", "100",
                   "--light", "directional", "--samples", "3", "--single-scattering"}}}) {
    const Run r = run_command(command, args);
    INFO(command << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK_THAT(r.err, Catch::Contains("--single-scattering: not computed under the distant light"));
  }
  // A flag takes no value.
  require_refusal(with(kGood, {"--distances", "1", "--single-scattering=yes"}), "takes no value");
}

TEST_CASE("the diffusion option grosjean names itself and reaches the exact column only",
          "[cli][profile][grosjean]") {
  const std::vector<std::string> grid = with(kGood, {"--distances", "0.5,2,6", "--sigma-a", "0.5"});
  std::vector<std::string> args = grid;
  args[3] = "0.5";  // the base's --sigma-a
  args.erase(args.end() - 2, args.end());
  const Run classical = run_profile(args), grosjean = run_profile(with(args, {"--diffusion", "grosjean"}));
  INFO(grosjean.err);
  REQUIRE(grosjean.status == 0);
  CHECK_THAT(model_line(grosjean.out), Catch::StartsWith("# model: point/extrapolated/grosjean ("));
  // D = (2 σa + σs')/(3 σt'²) = 2/6.75 in the derived line.
  CHECK_THAT(grosjean.out, Catch::Contains("D=" + format_number((2 * 0.5 + 1) / (3 * 1.5 * 1.5)) + " mm"));
  const Csv a = parse(classical.out), b = parse(grosjean.out);
  CHECK(column(a, 2) == column(b, 2));  // the dipole keeps the classical D
  ProfileOptions o;
  o.model.diffusion = DiffusionCoefficient::grosjean;
  const Profile p = sphere_profile({1, 0.5, 1.3}, 10, {0.5, 2, 6}, o);
  CHECK(column(b, 1) == p.exact);
  for (std::size_t i = 0; i < 3; ++i) CHECK(column(b, 1)[i] != column(a, 1)[i]);
  require_refusal(with(args, {"--diffusion", "fick"}), "--diffusion: 'fick' is not one of classical, grosjean");
  // --exitance flux-fluence: named in the model line, A from the Fresnel moments in the
  // derived line, the column the core's.
  const Run ff = run_profile(with(args, {"--exitance", "flux-fluence", "--source", "beam"}));
  INFO(ff.err);
  REQUIRE(ff.status == 0);
  CHECK_THAT(model_line(ff.out), Catch::StartsWith("# model: beam/extrapolated/ff ("));
  const double c1 = internal_fresnel_moment(1.3, 1), c2 = internal_fresnel_moment(1.3, 2);
  CHECK_THAT(ff.out, Catch::Contains("A=" + format_number((1 + 3 * c2) / (1 - 2 * c1))));
  ProfileOptions fo;
  fo.model.source = SourceModel::beam;
  fo.model.exitance = Exitance::flux_fluence;
  CHECK(column(parse(ff.out), 1) == sphere_profile({1, 0.5, 1.3}, 10, {0.5, 2, 6}, fo).exact);
  require_refusal(with(args, {"--exitance", "radiance"}), "--exitance: 'radiance' is not one of flux, flux-fluence");
}

TEST_CASE("profile and lit say how far the simpler models follow the exact one", "[cli][needs]") {
  // On a 10 m sphere the dipoles are the exact solution to far below 1 % over 30 mm; on a
  // 10 mm Skin1 sphere the planar dipole leaves 10 % within a few millimetres.
  const sss::testing::Run flat = sss::testing::run_cli(
      {"profile", "--sigma-s", "1", "--sigma-a", "0.01", "--radius", "10000", "--samples", "16", "--max-distance", "30"});
  REQUIRE(flat.status == 0);
  CHECK_THAT(flat.out, Catch::Contains("# against exact, planar_dipole: within 1 % over all, to s = 30 mm"));
  const sss::testing::Run skin = sss::testing::run_cli(
      {"profile", "--material", "Skin1", "--channel", "r", "--radius", "10", "--samples", "64",
       "--max-distance", "20", "--against-best"});
  REQUIRE(skin.status == 0);
  CHECK_THAT(skin.out, Catch::Contains("# against exact, planar_dipole: within 1 % to s = "));
  CHECK_THAT(skin.out, Catch::Contains("# against best (beam/robin), planar_dipole:"));
  const sss::testing::Run lit = sss::testing::run_cli(
      {"lit", "--material", "Skin1", "--channel", "r", "--radius", "10000", "--samples", "7"});
  REQUIRE(lit.status == 0);
  // The dipole follows exact wherever exact is resolved (to the terminator here: past it
  // exact is below its error); local is 0 at 90° where exact is not.
  CHECK_THAT(lit.out, Catch::Contains("# against exact, dipole: within 1 % over all, to gamma = 90 deg"));
  CHECK_THAT(lit.out, Catch::Contains("# against exact, local: within 1 % to gamma = 60 deg"));
}
