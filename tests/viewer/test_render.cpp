// The split sphere through OSMesa: properties that must hold whatever the golden image,
// then the golden image itself.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "cli/commands.h"
#include "headless/headless_render.h"
#include "materials.h"
#include "png_file.h"
#include "sphere_table.h"

using namespace sss;

namespace {

// Golden images may differ from a fresh render by this many 8-bit levels per channel:
// llvmpipe's shader arithmetic is deterministic for one Mesa build, but other builds or
// vector widths can move a value by an ulp, which after tone mapping and quantisation is
// at most one level; a change of physics or tone mapping moves many pixels by tens.
constexpr int kGoldenLevels = 2;

std::vector<Medium> rgb_of(const char* name) {
  const Material* m = find_material(name);
  REQUIRE(m);
  return {m->channel(0), m->channel(1), m->channel(2)};
}

Image render(const char* material, double radius, int w, int h, float exposure = 0) {
  const SphereTable table =
      make_sphere_table(rgb_of(material), radius, table_samples_for(0.46 * std::min(w, h)));
  return render_sphere_headless(table, w, h, exposure);
}

int luminance(const Image& im, int x, int y) {
  const unsigned char* p = &im.rgba[(static_cast<std::size_t>(y) * im.width + x) * 4];
  return (2126 * p[0] + 7152 * p[1] + 722 * p[2]) / 10000;
}

int channel_delta(const Image& a, const Image& b, std::size_t i) {
  return std::abs(int(a.rgba[i]) - int(b.rgba[i]));
}

}  // namespace

TEST_CASE("the sphere is brighter at the entry point than at the rim", "[viewer][render]") {
  const Image im = render("Skin1", 10.0, 96, 96);
  const int c = 48;
  for (int dx : {-40, 40}) {  // both halves: exact (left) and dipole (right)
    INFO("offset " << dx);
    CHECK(luminance(im, c + (dx < 0 ? -1 : 0), c) > luminance(im, c + dx, c) + 30);
  }
  CHECK(luminance(im, 2, 2) == 0);  // background outside the disk
}

TEST_CASE("top and bottom halves mirror each other", "[viewer][render]") {
  const Image im = render("Marble", 10.0, 80, 64);
  int worst = 0;
  for (int y = 0; y < im.height / 2; ++y)
    for (int x = 0; x < im.width; ++x)
      for (int ch = 0; ch < 3; ++ch) {
        const std::size_t a = (static_cast<std::size_t>(y) * im.width + x) * 4 + ch;
        const std::size_t b = (static_cast<std::size_t>(im.height - 1 - y) * im.width + x) * 4 + ch;
        worst = std::max(worst, std::abs(int(im.rgba[a]) - int(im.rgba[b])));
      }
  CHECK(worst <= 1);  // mirrored pixel centres may round one ulp apart
}

TEST_CASE("left (exact) and right (dipole) differ where the solutions differ",
          "[viewer][render]") {
  // On a small sphere the exact solution glows wider than the dipole (paper Fig. 1).
  const Image small = render("Potato", 5.0, 96, 96);
  int brighter_left = 0;
  for (int r = 10; r < 40; ++r)
    brighter_left += luminance(small, 47 - r, 48) > luminance(small, 48 + r, 48) + 2;
  CHECK(brighter_left > 20);
  // On a huge sphere near the entry point they agree: the halves match closely.
  const Image large = render("Potato", 5000.0, 96, 96);
  int worst = 0;
  for (int r = 0; r < 4; ++r)
    worst = std::max(worst, std::abs(luminance(large, 47 - r, 48) - luminance(large, 48 + r, 48)));
  CHECK(worst <= 3);
}

TEST_CASE("exposure brightens the image", "[viewer][render]") {
  const Image dark = render("Skin1", 10.0, 64, 64, -2);
  const Image bright = render("Skin1", 10.0, 64, 64, 2);
  CHECK(luminance(bright, 20, 32) > luminance(dark, 20, 32));
}

TEST_CASE("the render matches its golden image", "[viewer][render][golden]") {
  const std::string golden = std::string(SSS_TEST_DATA_DIR) + "/golden/potato_r10_128x128.png";
  const Image im = render("Potato", 10.0, 128, 128);
  if (std::getenv("SSS_UPDATE_GOLDEN")) {  // only on explicit request
    REQUIRE(write_png(golden, im.width, im.height, im.rgba));
    WARN("golden image regenerated: " << golden);
    return;
  }
  int w = 0, h = 0;
  const std::vector<unsigned char> expected = read_png(golden, w, h);
  REQUIRE(w == im.width);
  REQUIRE(h == im.height);
  Image reference{w, h, expected, ""};
  int worst = 0;
  std::size_t off = 0;
  std::vector<unsigned char> diff(im.rgba.size(), 255);
  for (std::size_t i = 0; i < im.rgba.size(); ++i) {
    if (i % 4 == 3) continue;
    const int d = channel_delta(im, reference, i);
    worst = std::max(worst, d);
    off += d > kGoldenLevels;
    diff[i] = static_cast<unsigned char>(std::min(255, 16 * d));
  }
  if (worst > kGoldenLevels) {
    const std::string out = std::string(SSS_TEST_OUTPUT_DIR) + "/potato_r10_128x128.diff.png";
    write_png(out, w, h, diff);
    write_png(std::string(SSS_TEST_OUTPUT_DIR) + "/potato_r10_128x128.actual.png", w, h, im.rgba);
    FAIL("render differs from " << golden << " by up to " << worst << " levels in " << off
                                << " channel values; difference image: " << out);
  }
  CHECK(worst <= kGoldenLevels);
}

TEST_CASE("render writes a readable PNG and refuses bad input", "[viewer][render][cli]") {
  const std::string path = std::string(SSS_TEST_OUTPUT_DIR) + "/render_cli.png";
  std::ostringstream out, err;
  REQUIRE(cli::run({"render", "--sigma-s", "1,1.2,1.4", "--sigma-a", "0.01", "--radius", "8",
                    "--width", "40", "--height", "30", "--out", path},
                   out, err) == 0);
  CHECK_THAT(err.str(), Catch::Contains("wrote " + path));
  int w = 0, h = 0;
  CHECK(read_png(path, w, h).size() == 40u * 30u * 4u);
  CHECK(w == 40);
  CHECK(h == 30);
  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--material", "Potato", "--radius", "0.1", "--width", "40", "--height", "40", "--out", path},
            "radius = 0.1 mm is outside the valid range"},
           {{"--material", "Potato", "--radius", "10", "--width", "4", "--height", "40", "--out", path},
            "width = 4 is outside the valid range [16, 8192] pixels"},
           {{"--material", "Potato", "--radius", "inf", "--width", "40", "--height", "40", "--out", path},
            "finite radius"},
           {{"--sigma-s", "1,2", "--sigma-a", "0", "--radius", "10", "--width", "40", "--height", "40", "--out", path},
            "one value or three"},
           {{"--material", "Potato", "--radius", "10", "--width", "40", "--height", "40"},
            "missing --out"}}) {
    std::ostringstream o, e;
    std::vector<std::string> all = {"render"};
    all.insert(all.end(), args.begin(), args.end());
    CHECK(cli::run(all, o, e) == 2);
    CHECK_THAT(e.str(), Catch::Contains(message));
  }
}
