// The split sphere through OSMesa: properties that must hold whatever the golden image,
// then the golden image itself.
#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "cli/commands.h"
#include "gl/sphere_camera.h"
#include "headless/headless_render.h"
#include "lighting/environment.h"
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
            "missing --out"},
           {{"--material", "Potato", "--radius", "10", "--width", "40", "--height", "40",
             "--out", path, "--light", "200"},
            "light = 200 degrees is outside the valid range [0, 180 degrees]"},
           {{"--material", "Potato", "--radius", "10", "--width", "40", "--height", "40",
             "--out", path, "--light", "-1"},
            "light = -1 degrees is outside the valid range [0, 180 degrees]"}}) {
    std::ostringstream o, e;
    std::vector<std::string> all = {"render"};
    all.insert(all.end(), args.begin(), args.end());
    CHECK(cli::run(all, o, e) == 2);
    CHECK_THAT(e.str(), Catch::Contains(message));
  }
}

// ---- the distant light (render --light, PHYSICS.md §7) ---------------------------------

namespace {

// The lit table's B/E0 per channel at γ, linear between its angles like the shader.
std::array<double, 3> table_rgb(const LitTable& t, const std::vector<float>& rgb, double gamma_deg) {
  const auto it = std::upper_bound(t.angle_deg.begin(), t.angle_deg.end(), gamma_deg);
  const std::size_t hi = std::clamp<std::size_t>(std::size_t(it - t.angle_deg.begin()), 1, t.samples() - 1);
  const std::size_t lo = hi - 1;
  const double f = std::clamp((gamma_deg - t.angle_deg[lo]) / (t.angle_deg[hi] - t.angle_deg[lo]), 0.0, 1.0);
  std::array<double, 3> out{};
  for (int c = 0; c < 3; ++c) out[c] = rgb[3 * lo + c] + f * (rgb[3 * hi + c] - rgb[3 * lo + c]);
  return out;
}

// Its Rec. 709 luminance, as the renderer weighs the channels.
double table_luminance(const LitTable& t, const std::vector<float>& rgb, double gamma_deg) {
  const std::array<double, 3> v = table_rgb(t, rgb, gamma_deg);
  return 0.2126 * v[0] + 0.7152 * v[1] + 0.0722 * v[2];
}

// The angle to a light straight up the image (render --light 90) at pixel row y of a
// square image: cos γ = n·l = q_y, the image plane's height in sphere radii.
double gamma_at_row(int y, int side) {
  const double p = 1 - 2 * (y + 0.5) / side;
  return std::acos(std::clamp(p / gl::SphereCamera::kFill, -1.0, 1.0)) * 180 / M_PI;
}

}  // namespace

TEST_CASE("render --light 90: lit top, terminator on the centre line, dark bottom",
          "[viewer][render][light]") {
  const int side = 96, c = side / 2;
  const LitTable table = make_lit_table(rgb_of("Skin1"), 10.0);
  REQUIRE(table.samples() > 100);
  const Image im = render_lit_sphere_headless(table, side, side, 0, 90);
  for (int dx : {-20, 19}) {  // a column in each half: exact (left), dipole (right)
    INFO("column " << c + dx);
    const int x = c + dx;
    CHECK(luminance(im, x, c - 30) > 40);  // both halves lit, not empty
    // The top faces the light, the bottom faces away: tens of levels apart.
    CHECK(luminance(im, x, c - 30) > luminance(im, x, c + 30) + 30);
    // The terminator: the first row from the top darker than the table's own B(90°),
    // drawn by a flat table of that value with the same normalisation.
    LitTable flat = table;
    for (std::vector<float>* row : {&flat.exact_rgb, &flat.dipole_rgb}) {
      const std::array<double, 3> at90 = table_rgb(table, *row, 90.0);
      for (std::size_t i = 0; i < flat.samples(); ++i)
        for (int ch = 0; ch < 3; ++ch) (*row)[3 * i + ch] = float(at90[ch]);
    }
    const int level = luminance(render_lit_sphere_headless(flat, side, side, 0, 90), x, c);
    int terminator = 0;
    while (terminator < side - 1 && luminance(im, x, terminator) < level) ++terminator;  // the dark rim
    while (terminator < side - 1 && luminance(im, x, terminator) > level) ++terminator;
    // One row spans 1/(0.46·96) sphere radii ≈ 1.3° of γ at the centre line; 8-bit
    // quantisation and the pixel-centre offset (half a row) put the crossing within two
    // rows of it, while a light off by 5° would move it by four.
    CHECK(std::abs(terminator - c) <= 2);
  }
}

TEST_CASE("render --light 90: left (exact) and right (dipole) past the terminator as the "
          "lit table says", "[viewer][render][light]") {
  const int side = 128, c = side / 2;
  const LitTable table = make_lit_table(rgb_of("Skin1"), 10.0);
  const Image im = render_lit_sphere_headless(table, side, side, 0, 90);
  int predicted = 0, agreed = 0, exact_higher = 0;
  for (int y = c + 2; y < side; ++y) {
    const double gamma = gamma_at_row(y, side);
    const double exact = table_luminance(table, table.exact_rgb, gamma);
    const double dipole = table_luminance(table, table.dipole_rgb, gamma);
    // Pixels 6 columns either side of the split see the same γ (the light is straight up).
    const int left = luminance(im, c - 7, y), right = luminance(im, c + 6, y);
    if (left == 0 && right == 0) continue;  // below black in both: nothing to compare
    // Only where the models differ by more than 10 %: 8-bit levels resolve that in the
    // dark part (the log mapping gives several levels per 10 % there), not 1 %.
    if (!(exact > 1.1 * dipole || dipole > 1.1 * exact)) continue;
    ++predicted;
    exact_higher += exact > dipole;
    agreed += exact > dipole ? left > right : left < right;
  }
  INFO(predicted << " rows where the models differ by > 10 %, exact above in " << exact_higher);
  REQUIRE(predicted >= 10);
  CHECK(agreed == predicted);
  // The physics (what the table says for Skin1 at 10 mm): past the terminator light
  // reaches farther round a small sphere than the flat dipole lets it.
  CHECK(exact_higher == predicted);
}

TEST_CASE("render and screenshot take --light", "[viewer][render][light][cli]") {
  const std::string path = std::string(SSS_TEST_OUTPUT_DIR) + "/render_light.png";
  std::ostringstream out, err;
  REQUIRE(cli::run({"render", "--material", "Skin1", "--radius", "10", "--width", "48",
                    "--height", "48", "--light", "90", "--out", path},
                   out, err) == 0);
  CHECK_THAT(err.str(), Catch::Contains("a distant light 90 deg from the view"));
  CHECK(out.str().empty());
  int w = 0, h = 0;
  const std::vector<unsigned char> lit = read_png(path, w, h);
  REQUIRE(lit.size() == 48u * 48u * 4u);
  // Lit from the top: the top of the disk outshines its bottom in both halves.
  const Image im{w, h, lit, ""};
  CHECK(luminance(im, 14, 10) > luminance(im, 14, 38));
  CHECK(luminance(im, 34, 10) > luminance(im, 34, 38));
  const std::string shot = std::string(SSS_TEST_OUTPUT_DIR) + "/screenshot_light.png";
  std::ostringstream out2, err2;
  REQUIRE(cli::run({"screenshot", "--material", "Skin1", "--radius", "10", "--width", "700",
                    "--height", "440", "--light", "60", "--out", shot},
                   out2, err2) == 0);
  const std::vector<unsigned char> point_shot = read_png(shot, w, h);
  CHECK(point_shot.size() == 700u * 440u * 4u);
  // The window's Model panel from the command line: another model draws other curves
  // (and names them in the legends).
  const std::string beam_shot = std::string(SSS_TEST_OUTPUT_DIR) + "/screenshot_light_beam.png";
  std::ostringstream out3, err3;
  REQUIRE(cli::run({"screenshot", "--material", "Skin1", "--radius", "10", "--width", "700",
                    "--height", "440", "--light", "60", "--source", "beam", "--boundary",
                    "robin", "--out", beam_shot},
                   out3, err3) == 0);
  const std::vector<unsigned char> beam = read_png(beam_shot, w, h);
  REQUIRE(beam.size() == point_shot.size());
  CHECK(beam != point_shot);
  std::ostringstream out4, err4;
  CHECK(cli::run({"screenshot", "--material", "Skin1", "--radius", "10", "--width", "700",
                  "--height", "440", "--source", "line", "--out", beam_shot},
                 out4, err4) != 0);
  CHECK_THAT(err4.str(), Catch::Contains("--source") && Catch::Contains("point, beam"));
}

TEST_CASE("lit_frame_milliseconds renders frames with a moving light", "[viewer][render][light]") {
  const LitTable table = make_lit_table(rgb_of("Potato"), 10.0);
  const double ms = lit_frame_milliseconds(table, 64, 64, 5);
  CHECK(ms > 0);
  CHECK(ms < 5000);  // llvmpipe draws 64×64 in well under a millisecond; 5 s means it hung
}

TEST_CASE("the sphere camera: orbit, zoom about a point, the light's angles",
          "[viewer][render][camera]") {
  gl::SphereCamera cam;
  CHECK(cam.home_orientation());
  // A drag across one sphere radius on screen turns the sphere by one radian.
  const double radius_px = 1 / cam.radii_per_pixel(200, 100);
  cam.orbit(radius_px, 0, 200, 100);
  const gl::Vec3 entry = cam.to_camera({0, 0, 1});  // the front pole moved right
  CHECK(entry.x == Approx(std::sin(1.0)).margin(1e-12));
  CHECK(entry.z == Approx(std::cos(1.0)).margin(1e-12));
  const gl::Vec3 back = cam.to_world(entry);
  CHECK(back.z == Approx(1).margin(1e-12));
  // Zooming keeps the image point under the cursor where it was.
  const auto before = cam.image_point(150, 30, 200, 100);
  cam.zoom_about(3, 150, 30, 200, 100);
  const auto after = cam.image_point(150, 30, 200, 100);
  CHECK(after[0] == Approx(before[0]).margin(1e-12));
  CHECK(after[1] == Approx(before[1]).margin(1e-12));
  CHECK(cam.zoom == Approx(3));
  // light_angles inverts light_direction (azimuth 0 is the image top).
  const gl::Vec3 l = gl::light_direction(90, 0);
  CHECK(l.y == Approx(1));
  double polar = 0, azimuth = 0;
  gl::light_angles(gl::light_direction(123, -40), &polar, &azimuth);
  CHECK(polar == Approx(123));
  CHECK(azimuth == Approx(-40));
  // Over the rim the drag map reaches the far pole.
  CHECK(gl::SphereCamera::normal_through({2, 0}).z == Approx(-1));
  CHECK(gl::SphereCamera::normal_through({0, 1}).y == Approx(1));
}

TEST_CASE("the window's pencil table: fine enough to zoom into, and the glow's extent",
          "[viewer][render][camera]") {
  const std::vector<Medium> rgb = rgb_of("Skin1");
  const double radius = 300;
  const std::size_t n = zoomable_table_samples(rgb, radius, 200, M_PI);
  // At s = z0 (the profile's own scale near the entry) the step of θ = π t² stays below
  // z0/12 for every channel, unless the 8192-sample cap is reached.
  for (const Medium& m : rgb) {
    const double z0 = derive(m).z0_mm, t = std::sqrt(z0 / (M_PI * radius));
    const double step = radius * M_PI * (std::pow(t + 1.0 / double(n - 1), 2) - t * t);
    INFO("sigma_s " << m.sigma_s_per_mm << ", " << n << " samples");
    CHECK((step <= z0 / 12 || n == 8192));
  }
  const SphereTable table = make_sphere_table(rgb, radius, n, {}, nullptr, M_PI);
  CHECK(table.theta_max_rad == M_PI);
  // On a 300 mm sphere the glow (down to 1e-4 of its peak) is centimetres across: a
  // small cap, which the default framing zooms to; on 10 mm Potato it is most of the
  // visible hemisphere.
  const double glow = glow_half_angle_rad(table, 1e-4);
  CHECK(glow * radius > 5);    // mm: more than a few of Skin1's diffusion lengths (≤ 4 mm)
  CHECK(glow * radius < 100);  // mm: far inside the 940 mm half circumference
  const SphereTable potato = make_sphere_table(rgb_of("Potato"), 10, 512, {}, nullptr, M_PI);
  CHECK(glow_half_angle_rad(potato, 1e-4) > 1.0);
}

TEST_CASE("render --env: every pixel is the CPU's shading of its normal", "[viewer][render][env]") {
  // Skin1 at 10 mm under a sun over a sky (SH to l = 24 and one sun), turned 25 degrees; the
  // linear tone map makes a pixel 255 (B/peak)^(1/2.2) exactly, before 8-bit rounding.
  const EnvironmentShading shading =
      make_environment_shading(rgb_of("Skin1"), 10.0, parse_environment_spec("sky:40,30"));
  const int side = 96;
  const double rotation = 25 * M_PI / 180;
  const Image im = render_environment_sphere_headless(shading, side, side, 0, 25.0, 2, false, 0.3, 1.3);
  int compared = 0;
  for (int y = 4; y < side; y += 7)
    for (int x = 4; x < side; x += 7) {
      const double px = (x + 0.5) / side * 2 - 1, py = 1 - (y + 0.5) / side * 2;
      if (std::fabs(px) < 0.05) continue;  // the split line
      const double qx = px / gl::SphereCamera::kFill, qy = py / gl::SphereCamera::kFill;
      const double r2 = qx * qx + qy * qy;
      if (r2 > 0.9) continue;
      const double nz = std::sqrt(1 - r2);  // the home view: camera = world
      const double ex = nz, ey = qx, ez = qy;  // the environment's frame (world_from_environment)
      const Rgb b = shade_environment(shading, px < 0 ? 0 : 1,
                                      std::cos(rotation) * ex + std::sin(rotation) * ey,
                                      -std::sin(rotation) * ex + std::cos(rotation) * ey, ez);
      for (int c = 0; c < 3; ++c) {
        const double expected = 255 * std::pow(std::clamp(b[c] / shading.peak_luminance, 0.0, 1.0), 1 / 2.2);
        const int got = im.rgba[(static_cast<std::size_t>(y) * side + x) * 4 + c];
        INFO("pixel " << x << "," << y << " channel " << c << " B " << b[c]);
        // 8-bit rounding (half a level) and float arithmetic in the shader (~1e-6 of B,
        // under a level): one level, plus the pixel's own sub-pixel position.
        CHECK(std::fabs(got - expected) <= 1.5);
      }
      ++compared;
    }
  CHECK(compared > 80);
}

TEST_CASE("render --env: tone maps, specular, and bad input", "[viewer][render][env][cli]") {
  const std::string dir = std::string(SSS_TEST_OUTPUT_DIR);
  auto run = [&](std::vector<std::string> more) {
    std::vector<std::string> args = {"render", "--material", "Skin1", "--radius", "10",
                                     "--width", "64", "--height", "64", "--out", dir + "/env.png"};
    args.insert(args.end(), more.begin(), more.end());
    std::ostringstream out, err;
    const int status = cli::run(args, out, err);
    return std::make_pair(status, err.str());
  };
  for (const char* tone : {"drago", "aces", "linear"}) CHECK(run({"--env", "rh01:grace", "--tone", tone}).first == 0);
  int w = 0, h = 0;
  CHECK(run({"--env", "sky:30,0", "--specular", "0.2"}).first == 0);
  const std::vector<unsigned char> with = read_png(dir + "/env.png", w, h);
  CHECK(run({"--env", "sky:30,0"}).first == 0);
  const std::vector<unsigned char> without = read_png(dir + "/env.png", w, h);
  long brighter = 0;
  for (std::size_t i = 0; i < with.size(); ++i) brighter += with[i] > without[i];
  CHECK(brighter > 0);  // the highlight adds light
  CHECK_THAT(run({"--env", "rh01:x"}).second, Catch::Contains("'x' is not one of grace"));
  CHECK(run({"--env", "sky:30,0", "--right", "burley"}).first == 0);  // a renderer model's half
  CHECK_THAT(run({"--env", "sky:30,0", "--right", "nope"}).second, Catch::Contains("'nope' is not one of dipole"));
  CHECK(run({"--env", "uniform", "--light", "30"}).first == 2);
  CHECK(run({"--env", "uniform", "--tone", "filmic"}).first == 2);
  CHECK(run({"--env", "uniform", "--specular", "0"}).first == 2);
  CHECK(run({"--tone", "aces"}).first == 2);
}

TEST_CASE("render --shape ellipsoid: both halves drawn, the curvature glow past the terminator",
          "[viewer][render][ellipsoid]") {
  const double axes[3] = {20, 10, 10};
  const std::vector<Medium> skin = rgb_of("Skin1");
  const ShapeLitTable lit = make_shape_lit_table(skin, {}, 1.02 * 20.0 / 100);
  const int side = 128, c = side / 2;
  const Image im = render_ellipsoid_headless(axes, nullptr, &lit, side, side, 0, 90);
  // Lit from the top: the top row of the silhouette lit on both halves.
  CHECK(luminance(im, c - 20, c - 12) > 40);
  CHECK(luminance(im, c + 20, c - 12) > 40);
  // Below the terminator (the bottom half) the planar half is dark, the curved half glows.
  CHECK(luminance(im, c - 20, c + 12) > luminance(im, c + 20, c + 12) + 10);
  const ShapePencilTable pencil = make_shape_pencil_table(skin, {}, 15, 0.2);
  const Image p = render_ellipsoid_headless(axes, &pencil, nullptr, side, side, 0, -1);
  CHECK(luminance(p, c - 2, c) > 200);  // the entry point, at the image centre
  std::ostringstream out, err;
  CHECK(cli::run({"render", "--material", "Skin1", "--shape", "ellipsoid:20,10,10", "--width", "64",
                  "--height", "64", "--out", std::string(SSS_TEST_OUTPUT_DIR) + "/ellipsoid.png"},
                 out, err) == 0);
  CHECK(cli::run({"render", "--material", "Skin1", "--shape", "ellipsoid:20,10", "--width", "64",
                  "--height", "64", "--out", std::string(SSS_TEST_OUTPUT_DIR) + "/bad.png"},
                 out, err) == 2);
}
