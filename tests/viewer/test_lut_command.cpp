// sss-explorer lut end to end: its CSV against `lit`, the EXR and 16-bit PNG read back,
// the JSON beside them, and bad input refused with nothing written.
#include <png.h>
#include <tinyexr.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "viewer/cli_run.h"
#include "cli/arguments.h"
#include "cli/commands.h"
#include "lighting/preintegrated_lut.h"
#include "lut_file.h"
#include "materials.h"

using namespace sss;

namespace {

using testing::Run;
using testing::run_cli;

std::string output_path(const std::string& name) {
  const std::string path = std::string(SSS_TEST_OUTPUT_DIR) + "/" + name;
  std::remove(path.c_str());
  std::remove(lut_json_path(path).c_str());
  return path;
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, sep);) cells.push_back(cell);
  return cells;
}

// The CSV rows after the '#' lines and the header.
struct Csv {
  std::vector<std::string> comments;
  std::string header;
  std::vector<std::vector<std::string>> rows;
};

Csv parse_csv(const std::string& text) {
  Csv csv;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) == 0) csv.comments.push_back(line);
    else if (csv.header.empty()) csv.header = line;
    else csv.rows.push_back(split(line, ','));
  }
  return csv;
}

// A 16-bit RGB PNG through libpng's own reader: the codes, row 0 first, into *codes
// (which lives in the caller: libpng's errors longjmp out of this frame).
bool read_png16_from(FILE* file, unsigned& width, unsigned& height, int& depth,
                     std::vector<unsigned>* codes) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, file);
  png_read_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  width = png_get_image_width(png, info);
  height = png_get_image_height(png, info);
  depth = png_get_bit_depth(png, info);
  const bool rgb = png_get_color_type(png, info) == PNG_COLOR_TYPE_RGB;
  png_bytepp rows = png_get_rows(png, info);
  for (unsigned j = 0; rgb && depth == 16 && j < height; ++j)
    for (unsigned k = 0; k < width * 3; ++k)
      codes->push_back(unsigned(rows[j][2 * k]) << 8 | rows[j][2 * k + 1]);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

std::vector<unsigned> read_png16(const std::string& path, unsigned& width, unsigned& height,
                                 int& depth) {
  std::vector<unsigned> codes;
  FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) return codes;
  if (!read_png16_from(file, width, height, depth, &codes)) codes.clear();
  std::fclose(file);
  return codes;
}

// The number after "key": in the JSON text (NaN when absent).
double json_number(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return NAN;
  return std::strtod(json.c_str() + at + key.size() + 4, nullptr);
}

std::vector<Medium> skin1() {
  const Material* m = find_material("Skin1");
  return {m->channel(0), m->channel(1), m->channel(2)};
}

const std::vector<std::string> kSmall = {"--material", "Skin1", "--width", "7", "--height", "3"};

std::vector<std::string> lut_args(const std::vector<std::string>& more) {
  std::vector<std::string> all = {"lut"};
  all.insert(all.end(), kSmall.begin(), kSmall.end());
  all.insert(all.end(), more.begin(), more.end());
  return all;
}

LutSpec small_spec(LutModel model) {
  LutSpec s;
  s.model = model;
  s.width = 7;
  s.height = 3;
  return s;
}

}  // namespace

TEST_CASE("lut's CSV agrees with lit at the same channel, radius and angles", "[cli][lut]") {
  const std::string path = output_path("lut_exact.csv");
  const Run r = run_cli(lut_args({"--model", "exact", "--out", path}));
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.empty());
  const Csv csv = parse_csv(slurp(path));
  CHECK(csv.header == "n_dot_l,radius_mm,r,g,b");
  REQUIRE(csv.rows.size() == 7 * 3);
  bool named_model = false;
  for (const std::string& c : csv.comments) named_model |= c == "# model: exact";
  CHECK(named_model);

  for (std::size_t row = 0; row < 3; ++row) {
    const std::string radius = csv.rows[row * 7][1];
    std::string angles;
    for (std::size_t i = 0; i < 7; ++i) {
      const std::vector<std::string>& cells = csv.rows[row * 7 + i];
      REQUIRE(cells[1] == radius);
      // γ exactly as the table computes it from N.L; %.17g carries it to lit unchanged.
      const double n = std::stod(cells[0]);
      char g[40];
      std::snprintf(g, sizeof g, "%.17g", std::min(180.0, std::acos(n) / (M_PI / 180)));
      angles += (i ? "," : "") + std::string(g);
    }
    for (int c = 0; c < 3; ++c) {
      const std::string channel(1, "rgb"[c]);
      const Run lit = run_cli({"lit", "--material", "Skin1", "--channel", channel, "--radius",
                               radius, "--angles", angles});
      REQUIRE(lit.status == 0);
      const Csv lit_csv = parse_csv(lit.out);
      REQUIRE(lit_csv.rows.size() == 7);
      double peak = 0;
      for (const auto& cells : lit_csv.rows) peak = std::max(peak, std::stod(cells[1]));
      for (std::size_t i = 0; i < 7; ++i) {
        const double from_lut = std::stod(csv.rows[row * 7 + i][2 + c]);
        const double from_lit = std::stod(lit_csv.rows[i][1]);
        INFO("row " << row << " channel " << channel << " column " << i);
        if (c == 2) {
          // Blue has Skin1's smallest z0, which sets lit's angular panels whether it is
          // computed alone or with r and g: the same computation, the same printed number
          // but for the rounding of lit's cached Funk–Hecke moments, which it recomputes
          // on more nodes when a channel or radius needs more terms (ε-level of the peak).
          CHECK(std::fabs(from_lut - from_lit) <= 1e-15 * peak);
        } else {
          // Alone, r and g get panels graded to their own z0: the same integral to lit's
          // target, 1e-7 × 1e-3 of the peak (the default tolerance), absolutely.
          CHECK(std::fabs(from_lut - from_lit) <= 1e-10 * peak);
        }
      }
    }
  }
  const std::string json = slurp(lut_json_path(path));
  CHECK_THAT(json, Catch::Contains("\"model\": \"exact\""));
  CHECK_THAT(json, Catch::Contains("\"format\": \"csv\""));
  CHECK(json.find("png_scale") == std::string::npos);
}

TEST_CASE("lut --model best is lit's exact column of beam/robin, dark cells 0 and counted",
          "[cli][lut]") {
  const std::string path = output_path("lut_best.csv");
  // Large spheres: their dark side is far below the beam series' 1e-5 of the peak.
  const Run r = run_cli(
      lut_args({"--model", "best", "--min-radius", "50", "--max-radius", "1000", "--out", path}));
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Csv csv = parse_csv(slurp(path));
  REQUIRE(csv.rows.size() == 7 * 3);
  const std::string radius = csv.rows[0][1];  // the flattest row (240 mm)
  std::string angles;
  for (std::size_t i = 0; i < 7; ++i) {
    char g[40];
    std::snprintf(g, sizeof g, "%.17g",
                  std::min(180.0, std::acos(std::stod(csv.rows[i][0])) / (M_PI / 180)));
    angles += (i ? "," : "") + std::string(g);
  }
  const Run lit = run_cli({"lit", "--material", "Skin1", "--channel", "r", "--radius", radius,
                           "--angles", angles, "--source", "beam", "--boundary", "robin"});
  REQUIRE(lit.status == 0);
  const Csv lit_csv = parse_csv(lit.out);
  REQUIRE(lit_csv.rows.size() == 7);
  std::size_t dark = 0;
  for (std::size_t i = 0; i < 7; ++i) {
    const double from_lut = std::stod(csv.rows[i][2]);
    const double from_lit = std::stod(lit_csv.rows[i][1]);
    INFO("column " << i << " lit status " << lit_csv.rows[i].back());
    if (lit_csv.rows[i].back() == "ok") {
      // The beam's series per channel is the same computation alone or with g and b.
      CHECK(std::fabs(from_lut - from_lit) <= 1e-12 * std::fabs(from_lit));
    } else {
      CHECK(from_lut == 0.0);  // not above its error estimate: written as 0
      ++dark;
    }
  }
  CHECK(dark > 0);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 2);
  CHECK_THAT(r.err, Catch::Contains("are written as 0"));
  CHECK_THAT(slurp(lut_json_path(path)), Catch::Contains("\"model\": \"best\""));
}

TEST_CASE("lut's EXR reads back as the table's values in float", "[cli][lut]") {
  const std::string path = output_path("lut_penner.exr");
  const Run r = run_cli(lut_args({"--model", "penner", "--out", path}));
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.err, Catch::Contains("wrote " + path));
  const PreintegratedLut lut = preintegrated_lut(skin1(), small_spec(LutModel::penner));
  float* rgba = nullptr;
  int width = 0, height = 0;
  const char* error = nullptr;
  REQUIRE(LoadEXR(&rgba, &width, &height, path.c_str(), &error) == TINYEXR_SUCCESS);
  CHECK(width == 7);
  CHECK(height == 3);
  for (std::size_t j = 0; j < 3; ++j)
    for (std::size_t i = 0; i < 7; ++i)
      for (std::size_t c = 0; c < 3; ++c)  // 32-bit floats: the value rounded once to float
        CHECK(rgba[4 * (j * 7 + i) + c] == static_cast<float>(lut.at(j, i, c)));
  std::free(rgba);

  const std::string json = slurp(lut_json_path(path));
  for (const char* key : {"\"model\": \"penner\"", "\"normalisation\": ", "\"axes\": ",
                          "\"n_dot_l\": {\"min\": -1, \"max\": 1, \"count\": 7",
                          "\"curvature_per_mm\": {\"min\": 0.005, \"max\": 0.5, \"count\": 3",
                          "\"spacing\": \"uniform\"", "\"name\": \"Skin1\"", "\"eta\": 1.3",
                          "\"command\": \"sss-explorer lut --material Skin1", "B/E0",
                          "Penner & Borshukov"})
    CHECK_THAT(json, Catch::Contains(key));
}

TEST_CASE("lut's 16-bit PNG holds value/png_scale x 65535, rounded", "[cli][lut]") {
  const std::string path = output_path("lut_dipole.png");
  const Run r = run_cli(lut_args({"--model", "dipole", "--out", path}));
  INFO(r.err);
  REQUIRE(r.status == 0);
  const PreintegratedLut lut = preintegrated_lut(skin1(), small_spec(LutModel::dipole));
  const std::string json = slurp(lut_json_path(path));
  const double scale = json_number(json, "png_scale");
  CHECK(scale == lut.max_value());  // printed to round-trip: the same double
  unsigned width = 0, height = 0;
  int depth = 0;
  const std::vector<unsigned> codes = read_png16(path, width, height, depth);
  CHECK(depth == 16);
  REQUIRE(width == 7);
  REQUIRE(height == 3);
  REQUIRE(codes.size() == 7 * 3 * 3);
  unsigned brightest = 0;
  for (std::size_t k = 0; k < codes.size(); ++k) {
    const double v = lut.value[k] / scale;
    CHECK(codes[k] == static_cast<unsigned>(std::lround(std::min(1.0, std::max(0.0, v)) * 65535)));
    brightest = std::max(brightest, codes[k]);
  }
  CHECK(brightest == 65535);
}

TEST_CASE("lut refuses bad input with status 2 and writes nothing", "[cli][lut]") {
  const std::string path = output_path("lut_refused.exr");
  // Skin1, the model and the file, with `more` after them (each option at most once).
  auto refused = [&](const std::vector<std::string>& more, const std::string& message,
                     const std::string& model = "exact", const std::string& out = "") {
    std::vector<std::string> args = {"lut", "--material", "Skin1", "--model", model, "--out",
                                     out.empty() ? path : out};
    args.insert(args.end(), more.begin(), more.end());
    const Run r = run_cli(args);
    INFO("args: " << cli::quote_command_line(args) << "\nstderr: " << r.err);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK_THAT(r.err, Catch::Contains(message));
    CHECK(!exists(path));
    CHECK(!exists(lut_json_path(path)));
  };
  refused({}, "--model: 'gaussian' is not one of exact, dipole, penner, best", "gaussian");
  refused({}, "--out: '" + path + ".tif' does not end in .exr, .png or .csv", "exact",
          path + ".tif");
  refused({"--min-radius", "50", "--max-radius", "50"},
          "min-radius = 50 mm is outside the valid range [1.30829");
  refused({"--min-radius", "50", "--max-radius", "50"}, "50) mm");
  refused({"--min-radius", "50", "--max-radius", "50"}, "(--min-radius)");
  refused({"--min-radius", "1.2"}, "min-radius = 1.2 mm is outside the valid range");
  refused({"--min-radius", "1.2"}, "1.01 z0 of channel r");
  refused({"--width", "1"}, "width = 1 is outside the valid range [2, 4096] (--width)");
  refused({"--height", "0"}, "height = 0 is outside the valid range [2, 4096] (--height)");
  refused({"--max-radius", "1e5"}, "(--max-radius)");
  refused({"--tolerance", "1"}, "(--tolerance)");
  refused({"--sigma-s", "1"}, "not both");
}

TEST_CASE("lut exits 1 when its file cannot be written", "[cli][lut]") {
  const Run r = run_cli(lut_args({"--model", "penner", "--out", "/nonexistent-dir/table.csv"}));
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("cannot write /nonexistent-dir/table.csv"));
}

TEST_CASE("lut --sh writes the band factors as CSV and JSON, and refuses what does not fit",
          "[cli][lut][sh-lut]") {
  const std::string path = output_path("lut_sh.csv");
  const Run r = run_cli({"lut", "--material", "Skin1", "--model", "best", "--sh", "4",
                         "--height", "3", "--out", path});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Csv csv = parse_csv(slurp(path));
  CHECK(csv.header == "l,radius_mm,r,g,b");
  REQUIRE(csv.rows.size() == 5 * 3);
  // The same rows as the N.L table at these options.
  const PreintegratedLut axes = lut_axes(skin1(), [] {
    LutSpec s;
    s.width = 2;
    s.height = 3;
    return s;
  }());
  for (std::size_t row = 0; row < 3; ++row)
    for (int l = 0; l <= 4; ++l) {
      const std::vector<std::string>& cells = csv.rows[row * 5 + l];
      CHECK(cells[0] == std::to_string(l));
      CHECK(std::stod(cells[1]) == Approx(axes.radius_mm[row]).epsilon(1e-15));
    }
  const std::string json = slurp(lut_json_path(path));
  for (const char* key : {"\"model\": \"best\"", "\"flat_beta\": ", "\"lambert_beta\": ",
                          "\"wrap_beta\": ", "\"ill_conditioned\": "})
    CHECK_THAT(json, Catch::Contains(key));

  auto refused = [&](std::vector<std::string> more, const std::string& text) {
    std::vector<std::string> args = {"lut", "--material", "Skin1", "--sh", "4"};
    args.insert(args.end(), more.begin(), more.end());
    const Run bad = run_cli(args);
    INFO(bad.err);
    CHECK(bad.status == 2);
    CHECK_THAT(bad.err, Catch::Contains(text));
  };
  const std::string out = output_path("lut_sh_refused.csv");
  refused({"--model", "penner", "--out", out}, "is not one of exact, best, dipole (with --sh)");
  refused({"--model", "exact", "--width", "8", "--out", out}, "--width is for the N.L table");
  refused({"--model", "exact", "--out", output_path("lut_sh.png")}, "no PNG");
  CHECK_FALSE(exists(out));
  const Run order = run_cli({"lut", "--material", "Skin1", "--model", "exact", "--sh", "65", "--out", out});
  CHECK(order.status == 2);
  CHECK_THAT(order.err, Catch::Contains("sh = 65 is outside the valid range [0, 64] (--sh)"));
}

TEST_CASE("curvature-table: CSV rows, the JSON's rules and first order, bad input refused",
          "[cli][curvature]") {
  const std::string path = output_path("curvature.csv");
  const Run r = run_cli({"curvature-table", "--sigma-s", "1", "--sigma-a", "0.01", "--distances", "4",
                         "--max-distance", "4", "--curvatures", "3", "--first-order", "--out", path});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Csv csv = parse_csv(slurp(path));
  CHECK(csv.header == "kappa_per_mm,distance_mm,c0");
  REQUIRE(csv.rows.size() == 12);
  for (std::size_t i = 0; i < 4; ++i) CHECK(csv.rows[i][2] == "1");  // κ = 0: C = 1
  const std::string json = slurp(lut_json_path(path));
  for (const char* key : {"\"rules\": ", "\"directional\": ", "\"first_order\": ", "\"A_over_J0\": ",
                          "\"B_over_J0\": "})
    CHECK_THAT(json, Catch::Contains(key));
  const Run png = run_cli({"curvature-table", "--material", "Skin1", "--out", output_path("curvature.png")});
  CHECK(png.status == 2);
  const Run big = run_cli({"curvature-table", "--material", "Skin1", "--max-curvature", "9",
                           "--out", output_path("curvature2.csv")});
  CHECK(big.status == 2);
  CHECK_THAT(big.err, Catch::Contains("max-curvature = 9"));
}
