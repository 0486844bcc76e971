// sss-explorer env end to end (issue #22): uniform radiance at sigma_a = 0 against
// mpmath's pi Tbar, a sun against `lit`, RH01's Grace Cathedral against beta_l computed
// from `lit` by another quadrature, an HDR file, EXR output, and bad input refused.
#include <stb_image_write.h>
#include <tinyexr.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "viewer/cli_run.h"

using sss::testing::Run;
using sss::testing::run_cli;

namespace {

std::string output_path(const std::string& name) {
  const std::string path = std::string(SSS_TEST_OUTPUT_DIR) + "/" + name;
  std::remove(path.c_str());
  return path;
}

// Rows of a CSV (after '#' lines), as numbers where they are, keyed by the header.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& name) const {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  }
  double at(std::size_t row, const std::string& name) const { return std::stod(rows[row][col(name)]); }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  return cells;
}

Table parse(const std::string& text) {
  Table t;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (t.header.empty())
      t.header = split(line);
    else
      t.rows.push_back(split(line));
  }
  return t;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Table run_env(std::vector<std::string> args, const std::string& name) {
  const std::string path = output_path(name);
  args.insert(args.begin(), "env");
  args.insert(args.end(), {"--out", path});
  const Run r = run_cli(args);
  INFO(r.err);
  REQUIRE(r.status == 0);
  return parse(slurp(path));
}

std::map<std::string, double> uniform_reference() {
  std::map<std::string, double> v;
  std::ifstream in(std::string(SSS_TEST_DATA_DIR) + "/environment_reference.csv");
  for (std::string line; std::getline(in, line);) {
    const std::vector<std::string> c = split(line);
    if (c.size() == 3 && c[0] == "uniform") v[c[1]] = std::stod(c[2]);
  }
  return v;
}

double degrees(double rad) { return rad * 180 / M_PI; }

}  // namespace

TEST_CASE("env: uniform radiance at sigma_a = 0 gives pi Tbar at every normal",
          "[cli][env]") {
  const std::map<std::string, double> reference = uniform_reference();
  REQUIRE(reference.size() == 5);
  // The beam's sources stop where each refracted ray leaves: what crosses the sphere
  // unscattered, e^{-2 sigma_t' R0 cos theta_t} <= e^{-14.9} at R0 = 10 mm, is not diffuse
  // exitance; at 5 mm it is 1.8e-4 of the total for eta = 1.5, so the beam is checked at 10.
  const std::vector<std::vector<std::string>> models = {
      {}, {"--boundary", "robin"}, {"--source", "beam"}, {"--source", "beam", "--boundary", "robin"}};
  for (const std::string eta : {"1.3", "1.5"})
    for (const auto& model : models)
      for (const std::string radius : {"5", "10"}) {
        if (!model.empty() && model[1] == "beam" && radius == "5") continue;
        std::vector<std::string> args = {"--sigma-s", "1", "--sigma-a", "0", "--eta", eta,
                                         "--radius", radius, "--env", "uniform", "--width", "6",
                                         "--height", "3"};
        args.insert(args.end(), model.begin(), model.end());
        const Table t = run_env(args, "env_uniform.csv");
        REQUIRE(t.rows.size() == 18);
        for (std::size_t k = 0; k < t.rows.size(); ++k) {
          INFO("eta " << eta << " R0 " << radius << " model " << (model.empty() ? "paper" : model[1]));
          CHECK(std::fabs(t.at(k, "exact") / reference.at(eta) - 1) < 1e-4);  // the bar
        }
      }
}

TEST_CASE("env: a sun is lit at the angle between each normal and the sun", "[cli][env]") {
  const Table t = run_env({"--material", "Skin1", "--channel", "g", "--radius", "7", "--env",
                           "sun:90,0", "--width", "12", "--height", "6"},
                          "env_sun.csv");
  REQUIRE(t.rows.size() == 72);
  std::vector<double> gamma;
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const double th = t.at(k, "theta_deg") * M_PI / 180, ph = t.at(k, "phi_deg") * M_PI / 180;
    gamma.push_back(degrees(std::acos(std::sin(th) * std::cos(ph))));  // the angle to +x
  }
  std::vector<double> sorted = gamma;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  std::string angles;
  for (double g : sorted) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", g);
    angles += (angles.empty() ? "" : ",") + std::string(b);
  }
  const Run lit = run_cli({"lit", "--material", "Skin1", "--channel", "g", "--radius", "7",
                           "--angles", angles});
  REQUIRE(lit.status == 0);
  const Table l = parse(lit.out);
  double peak = 0;
  for (std::size_t i = 0; i < l.rows.size(); ++i) peak = std::max(peak, l.at(i, "exact"));
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const std::size_t i = static_cast<std::size_t>(
        std::lower_bound(sorted.begin(), sorted.end(), gamma[k]) - sorted.begin());
    for (const char* column : {"exact", "dipole", "local"}) {
      INFO("pixel " << k << " column " << column);
      CHECK(std::fabs(t.at(k, column) - l.at(i, column)) <= 1e-4 * peak);  // the bar
    }
  }
}

TEST_CASE("env: RH01's Grace Cathedral is Sum beta_l L_lm Y_lm with beta_l from lit",
          "[cli][env]") {
  // beta_l = 2 pi Int_0^pi B(gamma) P_l(cos gamma) sin gamma dgamma by Simpson's rule on
  // lit's 3601 samples (every 0.05 degrees), not env's Gauss nodes in cos gamma.
  const std::vector<std::string> medium = {"--material", "Skin1", "--channel", "r",
                                           "--radius", "10"};
  std::vector<std::string> lit_args = {"lit", "--samples", "3601"};
  lit_args.insert(lit_args.end(), medium.begin(), medium.end());
  const Run lit = run_cli(lit_args);
  REQUIRE(lit.status == 0);
  const Table l = parse(lit.out);
  REQUIRE(l.rows.size() == 3601);
  double beta[3] = {0, 0, 0}, peak = 0;
  const double h = M_PI / 3600;
  for (std::size_t i = 0; i < l.rows.size(); ++i) {
    const double g = h * static_cast<double>(i), t = std::cos(g), b = l.at(i, "exact");
    const double w = (i == 0 || i == 3600) ? 1 : (i % 2 ? 4 : 2);
    const double p[3] = {1, t, 0.5 * (3 * t * t - 1)};
    for (int k = 0; k < 3; ++k) beta[k] += 2 * M_PI * w * h / 3 * b * p[k] * std::sin(g);
    peak = std::max(peak, b);
  }
  // RH01 Table 1, Grace Cathedral, red: L00, L1-1, L10, L11, L2-2, L2-1, L20, L21, L22.
  const double L[9] = {.79, .39, -.34, -.29, -.11, -.26, -.16, .56, .21};
  std::vector<std::string> env_args = {"--env", "rh01:grace", "--width", "16", "--height", "8"};
  env_args.insert(env_args.end(), medium.begin(), medium.end());
  const Table t = run_env(env_args, "env_grace.csv");
  REQUIRE(t.rows.size() == 128);
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const double th = t.at(k, "theta_deg") * M_PI / 180, ph = t.at(k, "phi_deg") * M_PI / 180;
    const double x = std::sin(th) * std::cos(ph), y = std::sin(th) * std::sin(ph), z = std::cos(th);
    const double Y[9] = {0.282095, 0.488603 * y, 0.488603 * z, 0.488603 * x, 1.092548 * x * y,
                         1.092548 * y * z, 0.315392 * (3 * z * z - 1), 1.092548 * x * z,
                         0.546274 * (x * x - y * y)};
    double expected = 0;
    for (int k2 = 0; k2 < 9; ++k2) expected += beta[k2 == 0 ? 0 : k2 < 4 ? 1 : 2] * L[k2] * Y[k2];
    INFO("pixel " << k);
    CHECK(std::fabs(t.at(k, "exact") - expected) <= 1e-3 * peak);  // the bar
  }
}

TEST_CASE("env: an HDR image of constant radiance is the uniform environment", "[cli][env]") {
  const std::string hdr = output_path("env_constant.hdr");
  std::vector<float> pixels(3 * 32 * 16, 1.0f);
  REQUIRE(stbi_write_hdr(hdr.c_str(), 32, 16, 3, pixels.data()) != 0);
  const std::vector<std::string> medium = {"--sigma-s", "1", "--sigma-a", "0.01", "--radius", "8",
                                           "--width", "6", "--height", "3"};
  std::vector<std::string> a = medium, b = medium;
  a.insert(a.end(), {"--env", hdr});
  b.insert(b.end(), {"--env", "uniform"});
  const Table from_file = run_env(a, "env_file.csv"), uniform = run_env(b, "env_uniform2.csv");
  for (std::size_t k = 0; k < uniform.rows.size(); ++k)
    // The pixels' exact solid angles sum to 4 pi: L00 is exact; the l > 0 coefficients of
    // a constant, by the pixel-centre rule, are ~1e-3 of L00 (16 rows).
    CHECK(from_file.at(k, "exact") == Approx(uniform.at(k, "exact")).epsilon(2e-3));
}

TEST_CASE("env: EXR holds a column's RGB; bad input is refused and nothing written",
          "[cli][env]") {
  const std::string exr = output_path("env_sky.exr");
  const Run ok = run_cli({"env", "--material", "Skin1", "--radius", "10", "--env", "sky:30,45",
                          "--width", "8", "--height", "4", "--out", exr, "--column", "dipole"});
  INFO(ok.err);
  REQUIRE(ok.status == 0);
  float* rgba = nullptr;
  int w = 0, h = 0;
  const char* message = nullptr;
  REQUIRE(LoadEXR(&rgba, &w, &h, exr.c_str(), &message) == TINYEXR_SUCCESS);
  CHECK(w == 8);
  CHECK(h == 4);
  bool positive = true;
  for (int k = 0; k < w * h; ++k) positive &= rgba[4 * k] > 0 && rgba[4 * k + 2] > 0;
  CHECK(positive);  // the sky lights every normal's upper part: nothing is 0 or negative
  std::free(rgba);

  auto refused = [](std::vector<std::string> args, const std::string& text) {
    const std::string path = output_path("env_refused.csv");
    args.insert(args.begin(), "env");
    args.insert(args.end(), {"--out", path});
    const Run r = run_cli(args);
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains(text));
    CHECK_FALSE(std::ifstream(path).good());
  };
  const std::vector<std::string> m = {"--sigma-s", "1", "--sigma-a", "0.01", "--radius", "10"};
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> all = m;
    all.insert(all.end(), more.begin(), more.end());
    return all;
  };
  refused(with({"--env", "rh01:notre-dame"}), "'notre-dame' is not one of grace");
  refused(with({"--env", "/nonexistent/sky.hdr"}), "no such file");
  refused(with({"--env", "sun:10,400"}), "PHI = 400 deg is outside the valid range");
  refused(with({"--env", "uniform", "--width", "1"}), "width = 1 is outside the valid range [2, 4096]");
  refused(with({"--env", "uniform", "--sh-order", "65"}), "sh-order = 65 is outside the valid range [0, 64]");
  refused(m, "missing --env");
  refused(with({"--env", "uniform", "--column", "dipole"}), "--column is for --out FILE.exr");
}
