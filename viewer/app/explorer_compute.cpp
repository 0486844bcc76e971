#include "app/explorer_compute.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include <imgui.h>

#include "materials.h"
#include "opencl_series.h"
#include "parameter_error.h"
#include "series_summer.h"

namespace sss {
namespace {

unsigned colour(int channel, bool rgb) {
  const unsigned rgb_colours[3] = {IM_COL32(230, 80, 70, 255), IM_COL32(90, 200, 90, 255),
                                   IM_COL32(90, 140, 240, 255)};
  return rgb ? rgb_colours[channel] : IM_COL32(230, 230, 230, 255);
}

std::vector<Medium> media_of(const ui::ExplorerParams& p) {
  std::vector<Medium> m;
  const int n = p.rgb ? 3 : 1;
  for (int c = 0; c < n; ++c) m.push_back({p.sigma_s_per_mm[c], p.sigma_a_per_mm[c], p.eta});
  return m;
}

// Distances for the curves: up to a few transport lengths of the least absorbing
// channel, at most the antipode.
std::vector<double> plot_distances(const std::vector<Medium>& media, double radius,
                                   bool log_spacing, std::size_t n) {
  double reach = 0;
  for (const Medium& m : media) {
    const MediumQuantities q = derive(m);
    const double transport = q.sigma_tr_per_mm > 0 ? 6.0 / q.sigma_tr_per_mm : 200.0;
    reach = std::max(reach, std::max(transport, 12 * (q.z0_mm + 2 * q.zb_mm)));
  }
  const double end = std::min({reach, 200.0, max_distance_mm(radius)});
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(n - 1);
    s[i] = log_spacing ? end * std::pow(10.0, -3.0 * (1 - t)) : end * t;
  }
  return s;
}

}  // namespace

ComputeResult compute_explorer(const ComputeRequest& request, const std::atomic<bool>* cancel) {
  const auto start = std::chrono::steady_clock::now();
  ComputeResult r;
  r.generation = request.generation;
  r.params = request.params;
  r.preview = request.preview;
  const ui::ExplorerParams& p = request.params;
  try {
    const std::vector<Medium> media = media_of(p);
    const double radius = p.half_space ? INFINITY : p.radius_mm;
    for (const Medium& m : media) validate_radius(m, radius);
    ProfileOptions options;
    options.cancel = cancel;
    options.tolerance = request.preview ? std::max(1e-8, std::pow(10.0, p.log10_tolerance))
                                        : std::pow(10.0, p.log10_tolerance);
    std::unique_ptr<SeriesSummer> summer;
    std::string fallback;
    if (p.backend == 1) {
      OpenClOptions o;
      o.device = p.device;
      o.precision = p.precision == 1 ? "float" : "double";
      summer = make_opencl_summer(o, &fallback);
    }
    const std::vector<double> s =
        plot_distances(media, radius, p.log_distance, request.preview ? 160 : 480);
    const std::vector<Profile> profiles = sphere_profiles(media, radius, s, options, summer.get());
    std::size_t terms = 0;
    double worst_error = 0, unresolved_from = INFINITY;
    for (std::size_t c = 0; c < profiles.size(); ++c) {
      const Profile& pr = profiles[c];
      terms = std::max(terms, pr.terms);
      const char* name = p.rgb ? (c == 0 ? "r" : c == 1 ? "g" : "b") : "";
      ui::PlotSeries exact{std::string("exact ") + name, colour(int(c), p.rgb), false, s, {}};
      ui::PlotSeries dipole{std::string("dipole ") + name, colour(int(c), p.rgb), true, s, pr.dipole};
      ui::PlotSeries ratio{std::string("exact/dipole ") + name, colour(int(c), p.rgb), false, s, {}};
      for (std::size_t i = 0; i < s.size(); ++i) {
        const bool ok = pr.significant(i);  // unresolved values are left out, not drawn
        if (!ok) unresolved_from = std::min(unresolved_from, s[i]);
        exact.y.push_back(ok ? pr.exact[i] : NAN);
        ratio.y.push_back(ok ? pr.exact[i] / pr.dipole[i] : NAN);
        if (ok) worst_error = std::max(worst_error, pr.exact_error[i] / pr.peak);
      }
      r.reflectance.push_back(std::move(exact));
      r.reflectance.push_back(std::move(dipole));
      if (p.show_planar)
        r.reflectance.push_back({std::string("planar ") + name,
                                 (colour(int(c), p.rgb) & 0x00ffffffu) | 0x90000000u, true, s,
                                 pr.planar_dipole});
      r.ratio.push_back(std::move(ratio));
    }
    r.profiles = profiles;
    r.has_sphere = !p.half_space;
    if (r.has_sphere) {
      std::vector<Medium> rgb = media;
      while (rgb.size() < 3) rgb.push_back(rgb[0]);
      r.table = make_sphere_table(rgb, radius, request.preview ? request.table_samples / 2 + 2
                                                             : request.table_samples,
                                  options, summer.get());
    }
    const std::size_t table_below = r.has_sphere ? r.table.below_error : 0;
    r.milliseconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() * 1e3;
    char text[512];
    std::snprintf(text, sizeof text, "%s %.1f ms, %zu terms, %s%s%s; error estimate <= %.1e of the peak",
                  request.preview ? "preview" : "full", r.milliseconds, terms,
                  profiles.empty() ? "" : profiles[0].summed_on.c_str(),
                  fallback.empty() ? "" : " (OpenCL unavailable: ",
                  fallback.empty() ? "" : (fallback + ")").c_str(), worst_error);
    r.summary = text;
    if (std::isfinite(unresolved_from)) {
      std::snprintf(text, sizeof text, "; exact below its error bound from s = %.3g mm (not drawn)",
                    unresolved_from);
      r.summary += text;
    }
    if (table_below) {
      std::snprintf(text, sizeof text, "; sphere: %zu of %zu exact samples below their error bound, drawn black",
                    table_below, 3 * r.table.samples);
      r.summary += text;
    }
  } catch (const Cancelled&) {
    throw;
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  return r;
}

ComputeWorker::ComputeWorker() : thread_([this] { run(); }) {}

ComputeWorker::~ComputeWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    cancel_ = true;  // do not wait out a long computation on close
  }
  wake_.notify_all();
  thread_.join();
}

void ComputeWorker::submit(ComputeRequest request) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (working_ && !(working_preview_ && request.preview)) cancel_ = true;
    pending_ = std::move(request);
  }
  wake_.notify_all();
}

std::optional<ComputeResult> ComputeWorker::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<ComputeResult> out = std::move(done_);
  done_.reset();
  return out;
}

bool ComputeWorker::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return working_ || pending_.has_value();
}

void ComputeWorker::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
    if (stop_) return;
    ComputeRequest request = std::move(*pending_);
    pending_.reset();
    working_ = true;
    working_preview_ = request.preview;
    cancel_ = false;
    lock.unlock();
    std::optional<ComputeResult> result;
    try {
      result = compute_explorer(request, &cancel_);
    } catch (const Cancelled&) {  // superseded: the newer request is already pending
    }
    lock.lock();
    working_ = false;
    // Newer than what is waiting to be shown: replace it (latest wins).
    if (result && (!done_ || done_->generation < result->generation)) done_ = std::move(result);
  }
}

}  // namespace sss
