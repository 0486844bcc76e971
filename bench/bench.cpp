// Benchmarks (not tests), medians over repeated runs, baselines in the same process:
//  - the CPU core: coefficients plus the Reinsch–Clenshaw sum of a 1024-sample profile,
//    the sum's GFLOP/s against the core's FMA peak;
//  - the double path's error against the mpmath reference table;
//  - OpenCL: the sum kernel's GFLOP/s per core against the CPU core's, the kernel shape
//    sweep, and whole 3-channel profiles, first call (cold) and steady state.
//  - the lit sphere: the B(γ) table per parameter change, and its accuracy against the
//    independent reference.
// With --readme FILE it rewrites the sections between <!-- NAME:begin --> and
// <!-- NAME:end --> for NAME = core-bench, core-accuracy, opencl-bench, ui-latency, mc-bench,
// lit-bench, lit-accuracy, model-bench, renderer-bench, process-bench (whole-process
// timings against the scipy peer, by sss-process-bench; alone with --only process).
// Speed against error, with the naive baseline, is `sss-explorer bench`.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>
#include <memory>
#include <unistd.h>

#include "geometry.h"
#include "reference_table.h"
#include "legendre_sum.h"
#include "lighting/distant_light.h"
#include "lit_reference.h"
#include "materials.h"
#include <imgui.h>

#include "app/explorer_app.h"
#include "app/explorer_compute.h"
#include "app/renderer_overlays.h"
#include "headless/headless_render.h"
#include "headless/osmesa_context.h"
#include "opencl_series.h"
#include "opencl_mc.h"
#include "monte_carlo.h"
#include <thread>
#include "readme_section.h"
#include "lighting/environment.h"
#include "monte_carlo_ellipsoid.h"
#include "lighting/environment_response.h"
#include "dipole.h"
#include "geometry.h"
#include "renderer/renderer_models.h"
#include "series_summer.h"
#include "sphere_profile.h"
#include "sphere_series.h"

namespace {

using Clock = std::chrono::steady_clock;

// Medians of two computations timed in alternation, so that both see the same machine
// state (frequency, other load): the ratio between them is then stable.
template <class F, class G>
std::pair<double, double> alternating_medians(int runs, F&& f, G&& g) {
  std::vector<double> a, b;
  for (int i = 0; i < runs; ++i) {
    auto start = Clock::now();
    f();
    a.push_back(std::chrono::duration<double>(Clock::now() - start).count());
    start = Clock::now();
    g();
    b.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return {a[a.size() / 2], b[b.size() / 2]};
}

template <class F>
double median_seconds(int runs, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const auto start = Clock::now();
    f();
    t.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Independent FMA chains, enough to cover latency: the attainable FMA peak of one core.
typedef double V8 __attribute__((vector_size(64)));
typedef double V4 __attribute__((vector_size(32)));
template <class V>
__attribute__((always_inline)) inline double fma_peak_kernel(long iterations) {
  constexpr int kChains = 16;
  V acc[kChains];
  for (int i = 0; i < kChains; ++i) acc[i] = V{} + 1e-3 * i;
  const V a = V{} + 0.999999, b = V{} + 1e-7;
  for (long n = 0; n < iterations; ++n) {
#pragma GCC unroll 16
    for (int i = 0; i < kChains; ++i) acc[i] = acc[i] * a + b;
  }
  double s = 0;
  for (int i = 0; i < kChains; ++i) s += acc[i][0];
  return s;
}
__attribute__((target("avx512f"))) double fma_avx512(long n) { return fma_peak_kernel<V8>(n); }
__attribute__((target("avx2,fma"))) double fma_avx2(long n) { return fma_peak_kernel<V4>(n); }

double fma_peak_gflops() {
  // A peak is the best the core attains: the fastest of several runs, not the median.
  const long iterations = 40'000'000;
  const bool wide = __builtin_cpu_supports("avx512f");
  const int lanes = wide ? 8 : 4;
  volatile double sink = 0;
  double best = INFINITY;
  for (int run = 0; run < 9; ++run) {
    const auto start = Clock::now();
    sink = wide ? fma_avx512(iterations) : fma_avx2(iterations);
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
  }
  (void)sink;
  return 16.0 * lanes * 2.0 * iterations / best * 1e-9;
}

struct Row {
  std::string name;
  std::size_t terms;
  double coeff_ms, sum_ms, total_ms, gflops;
};

Row run_case(const std::string& name, const sss::Medium& medium, double radius_mm, int runs) {
  const sss::MediumQuantities q = sss::derive(medium);
  const sss::SphereGeometry g = sss::sphere_geometry(q, radius_mm);
  const double free0 = sss::free_space_term(q, g, sss::surface_point(0.0, radius_mm));
  const std::size_t samples = 1024;
  std::vector<double> u(samples), out(samples);
  for (std::size_t i = 0; i < samples; ++i) {
    const double s = 0.5 * M_PI * radius_mm * i / (samples - 1);  // θ ≤ π/2: one pass
    u[i] = 2.0 * sss::surface_point(s, radius_mm).sin2_half;
  }
  sss::SeriesCoefficients series;
  const double tc = median_seconds(runs, [&] {
    series = sss::sphere_series_coefficients(q, g, 1e-16 * free0, std::size_t{1} << 26);
  });
  const double ts = median_seconds(runs, [&] {
    sss::legendre_series(series.c.data(), series.c.size(), u.data(), out.data(), samples);
  });
  std::vector<double> distances(samples);
  for (std::size_t i = 0; i < samples; ++i) distances[i] = M_PI * radius_mm * i / (samples - 1);
  const double tp = median_seconds(runs, [&] { sss::sphere_profile(medium, radius_mm, distances); });
  const double flops = double(sss::kLegendreFlopsPerTerm) * series.c.size() * samples;
  return {name, series.c.size(), tc * 1e3, ts * 1e3, tp * 1e3, flops / ts * 1e-9};
}

std::string accuracy_table() {
  std::ostringstream md;
  md << "Double CPU path against the 30-digit mpmath table `tests/data/sphere_reference.csv`"
        " (default tolerance 1e-16). \"max rel\": worst relative error where the reference"
        " exceeds 1e-3 of the case's peak (contract ≤ 1e-12); \"max abs/peak\": worst"
        " absolute error below that, over the peak (contract ≤ 1e-15); \"err/estimate\":"
        " worst true error over the reported `exact_error` (≤ 1: the estimate is honest);"
        " \"resolved\": samples whose value exceeds its error estimate.\n\n";
  md << "| case | sigma_s' | sigma_a | eta | R0 (mm) | terms | max rel | max abs/peak | "
        "err/estimate | resolved |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  double worst_rel = 0, worst_abs = 0;
  std::string worst_rel_case, worst_abs_case;
  char line[512];
  for (const auto& c : sss::test::load_reference(sss::test::default_reference_path())) {
    const sss::Profile p = sss::sphere_profile(c.medium, c.radius_mm, c.distance_mm);
    const auto score = sss::test::score_profile(c, p);
    std::snprintf(line, sizeof line, "| %s | %g | %g | %g | %g | %zu | %.1e | %.1e | %.1e | %zu/%zu |\n",
                  c.name.c_str(), c.medium.sigma_s_per_mm, c.medium.sigma_a_per_mm,
                  c.medium.eta, c.radius_mm, p.terms, score.max_relative,
                  score.max_absolute_of_peak, score.worst_error_over_estimate, score.resolved,
                  c.exact.size());
    md << line;
    if (score.max_relative > worst_rel) worst_rel = score.max_relative, worst_rel_case = c.name;
    if (score.max_absolute_of_peak > worst_abs)
      worst_abs = score.max_absolute_of_peak, worst_abs_case = c.name;
  }
  std::snprintf(line, sizeof line,
                "\nWorst relative error %.2e (%s); worst absolute error %.2e of the peak (%s).\n",
                worst_rel, worst_rel_case.c_str(), worst_abs, worst_abs_case.c_str());
  md << line;
  return md.str();
}

// ---- OpenCL ----------------------------------------------------------------------------

struct SumSetup {
  std::vector<sss::SeriesCoefficients> series;
  sss::SeriesSumRequest request;
  double flops = 0;
};

// Skin1's three channels at R0 = 1000 mm, 1024 samples over the whole sphere.
const std::vector<sss::Medium> kSkin1 = {{0.74, 0.032, 1.3}, {0.88, 0.17, 1.3}, {1.01, 0.48, 1.3}};
const std::vector<sss::Medium> kPaperRgb = {{1.0, 0.01, 1.3}, {1.0, 0.01, 1.3}, {1.0, 0.01, 1.3}};

std::vector<double> whole_sphere(double radius, std::size_t n) {
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) s[i] = M_PI * radius * i / (n - 1);
  return s;
}

SumSetup sum_setup(const std::vector<sss::Medium>& media, double radius) {
  SumSetup setup;
  for (const sss::Medium& m : media) {
    const sss::MediumQuantities q = sss::derive(m);
    const sss::SphereGeometry g = sss::sphere_geometry(q, radius);
    const double free0 = sss::free_space_term(q, g, sss::surface_point(0.0, radius));
    setup.series.push_back(sss::sphere_series_coefficients(q, g, 1e-16 * free0, 1 << 26));
    setup.request.scale.push_back(free0 + setup.series.back().sum);
  }
  for (const auto& s : setup.series) setup.request.channels.push_back(&s);
  for (double d : whole_sphere(radius, 1024)) {
    const sss::SurfacePoint p = sss::surface_point(d, radius);
    if (p.sin2_half <= 0.5) setup.request.u_near.push_back(2 * p.sin2_half);
    else setup.request.u_far.push_back(2 * p.cos2_half);
  }
  for (const auto& s : setup.series) setup.flops += double(sss::kLegendreFlopsPerTerm) * s.c.size() * 1024;
  return setup;
}

std::unique_ptr<sss::SeriesSummer> opencl(const std::string& precision, int accumulators = 8,
                                          std::size_t local = 2) {
  sss::OpenClOptions o;
  o.precision = precision;
  o.accumulators = accumulators;
  o.local_size = local;
  std::string why;
  auto s = sss::make_opencl_summer(o, &why);
  if (!s) std::fprintf(stderr, "sss-bench: OpenCL %s unavailable: %s\n", precision.c_str(), why.c_str());
  return s;
}

// First sphere_profiles call of a fresh process (context, build, sum), in ms, run as a
// child so that nothing is warm; cache_dir empty means PoCL's default kernel cache.
double first_call_ms(const char* self, const std::string& precision, const std::string& cache_dir) {
  std::string command;
  if (!cache_dir.empty()) command = "POCL_CACHE_DIR=" + cache_dir + " ";
  command += std::string(self) + " --first-call " + precision;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return NAN;
  double ms = NAN;
  if (std::fscanf(pipe, "%lf", &ms) != 1) ms = NAN;
  pclose(pipe);
  return ms;
}

int run_first_call(const std::string& precision) {
  const auto start = Clock::now();
  auto summer = opencl(precision);
  if (!summer) return 1;
  sss::sphere_profiles(kSkin1, 1000.0, whole_sphere(1000.0, 1024), {}, summer.get());
  std::printf("%.3f\n", std::chrono::duration<double>(Clock::now() - start).count() * 1e3);
  return 0;
}

std::string opencl_table(const char* self, int runs) {
  std::ostringstream md;
  std::string why;
  const auto devices = sss::opencl_devices(&why);
  if (devices.empty()) return "No OpenCL device on this machine (" + why + ").\n";
  const sss::OpenClDevice& d = devices[0];
  // Throughput on a problem large enough (~20 ms) that waking PoCL's worker threads,
  // launching and copying are small beside the sum itself.
  const double throughput_radius = 10000.0;
  const SumSetup setup = sum_setup(kSkin1, throughput_radius);
  char line[512];
  sss::CpuSeriesSummer cpu;
  md << "Device 0: " << d.name << " (" << d.platform << ", " << d.compute_units
     << " compute units). Throughput: Skin1 RGB at R0 = " << throughput_radius
     << " mm, 1024 samples over the whole sphere, "
     << setup.series[0].c.size() << "/" << setup.series[1].c.size() << "/"
     << setup.series[2].c.size() << " terms; " << 2 * runs << " runs each, medians, each OpenCL run "
     "alternating with a CPU run so that both see the same machine. GFLOP/s count "
     << sss::kLegendreFlopsPerTerm << " flops per term and sample; both sums include their "
     "per-call set-up (tables, and for OpenCL the uploads and read-back).\n\n";
  md << "| series sum, 3 channels | time (ms) | GFLOP/s | cores | GFLOP/s per core | per core vs CPU core | back-to-back runs: time (ms), per core vs CPU core |\n"
        "|---|---:|---:|---:|---:|---:|---:|\n";
  for (const char* precision : {"double", "float"}) {
    auto summer = opencl(precision);
    if (!summer) continue;
    summer->sum(setup.request);  // warm
    const auto [t_cpu, t] = alternating_medians(
        2 * runs, [&] { cpu.sum(setup.request); }, [&] { summer->sum(setup.request); });
    // Back to back: PoCL's threads stay awake and its tables stay in cache.
    const double t_cpu_b2b = median_seconds(runs, [&] { cpu.sum(setup.request); });
    const double t_b2b = median_seconds(runs, [&] { summer->sum(setup.request); });
    const double cpu_rate = setup.flops / t_cpu * 1e-9;
    const double rate = setup.flops / t * 1e-9, per_core = rate / d.compute_units;
    std::snprintf(line, sizeof line, "| CPU core, double (`%s`), beside the next row | %.3f | %.1f | 1 | %.1f | 100%% | %.3f |\n",
                  sss::legendre_series_isa(), t_cpu * 1e3, cpu_rate, cpu_rate, t_cpu_b2b * 1e3);
    md << line;
    std::snprintf(line, sizeof line, "| OpenCL, %s | %.3f | %.1f | %u | %.1f | %.0f%% | %.3f, %.0f%% |\n",
                  precision == std::string("double") ? "double" : "float (low orders in double)",
                  t * 1e3, rate, d.compute_units, per_core, 100 * per_core / cpu_rate, t_b2b * 1e3,
                  100 * (t_cpu_b2b / t_b2b) / d.compute_units);
    md << line;
  }

  md << "\nKernel shape on this device (double, Skin1 RGB at R0 = 1000 mm, 1024 samples, "
        "back-to-back runs): independent accumulator "
        "vectors per work-item × work-items per work-group.\n\n| accumulators | local size | time (ms) | GFLOP/s |\n|---:|---:|---:|---:|\n";
  const SumSetup small = sum_setup(kSkin1, 1000.0);
  for (int acc : {1, 2, 4, 8}) {
    for (std::size_t local : {1, 2, 4}) {
      auto summer = opencl("double", acc, local);
      if (!summer) continue;
      summer->sum(small.request);
      const double t = median_seconds(std::max(3, runs / 3), [&] { summer->sum(small.request); });
      std::snprintf(line, sizeof line, "| %d | %zu | %.3f | %.1f |\n", acc, local, t * 1e3,
                    small.flops / t * 1e-9);
      md << line;
    }
  }

  md << "\nWhole 3-channel profile (coefficients on the CPU, sums where named, dipoles), "
        "Skin1 at R0 = 1000 mm, 1024 samples:\n\n| path | first call of a process (ms) | steady state (ms) |\n|---|---:|---:|\n";
  const auto distances = whole_sphere(1000.0, 1024);
  const double t_cpu_profile =
      median_seconds(runs, [&] { sss::sphere_profiles(kSkin1, 1000.0, distances); });
  std::snprintf(line, sizeof line, "| CPU, double | – | %.3f |\n", t_cpu_profile * 1e3);
  md << line;
  char tmpl[] = "/tmp/sss-pocl-cache-XXXXXX";
  const std::string empty_cache = mkdtemp(tmpl) ? tmpl : "";
  for (const char* precision : {"double", "float"}) {
    auto summer = opencl(precision);
    if (!summer) continue;
    const double t = median_seconds(
        runs, [&] { sss::sphere_profiles(kSkin1, 1000.0, distances, {}, summer.get()); });
    const double cold = first_call_ms(self, precision, empty_cache + "/" + precision);
    const double warm_cache = first_call_ms(self, precision, "");
    std::snprintf(line, sizeof line,
                  "| OpenCL %s | %.0f (empty PoCL cache); %.0f (PoCL's cache warm) | %.3f |\n",
                  precision, cold, warm_cache, t * 1e3);
    md << line;
  }
  if (!empty_cache.empty()) std::system(("rm -rf '" + empty_cache + "'").c_str());
  return md.str();
}

// ---- The explorer's latency ---------------------------------------------------------

// Headless through OSMesa with the real worker thread: from a parameter change to the
// first frame that shows its full-accuracy result; and the UI thread's frame time while
// the worker is busy with a new radius every frame (as while dragging).
std::string latency_table(int runs) {
  std::ostringstream md;
  const int w = 1400, h = 880;
  std::string error;
  auto context = sss::OsMesaContext::create(w, h, &error);
  if (!context) return "No OSMesa context (" + error + ").\n";
  ImGuiContext* imgui = ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.DisplaySize = ImVec2(float(w), float(h));
  io.DeltaTime = 1.0f / 60;
  char line[256];
  {
    sss::ExplorerApp app;
    app.params.backend = 0;  // the CPU, as the table says, whatever GPU the probe finds
    if (!app.init(context->api(), /*synchronous=*/false, &error)) return error + "\n";
    auto frame = [&] {
      ImGui::NewFrame();
      app.build_ui();
      ImGui::Render();
      app.render(w, h);
      context->api().Finish();
    };
    md << "Skin1 RGB, the window at " << w << " x " << h << " rendered headless (OSMesa, "
       << context->renderer() << "), the compute on its worker thread; " << runs
       << " changes each, medians.\n\n| R0 | change to updated frame (ms) | frames until then |\n|---:|---:|---:|\n";
    for (double radius : {10.0, 1000.0}) {
      std::vector<double> latency, frames;
      for (int r = 0; r < runs; ++r) {
        app.params.radius_mm = radius * (r % 2 ? 1.0 : 1.01);  // a change every run
        const auto start = Clock::now();
        int n = 0;
        do {
          frame();
          ++n;
        } while (!app.shown() || app.shown()->generation != app.requested_generation() ||
                 app.shown()->preview);
        latency.push_back(std::chrono::duration<double>(Clock::now() - start).count() * 1e3);
        frames.push_back(n);
      }
      std::sort(latency.begin(), latency.end());
      std::sort(frames.begin(), frames.end());
      std::snprintf(line, sizeof line, "| %g mm | %.1f | %.0f |\n", radius,
                    latency[latency.size() / 2], frames[frames.size() / 2]);
      md << line;
    }
    std::vector<double> frame_ms;
    for (int f = 0; f < 4 * runs; ++f) {
      app.params.radius_mm = 5.0 + f;  // the worker never idles
      const auto start = Clock::now();
      frame();
      frame_ms.push_back(std::chrono::duration<double>(Clock::now() - start).count() * 1e3);
    }
    std::sort(frame_ms.begin(), frame_ms.end());
    std::snprintf(line, sizeof line,
                  "\nFrame time of the UI thread while the worker recomputes every frame "
                  "(as while dragging): median %.1f ms, 90th percentile %.1f ms.\n",
                  frame_ms[frame_ms.size() / 2], frame_ms[frame_ms.size() * 9 / 10]);
    md << line;
  }
  ImGui::DestroyContext(imgui);
  return md.str();
}



// ---- Monte Carlo throughput ---------------------------------------------------------------

std::string mc_table(int runs) {
  std::ostringstream md;
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::string why;
  auto device = sss::OpenClMonteCarlo::create(-1, &why);
  const auto devices = sss::opencl_devices();
  const int n = std::max(3, runs / 7);
  struct Case {
    const char* name;
    double sigma_s, sigma_a, eta, radius;
    sss::McLight light = sss::McLight::pencil;
  };
  const Case cases[] = {{"sigma_s'=1, sigma_a=0.01, eta=1.3, R0 = 10 mm", 1, 0.01, 1.3, 10},
                        {"the same, under a distant light (rings of gamma)", 1, 0.01, 1.3, 10,
                         sss::McLight::directional},
                        {"the same, half-space", 1, 0.01, 1.3, INFINITY},
                        {"Skin1 blue (sigma_s'=1.01, sigma_a=0.48), R0 = 10 mm", 1.01, 0.48, 1.3, 10},
                        {"sigma_s'=10, sigma_a=0.001, R0 = 10 mm (albedo 0.9999)", 10, 0.001, 1.3, 10}};
  md << "Photons per second of the Monte Carlo walk (`core/mc_transport.h`), 200,000 photons "
        "per run, medians of " << n << " runs; the CPU reference on all " << threads
     << " hardware threads, the OpenCL kernel on "
     << (device ? device->describe() : "no device (" + why + ")")
     << (devices.empty() ? "" : ", " + std::to_string(devices[0].compute_units) + " compute units")
     << "; both tally on the host.\n\n| case | CPU photons/s | OpenCL photons/s | OpenCL / CPU |\n"
        "|---|---:|---:|---:|\n";
  char line[256];
  for (const Case& c : cases) {
    sss::McOptions o;
    o.sigma_s_per_mm = c.sigma_s;
    o.sigma_a_per_mm = c.sigma_a;
    o.eta = c.eta;
    o.radius_mm = c.radius;
    o.photons = 200000;
    o.light = c.light;
    if (c.light == sss::McLight::directional)
      o.ring_angles_deg = {0, 30, 60, 90, 120, 150, 180};
    else
      o.ring_edges_mm = {0, 1, 2, 5, 10, 20};
    const double t_cpu = median_seconds(n, [&] { sss::mc_run_cpu(o); });
    double t_cl = NAN;
    if (device) {
      device->run(o);  // warm
      t_cl = median_seconds(n, [&] { device->run(o); });
    }
    if (device)
      std::snprintf(line, sizeof line, "| %s | %.3g | %.3g | %.0f%% |\n", c.name,
                    o.photons / t_cpu, o.photons / t_cl, 100 * t_cpu / t_cl);
    else
      std::snprintf(line, sizeof line, "| %s | %.3g | – | – |\n", c.name, o.photons / t_cpu);
    md << line;
  }
  // Issue #23: the ellipsoid's walk (ray–quadric intersections, and its own tally by section
  // arc length and direction) against the sphere's, the same medium and photons, CPU.
  md << "\nThe ellipsoid (`mc --shape`, issue #23) against the sphere walk above (its first "
        "row, measured again here), the same medium, pencil beam, 200,000 photons, CPU:\n\n"
        "| shape | CPU photons/s | time per photon / sphere's |\n|---|---:|---:|\n";
  sss::McOptions sphere;
  sphere.photons = 200000;
  sphere.radius_mm = 10;
  sphere.ring_edges_mm = {0, 1, 2, 5, 10, 20};
  const double t_sphere = median_seconds(n, [&] { sss::mc_run_cpu(sphere); });
  std::snprintf(line, sizeof line, "| sphere R0 = 10 mm | %.3g | 1 |\n", sphere.photons / t_sphere);
  md << line;
  for (const sss::Ellipsoid& e : {sss::Ellipsoid{10, 10, 10}, sss::Ellipsoid{30, 10, 10}, sss::Ellipsoid{30, 20, 10}}) {
    sss::McEllipsoidOptions eo;
    eo.walk = sphere;
    eo.walk.ring_edges_mm = {0, 1, 2, 5, 10, 15};
    eo.shape = e;
    const double t = median_seconds(n, [&] { sss::mc_ellipsoid_cpu(eo); });
    std::snprintf(line, sizeof line, "| ellipsoid %g, %g, %g mm | %.3g | %.2f |\n", e.a, e.b, e.c,
                  eo.walk.photons / t, t / t_sphere);
    md << line;
  }
  return md.str();
}

// ---- the lit sphere ------------------------------------------------------------------------

// The B(γ) table the explorer computes per parameter change, for every exact model: Skin1
// (1 channel: red; 3: RGB), every column (exact, dipole, chord dipole, local), at the angles
// of lit_table_angles_deg. Below-error: exact samples not above their error bound, the ones
// the window draws black.
std::string lit_table(int runs) {
  const sss::Material& skin = *sss::find_material("Skin1");
  std::vector<sss::Medium> rgb;
  for (int c = 0; c < 3; ++c) rgb.push_back(skin.channel(c));
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::ostringstream md;
  md << "The lit sphere's B(γ) table for every exact model, Skin1 (1 channel: red; 3: RGB; "
        "exact, dipole, chord dipole and local each), at `lit_table_angles_deg` (91 uniform "
        "angles and 97 around the terminator), tolerance 1e-7, on the CPU with " << threads
     << " threads. *First*: the first call for that model and radius in the process (the "
        "first of all also computes the moments e_m for this η); *median*: later calls, "
        "median of " << runs << " (3 for the beam, whose calls take up to seconds); *PoCL "
        "sums*: the same with the Legendre sums on OpenCL (PoCL on this CPU, double). *Error / "
        "peak*: the largest error estimate; *below error*: exact samples not above their "
        "error bound (the window draws them black), of all channels' samples.\n\n"
        "| model | R0 (mm) | channels | terms | first (ms) | median (ms) | PoCL sums, median (ms) | error / peak | below error |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  char line[256];
  // The same with the Legendre sums on OpenCL (the coefficients stay on the CPU).
  const std::unique_ptr<sss::SeriesSummer> pocl = opencl("double");
  for (const sss::SphereModel& model : sss::all_sphere_models()) {
    const bool beam = model.source == sss::SourceModel::beam;
    for (double radius : {5.0, 10.0, 100.0, 1000.0, 10000.0}) {
      for (std::size_t channels : {1, 3}) {
        const std::vector<sss::Medium> media(rgb.begin(), rgb.begin() + channels);
        const std::vector<double> angles = sss::lit_table_angles_deg(media, radius);
        sss::LitOptions options;
        options.model = model;
        std::vector<sss::LitProfile> result;
        const auto start = Clock::now();
        result = sss::lit_profiles(media, radius, angles, options);
        const double first = std::chrono::duration<double>(Clock::now() - start).count();
        const int n = beam ? 3 : radius >= 1e4 ? std::max(3, runs / 4) : runs;
        const double median =
            median_seconds(n, [&] { result = sss::lit_profiles(media, radius, angles, options); });
        double worst = 0;
        std::size_t terms = 0, below = 0;
        for (const sss::LitProfile& p : result) {
          terms = std::max(terms, p.terms);
          for (std::size_t i = 0; i < p.exact.size(); ++i) {
            worst = std::max(worst, p.exact_error[i] / p.peak);
            below += !p.significant(i);
          }
        }
        std::string on_pocl = "–";
        if (pocl) {
          sss::lit_profiles(media, radius, angles, options, pocl.get());  // warm
          const double t = median_seconds(
              n, [&] { sss::lit_profiles(media, radius, angles, options, pocl.get()); });
          char cell[32];
          std::snprintf(cell, sizeof cell, "%.1f", 1e3 * t);
          on_pocl = cell;
        }
        std::snprintf(line, sizeof line, "| %s | %g | %zu | %zu | %.1f | %.1f | %s | %.1e | %zu of %zu |\n",
                      sss::model_label(model).c_str(), radius, channels, terms, 1e3 * first,
                      1e3 * median, on_pocl.c_str(), worst, below, channels * angles.size());
        md << line;
      }
    }
  }
  md << "\nFrame time while the light is dragged (the table uploaded once, only the light's "
        "uniform changing; headless OSMesa on llvmpipe, the CPU's rasteriser, so a GPU does "
        "far better), median of 41 frames:\n\n| R0 (mm) | 256 × 256 (ms) | 512 × 512 (ms) |\n"
        "|---:|---:|---:|\n";
  for (double radius : {10.0, 1000.0}) {
    const sss::LitTable table = sss::make_lit_table(rgb, radius);
    std::snprintf(line, sizeof line, "| %g | %.1f | %.1f |\n", radius,
                  sss::lit_frame_milliseconds(table, 256, 256, 41),
                  sss::lit_frame_milliseconds(table, 512, 512, 41));
    md << line;
  }
  return md.str();
}

// Issue #22: what the environment costs beside the distant light's table it builds on
// (baseline, same process): the window's shading (SH projection of lit's columns plus the
// suns' lit table), env's map of normals, an image's SH projection, and frames.
std::string environment_table(int runs) {
  const sss::Material& skin = *sss::find_material("Skin1");
  std::vector<sss::Medium> rgb;
  for (int c = 0; c < 3; ++c) rgb.push_back(skin.channel(c));
  // A 512 × 256 image: a gradient sky and a sun disk 0.8° across (the image's centre, 40°
  // up), built in memory.
  sss::LatLongImage image;
  image.width = 512;
  image.height = 256;
  for (std::size_t j = 0; j < image.height; ++j)
    for (std::size_t i = 0; i < image.width; ++i) {
      const double th = (j + 0.5) * M_PI / image.height, ph = -M_PI + (i + 0.5) * 2 * M_PI / image.width;
      const double z = std::cos(th), c = std::sin(th) * std::cos(ph) * std::sin(0.872665) + z * std::cos(0.872665);
      const float v = z > 0 ? float(0.3 * (1 + 2 * z) / 3) : 0.04f;
      const bool sun = c > std::cos(0.8 * M_PI / 180);
      for (float k : {1.0f, 1.4f, 2.2f}) image.rgb.push_back(sun ? 3000.0f : v * k);
    }
  std::ostringstream md;
  md << "Skin1 RGB, the paper's model, CPU, medians of " << runs
     << " (the frames: 41, headless OSMesa on llvmpipe, the environment turning between "
        "frames). *× lit table*: over building the distant light's table at the same radius in "
        "the same process (`make_lit_table`, the window's distant-light cost).\n\n"
        "| what | R0 (mm) | environment | median (ms) | × lit table |\n|---|---:|---|---:|---:|\n";
  char line[256];
  for (double radius : {10.0, 100.0}) {
    const double lit = median_seconds(runs, [&] { sss::make_lit_table(rgb, radius); });
    std::snprintf(line, sizeof line, "| lit table (baseline) | %g | – | %.2f | 1 |\n", radius, 1e3 * lit);
    md << line;
    for (const char* spec : {"rh01:grace", "sky:40,30"}) {
      const sss::Environment env = sss::parse_environment_spec(spec);
      const double t = median_seconds(runs, [&] { sss::make_environment_shading(rgb, radius, env); });
      std::snprintf(line, sizeof line, "| window shading | %g | %s | %.2f | %.1f |\n", radius, spec,
                    1e3 * t, t / lit);
      md << line;
      const sss::ZonalColumnsFn columns = [&](const std::vector<double>& angles) {
        const sss::LitProfile p = sss::lit_profiles({rgb[0]}, radius, angles).front();
        sss::ZonalColumns z;
        z.names = {"exact", "dipole", "local"};
        z.values = {p.exact, p.dipole, p.local};
        z.errors = {p.exact_error, std::vector<double>(angles.size(), 0.0),
                    std::vector<double>(angles.size(), 0.0)};
        return z;
      };
      const double m = median_seconds(runs, [&] { sss::environment_map(env, 0, columns, 128, 64); });
      std::snprintf(line, sizeof line, "| env map 128 × 64, red | %g | %s | %.2f | %.1f |\n", radius,
                    spec, 1e3 * m, m / lit);
      md << line;
    }
  }
  const double project = median_seconds(std::max(3, runs / 3), [&] { sss::image_environment(image, "bench"); });
  std::snprintf(line, sizeof line, "| SH projection of a 512 × 256 image to l = 24 | – | image | %.1f | – |\n",
                1e3 * project);
  md << line;
  for (const char* spec : {"rh01:grace", "sky:40,30"}) {
    const sss::EnvironmentShading shading =
        sss::make_environment_shading(rgb, 10.0, sss::parse_environment_spec(spec));
    std::snprintf(line, sizeof line,
                  "| frame 256 × 256 / 512 × 512 (diffuse SH to l = %d of %d) | 10 | %s | %.1f / %.1f | – |\n",
                  shading.diffuse_lmax, shading.lmax, spec, sss::environment_frame_milliseconds(shading, 256, 256, 41),
                  sss::environment_frame_milliseconds(shading, 512, 512, 41));
    md << line;
  }
  return md.str();
}

// Samples not above their error bound whose bound exceeds `floor` of the largest value: the
// ones that would be visible and are drawn black (issue #20 item 7 resolves to 1e-10).
std::size_t unresolved_above(const std::vector<double>& value, const std::vector<double>& error,
                             double floor) {
  double peak = 0;
  for (double v : value)
    if (std::isfinite(v)) peak = std::max(peak, v);
  std::size_t n = 0;
  for (std::size_t i = 0; i < value.size(); ++i) n += !(value[i] > error[i]) && error[i] > floor * peak;
  return n;
}

// The window's own compute path under the distant light (what its worker runs per
// parameter change: the pencil curves and table, then the lit table), Skin1 RGB, CPU.
std::string window_lit_table(int runs) {
  std::ostringstream md;
  md << "The window's compute path in light mode (`compute_explorer` as its worker runs it: "
        "the pencil curves and sphere table, then B(γ) for the lit sphere and the terminator "
        "plot), Skin1 RGB on the CPU, per parameter change; *preview*: while a slider is "
        "dragged, *full*: on release. Medians of " << runs << " (3 for the beam models, 1 "
        "at 1000 mm). Budgets (issue #20): preview ≤ 16 ms and full ≤ 50 ms for R0 ≤ 100 mm, "
        "full ≤ 250 ms at 1000 mm. *Below error*: exact samples the window draws black, "
        "under the light (the lit table) and under the pencil beam (the sphere table); *unresolved*: "
        "of those, the ones whose error bound is above 1e-10 of the peak (under the pencil, "
        "of the reflectance curves' samples), which the window should show and cannot (goal 0)."
        "\n\n"
        "| model | R0 (mm) | preview (ms) | full (ms) | within budget | below error, light | "
        "unresolved, light | below error, pencil | unresolved, pencil |\n"
        "|---|---:|---:|---:|:---:|---:|---:|---:|---:|\n";
  char line[256];
  for (const sss::SphereModel& model : sss::all_sphere_models()) {
    const bool beam = model.source == sss::SourceModel::beam;
    for (double radius : {5.0, 10.0, 30.0, 100.0, 1000.0}) {
      sss::ComputeRequest request;
      request.params.backend = 0;
      request.params.model = model;
      request.params.radius_mm = radius;
      request.params.sphere_source = sss::ui::ExplorerParams::distant_light;
      request.lit = true;
      const int n = radius >= 1000 ? 1 : beam ? 3 : runs;
      double ms[2];
      sss::ComputeResult full;
      for (int preview = 0; preview < 2; ++preview) {
        request.preview = preview;
        ms[preview] = 1e3 * median_seconds(n, [&] {
          sss::ComputeResult r = sss::compute_explorer(request);
          if (!preview) full = std::move(r);
        });
      }
      const bool ok = radius >= 1000 ? ms[0] <= 250 : ms[1] <= 16 && ms[0] <= 50;
      std::size_t lit_unresolved = 0, pencil_unresolved = 0, curve_samples = 0;
      for (const sss::LitProfile& p : full.lit)
        lit_unresolved += unresolved_above(p.exact, p.exact_error, 1e-10);
      for (const sss::Profile& p : full.profiles) {
        pencil_unresolved += unresolved_above(p.exact, p.exact_error, 1e-10);
        curve_samples += p.exact.size();
      }
      std::snprintf(line, sizeof line,
                    "| %s | %g | %.1f | %.1f | %s | %zu of %zu | %zu | %zu of %zu | %zu of %zu |\n",
                    sss::model_label(model).c_str(), radius, ms[1], ms[0], ok ? "yes" : "**no**",
                    full.lit_table.below_error, 3 * full.lit_table.samples(), lit_unresolved,
                    full.table.below_error, 3 * full.table.samples, pencil_unresolved,
                    curve_samples);
      md << line;
    }
  }
  return md.str();
}

// Each renderer column under the distant light as the window's terminator plot asks for it:
// Skin1 RGB at the lit table's angles, the window's tolerance, all hardware threads.
std::string renderer_lit_table() {
  const sss::Material& skin = *sss::find_material("Skin1");
  std::vector<sss::Medium> rgb;
  for (int c = 0; c < 3; ++c) rgb.push_back(skin.channel(c));
  std::ostringstream md;
  md << "Each renderer column under the distant light as the window's terminator plot asks "
        "for it: Skin1 RGB at `lit_table_angles_deg`, tolerance " << sss::kRendererLitTolerance
     << ", on all " << std::max(1u, std::thread::hardware_concurrency())
     << " hardware threads, one run (pbd and pbd_multiple share their multiple-scattering "
        "integral in the window; each is timed alone here). Budget (issue #20): 250 ms.\n\n"
        "| column | R0 (mm) | angles | RGB (ms) | within budget |\n|---|---:|---:|---:|:---:|\n";
  char line[256];
  for (sss::RendererColumn c : sss::renderer_columns(sss::all_renderer_models())) {
    for (double radius : {10.0, 100.0}) {
      const std::vector<double> angles = sss::lit_table_angles_deg(rgb, radius);
      sss::LitColumnOptions options;
      options.tolerance = sss::kRendererLitTolerance;
      const auto start = Clock::now();
      for (const sss::Medium& m : rgb) sss::renderer_lit_columns(m, radius, angles, {c}, options);
      const double ms = 1e3 * std::chrono::duration<double>(Clock::now() - start).count();
      std::snprintf(line, sizeof line, "| %s | %g | %zu | %.0f | %s |\n", sss::renderer_column_name(c),
                    radius, angles.size(), ms, ms <= 250 ? "yes" : "**no**");
      md << line;
    }
  }
  return md.str();
}

// Issue #12's source × boundary combinations: the whole `profile` computation per radius,
// beside the paper's model in the same process, and the lit sphere's beam.
std::string model_table(int runs) {
  const sss::Medium medium{1.0, 0.01, 1.3};
  std::ostringstream md;
  md << "Each source × boundary combination of the exact sphere (issue #12): σs' = 1, σa = 0.01, "
        "η = 1.3; 1024 samples uniform in (0, min(πR0, 100 mm)), s = 0 left out (the beam "
        "diverges there); the whole `sphere_profile` call (coefficients, depth integrals, sums) "
        "on all hardware threads, median of " << runs << " runs (3 where one takes seconds); "
        "*× paper* is the ratio to point/extrapolated at the same radius, measured in the same "
        "process. *error/value*: the largest error estimate relative to the value at s ≥ 0.5 mm, where the value is at least 1e-3 of its value at 0.5 mm.\n\n"
        "| model | R0 (mm) | terms | median (ms) | × paper | error/value |\n"
        "|---|---:|---:|---:|---:|---:|\n";
  char line[256];
  for (double radius : {10.0, 100.0, 1000.0}) {
    const double top = std::min(M_PI * radius, 100.0);
    std::vector<double> s(1024);
    for (std::size_t i = 0; i < s.size(); ++i) s[i] = top * (i + 1.0) / (s.size() + 1.0);
    double paper_ms = 0;
    for (const sss::SphereModel& model : sss::all_sphere_models()) {
      sss::ProfileOptions o;
      o.model = model;
      o.dipoles = false;
      sss::Profile p;
      const auto start = Clock::now();
      p = sss::sphere_profile(medium, radius, s, o);
      const double first = std::chrono::duration<double>(Clock::now() - start).count();
      const int n = first > 0.5 ? 3 : runs;
      const double ms = 1e3 * median_seconds(n, [&] { p = sss::sphere_profile(medium, radius, s, o); });
      if (model == sss::SphereModel{}) paper_ms = ms;
      // The contract's region: s ≥ 0.5 mm where the value is ≥ 1e-3 of its value there.
      double worst = 0, at_half = 0;
      for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] < 0.5) continue;
        if (at_half == 0) at_half = p.exact[i];
        if (p.exact[i] >= 1e-3 * at_half) worst = std::max(worst, p.exact_error[i] / p.exact[i]);
      }
      std::snprintf(line, sizeof line, "| %s | %g | %zu | %.2f | %.1f | %.1e |\n",
                    sss::model_label(model).c_str(), radius, p.terms, ms, ms / paper_ms, worst);
      md << line;
    }
  }
  md << "\nUnder the distant light (`lit`, 46 angles, one channel, tolerance 1e-7; the beam's "
        "series is cut at an estimated 1e-5 of the peak):\n\n"
        "| model | R0 (mm) | terms | median (ms) | × paper | max error estimate / peak |\n"
        "|---|---:|---:|---:|---:|---:|\n";
  std::vector<double> angles(46);
  for (std::size_t i = 0; i < angles.size(); ++i) angles[i] = 4.0 * i;
  for (double radius : {10.0, 50.0}) {
    double paper_ms = 0;
    for (const sss::SphereModel& model : sss::all_sphere_models()) {
      sss::LitOptions o;
      o.model = model;
      sss::LitProfile p;
      const double ms =
          1e3 * median_seconds(3, [&] { p = sss::lit_profile(medium, radius, angles, o); });
      if (model == sss::SphereModel{}) paper_ms = ms;
      double worst = 0;
      for (double e : p.exact_error) worst = std::max(worst, e / p.peak);
      std::snprintf(line, sizeof line, "| %s | %g | %zu | %.0f | %.1f | %.1e |\n",
                    sss::model_label(model).c_str(), radius, p.terms, ms, ms / paper_ms, worst);
      md << line;
    }
  }
  return md.str();
}

// The renderer models (issue #13): cost per sample beside the dipole's, in one process.
std::string renderer_table(int runs) {
  const sss::Medium medium{1.0, 0.01, 1.3};
  const double radius = 10;
  const sss::MediumQuantities q = sss::derive(medium);
  std::vector<double> s(4096);
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = M_PI * radius * (i + 0.5) / s.size();
  std::ostringstream md;
  md << "Each renderer model's cost per sample on one thread (σs' = 1, σa = 0.01, η = 1.3, "
        "R0 = 10 mm, pencil beam, "
     << s.size()
     << " distances over (0, πR0)), median of " << runs
     << " runs, each timed in alternation with the chord dipole (eq. 5 at the chord) in the "
        "same process; *setup* is the per-medium work (pbrt's ρ_eff for normalized "
        "diffusion's A, computed whenever a renderer column is asked for). Under the "
        "distant light: one γ = 60° of `lit` on the sphere (a 2-D integral over the lit "
        "entry points), one thread.\n\n"
        "| column | ns / sample | × chord dipole | lit, ms per angle |\n|---|---:|---:|---:|\n";
  double sink = 0;
  char line[256];
  const auto dipole_pass = [&] {
    for (double d : s) sink += sss::chord_dipole(q, radius, sss::surface_point(d, radius));
  };
  const sss::RendererMedium m = sss::renderer_medium(medium);
  for (sss::RendererColumn c : sss::renderer_columns(sss::all_renderer_models())) {
    const auto [model_s, dipole_s] = alternating_medians(
        runs,
        [&] {
          for (double d : s) sink += sss::renderer_pencil(m, c, radius, d);
        },
        dipole_pass);
    const double lit_s = median_seconds(3, [&] {
      sink += sss::renderer_lit_columns(medium, radius, {60.0}, {c}).front().values[0];
    });
    std::snprintf(line, sizeof line, "| %s | %.0f | %.1f | %.2f |\n",
                  sss::renderer_column_name(c), 1e9 * model_s / s.size(), model_s / dipole_s,
                  1e3 * lit_s);
    md << line;
  }
  const double dipole_ns = 1e9 * median_seconds(runs, dipole_pass) / s.size();
  const double setup_ms =
      1e3 * median_seconds(runs, [&] { sink += sss::renderer_medium(medium).burley_albedo; });
  std::snprintf(line, sizeof line,
                "\nThe chord dipole itself: %.0f ns a sample. Setup: %.2f ms per medium.\n",
                dipole_ns, setup_ms);
  md << line;
  if (sink == 42) md << " ";  // keeps the loops from being optimised away
  return md.str();
}

// lit against tests/data/lit_reference.csv, column by column, under issue #11's contract.
std::string lit_accuracy_table() {
  const auto cases = sss::test::load_lit_reference(sss::test::default_lit_reference_path());
  std::ostringstream md;
  md << "`lit` (default tolerance 1e-7) against the independent reference "
        "`tests/data/lit_reference.csv` (a light-centred quadrature of the mpmath kernel, "
        "`tests/data/make_lit_reference.py`). Worst relative error where the reference is at "
        "least 1e-3 of the case's peak and resolves itself to 1e-8 (contract ≤ 1e-6); "
        "\"err/estimate\": worst true error of `exact` over its `exact_error` (≤ 1: honest).\n\n"
        "| case | sigma_s' | sigma_a | eta | R0 (mm) | angles | exact | dipole | chord_dipole | local | err/estimate |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  char line[512];
  for (const sss::test::LitReferenceCase& c : cases) {
    const sss::LitProfile p = sss::lit_profile(c.medium, c.radius_mm, c.angle_deg);
    double peak = 0;
    for (double v : c.exact)
      if (!std::isnan(v)) peak = std::max(peak, v);
    double worst[4] = {0, 0, 0, 0}, honesty = 0;
    for (std::size_t i = 0; i < c.angle_deg.size(); ++i) {
      if (!(c.estimated_relative_error[i] <= 1e-8)) continue;
      const double refs[4] = {c.exact[i], c.dipole[i], c.chord_dipole[i], c.local[i]};
      const double got[4] = {p.exact[i], p.dipole[i], p.chord_dipole[i], p.local[i]};
      for (int k = 0; k < 4; ++k)
        if (refs[k] >= 1e-3 * peak) worst[k] = std::max(worst[k], std::fabs(got[k] - refs[k]) / refs[k]);
      if (!std::isnan(c.exact[i]))
        honesty = std::max(honesty, std::fabs(p.exact[i] - c.exact[i]) / p.exact_error[i]);
    }
    std::snprintf(line, sizeof line,
                  "| %s | %g | %g | %g | %g | %zu | %.1e | %.1e | %.1e | %.1e | %.1e |\n",
                  c.name.c_str(), c.medium.sigma_s_per_mm, c.medium.sigma_a_per_mm, c.medium.eta,
                  c.radius_mm, c.angle_deg.size(), worst[0], worst[1], worst[2], worst[3], honesty);
    md << line;
  }
  return md.str();
}

// The whole-process table: sss-process-bench's output (a small process of its own, so that
// its children's peak RSS is theirs, not this one's).
std::string process_table(int runs) {
  const std::string command = std::string(SSS_PROCESS_BENCH_BINARY) + " --runs " + std::to_string(runs);
  FILE* pipe = popen(command.c_str(), "r");
  std::string md;
  char buffer[4096];
  while (pipe && std::fgets(buffer, sizeof buffer, pipe)) md += buffer;
  if (!pipe || pclose(pipe) != 0) {
    std::fprintf(stderr, "sss-bench: %s failed\n", command.c_str());
    std::exit(1);
  }
  return md;
}

// Replaces each (name, body) section of the README; false, with a message, when a
// section's markers are missing (then nothing is written).
bool rewrite_readme(const std::string& readme,
                    const std::vector<std::pair<std::string, std::string>>& sections) {
  std::ifstream in(readme);
  std::stringstream all;
  all << in.rdbuf();
  std::string text = all.str();
  for (const auto& [name, body] : sections) {
    if (!sss::replace_readme_section(text, name, body)) {
      std::fprintf(stderr, "sss-bench: section %s's markers not found in %s\n", name.c_str(),
                   readme.c_str());
      return false;
    }
  }
  std::ofstream(readme) << text;
  return true;
}

}  // namespace

// The core series: coefficients and sums, one core.
std::string core_table(int runs) {
  const double peak = fma_peak_gflops();
  std::vector<Row> rows;
  for (double radius : {10.0, 100.0, 1000.0, 10000.0})
    rows.push_back(run_case("sigma_s=1, sigma_a=0.01, R0=" + std::to_string(int(radius)) + " mm",
                            {1.0, 0.01, 1.3}, radius, runs));
  rows.push_back(run_case("sigma_s=1, sigma_a=0, R0=10000 mm", {1.0, 0.0, 1.3}, 1e4, std::max(3, runs / 4)));

  std::ostringstream md;
  md << "One core, " << runs << " runs each, medians; 1024 samples; Reinsch–Clenshaw sum on `"
     << sss::legendre_series_isa() << "`. Measured FMA peak of one core (fastest of 9 runs of 16 "
        "independent FMA chains): "
     << static_cast<int>(std::lround(peak)) << " GFLOP/s (double).\n\n";
  md << "| case | terms | coefficients (ms) | sum, 1024 samples (ms) | coefficients + sum (ms) | "
        "whole profile incl. dipoles (ms) | sum GFLOP/s | % of FMA peak |\n";
  md << "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  char line[512];
  for (const Row& r : rows) {
    std::snprintf(line, sizeof line, "| %s | %zu | %.3f | %.3f | %.3f | %.3f | %.1f | %.0f%% |\n",
                  r.name.c_str(), r.terms, r.coeff_ms, r.sum_ms, r.coeff_ms + r.sum_ms,
                  r.total_ms, r.gflops, 100.0 * r.gflops / peak);
    md << line;
  }
  return md.str();
}

int main(int argc, char** argv) {
  std::string readme, only;
  int runs = 21;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--readme") && i + 1 < argc) readme = argv[++i];
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = std::string(",") + argv[++i] + ",";
    else if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) runs = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--first-call") && i + 1 < argc) return run_first_call(argv[++i]);
    else {
      std::fprintf(stderr,
                   "usage: sss-bench [--runs N] [--only SECTION,...] [--readme README.md]\n"
                   "sections: process-bench core-bench core-accuracy opencl-bench ui-latency "
                   "mc-bench lit-bench window-lit renderer-lit lit-accuracy model-bench renderer-bench "
                   "environment-bench\n");
      return 2;
    }
  }
  if (only == ",process,") only = ",process-bench,";  // the older spelling
  const int third = std::max(5, runs / 3);
  // README section name and the table, in the order they print.
  const std::vector<std::pair<std::string, std::function<std::string()>>> sections = {
      {"process-bench", [&] { return process_table(runs); }},
      {"core-bench", [&] { return core_table(runs); }},
      {"core-accuracy", [&] { return accuracy_table(); }},
      {"opencl-bench", [&] { return opencl_table(argv[0], runs); }},
      {"ui-latency", [&] { return latency_table(std::max(5, runs / 2)); }},
      {"mc-bench", [&] { return mc_table(runs); }},
      {"lit-bench", [&] { return lit_table(third); }},
      {"window-lit", [&] { return window_lit_table(third); }},
      {"renderer-lit", [&] { return renderer_lit_table(); }},
      {"lit-accuracy", [&] { return lit_accuracy_table(); }},
      {"model-bench", [&] { return model_table(third); }},
      {"renderer-bench", [&] { return renderer_table(third); }},
      {"environment-bench", [&] { return environment_table(third); }},
  };
  std::vector<std::pair<std::string, std::string>> done;
  for (const auto& [name, table] : sections) {
    if (!only.empty() && only.find("," + name + ",") == std::string::npos) continue;
    try {
      done.push_back({name, table()});
    } catch (const std::exception& e) {  // the reference tables read files and may throw
      std::fprintf(stderr, "sss-bench: no %s table: %s\n", name.c_str(), e.what());
      if (!readme.empty()) return 1;
      continue;
    }
    std::printf("%s\n", done.back().second.c_str());
    std::fflush(stdout);
  }
  if (done.empty()) {
    std::fprintf(stderr, "sss-bench: no section named in --only %s\n", only.c_str());
    return 2;
  }
  return readme.empty() || rewrite_readme(readme, done) ? 0 : 1;
}
