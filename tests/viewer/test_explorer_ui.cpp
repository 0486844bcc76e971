// The real explorer panels driven headless for several frames: a parameter change must
// change the curves and the sphere; bad input keeps the last good result and says why.
#include <catch2/catch.hpp>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <thread>
#include <sstream>

#include "app/explorer_app.h"
#include "app/view_commands.h"
#include "app/user_materials.h"
#include <filesystem>
#include "tolerances.h"
#include "cli/commands.h"
#include "png_file.h"
#include "headless/osmesa_context.h"
#include "opencl_probe.h"

using namespace sss;

namespace {

struct Harness {
  std::unique_ptr<OsMesaContext> context;
  ImGuiContext* imgui = nullptr;
  ExplorerApp app;
  int w = 900, h = 600;

  Harness() {
    std::string error;
    context = OsMesaContext::create(w, h, &error);
    REQUIRE(context);
    imgui = ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = ImVec2(float(w), float(h));
    io.DeltaTime = 1.0f / 60;
    REQUIRE(app.init(context->api(), /*synchronous=*/true, &error));
  }
  ~Harness() { ImGui::DestroyContext(imgui); }

  std::vector<unsigned char> frames(int n) {
    for (int i = 0; i < n; ++i) {
      ImGui::NewFrame();
      app.build_ui();
      ImGui::Render();
      app.render(w, h);
    }
    return context->read_rgba();
  }
};

double mean_abs_difference(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b,
                           int w, int x0, int y0, int x1, int y1) {
  double sum = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < 3; ++c) {
        const std::size_t i = (static_cast<std::size_t>(y) * w + x) * 4 + c;
        sum += std::abs(int(a[i]) - int(b[i]));
      }
  return sum / ((x1 - x0) * (y1 - y0) * 3.0);
}

}  // namespace

TEST_CASE("changing the radius changes the curves and the sphere", "[viewer][ui]") {
  Harness t;
  // The exact/dipole ratio at one distance, s = 5 mm, read off the shown curve.
  auto ratio_at_5mm = [&] {
    const ui::PlotSeries& r = t.app.shown()->ratio[0];
    const auto it = std::lower_bound(r.x.begin(), r.x.end(), 5.0);
    REQUIRE(it != r.x.end());
    const std::size_t i = std::size_t(it - r.x.begin());
    const double f = (5.0 - r.x[i - 1]) / (r.x[i] - r.x[i - 1]);
    return r.y[i - 1] + f * (r.y[i] - r.y[i - 1]);
  };
  const auto before = t.frames(3);
  REQUIRE(t.app.shown());
  const double ratio_before = ratio_at_5mm();
  t.app.params.radius_mm = 3.0;
  const auto after = t.frames(3);
  REQUIRE(t.app.shown());
  const double ratio_after = ratio_at_5mm();
  CHECK(ratio_after > ratio_before * 1.1);  // a smaller sphere lifts the exact curve
  // The sphere panel (bottom left) and the plot panel (right) both repaint.
  CHECK(mean_abs_difference(before, after, t.w, 10, t.h - 250, 280, t.h - 10) > 1.0);
  CHECK(mean_abs_difference(before, after, t.w, 320, 40, t.w - 20, 300) > 0.5);
}

TEST_CASE("an invalid radius keeps the last good result and shows the error", "[viewer][ui]") {
  Harness t;
  t.frames(2);
  REQUIRE(t.app.shown());
  const double kept = t.app.shown()->reflectance[0].y[10];
  t.app.params.sigma_s_per_mm = {0.01, 0.01, 0.01};  // z0 = 1/(σs' + σa) ≈ 20 mm > R0
  t.app.params.material = -1;
  t.frames(2);
  CHECK_THAT(t.app.status().error, Catch::Contains("radius") && Catch::Contains("valid range"));
  REQUIRE(t.app.shown());
  CHECK(t.app.shown()->reflectance[0].y[10] == kept);
}

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string data_rows(const std::string& csv) {
  std::istringstream in(csv);
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("#", 0) != 0) out += line + "\n";
  return out;
}

}  // namespace

TEST_CASE("the figure export writes PNG, CSV and JSON, and its command regenerates them",
          "[viewer][ui][export]") {
  const std::string prefix = std::string(SSS_TEST_OUTPUT_DIR) + "/figure";
  std::ostringstream out, err;
  REQUIRE(cli::run({"export", "--material", "Potato", "--radius", "5", "--width", "1000",
                    "--height", "700", "--out", prefix},
                   out, err) == 0);
  int w = 0, h = 0;
  CHECK(!read_png(prefix + ".png", w, h).empty());
  CHECK(w > 200);
  const std::string csv = read_text(prefix + ".csv"), json = read_text(prefix + ".json");
  CHECK_THAT(csv, Catch::Contains("sigma_s=0.68 mm^-1, sigma_a=0.0024 mm^-1, eta=1.3") &&
                      Catch::Contains("radius=5 mm") && Catch::Contains("mm^-2"));
  CHECK(data_rows(csv).rfind("distance_mm,exact_r,exact_error_r,exact_status_r,dipole_r", 0) == 0);
  const std::string key = "\"command\": \"sss-explorer ";
  const auto at = json.find(key);
  REQUIRE(at != std::string::npos);
  const std::string command = json.substr(at + key.size(), json.find('"', at + key.size()) - at - key.size());
  std::vector<std::string> args;
  std::istringstream words(command);
  for (std::string word; words >> word;) args.push_back(word);
  for (const char* ext : {".png", ".csv", ".json"}) std::remove((prefix + ext).c_str());
  std::ostringstream out2, err2;
  REQUIRE(cli::run(args, out2, err2) == 0);
  CHECK(read_text(prefix + ".csv") == csv);  // header and rows alike
  CHECK(read_text(prefix + ".json") == json);
  int w2 = 0, h2 = 0;
  CHECK(read_png(prefix + ".png", w2, h2).size() == std::size_t(w) * h * 4);
}

TEST_CASE("an export with non-default settings regenerates from its own command",
          "[viewer][ui][export]") {
  const std::string prefix = std::string(SSS_TEST_OUTPUT_DIR) + "/figure mono";  // a space
  std::ostringstream out, err;
  REQUIRE(cli::run({"export", "--sigma-s", "2", "--sigma-a", "0.05", "--eta", "1.4", "--radius",
                    "7", "--tolerance", "1e-12", "--exposure", "1", "--log-distance", "--planar",
                    "--out", prefix},
                   out, err) == 0);
  const std::string csv = read_text(prefix + ".csv");
  CHECK_THAT(csv, Catch::Contains("channel mono: sigma_s=2 mm^-1, sigma_a=0.05 mm^-1, eta=1.4") &&
                      Catch::Contains("tolerance 1e-12"));
  CHECK(data_rows(csv).rfind("distance_mm,exact_mono,", 0) == 0);
  const std::string json = read_text(prefix + ".json");
  CHECK_THAT(json, Catch::Contains("--log-distance --planar") &&
                       Catch::Contains("--out '" + prefix + "'"));
}

TEST_CASE("a newer request cancels a long computation (latest wins)", "[viewer][ui][worker]") {
  ComputeWorker worker;
  ComputeRequest slow;  // the domain's corner: 1.7e7 terms, seconds of work
  slow.params.rgb = false;
  slow.params.sigma_s_per_mm = {100, 100, 100};
  slow.params.sigma_a_per_mm = {0, 0, 0};
  slow.params.eta = 1.0;
  slow.params.radius_mm = 1e4;
  slow.generation = 1;
  ComputeRequest quick;
  quick.generation = 2;
  worker.submit(slow);
  while (!worker.busy()) std::this_thread::yield();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // well inside the slow job
  worker.submit(quick);
  std::optional<ComputeResult> got;
  while (!got) {
    got = worker.take();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  // Without cancellation the slow result (generation 1) would finish first and be taken.
  CHECK(got->generation == 2);
  CHECK(got->error.empty());
}

TEST_CASE("explorer: the speed/accuracy panel measures the current material and radius",
          "[ui][bench]") {
  Harness t;
  t.app.params.rgb = false;  // one channel (Skin1's red), R0 = 10 mm
  t.frames(2);
  SpeedProbe& probe = t.app.speed_probe();
  probe.start(t.app.params);
  probe.wait();
  const ui::SpeedPanelData d = probe.data(t.app.params);
  INFO(d.reference);
  CHECK_FALSE(d.running);
  CHECK_FALSE(d.stale);
  // Skin1's red channel alone is a case of the committed table: the better reference.
  CHECK_THAT(d.reference, Catch::Contains("mpmath table, case skin1_red"));
  REQUIRE(d.rows.size() >= 3);  // full, preview, naive (no OpenCL rows on the CPU backend)
  CHECK_THAT(d.rows[0].configuration, Catch::Contains("(full)"));
  CHECK(d.rows[0].ran);
  CHECK(d.rows[0].max_relative <= test::kReferenceRelative);
  CHECK_THAT(d.rows[1].configuration, Catch::Contains("(preview)"));
  // The preview's truncation bound is 1e-8 of the peak; its true error at most that.
  CHECK(d.rows[1].max_relative <= 1e-8 / 1e-3);  // relative only above 1e-3 of the peak
  CHECK(d.rows[1].terms < d.rows[0].terms);
  t.app.show_speed = true;  // the window draws the rows (and does not start anything)
  const auto before = t.frames(1);
  t.app.show_speed = false;
  CHECK(before != t.frames(1));
  CHECK_FALSE(probe.data(t.app.params).running);
  t.app.params.radius_mm = 20;
  CHECK(probe.data(t.app.params).stale);
}

TEST_CASE("explorer: the Monte Carlo checkbox samples progressively beside the curves",
          "[ui][mc]") {
  Harness t;
  t.app.params.rgb = false;
  t.app.params.monte_carlo = true;
  t.frames(2);
  // Photons arrive in rounds on their own thread; the snapshot grows.
  std::uint64_t first = 0;
  for (int i = 0; i < 400 && first == 0; ++i) {
    t.frames(1);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    first = t.app.monte_carlo_photons();
  }
  REQUIRE(first > 0);
  std::uint64_t later = first;
  for (int i = 0; i < 400 && later == first; ++i) {
    t.frames(1);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    later = t.app.monte_carlo_photons();
  }
  CHECK(later > first);  // "keep sampling"
  // A change of radius starts over for the new sphere.
  t.app.params.radius_mm = 20;
  t.frames(2);
  CHECK(t.app.monte_carlo_photons() < later);
  t.app.params.monte_carlo = false;
  t.frames(1);
  CHECK(t.app.monte_carlo_photons() == 0);
}

TEST_CASE("explorer: the Monte Carlo checkbox samples the distant light in light mode",
          "[ui][mc][light]") {
  Harness t;
  t.app.params.rgb = false;
  t.app.params.monte_carlo = true;
  t.app.params.sphere_source = ui::ExplorerParams::distant_light;
  auto wait_for_photons = [&] {
    for (int i = 0; i < 600 && t.app.monte_carlo_photons() == 0; ++i) {
      t.frames(1);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  };
  t.frames(3);
  wait_for_photons();
  REQUIRE(t.app.monte_carlo_photons() > 0);
  CHECK(t.app.monte_carlo_lit());  // tallied by the angle from the light
  // Back to the pencil beam: the sampling starts over in rings of distance.
  t.app.params.sphere_source = ui::ExplorerParams::pencil_beam;
  t.frames(2);
  wait_for_photons();
  REQUIRE(t.app.monte_carlo_photons() > 0);
  CHECK_FALSE(t.app.monte_carlo_lit());
}

TEST_CASE("explorer: the distant light computes once; moving the light or the camera does not",
          "[viewer][ui][light]") {
  Harness t;
  t.app.params.sphere_source = ui::ExplorerParams::distant_light;
  t.app.params.light_polar_deg = 90;
  const auto first = t.frames(3);
  REQUIRE(t.app.shown());
  REQUIRE(t.app.shown()->has_lit);
  const std::uint64_t generation = t.app.requested_generation();
  t.app.params.light_polar_deg = 30;  // what the sliders and a right-drag set
  t.app.params.light_azimuth_deg = 45;
  t.app.orbit_camera(40, -25, 300, 300);  // what a drag and the wheel on the sphere do
  t.app.zoom_camera(1.5, 150, 150, 300, 300);
  const auto moved = t.frames(2);
  CHECK(t.app.requested_generation() == generation);  // uniforms only: no computation
  CHECK(t.app.user_camera());
  // The sphere panel (bottom left) repaints with the light where it now is.
  CHECK(mean_abs_difference(first, moved, t.w, 10, t.h - 250, 280, t.h - 10) > 1.0);
  // Back to the pencil beam: its table is always there, nothing to compute either.
  t.app.params.sphere_source = ui::ExplorerParams::pencil_beam;
  t.frames(2);
  CHECK(t.app.requested_generation() == generation);
  // A change of radius under the pencil beam leaves the light out; coming back asks for it.
  t.app.params.radius_mm = 20;
  t.frames(2);
  REQUIRE(t.app.requested_generation() == generation + 1);
  CHECK_FALSE(t.app.shown()->has_lit);
  t.app.params.sphere_source = ui::ExplorerParams::distant_light;
  t.frames(2);
  CHECK(t.app.requested_generation() == generation + 2);
  CHECK(t.app.shown()->has_lit);
}

TEST_CASE("explorer: the distant light's terminator plot, from the same lit result",
          "[viewer][ui][light]") {
  Harness t;
  t.app.params.sphere_source = ui::ExplorerParams::distant_light;
  t.frames(3);
  REQUIRE(t.app.shown());
  const ComputeResult& r = *t.app.shown();
  REQUIRE(r.has_lit);
  // Per channel: exact (solid), dipole (dashed), local (dotted); and exact/dipole.
  REQUIRE(r.terminator.size() == 9);
  REQUIRE(r.terminator_ratio.size() == 3);
  // The exact curve's legend names its model, the paper's by default.
  const char* kinds[3] = {"exact point/extrapolated ", "dipole ", "local "};
  for (std::size_t c = 0; c < 3; ++c) {
    for (int k = 0; k < 3; ++k) {
      const ui::PlotSeries& s = r.terminator[3 * c + k];
      INFO(s.label);
      CHECK(s.label == std::string(kinds[k]) + "rgb"[c]);
      CHECK(s.dashed == (k == 1));
      CHECK(s.dotted == (k == 2));
      CHECK(s.x == r.lit[c].angle_deg);  // the lit table's own angles
      CHECK(s.x.front() == 0.0);
      CHECK(s.x.back() == 180.0);
    }
    CHECK(r.terminator[3 * c + 1].y == r.lit[c].dipole);
    CHECK(r.terminator[3 * c + 2].y == r.lit[c].local);
    CHECK(r.terminator_ratio[c].y.front() == Approx(r.lit[c].exact[0] / r.lit[c].dipole[0]));
  }
  CHECK(r.lit_table.samples() == r.lit[0].angle_deg.size());
  CHECK(r.lit_table.exact_rgb[0] == float(r.lit[0].exact[0]));
}

TEST_CASE("explorer: the pencil beam frames its glow by default, the whole sphere on request",
          "[viewer][ui][camera]") {
  Harness t;
  t.app.params.radius_mm = 300;  // Skin1: the glow is a few centimetres of a 30 cm sphere
  t.frames(3);
  REQUIRE(t.app.shown());
  CHECK_FALSE(t.app.user_camera());
  const double fitted = t.app.camera().zoom;
  CHECK(fitted > 4);  // the whole sphere would show the glow as a dot
  CHECK(t.app.camera().home_orientation());
  // The distant light's default is the whole sphere; back to the pencil beam, the glow.
  t.app.params.sphere_source = ui::ExplorerParams::distant_light;
  t.frames(2);
  CHECK(t.app.camera().zoom == 1);
  t.app.params.sphere_source = ui::ExplorerParams::pencil_beam;
  t.frames(1);
  CHECK(t.app.camera().zoom == fitted);
  // Once the user zooms, a new result keeps the user's view.
  t.app.zoom_camera(2, 100, 100, 300, 300);
  t.app.params.radius_mm = 250;
  t.frames(2);
  CHECK(t.app.camera().zoom == Approx(2 * fitted));
  t.app.frame_default();
  CHECK_FALSE(t.app.user_camera());
}

TEST_CASE("explorer: the beam/robin model for the exact side, headless", "[viewer][ui][model]") {
  Harness t;
  t.app.params.radius_mm = 3;  // the curves reach the antipode, where the beam diverges too
  t.frames(2);
  REQUIRE(t.app.shown());
  CHECK_THAT(t.app.status().summary, Catch::Contains("model point/extrapolated"));
  const std::vector<double> point = t.app.shown()->reflectance[0].y;
  const std::uint64_t generation = t.app.requested_generation();
  // What the two combos set: a change recomputes like any parameter.
  t.app.params.model = {SourceModel::beam, BoundaryModel::robin};
  t.frames(2);
  REQUIRE(t.app.requested_generation() == generation + 1);
  REQUIRE(t.app.shown());
  INFO(t.app.status().error);
  CHECK(t.app.status().error.empty());
  CHECK_THAT(t.app.status().summary, Catch::Contains("model beam/robin"));
  const ComputeResult& r = *t.app.shown();
  CHECK(r.params.model == t.app.params.model);
  CHECK(r.reflectance[0].label == "exact beam/robin r");
  CHECK(r.reflectance[1].label == "dipole r");
  // Neither end of the curve is where the beam diverges: s = 0 and s = pi R0 are left out.
  const std::vector<double>& s = r.reflectance[0].x;
  CHECK(s.front() > 0);
  CHECK(s.back() < M_PI * 3);
  CHECK(std::isfinite(r.reflectance[0].y.front()));
  CHECK(r.reflectance[0].y != point);
  // The pencil table's θ = 0 (and θ = π) entries repeat their neighbours, finite.
  REQUIRE(r.has_sphere);
  const SphereTable& table = r.table;
  for (int c = 0; c < 3; ++c) {
    CHECK(table.exact_rgb[c] == table.exact_rgb[3 + c]);
    CHECK(std::isfinite(table.exact_rgb[c]));
    CHECK(table.exact_rgb[3 * (table.samples - 1) + c] == table.exact_rgb[3 * (table.samples - 2) + c]);
  }
  CHECK(std::isfinite(table.peak_luminance));
  // Headless frames of the window draw it (for inspection: the test output folder).
  const auto frame = t.frames(1);
  CHECK(write_png(std::string(SSS_TEST_OUTPUT_DIR) + "/explorer-beam-robin.png", t.w, t.h, frame));
  // The distant light: the terminator plot's exact curve is the chosen model (point/robin
  // here: the lit beam's series is the costly one, and the choice reaches the core alike).
  t.app.params.model = {SourceModel::point, BoundaryModel::robin};
  t.app.params.sphere_source = ui::ExplorerParams::distant_light;
  t.frames(2);
  REQUIRE(t.app.shown());
  REQUIRE(t.app.shown()->has_lit);
  CHECK(t.app.shown()->terminator[0].label == "exact point/robin r");
  CHECK_THAT(t.app.status().summary, Catch::Contains("model point/robin"));
}

// ---- Renderer models (issue #13): overlays on the plots, the sphere's right half ----

namespace {

Medium channel_medium(const ui::ExplorerParams& p, int c) {
  return {p.sigma_s_per_mm[c], p.sigma_a_per_mm[c], p.eta};
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// What the window asks for under the light with `right` on the right half (Skin1, RGB).
ComputeRequest lit_request(RendererColumn right, double radius_mm, std::uint64_t generation) {
  ComputeRequest q;
  q.params.radius_mm = radius_mm;
  q.params.right_half = right;
  q.params.sphere_source = ui::ExplorerParams::distant_light;
  q.lit = true;
  q.generation = generation;
  return q;
}

}  // namespace

TEST_CASE("explorer: renderer overlays are the core's columns, computed only when selected",
          "[explorer][renderer]") {
  Harness t;
  t.app.params.radius_mm = 5;
  t.frames(2);
  REQUIRE(t.app.shown());
  CHECK(t.app.shown()->renderer.empty());  // nothing selected: no renderer column computed
  CHECK(t.app.shown()->table.dipole_rgb == t.app.shown()->paper_dipole_rgb);
  CHECK_THAT(t.app.status().summary, Catch::Contains("right half: dipole"));
  const std::vector<double> exact_before = t.app.shown()->reflectance[0].y;
  const std::uint64_t generation = t.app.requested_generation();
  // What two checkboxes and the combo set.
  ui::set_overlaid(t.app.params, RendererColumn::burley, true);
  ui::set_overlaid(t.app.params, RendererColumn::pbd, true);
  t.app.params.right_half = RendererColumn::directional_dipole;
  CHECK(t.app.params.renderer_overlays ==
        std::vector<RendererColumn>{RendererColumn::pbd, RendererColumn::burley});
  t.frames(2);
  REQUIRE(t.app.requested_generation() == generation + 1);
  REQUIRE(t.app.shown());
  const ComputeResult& r = *t.app.shown();
  // The exact and dipole results are kept, not recomputed.
  CHECK_THAT(r.summary, Catch::Contains("kept") && Catch::Contains("right half: directional-dipole"));
  CHECK(r.reflectance[0].y == exact_before);
  // The two overlays and the right half's column, no curve values for the latter.
  REQUIRE(r.renderer.size() == 3);
  CHECK(r.renderer[2].column == RendererColumn::directional_dipole);
  CHECK(r.renderer[2].pencil.empty());
  CHECK(r.renderer[2].lit.empty());  // the pencil beam: nothing lit is computed
  REQUIRE(r.renderer_reflectance.size() == 6);  // 2 columns x 3 channels
  const char* labels[6] = {"pbd r", "pbd g", "pbd b", "burley r", "burley g", "burley b"};
  for (int k = 0; k < 6; ++k) {
    const ui::PlotSeries& s = r.renderer_reflectance[k];
    CHECK(s.label == labels[k]);
    CHECK(s.x == r.profiles[k % 3].distance_mm);
    for (const ui::PlotSeries& base : r.reflectance) CHECK(s.colour != base.colour);
  }
  CHECK(r.renderer_reflectance[0].colour != r.renderer_reflectance[3].colour);
  for (int c = 0; c < 3; ++c) {
    const std::vector<NamedColumn> expected =
        renderer_pencil_columns(channel_medium(r.params, c), 5, r.profiles[c].distance_mm,
                                {RendererColumn::pbd, RendererColumn::burley});
    CHECK(r.renderer[0].pencil[c] == expected[0].values);  // bit for bit: the same function
    CHECK(r.renderer[1].pencil[c] == expected[1].values);
    CHECK(r.renderer_reflectance[c].y == expected[0].values);
    CHECK(r.renderer_reflectance[3 + c].y == expected[1].values);
  }
  // The pencil table's right half: α' x the column at the table's distances.
  const SphereTable& table = r.table;
  CHECK(table.dipole_rgb != r.paper_dipole_rgb);
  CHECK(table.exact_rgb[0] > 0);
  const std::vector<double> s = pencil_table_distances_mm(table, 5);
  for (std::size_t i : {std::size_t(0), std::size_t(1), table.samples / 3, table.samples - 1}) {
    const double u = double(i) / double(table.samples - 1);
    CHECK(s[i] == (i + 1 < table.samples ? 5 * M_PI * u * u : max_distance_mm(5)));
    for (int c = 0; c < 3; ++c) {
      const Medium m = channel_medium(r.params, c);
      const double v = renderer_pencil_columns(m, 5, {s[i]}, {RendererColumn::directional_dipole})[0].values[0];
      CHECK(table.dipole_rgb[3 * i + c] == float(derive(m).albedo * v));
    }
  }
  const std::string png = std::string(SSS_TEST_OUTPUT_DIR) + "/explorer-renderer-models";
  CHECK(write_png(png + ".png", t.w, t.h, t.frames(1)));  // for inspection
  // Bad input keeps the last good result, renderer curves and all.
  t.app.params.sigma_s_per_mm = {0.01, 0.01, 0.01};
  t.app.params.material = -1;
  t.frames(2);
  CHECK_THAT(t.app.status().error, Catch::Contains("radius"));
  CHECK(t.app.shown()->renderer_reflectance.size() == 6);
  // Deselected again: nothing left, the paper's dipole back on the right.
  t.app.params = ui::ExplorerParams{};
  t.app.params.radius_mm = 5;
  t.frames(2);
  REQUIRE(t.app.status().error.empty());
  CHECK(t.app.shown()->renderer.empty());
  CHECK(t.app.shown()->table.dipole_rgb == t.app.shown()->paper_dipole_rgb);
}

TEST_CASE("explorer: under the distant light the right half is renderer_lit_columns",
          "[explorer][renderer][light]") {
  Harness t;
  t.app.params.rgb = false;  // one channel: the lit integrals are the costly part
  t.app.params.radius_mm = 5;
  t.app.params.sphere_source = ui::ExplorerParams::distant_light;
  // Normalized diffusion (~1 ms an angle), on the right half and overlaid: computed once.
  t.app.params.right_half = RendererColumn::burley_dmfp;
  ui::set_overlaid(t.app.params, RendererColumn::burley_dmfp, true);
  t.frames(2);
  REQUIRE(t.app.shown());
  const ComputeResult& r = *t.app.shown();
  REQUIRE(r.has_lit);
  CHECK(r.lit_right_half);
  CHECK_FALSE(r.renderer_pending);
  const std::vector<double>& angles = r.lit_table.angle_deg;
  CHECK(angles == r.lit[0].angle_deg);
  LitColumnOptions o;
  o.tolerance = kRendererLitTolerance;
  REQUIRE(r.renderer.size() == 1);
  const std::vector<NamedColumn> expected =
      renderer_lit_columns(channel_medium(r.params, 0), 5, angles, {RendererColumn::burley_dmfp}, o);
  CHECK(r.lit_table.exact_rgb == make_lit_table(r.lit).exact_rgb);  // the left half as ever
  CHECK(r.lit_table.dipole_rgb != make_lit_table(r.lit).dipole_rgb);
  for (std::size_t i = 0; i < angles.size(); ++i)
    for (int c = 0; c < 3; ++c)  // grey: the one channel repeated
      CHECK(r.lit_table.dipole_rgb[3 * i + c] == float(expected[0].values[i]));
  // The overlay on the terminator plot, from the same values.
  REQUIRE(r.renderer_terminator.size() == 1);
  CHECK(r.renderer_terminator[0].label == "burley_dmfp");
  CHECK(r.renderer_terminator[0].x == angles);
  CHECK(r.renderer_terminator[0].y == expected[0].values);
  // Moving the light computes nothing (uniforms).
  const std::uint64_t generation = t.app.requested_generation();
  t.app.params.light_polar_deg = 40;
  const auto frame = t.frames(1);
  CHECK(t.app.requested_generation() == generation);
  CHECK(write_png(std::string(SSS_TEST_OUTPUT_DIR) + "/explorer-renderer-models-lit.png", t.w, t.h, frame));
}

TEST_CASE("explorer: a costly lit right half shows in stages, and a newer request cancels it",
          "[explorer][renderer][worker]") {
  ComputeWorker worker;
  const auto start = std::chrono::steady_clock::now();
  worker.submit(lit_request(RendererColumn::directional_dipole, 20, 1));
  std::optional<ComputeResult> stage;
  while (!stage && seconds_since(start) < 5) {
    stage = worker.take();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  REQUIRE(stage);  // the exact and dipole sphere first, the directional dipole pending
  CHECK(stage->generation == 1);
  CHECK(stage->has_lit);
  CHECK(stage->renderer_pending);
  CHECK_FALSE(stage->lit_right_half);
  CHECK(stage->lit_table.dipole_rgb == make_lit_table(stage->lit).dipole_rgb);
  CHECK_THAT(stage->summary, Catch::Contains("computing under the light: directional-dipole"));
  ComputeRequest quick;  // a newer request supersedes the integrals in progress
  quick.params.rgb = false;
  quick.params.radius_mm = 20;
  quick.generation = 2;
  worker.submit(quick);
  std::optional<ComputeResult> got;
  while ((!got || got->generation != 2) && seconds_since(start) < 5) {
    if (auto next = worker.take()) got = std::move(next);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  REQUIRE(got);
  CHECK(got->generation == 2);
  CHECK(got->renderer.empty());
  CHECK(seconds_since(start) < 1.5);
}

TEST_CASE("explorer: a costly lit column continues from a superseded stage's values",
          "[explorer][renderer][worker]") {
  ComputeRequest q = lit_request(RendererColumn::directional_dipole, 20, 1);
  q.params.rgb = false;
  q.params.right_half.reset();
  ComputeResult before = compute_explorer(q);  // the exact and dipole results
  REQUIRE(before.has_lit);
  const std::vector<double> angles = before.lit[0].angle_deg;
  const std::size_t n = angles.size(), done = n - 17;  // most of them
  // As a stage leaves it when a newer request cancels it: values so far (marked here).
  RendererCurves partial;
  partial.column = RendererColumn::directional_dipole;
  partial.lit_partial = {std::vector<double>(done, -1.0)};
  before.renderer.push_back(partial);
  q.params.right_half = RendererColumn::directional_dipole;
  q.previous = std::make_shared<const ComputeResult>(before);
  std::vector<double> fractions;
  const ComputeResult r = compute_explorer(
      q, nullptr, [&](const ComputeResult& stage) { fractions.push_back(stage.renderer_done); });
  REQUIRE(fractions.size() >= 2);
  CHECK(fractions.front() == Approx(double(done) / n));  // resumed, not restarted
  CHECK(fractions.back() == 1);
  REQUIRE(r.renderer.size() == 1);
  REQUIRE(r.renderer[0].lit.size() == 1);
  CHECK(r.renderer[0].lit_partial.empty());
  const std::vector<double>& lit = r.renderer[0].lit[0];
  REQUIRE(lit.size() == n);
  CHECK(std::count(lit.begin(), lit.end(), -1.0) == long(done));  // taken over as they were
  LitColumnOptions o;
  o.tolerance = kRendererLitTolerance;
  const std::vector<double> rest(angles.begin() + done, angles.end());
  CHECK(std::vector<double>(lit.begin() + done, lit.end()) ==
        renderer_lit_columns(channel_medium(q.params, 0), 20, rest, {RendererColumn::directional_dipole}, o)[0].values);
  CHECK(r.lit_right_half);
}

// Hidden, `sss-tests "[explorer-timing]"` (minutes): how long until the window's right
// half shows pbd and the directional dipole under the light (issue #13's report).
TEST_CASE("explorer: time to a lit renderer right half", "[.][explorer-timing]") {
  for (RendererColumn c : {RendererColumn::pbd, RendererColumn::directional_dipole}) {
    ComputeWorker worker;
    const auto start = std::chrono::steady_clock::now();
    worker.submit(lit_request(c, 10, 1));
    double first = 0;
    std::optional<ComputeResult> got;
    while (!got || got->renderer_pending) {
      if (auto next = worker.take()) got = std::move(next);
      if (got && first == 0) first = seconds_since(start);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    WARN(renderer_column_name(c) << " on the right half, Skin1 RGB, R0 = 10 mm: exact sphere after "
         << first << " s, the right half after " << seconds_since(start) << " s, "
         << got->lit_table.samples() << " angles; " << got->summary);
  }
}

TEST_CASE("plot: an infinite value (1/r at s = 0) does not break the auto-fit", "[explorer][renderer][plot]") {
  ui::PlotSeries s{"burley", 0xffffffff, false, {0, 1, 2}, {INFINITY, 1e-2, 1e-3}};
  ui::PlotView view;
  ui::fit_view({s}, view);
  CHECK(view.y_max == Approx(1e-2));
  CHECK(std::isfinite(view.y_min));
  s.fit_y = false;  // an overlay: the other curves frame the plot
  ui::fit_view({s, {"exact", 0xffffffff, false, {0, 1}, {0.5, 0.1}}}, view);
  CHECK(view.y_max == Approx(1));
}

TEST_CASE("the status line names the backend, chosen automatically from the OpenCL probe",
          "[viewer][ui]") {
  Harness t;  // default parameters: the automatic backend
  t.frames(2);
  const OpenClProbe& probe = opencl_probe();  // the app's, cached: no second probe
  const OpenClAutoChoice choice = choose_opencl_gpu(probe);
  INFO(t.app.status_line());
  CHECK(t.app.params.backend == (choice.device >= 0 ? 1 : 0));
  if (choice.device >= 0)
    CHECK_THAT(t.app.status_line(), Catch::StartsWith("backend: OpenCL on " + choice.name +
                                                      " (chosen automatically"));
  else
    CHECK_THAT(t.app.status_line(), Catch::StartsWith("backend: CPU (chosen automatically: " +
                                                      choice.why + ")"));
  // A broken driver: the line says why (the broken-driver test runs this with a fake ICD).
  if (!probe.ok) CHECK_THAT(t.app.status_line(), Catch::Contains(probe.error));
  CHECK_THAT(t.app.status_line(), Catch::Contains(t.app.status().summary));
}

// Hidden: run by the worker-fault test (tests/kernels/worker_fault_test.sh window) under a
// fault shim that crashes or hangs the OpenCL worker. The window, asked for OpenCL, still
// shows a result, computed on the CPU, and its status line names the fault
// ($SSS_EXPECT_FAULT), in the backend part and in the summary.
TEST_CASE("the window falls back to the CPU when the OpenCL worker fails, saying why",
          "[.][opencl-fault]") {
  const char* expected = std::getenv("SSS_EXPECT_FAULT");
  REQUIRE(expected);
  REQUIRE(*expected);
  Harness t;
  t.app.params.backend = 1;  // OpenCL, as the automatic choice makes it on a GPU
  t.app.params.device = 0;
  t.frames(2);  // the second frame's status line is the first result's
  const std::string line = t.app.status_line();
  std::fprintf(stderr, "status line: %s\n", line.c_str());
  CHECK_THAT(line, Catch::StartsWith("backend: CPU (OpenCL unavailable: the OpenCL worker "));
  CHECK_THAT(line, Catch::Contains(expected));
  CHECK_THAT(t.app.status().summary, Catch::Contains("cpu (double"));
  CHECK_THAT(t.app.status().summary, Catch::Contains(expected));
  CHECK(t.app.status().error.empty());
}

TEST_CASE("the status line names a backend set by the caller, with no note", "[viewer][ui]") {
  Harness t;
  t.app.params.backend = 0;  // as `screenshot --backend cpu` sets it
  t.frames(1);
  CHECK_THAT(t.app.status_line(), Catch::StartsWith("backend: CPU; full "));
}

TEST_CASE("the window's first frame does not wait for the OpenCL probe", "[viewer][ui]") {
  std::string error;
  const int w = 320, h = 240;
  const auto context = OsMesaContext::create(w, h, &error);
  REQUIRE(context);
  ImGuiContext* imgui = ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.DisplaySize = ImVec2(float(w), float(h));
  io.DeltaTime = 1.0f / 60;
  {
    ExplorerApp app;  // as the window makes it: the worker, the automatic backend
    REQUIRE(app.init(context->api(), /*synchronous=*/false, &error));
    auto frame = [&] {
      ImGui::NewFrame();
      app.build_ui();
      ImGui::Render();
      app.render(w, h);
    };
    const auto start = std::chrono::steady_clock::now();
    frame();
    const double first = seconds_since(start);
    while (app.params.backend == -1 && seconds_since(start) < 30) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      frame();
    }
    INFO(app.status_line());
    CHECK(app.params.backend != -1);
    CHECK_THAT(app.status_line(), Catch::Contains("chosen automatically"));
    // A frame's own work (tens of ms on llvmpipe), well under the probe's time limit
    // (1 s in the broken-driver test's hanging mode, which runs this).
    CHECK(first < 0.5);
    while (app.busy()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ImGui::DestroyContext(imgui);
}

TEST_CASE("explorer: the environment computes once; turning it, tone and specular do not",
          "[viewer][ui][env]") {
  Harness t;
  t.app.params.sphere_source = ui::ExplorerParams::environment_light;
  t.app.params.environment = "sky:40,30";
  const auto first = t.frames(3);
  REQUIRE(t.app.shown());
  REQUIRE(t.app.shown()->has_environment);
  const ComputeResult& r = *t.app.shown();
  CHECK(r.environment.suns.size() == 1);
  CHECK(r.bands.size() == 6);  // exact and dipole per channel
  // The band plot: l = 0..12; β_0(R0)/β_0(∞) is the sphere's total over the flat one's.
  REQUIRE(r.bands[0].x.size() == 13);
  CHECK(r.bands[0].y[0] > 1);  // a sphere returns more than the half-space (less absorbed)
  const std::uint64_t generation = t.app.requested_generation();
  t.app.params.environment_rotation_deg = 90;
  t.app.params.tone_map = 1;
  t.app.params.specular = true;
  const auto turned = t.frames(2);
  CHECK(t.app.requested_generation() == generation);  // uniforms only
  CHECK(mean_abs_difference(first, turned, t.w, 10, t.h - 250, 280, t.h - 10) > 1.0);
  // A bad file: the message, and the last good result stays.
  t.app.params.environment = "/nonexistent/sky.hdr";
  t.frames(3);
  CHECK_THAT(t.app.status().error, Catch::Contains("no such file"));
  CHECK(t.app.shown()->has_environment);
  CHECK(t.app.shown()->params.environment == "sky:40,30");
  // A new spec recomputes the environment only, the profiles are kept.
  t.app.params.environment = "rh01:stpeters";
  t.frames(3);
  CHECK(t.app.status().error.empty());
  CHECK(t.app.shown()->environment.suns.empty());
  CHECK(t.app.shown()->environment.lmax == 2);
}

TEST_CASE("explorer: the ellipsoid view, its tables computed once per shape",
          "[viewer][ui][ellipsoid]") {
  Harness t;
  t.app.params.ellipsoid = true;
  t.app.params.axes_mm = {30, 10, 10};
  const auto pencil = t.frames(3);
  REQUIRE(t.app.shown());
  REQUIRE(t.app.shown()->has_shape);
  CHECK(t.app.shown()->shape_pencil.distances > 0);
  CHECK(t.app.shown()->shape_lit.angles == 0);  // the light's only when asked for
  t.app.params.sphere_source = ui::ExplorerParams::distant_light;
  const auto lit = t.frames(3);
  CHECK(t.app.shown()->shape_lit.angles > 0);
  CHECK(mean_abs_difference(pencil, lit, t.w, 10, t.h - 250, 280, t.h - 10) > 1.0);
  const std::uint64_t generation = t.app.requested_generation();
  t.app.params.light_polar_deg = 40;  // a uniform
  t.frames(2);
  CHECK(t.app.requested_generation() == generation);
  t.app.params.axes_mm = {20, 10, 10};  // a new shape: its tables again, the profiles kept
  t.frames(3);
  CHECK(t.app.requested_generation() == generation + 1);
  CHECK(t.app.shown()->params.axes_mm[0] == 20);
  CHECK(t.app.status().error.empty());
}

TEST_CASE("sessions: save, load, save gives the same JSON; a bad field keeps the view",
          "[viewer][ui][session]") {
  Harness t;
  t.app.params.material = -1;
  t.app.params.sigma_s_per_mm = {1.25, 0.5, 0.75};
  t.app.params.radius_mm = 7.5;
  t.app.params.model = preset_model(ModelPreset::best);
  t.app.params.sphere_source = ui::ExplorerParams::distant_light;
  t.app.params.light_polar_deg = 120;
  t.app.params.exposure = 1.5f;
  t.app.orbit_camera(30, 10, 300, 300);
  t.frames(2);
  const std::string first = t.app.session_text();
  const std::string path = std::string(SSS_TEST_OUTPUT_DIR) + "/session.json";
  std::string why;
  REQUIRE(t.app.save_session(path, &why));
  Harness u;
  REQUIRE(u.app.load_session(path));
  CHECK(u.app.params == t.app.params);
  CHECK(u.app.camera().orientation() == t.app.camera().orientation());
  CHECK(u.app.session_text() == first);  // save → load → save: the same text
  std::ofstream(path) << "{\"session\": 1, \"radius_mm\": 3, \"colour\": \"red\"}";
  const ui::ExplorerParams before = u.app.params;
  CHECK_FALSE(u.app.load_session(path));
  CHECK_THAT(u.app.status().error, Catch::Contains("unknown field 'colour'"));
  CHECK(u.app.params == before);
  std::ofstream(path) << "{\"eta\": 5}";
  CHECK_FALSE(u.app.load_session(path));
  CHECK_THAT(u.app.status().error, Catch::Contains("field 'eta': 5 is outside the valid range [1, 2]"));
}

TEST_CASE("undo and redo restore the exact bits; a drag is one step", "[viewer][ui][session]") {
  Harness t;
  t.frames(2);
  const ui::ExplorerParams start = t.app.params;
  // A drag: the radius moves over several frames while the slider is held.
  for (double r : {10.5, 11.25, 12.125}) {
    t.app.params.radius_mm = r;
    t.app.record_history(true);
  }
  t.app.record_history(false);  // released
  t.app.params.exposure = 2;
  t.app.record_history(false);
  REQUIRE(t.app.undo());
  CHECK(t.app.params.exposure == start.exposure);
  CHECK(t.app.params.radius_mm == 12.125);
  REQUIRE(t.app.undo());  // the whole drag at once
  CHECK(t.app.params == start);
  CHECK_FALSE(t.app.undo());
  REQUIRE(t.app.redo());
  CHECK(t.app.params.radius_mm == 12.125);
}

TEST_CASE("the copied profile command's CSV is the window's table", "[viewer][ui][session]") {
  Harness t;
  t.app.params.radius_mm = 8;
  t.frames(3);
  REQUIRE(t.app.shown());
  const std::vector<ViewCommand> commands = view_commands(t.app.params, &*t.app.shown());
  REQUIRE(commands.size() >= 4);  // profile per channel, render
  std::vector<std::string> words;
  std::stringstream in(commands[0].command);
  for (std::string w; in >> w;) words.push_back(w);
  REQUIRE(words[0] == "sss-explorer");
  words.erase(words.begin());
  std::ostringstream out, err;
  REQUIRE(cli::run(words, out, err) == 0);
  std::istringstream csv(out.str());
  std::vector<double> exact;
  for (std::string line; std::getline(csv, line);) {
    if (line.empty() || line[0] == '#' || line[0] == 'd') continue;
    exact.push_back(std::stod(line.substr(line.find(',') + 1)));
  }
  const Profile& red = t.app.shown()->profiles[0];
  REQUIRE(exact.size() == red.exact.size());
  for (std::size_t i = 0; i < exact.size(); ++i) {
    INFO("sample " << i);
    // The same series; the window sums three channels at once, the command one: the same
    // numbers but for the last bits of the shared summation (1e-14 of the value).
    CHECK(exact[i] == Approx(red.exact[i]).epsilon(1e-14));
  }
}

TEST_CASE("screenshot --session with export's JSON is the screenshot of the same options",
          "[viewer][ui][session]") {
  const std::string dir = std::string(SSS_TEST_OUTPUT_DIR);
  std::ostringstream out, err;
  REQUIRE(cli::run({"export", "--material", "Marble", "--radius", "12", "--exposure", "1",
                    "--width", "640", "--height", "400", "--out", dir + "/session_export"},
                   out, err) == 0);
  INFO(err.str());
  REQUIRE(cli::run({"screenshot", "--session", dir + "/session_export.json", "--width", "640",
                    "--height", "400", "--out", dir + "/from_session.png"},
                   out, err) == 0);
  REQUIRE(cli::run({"screenshot", "--material", "Marble", "--radius", "12", "--exposure", "1",
                    "--width", "640", "--height", "400", "--out", dir + "/from_options.png"},
                   out, err) == 0);
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const std::string a = bytes(dir + "/from_session.png"), b = bytes(dir + "/from_options.png");
  REQUIRE(a.size() > 1000);
  CHECK(a == b);  // byte for byte
  // render --session and export --session read the same file.
  REQUIRE(cli::run({"render", "--session", dir + "/session_export.json", "--width", "96", "--height", "96",
                    "--out", dir + "/render_session.png"}, out, err) == 0);
  REQUIRE(cli::run({"render", "--material", "Marble", "--radius", "12", "--exposure", "1", "--width", "96",
                    "--height", "96", "--out", dir + "/render_options.png"}, out, err) == 0);
  CHECK(bytes(dir + "/render_session.png") == bytes(dir + "/render_options.png"));
  REQUIRE(cli::run({"export", "--session", dir + "/session_export.json", "--width", "640", "--height", "400",
                    "--out", dir + "/session_again"}, out, err) == 0);
  auto data = [&](const std::string& path) {  // past the title and the command (its --out)
    const std::string text = bytes(path);
    return text.substr(text.find('\n', text.find('\n') + 1));
  };
  CHECK(data(dir + "/session_again.csv") == data(dir + "/session_export.csv"));
  std::ostringstream e2;
  CHECK(cli::run({"screenshot", "--session", dir + "/missing.json", "--width", "64", "--height", "64",
                  "--out", dir + "/x.png"},
                 out, e2) == 2);
  CHECK_THAT(e2.str(), Catch::Contains("missing.json: cannot be opened"));
}

TEST_CASE("user materials: saved by name, listed again, a corrupt file kept as it is",
          "[viewer][ui][session]") {
  const std::string dir = std::string(SSS_TEST_OUTPUT_DIR) + "/config";
  std::filesystem::remove_all(dir);
  setenv("XDG_CONFIG_HOME", dir.c_str(), 1);
  CHECK(user_materials_path() == dir + "/sss-explorer/materials.json");
  UserMaterials m = load_user_materials();
  CHECK(m.materials.empty());
  CHECK(m.error.empty());
  ui::ExplorerParams p;
  p.sigma_s_per_mm = {1.5, 1.25, 1};
  p.eta = 1.44;
  std::string why;
  REQUIRE(save_user_material(m, "my wax", p, &why));
  const UserMaterials again = load_user_materials();
  REQUIRE(again.materials.size() == 1);
  CHECK(again.materials[0].name == "my wax");
  CHECK(again.materials[0].sigma_s_per_mm == p.sigma_s_per_mm);
  CHECK(again.materials[0].eta == 1.44);
  std::ofstream(m.path) << "{\"materials\": [ broken";
  UserMaterials corrupt = load_user_materials();
  CHECK_THAT(corrupt.error, Catch::Contains("is not a valid materials file"));
  CHECK_FALSE(save_user_material(corrupt, "other", p, &why));
  std::ifstream in(m.path);
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str() == "{\"materials\": [ broken");  // untouched
  unsetenv("XDG_CONFIG_HOME");
}

TEST_CASE("A/B snapshots: an unchanged view has ratio 1, a change shows, the session keeps them",
          "[viewer][ui][session]") {
  Harness t;
  t.frames(3);
  REQUIRE(t.app.take_snapshot("before"));
  std::vector<ui::PlotSeries> ratios = t.app.snapshot_ratios();
  REQUIRE(ratios.size() == 3);  // per channel
  for (const ui::PlotSeries& r : ratios)
    for (double v : r.y)
      if (std::isfinite(v)) CHECK(v == 1.0);  // the same curves, bit for bit
  t.app.params.radius_mm = 20;
  t.frames(3);
  ratios = t.app.snapshot_ratios();
  double far = 0;
  for (double v : ratios[0].y)
    if (std::isfinite(v)) far = std::max(far, std::fabs(v - 1));
  CHECK(far > 0.05);  // a larger sphere: the exact curve moves, the snapshot does not
  const std::string path = std::string(SSS_TEST_OUTPUT_DIR) + "/snapshots.json";
  std::string why;
  REQUIRE(t.app.save_session(path, &why));
  Harness u;
  REQUIRE(u.app.load_session(path));
  REQUIRE(u.app.snapshots().size() == 1);
  CHECK(u.app.snapshots()[0].name == "before");
  CHECK(u.app.snapshots()[0].params.radius_mm == 10);
  CHECK(u.app.snapshots()[0].exact[0].y == t.app.snapshots()[0].exact[0].y);  // recomputed alike
  t.app.remove_snapshot(0);
  CHECK(t.app.snapshots().empty());
}

TEST_CASE("A/B: the split sphere as live | snapshot", "[viewer][ui][session]") {
  Harness t;
  const auto plain = t.frames(3);
  REQUIRE(t.app.take_snapshot("A"));
  t.app.sphere_against_snapshot = true;
  const auto same = t.frames(2);
  // The right half now shows the snapshot's exact solution, the view unchanged: the halves
  // mirror each other, unlike exact | dipole.
  CHECK(mean_abs_difference(plain, same, t.w, 10, t.h - 250, 280, t.h - 10) > 0.5);
  t.app.params.radius_mm = 30;
  const auto moved = t.frames(3);
  CHECK(mean_abs_difference(same, moved, t.w, 10, t.h - 250, 280, t.h - 10) > 0.5);
}
