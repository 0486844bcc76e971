// `sss-explorer figure`: every figure renders headlessly and writes valid files, and its
// CSV agrees with the `profile` command for the same parameters.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "viewer/cli_run.h"
#include "app/figure_launch.h"
#include "cli/commands.h"
#include "png_file.h"
#include "tolerances.h"

using namespace sss;

namespace {

using testing::Run;
Run run(const std::vector<std::string>& args) { return testing::run_cli(args); }

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Data rows of a CSV (lines not starting with '#'), split at commas; the first is the header.
std::vector<std::vector<std::string>> csv_rows(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  REQUIRE(it != header.end());
  return std::size_t(it - header.begin());
}

struct ProfileValues {
  double exact, dipole;
  std::string status;  // ok or below_error
};

// exact, dipole and exact_status from `profile` at one radius and distance.
ProfileValues profile_at(const std::vector<std::string>& medium, double radius,
                                     double distance) {
  std::vector<std::string> args = {"profile"};
  args.insert(args.end(), medium.begin(), medium.end());
  char r[40], d[40];
  std::snprintf(r, sizeof r, "%.17g", radius);
  std::snprintf(d, sizeof d, "%.17g", distance);
  args.insert(args.end(), {"--radius", r, "--distances", d});
  const Run p = run(args);
  REQUIRE(p.status == 0);
  std::stringstream in(p.out);
  std::vector<std::string> header, values;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::vector<std::string>& into = header.empty() ? header : values;
    for (std::string cell; std::getline(ss, cell, ',');) into.push_back(cell);
  }
  return {std::stod(values[column(header, "exact")]), std::stod(values[column(header, "dipole")]),
          values[column(header, "exact_status")]};
}

// The figure and `profile` make the same calls on the same inputs, the figure with more
// distances per call; a sample's sum may then run in another vector lane or the scalar
// tail, with its own FMA contraction: a few ulps.
constexpr double kSameComputation = 8 * test::kEps;

const std::string kDir = std::string(SSS_TEST_OUTPUT_DIR) + "/figures";

void check_files(const std::string& name, int width, int height) {
  int w = 0, h = 0;
  CHECK(!read_png(kDir + "/" + name + ".png", w, h).empty());
  CHECK(w == width);
  CHECK(h == height);
  const std::string json = read_file(kDir + "/" + name + ".json");
  CHECK_THAT(json, Catch::Contains("\"figure\": \"" + name + "\"") &&
                       Catch::Contains("\"command\": \"sss-explorer figure " + name) &&
                       Catch::Contains("\"findings\": ") && !Catch::Contains("nan"));
  CHECK(csv_rows(kDir + "/" + name + ".csv").size() > 2);
}

}  // namespace

TEST_CASE("figure paper-profiles: files, and the data of the profile command", "[figure][cli]") {
  const Run r = run({"figure", "paper-profiles", "--out", kDir, "--width", "700", "--height", "450"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  check_files("paper-profiles", 700, 450);
  CHECK_THAT(r.out, Catch::Contains("the dipole underestimates the reflectance on a sphere"));
  const auto rows = csv_rows(kDir + "/paper-profiles.csv");
  const auto& header = rows[0];
  for (double radius : {2.0, 10.0, 50.0}) {
    const std::string tag = radius == 2 ? "2" : radius == 10 ? "10" : "50";
    const std::size_t ce = column(header, "exact_R" + tag), cd = column(header, "dipole_R" + tag);
    for (std::size_t i : {1u, 40u, 120u}) {  // s = 0.05, 2 and 6 mm
      const double s = std::stod(rows[i][0]);
      const auto [exact, dipole, status] =
          profile_at({"--sigma-s", "1", "--sigma-a", "0.01", "--eta", "1.3"}, radius, s);
      INFO("R0 = " << radius << " s = " << s);
      CHECK(std::stod(rows[i][ce]) == Approx(exact).epsilon(kSameComputation));
      CHECK(std::stod(rows[i][cd]) == Approx(dipole).epsilon(kSameComputation));
    }
  }
  // Past pi R0 = 6.28 mm the 2 mm sphere has no data, and says so by an empty cell.
  CHECK(rows[200][column(header, "exact_R2")].empty());
}

TEST_CASE("figure curvature-map: files, and ratios of the profile command", "[figure][cli]") {
  const Run r = run({"figure", "curvature-map", "--out", kDir, "--width", "900", "--height", "400"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  check_files("curvature-map", 900, 400);
  const auto rows = csv_rows(kDir + "/curvature-map.csv");
  const auto& header = rows[0];
  const std::size_t red = column(header, "ratio_red"), blue = column(header, "ratio_blue");
  std::size_t checked = 0, masked = 0;
  for (std::size_t i = 1; i < rows.size(); i += 397) {
    const double radius = std::stod(rows[i][0]), s = std::stod(rows[i][1]);
    if (rows[i][blue].empty()) {  // only where the point does not exist or is unresolved
      ++masked;
      if (s > M_PI * radius || radius < 1.01 / (1.01 + 0.48)) continue;
      CHECK(profile_at({"--material", "Skin1", "--channel", "b"}, radius, s).status == "below_error");
      continue;
    }
    if (rows[i][red].empty()) continue;
    const auto [exact, dipole, status] =
        profile_at({"--material", "Skin1", "--channel", "r"}, radius, s);
    INFO("R0 = " << radius << " s = " << s);
    CHECK(std::stod(rows[i][red]) == Approx(exact / dipole).epsilon(kSameComputation));
    ++checked;
  }
  CHECK(checked > 5);
  CHECK(masked > 0);
  CHECK(!rows[rows.size() - 1][red].empty());  // R0 = 1 m, s = 20 mm: resolved in red
}

TEST_CASE("figure radius-threshold: the threshold is where the difference crosses 5%",
          "[figure][cli]") {
  const Run r = run({"figure", "radius-threshold", "--out", kDir, "--width", "900", "--height", "500"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  check_files("radius-threshold", 900, 500);
  const auto rows = csv_rows(kDir + "/radius-threshold.csv");
  REQUIRE(rows.size() == 1 + 12 * 3);
  const auto& header = rows[0];
  std::size_t found = 0;
  for (std::size_t i = 1; i < rows.size(); i += 5) {
    if (rows[i][column(header, "kind")] != "found") continue;
    ++found;
    const double radius = std::stod(rows[i][column(header, "threshold_radius_mm")]);
    const std::vector<std::string> medium = {"--sigma-s", rows[i][2], "--sigma-a", rows[i][3],
                                             "--eta", rows[i][4]};
    // Bisected to 1e-6 in ln R0: 1e-4 either side is clearly on each side.
    const auto [e0, d0, s0] = profile_at(medium, radius * (1 - 1e-4), 2.0);
    const auto [e1, d1, s1] = profile_at(medium, radius * (1 + 1e-4), 2.0);
    INFO(rows[i][0] << " " << rows[i][1] << " R0 = " << radius);
    CHECK(std::fabs(e0 / d0 - 1) > 0.05);
    CHECK(std::fabs(e1 / d1 - 1) <= 0.05);
  }
  CHECK(found > 0);
}

TEST_CASE("figure paper-spheres: the two spheres render headlessly", "[figure][cli]") {
  const Run r = run({"figure", "paper-spheres", "--out", kDir, "--width", "640", "--height", "400"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  check_files("paper-spheres", 640, 400);
  int w = 0, h = 0;
  const auto rgba = read_png(kDir + "/paper-spheres.png", w, h);
  // A lit pixel near each sphere's centre (the pencil beam's entry point).
  for (int cx : {w / 4, 3 * w / 4}) {
    const std::size_t i = (std::size_t(h / 2 + 10) * w + cx) * 4;
    CHECK(int(rgba[i]) + rgba[i + 1] + rgba[i + 2] > 300);
  }
}

TEST_CASE("figure: bad input is refused with the reason", "[figure][cli]") {
  Run r = run({"figure", "nosuch", "--out", kDir});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("unknown figure 'nosuch'"));
  r = run({"figure", "paper-profiles"});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("missing --out DIR"));
  r = run({"figure", "radius-threshold", "--out", kDir, "--radii", "5"});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--radii does not apply to radius-threshold"));
  r = run({"figure", "paper-profiles", "--out", kDir, "--radii", "0.5"});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("radius = 0.5 mm is outside the valid range"));
  r = run({"figure", "curvature-map", "--out", kDir, "--material", "Cheese"});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("unknown material 'Cheese'"));
  CHECK(r.out.empty());
}

TEST_CASE("explorer export menu: the figure command for the current parameters, run as a child",
          "[figure][ui]") {
  ui::ExplorerParams p;  // Skin1 RGB, R0 = 10 mm
  CHECK(figure_arguments(p, "curvature-map", "out") ==
        std::vector<std::string>{"figure", "curvature-map", "--out", "out", "--material", "Skin1"});
  p.material = -1;  // custom: the coefficients themselves
  p.radius_mm = 25;
  const auto spheres = figure_arguments(p, "paper-spheres", "out");
  CHECK(std::find(spheres.begin(), spheres.end(), "0.74,0.88,1.01") != spheres.end());
  CHECK(std::find(spheres.begin(), spheres.end(), "25") != spheres.end());
  const auto profiles = figure_arguments(p, "paper-profiles", "out");
  CHECK(std::find(profiles.begin(), profiles.end(), "0.032") != profiles.end());  // red σa
  // The real binary writes it; the launcher reports the last line of its stderr.
  const std::string dir = kDir + "/launched";
  FigureLauncher launcher(SSS_EXPLORER_BINARY);
  auto args = figure_arguments(p, "paper-profiles", dir);
  args.insert(args.end(), {"--width", "640", "--height", "400"});
  REQUIRE(launcher.launch(args));
  launcher.wait();
  CHECK_FALSE(launcher.running());
  CHECK_THAT(launcher.status(), Catch::Contains("wrote " + dir + "/paper-profiles.png"));
  int w = 0, h = 0;
  CHECK(!read_png(dir + "/paper-profiles.png", w, h).empty());
  // A failing command's message comes back instead.
  REQUIRE(launcher.launch({"figure", "nosuch", "--out", dir}));
  launcher.wait();
  CHECK_THAT(launcher.status(), Catch::Contains("unknown figure 'nosuch'"));
}

TEST_CASE("figure mc-validation: five cases of thirty rings, with both models", "[figure][cli][mc]") {
  const Run r = run({"figure", "mc-validation", "--out", kDir, "--photons", "3000", "--width", "1200",
                     "--height", "600"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  check_files("mc-validation", 1200, 600);
  const auto rows = csv_rows(kDir + "/mc-validation.csv");
  CHECK(rows.size() == 1 + 5 * 30);
  CHECK_THAT(r.out, Catch::Contains("exact closer to MC"));
  const Run bad = run({"figure", "mc-validation", "--out", kDir, "--photons", "10"});
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Catch::Contains("photons = 10 is outside the valid range"));
}

TEST_CASE("mc: CSV with the totals, and errors that name the option", "[cli][mc]") {
  const Run r = run({"mc", "--sigma-s", "1", "--sigma-a", "0.01", "--radius", "10", "--photons",
                     "20000", "--samples", "5", "--max-distance", "10"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("# total diffuse reflectance (fraction of incident power) = ") &&
                        Catch::Contains("# absorbed fraction = ") &&
                        Catch::Contains("\ndistance_mm,mc,mc_stderr,exact,dipole,model\n1,") &&
                        !Catch::Contains("nan"));
  // The same seed, the same numbers: reproducible from the command line.
  const Run again = run({"mc", "--sigma-s", "1", "--sigma-a", "0.01", "--radius", "10", "--photons",
                         "20000", "--samples", "5", "--max-distance", "10"});
  auto data = [](const std::string& out) { return out.substr(out.find("distance_mm")); };
  CHECK(data(again.out) == data(r.out));
  Run bad = run({"mc", "--sigma-s", "1", "--sigma-a", "0.01", "--radius", "10", "--photons",
                 "1000", "--samples", "5", "--max-distance", "40"});
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Catch::Contains("max-distance = 40 mm is outside the valid range"));
  CHECK(bad.out.empty());
  bad = run({"mc", "--sigma-s", "1", "--sigma-a", "0", "--radius", "inf", "--photons", "1000",
             "--samples", "5", "--max-distance", "4"});
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Catch::Contains("no finite mean"));
  bad = run({"mc", "--sigma-s", "1", "--sigma-a", "0.01", "--radius", "10", "--photons", "1000",
             "--distances", "3,2"});
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Catch::Contains("distances = 2 mm"));
}

TEST_CASE("figure model-scoreboard: every case, light and model, and its own README section",
          "[figure][cli][mc][slow]") {
  // Few photons, so every ring with photons counts (--max-rel-stderr 1): the shape of the
  // scoreboard, not its numbers.
  std::filesystem::create_directories(kDir);
  const std::string readme = kDir + "/scoreboard-readme.md";
  std::ofstream(readme) << "top\n<!-- figures:begin -->\nkeep figures\n<!-- figures:end -->\n"
                           "middle\n<!-- model-scoreboard:begin -->\nold table\n"
                           "<!-- model-scoreboard:end -->\nbottom\n";
  const Run r = run({"figure", "model-scoreboard", "--out", kDir, "--photons", "2000",
                     "--max-rel-stderr", "1", "--width", "800", "--height", "400", "--readme", readme});
  INFO(r.err);
  REQUIRE(r.status == 0);
  check_files("model-scoreboard", 800, 400);
  CHECK_THAT(r.err, Catch::Contains("[34/34] Potato_r_halfspace, pencil") && Catch::Contains(" s in all"));
  const auto rows = csv_rows(kDir + "/model-scoreboard.csv");
  // 20 cases × 2 lights, less the 6 half-spaces' distant light; 4 exact models, the dipole
  // and 6 renderer columns.
  constexpr std::size_t kRuns = 34, kModels = 11;
  REQUIRE(rows.size() == 1 + kRuns * kModels);
  const auto& header = rows[0];
  for (const char* name : {"case", "material", "channel", "radius_mm", "light", "model", "rings",
                           "mean_abs_dev", "worst_abs_dev", "mc_median_rel_stderr"})
    column(header, name);
  std::set<std::string> keys;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    keys.insert(row[column(header, "case")] + " " + row[column(header, "light")] + " " +
                row[column(header, "model")]);
    INFO(row[0] << " " << row[4] << " " << row[5]);
    CHECK(std::stoi(row[column(header, "rings")]) > 0);
    const double mean = std::stod(row[column(header, "mean_abs_dev")]);
    const double worst = std::stod(row[column(header, "worst_abs_dev")]);
    const double noise = std::stod(row[column(header, "mc_median_rel_stderr")]);
    CHECK(std::isfinite(mean));
    CHECK(std::isfinite(worst));
    CHECK(worst >= mean);
    CHECK((std::isfinite(noise) && noise > 0));
  }
  const std::vector<std::string> cases = {
      "paper_R5", "paper_R10", "paper_R20", "paper_R50", "paper_halfspace", "Skin1_r_R10",
      "Skin1_r_R20", "Skin1_g_R10", "Skin1_g_R20", "Skin1_b_R10", "Skin1_b_R20", "Marble_r_R10",
      "Marble_r_R20", "Potato_r_R10", "Potato_r_R20", "Skin1_r_halfspace", "Skin1_g_halfspace",
      "Skin1_b_halfspace", "Marble_r_halfspace", "Potato_r_halfspace"};
  for (const std::string& c : cases)
    for (const char* light : {"pencil", "distant"})
      for (const char* model : {"point/extrapolated", "point/robin", "beam/extrapolated",
                                "beam/robin", "dipole", "pbd", "pbd_multiple", "burley",
                                "burley_diffuse", "burley_dmfp", "directional-dipole"}) {
        if (c.find("halfspace") != std::string::npos && std::string(light) == "distant") continue;
        INFO(c << " " << light << " " << model);
        CHECK(keys.count(c + " " + light + " " + model));
      }
  CHECK(keys.size() == kRuns * kModels);
  const std::string json = read_file(kDir + "/model-scoreboard.json");
  CHECK_THAT(json, Catch::Contains("\"photons\": 2000") && Catch::Contains("\"seed\": 1") &&
                       Catch::Contains("--max-rel-stderr 1"));
  // Only the marked section changes, and it holds the table and the goal.
  const std::string text = read_file(readme);
  CHECK(text.rfind("top\n<!-- figures:begin -->\nkeep figures\n<!-- figures:end -->\nmiddle\n"
                   "<!-- model-scoreboard:begin -->\n", 0) == 0);
  const std::string tail = "<!-- model-scoreboard:end -->\nbottom\n";
  CHECK((text.size() > tail.size() && text.substr(text.size() - tail.size()) == tail));
  CHECK_THAT(text, !Catch::Contains("old table") && Catch::Contains("| paper, R₀ = 10 mm | pencil |") &&
                       Catch::Contains("**Goal**") && Catch::Contains("model-scoreboard.png") &&
                       Catch::Contains("**The planar check**") &&
                       Catch::Contains("| Skin1 b, half-space | pencil |") &&
                       Catch::Contains("curvature effect") &&
                       Catch::Contains("Regenerate: `sss-explorer figure model-scoreboard"));
}

TEST_CASE("figure NAME --readme replaces only its own subsection of the figures section",
          "[cli][figure][env]") {
  const std::string dir = std::string(SSS_TEST_OUTPUT_DIR) + "/figure_merge";
  const std::string readme = dir + "/README.md";
  std::filesystem::create_directories(dir);
  std::ofstream(readme) << "# t\n\n<!-- figures:begin -->\n### paper-profiles\n\nkept\n\n"
                           "### environment\n\nold\n\n### terminator\n\nkept too\n\n"
                           "<!-- figures:end -->\ntail\n";
  std::ostringstream out, err;
  const int status = sss::cli::run({"figure", "environment", "--photons", "2000", "--out", dir,
                                    "--readme", readme},
                                   out, err);
  INFO(err.str());
  REQUIRE(status == 0);
  std::ifstream in(readme);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  CHECK_THAT(s, Catch::Contains("### paper-profiles\n\nkept\n\n### environment\n"));
  CHECK_THAT(s, Catch::Contains("### terminator\n\nkept too"));
  CHECK(s.find("\nold\n") == std::string::npos);
  CHECK_THAT(s, Catch::Contains("rh01:grace"));
  CHECK_THAT(s, Catch::EndsWith("<!-- figures:end -->\ntail\n"));
}
