#include "app/explorer_compute.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include <imgui.h>

#include "agreement_text.h"
#include "environment_file.h"
#include "lighting/band_factors.h"
#include "monte_carlo_ellipsoid.h"
#include "materials.h"
#include "opencl_series.h"
#include "parameter_error.h"
#include "series_summer.h"
#include "sphere/sphere_model.h"

namespace sss {
namespace {

unsigned colour(int channel, bool rgb) {
  const unsigned rgb_colours[3] = {IM_COL32(230, 80, 70, 255), IM_COL32(90, 200, 90, 255),
                                   IM_COL32(90, 140, 240, 255)};
  return rgb ? rgb_colours[channel] : IM_COL32(230, 230, 230, 255);
}

const char* channel_name(std::size_t channel, bool rgb) {
  return rgb ? (channel == 0 ? "r" : channel == 1 ? "g" : "b") : "";
}

// The exact curve's legend names its model: "exact beam/robin r".
std::string exact_label(const SphereModel& model, const std::string& channel) {
  return "exact " + model_label(model) + (channel.empty() ? "" : " " + channel);
}

// B(γ)/E0 per channel at the lit table's angles, from one call to the core. The full
// result takes the core's defaults (every 2° plus the terminator's samples, interpolation
// error ~2e-4 of B where B is smooth); a preview every 4° (four times that) at a looser
// series tolerance, the dipoles' shadow from their series alone, and the beam source to
// at most 128 orders (its error estimate says how far that resolves).
std::vector<LitProfile> compute_lit(const std::vector<Medium>& media, double radius,
                                    const SphereModel& model, bool preview,
                                    const std::atomic<bool>* cancel, SeriesSummer* summer) {
  LitOptions options;
  options.cancel = cancel;
  options.model = model;
  // Single scattering is a term of the pencil profile only so far (issue #21): the lit
  // table is the model without it, and the status line says so.
  options.model.single_scattering = false;
  if (preview) {
    options.tolerance = 1e-5;
    options.refine_dipole_shadow = false;
    options.beam_max_terms = 128;  // a tenth of the full beam's cost
  }
  const std::vector<double> angles =
      preview ? lit_table_angles_deg(media, radius, 46) : lit_table_angles_deg(media, radius);
  return lit_profiles(media, radius, angles, options, summer);
}

// The terminator plot from r.lit: exact solid, the paper's dipole dashed, the local model
// dotted, and exact/dipole against γ.
void lit_series(bool rgb, const SphereModel& model, ComputeResult& r) {
  for (std::size_t c = 0; c < r.lit.size(); ++c) {
    const LitProfile& pr = r.lit[c];
    const std::string name = channel_name(c, rgb);
    const unsigned col = colour(int(c), rgb);
    ui::PlotSeries exact{exact_label(model, name), col, false, pr.angle_deg, {}};
    ui::PlotSeries dipole{"dipole " + name, col, true, pr.angle_deg, pr.dipole};
    ui::PlotSeries local{"local " + name, col, false, pr.angle_deg, pr.local};
    local.dotted = true;
    ui::PlotSeries ratio{"exact/dipole " + name, col, false, pr.angle_deg, {}};
    for (std::size_t i = 0; i < pr.angle_deg.size(); ++i) {
      const bool ok = pr.significant(i);  // unresolved values are not drawn
      exact.y.push_back(ok ? pr.exact[i] : NAN);
      ratio.y.push_back(ok && pr.dipole[i] > 0 ? pr.exact[i] / pr.dipole[i] : NAN);
    }
    r.terminator.push_back(std::move(exact));
    r.terminator.push_back(std::move(dipole));
    r.terminator.push_back(std::move(local));
    r.terminator_ratio.push_back(std::move(ratio));
  }
}

// The ellipsoid's tables (shape_table.h), with the light's only when asked for; the model
// single scattering aside.
void shape_view(const std::vector<Medium>& media, const ui::ExplorerParams& p, bool lit,
                ComputeResult& r) {
  std::vector<Medium> rgb = media;
  while (rgb.size() < 3) rgb.push_back(rgb[0]);
  SphereModel model = p.model;
  model.single_scattering = false;
  const Ellipsoid e{p.axes_mm[0], p.axes_mm[1], p.axes_mm[2]};
  r.shape_pencil = ellipsoid_pencil_table(rgb, model, e);
  if (lit) r.shape_lit = ellipsoid_lit_table(rgb, model, e);
}

// The environment view: the shading the renderer draws, and β_l(R0)/β_l(∞) against l per
// channel (exact solid, the paper's dipole dashed), l ≤ 12. A bad spec or file throws
// EnvironmentError, which the window shows keeping the last good result.
void environment_view(const std::vector<Medium>& media, double radius, const ui::ExplorerParams& p,
                      bool preview, const std::atomic<bool>* cancel, SeriesSummer* summer,
                      ComputeResult& r) {
  LitOptions options;
  options.cancel = cancel;
  options.model = p.model;
  options.model.single_scattering = false;
  if (preview) {
    options.tolerance = 1e-5;
    options.refine_dipole_shadow = false;
    options.beam_max_terms = 128;
  }
  std::vector<Medium> rgb = media;
  while (rgb.size() < 3) rgb.push_back(rgb[0]);
  r.environment = make_environment_shading(rgb, radius, load_environment(p.environment), options,
                                           summer, p.right_half, kRendererLitTolerance);
  constexpr int kOrders = 12;
  const BandRatios b = band_ratios(media, radius, options, kOrders);
  std::vector<double> orders;
  for (int l = 0; l <= kOrders; ++l) orders.push_back(l);
  for (std::size_t c = 0; c < media.size(); ++c) {
    const std::string name = channel_name(c, p.rgb);
    const unsigned col = colour(int(c), p.rgb);
    ui::PlotSeries exact{exact_label(p.model, name), col, false, orders, b.exact[c]};
    ui::PlotSeries dipole{"dipole " + name, col, true, orders, b.dipole[c]};
    exact.marker = ui::PlotMarker::circle;
    dipole.marker = ui::PlotMarker::square;
    r.bands.push_back(std::move(exact));
    r.bands.push_back(std::move(dipole));
  }
}

// The profile curves from r.profiles: exact, dipole (and planar) per channel, and
// exact/dipole; what the summary reports of them.
struct PencilFacts {
  std::size_t terms = 0;
  double worst_error = 0, unresolved_from = INFINITY;
};
PencilFacts pencil_series(const ui::ExplorerParams& p, ComputeResult& r) {
  PencilFacts f;
  for (std::size_t c = 0; c < r.profiles.size(); ++c) {
    const Profile& pr = r.profiles[c];
    const std::vector<double>& s = pr.distance_mm;
    f.terms = std::max(f.terms, pr.terms);
    const char* name = channel_name(c, p.rgb);
    ui::PlotSeries exact{exact_label(p.model, name), colour(int(c), p.rgb), false, s, {}};
    ui::PlotSeries dipole{std::string("dipole ") + name, colour(int(c), p.rgb), true, s, pr.dipole};
    ui::PlotSeries ratio{std::string("exact/dipole ") + name, colour(int(c), p.rgb), false, s, {}};
    for (std::size_t i = 0; i < s.size(); ++i) {
      const bool ok = pr.significant(i);  // unresolved values are left out, not drawn
      if (!ok) f.unresolved_from = std::min(f.unresolved_from, s[i]);
      exact.y.push_back(ok ? pr.exact[i] : NAN);
      ratio.y.push_back(ok ? pr.exact[i] / pr.dipole[i] : NAN);
      if (ok) f.worst_error = std::max(f.worst_error, pr.exact_error[i] / pr.peak);
    }
    r.reflectance.push_back(std::move(exact));
    r.reflectance.push_back(std::move(dipole));
    if (p.show_planar)
      r.reflectance.push_back({std::string("planar ") + name,
                               (colour(int(c), p.rgb) & 0x00ffffffu) | 0x90000000u, true, s,
                               pr.planar_dipole});
    r.ratio.push_back(std::move(ratio));
  }
  return f;
}

// The summary after its time: model, terms, where summed, the error estimate.
std::string summary_start(const ComputeRequest& request, const ComputeResult& r,
                          const PencilFacts& facts, const std::string& fallback, bool kept) {
  const std::string summed_on = r.profiles.empty() ? "" : r.profiles[0].summed_on;
  // A summer that fell back mid-way says why in its own description already.
  const bool said = !fallback.empty() && summed_on.find(fallback) != std::string::npos;
  const std::string why = fallback.empty() || said ? "" : " (OpenCL unavailable: " + fallback + ")";
  char text[160];
  std::snprintf(text, sizeof text, "; error estimate <= %.1e of the peak", facts.worst_error);
  // Assembled, not printed into a fixed buffer: a fault's message is long.
  std::string out = "model " + model_label(request.params.model) + ", " +
                    std::to_string(facts.terms) + " terms, " + summed_on + why + text;
  if (kept) out += " (exact and dipole kept from the last result)";
  if (std::isfinite(facts.unresolved_from)) {
    std::snprintf(text, sizeof text, "; exact below its error bound from s = %.3g mm (not drawn)",
                  facts.unresolved_from);
    out += text;
  }
  return out;
}

double since_ms(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count() * 1e3;
}

std::vector<Medium> media_of(const ui::ExplorerParams& p) {
  std::vector<Medium> m;
  const int n = p.rgb ? 3 : 1;
  for (int c = 0; c < n; ++c) m.push_back({p.sigma_s_per_mm[c], p.sigma_a_per_mm[c], p.eta, p.g});
  return m;
}

// Distances for the curves: up to a few transport lengths of the least absorbing
// channel, at most the antipode. The beam's profile diverges at s = 0 and at the antipode
// (the core refuses both): its linear grid starts where the logarithmic one does, at 1e-3
// of the end, and ends 1e-3 of π R0 short of the antipode.
std::vector<double> plot_distances(const std::vector<Medium>& media, double radius,
                                   bool log_spacing, std::size_t n, const SphereModel& model) {
  double reach = 0;
  for (const Medium& m : media) {
    const MediumQuantities q = derive(m);
    const double transport = q.sigma_tr_per_mm > 0 ? 6.0 / q.sigma_tr_per_mm : 200.0;
    reach = std::max(reach, std::max(transport, 12 * (q.z0_mm + 2 * q.zb_mm)));
  }
  const bool beam = diverges_at_ends(model);  // the beam, or single scattering
  const double end = std::min({reach, 200.0, max_distance_mm(radius) * (beam ? 1 - 1e-3 : 1)});
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(n - 1);
    s[i] = log_spacing ? end * std::pow(10.0, -3.0 * (1 - t)) : end * t;
  }
  if (beam && !log_spacing) s[0] = end * 1e-3;
  return s;
}

}  // namespace

bool reusable(const ComputeResult& previous, const ComputeRequest& request) {
  return previous.error.empty() && previous.preview == request.preview &&
         previous.params.same_physics(request.params);
}

ComputeResult compute_explorer(const ComputeRequest& request, const std::atomic<bool>* cancel,
                               const std::function<void(const ComputeResult&)>& on_stage) {
  const auto start = std::chrono::steady_clock::now();
  ComputeResult r;
  r.generation = request.generation;
  r.params = request.params;
  r.preview = request.preview;
  const ui::ExplorerParams& p = request.params;
  // What the result on screen already holds for this physics is taken over.
  const ComputeResult* kept =
      request.previous && reusable(*request.previous, request) ? request.previous.get() : nullptr;
  try {
    const std::vector<Medium> media = media_of(p);
    const double radius = p.half_space ? INFINITY : p.radius_mm;
    for (const Medium& m : media) validate_radius(m, radius);
    ProfileOptions options;
    options.cancel = cancel;
    options.model = p.model;
    options.tolerance = request.preview ? std::max(1e-8, std::pow(10.0, p.log10_tolerance))
                                        : std::pow(10.0, p.log10_tolerance);
    std::unique_ptr<SeriesSummer> summer;
    std::string fallback;
    auto series_summer = [&]() -> SeriesSummer* {  // made only when a series is summed
      if (p.backend == 1 && !summer) {
        OpenClOptions o;
        o.device = p.device;
        o.precision = p.precision == 1 ? "float" : "double";
        summer = make_opencl_summer(o, &fallback);
      }
      return summer.get();
    };
    r.has_sphere = !p.half_space;
    if (kept) {
      r.profiles = kept->profiles;
      r.table = kept->table;
      r.table.dipole_rgb = kept->paper_dipole_rgb;
      r.table.peak_luminance = kept->paper_peak_luminance;
    } else {
      const std::vector<double> s =
          plot_distances(media, radius, p.log_distance, request.preview ? 160 : 480, p.model);
      r.profiles = sphere_profiles(media, radius, s, options, series_summer());
      if (r.has_sphere) {
        std::vector<Medium> rgb = media;
        while (rgb.size() < 3) rgb.push_back(rgb[0]);
        // Over [0, π]: an orbiting camera sees the far side; fine enough to zoom into.
        const std::size_t n = zoomable_table_samples(rgb, radius, request.sphere_radius_px, M_PI);
        r.table = make_sphere_table(rgb, radius, request.preview ? n / 2 + 2 : n, options,
                                    series_summer(), M_PI);
      }
    }
    r.paper_dipole_rgb = r.table.dipole_rgb;
    r.paper_peak_luminance = r.table.peak_luminance;
    const std::vector<double>& s = r.profiles[0].distance_mm;
    const PencilFacts facts = pencil_series(p, r);
    const std::size_t table_below = r.has_sphere ? r.table.below_error : 0;
    double lit_ms = 0;
    if (request.lit && r.has_sphere) {
      const auto lit_start = std::chrono::steady_clock::now();
      r.lit = kept && kept->has_lit
                  ? kept->lit
                  : compute_lit(media, radius, p.model, request.preview, cancel, series_summer());
      r.lit_table = make_lit_table(r.lit);
      r.has_lit = true;
      lit_series(p.rgb, p.model, r);
      lit_ms = since_ms(lit_start);
    }
    if (p.ellipsoid && r.has_sphere && !request.environment) {
      const ui::ExplorerParams* kp = kept ? &kept->params : nullptr;
      if (kept && kept->has_shape && kp->ellipsoid && kp->axes_mm == p.axes_mm &&
          (kept->shape_lit.angles > 0 || !request.lit)) {
        r.shape_pencil = kept->shape_pencil;
        r.shape_lit = kept->shape_lit;
      } else {
        shape_view(media, p, request.lit, r);
      }
      r.has_shape = true;
    }
    double env_ms = 0;
    if (request.environment && r.has_sphere) {
      const auto env_start = std::chrono::steady_clock::now();
      if (kept && kept->has_environment && kept->params.environment == p.environment &&
          kept->params.right_half == p.right_half) {
        r.environment = kept->environment;
        r.bands = kept->bands;
      } else {
        environment_view(media, radius, p, request.preview, cancel, series_summer(), r);
      }
      r.has_environment = true;
      env_ms = since_ms(env_start);
    }
    // The renderer models shown, and only those, taken over where the result on screen
    // has them. The pencil columns are cheap. The lit ones (a 2-D integral per angle, tens
    // of ms for pbd and the directional dipole) wait for the full result, and before each
    // costly one the result so far goes to on_stage: the sphere and the curves show while
    // the renderer models are integrated.
    const auto renderer_start = std::chrono::steady_clock::now();
    const bool lit_renderers = r.has_lit && !request.preview;
    for (RendererColumn c : needed_renderer_columns(p)) {
      RendererCurves k;
      k.column = c;
      if (kept)
        for (const RendererCurves& old : kept->renderer)
          if (old.column == c) k = old;
      if (!ui::overlaid(p, c)) k.pencil.clear();
      if (!lit_renderers) k.lit.clear(), k.lit_partial.clear();
      r.renderer.push_back(std::move(k));
    }
    std::vector<RendererCurves*> pencil_missing, cheap_lit_missing, costly_lit_missing;
    for (RendererCurves& k : r.renderer) {
      if (ui::overlaid(p, k.column) && k.pencil.empty()) pencil_missing.push_back(&k);
      if (lit_renderers && k.lit.empty())
        (costly_lit(k.column) ? costly_lit_missing : cheap_lit_missing).push_back(&k);
    }
    std::vector<RendererMedium> models;  // derived once per channel, and only when used
    if (!pencil_missing.empty() || (p.right_half && r.has_sphere))
      for (const Medium& m : media) models.push_back(renderer_medium(m));
    compute_renderer_pencil(pencil_missing, models, radius, s);
    if (p.right_half && r.has_sphere) put_right_half(r.table, models, radius, *p.right_half);
    // A summer that was made but whose device then failed (a crash or a hang in the OpenCL
    // worker) summed on the CPU: the status line says why, as for one never made.
    if (fallback.empty() && summer) fallback = summer->fell_back();
    const std::string pencil_summary = summary_start(request, r, facts, fallback, kept != nullptr);
    std::string progress;  // of the column being integrated, for the stages' summary
    auto finish = [&] {  // the curves, the lit right half and the summary from what is there
      r.opencl_fallback = fallback;
      r.renderer_reflectance = renderer_series(r.renderer, p, s, false);
      if (r.has_lit) r.renderer_terminator = renderer_series(r.renderer, p, r.lit[0].angle_deg, true);
      std::string pending;
      for (const RendererCurves& k : r.renderer) {
        if (!r.has_lit) break;
        if (k.lit.empty()) pending += (pending.empty() ? "" : ", ") + std::string(renderer_column_name(k.column));
        else if (k.column == p.right_half) put_right_half(r.lit_table, k.lit);
        r.lit_right_half |= !k.lit.empty() && k.column == p.right_half;
      }
      r.renderer_pending = !pending.empty();
      r.milliseconds = since_ms(start);
      char text[512];
      std::snprintf(text, sizeof text, "%s %.1f ms, ", request.preview ? "preview" : "full",
                    r.milliseconds);
      r.summary = text + pencil_summary;
      if (!r.profiles.empty()) {
        const Profile& pr = r.profiles[0];
        r.needs = "against exact (" + std::string(channel_name(0, p.rgb)) + "): " +
                  agreement_text("planar dipole", pr.distance_mm, pr.planar_dipole, pr.exact, pr.exact_error, "s", " mm");
        for (const RendererCurves& k : r.renderer)
          if (!k.pencil.empty())
            r.needs += "; " + agreement_text(renderer_column_name(k.column), pr.distance_mm, k.pencil[0], pr.exact,
                                             pr.exact_error, "s", " mm");
      }
      if (r.has_lit) {
        std::snprintf(text, sizeof text, "; distant light: %zu angles, %.1f ms, %zu terms",
                      r.lit_table.samples(), lit_ms, r.lit_table.terms);
        r.summary += text;
        if (p.model.single_scattering)
          r.summary += " (without single scattering: pencil beam only so far)";
      }
      if (!r.renderer.empty()) {
        std::string names;
        for (const RendererCurves& k : r.renderer)
          names += (names.empty() ? "" : ", ") + std::string(renderer_column_name(k.column));
        std::snprintf(text, sizeof text, "; renderer models %s: %.1f ms", names.c_str(),
                      since_ms(renderer_start));
        r.summary += text;
      }
      if (r.renderer_pending)
        r.summary += (request.preview ? "; under the light after the drag: "
                                      : "; computing under the light: ") + pending + progress;
      if (r.has_environment) {
        std::snprintf(text, sizeof text, "; environment: SH to l=%d, %zu sun(s), %.1f ms",
                      r.environment.lmax, r.environment.suns.size(), env_ms);
        r.summary += text;
      }
      if (r.has_sphere) r.summary += "; right half: " + ui::right_half_name(p);
      if (table_below) {
        std::snprintf(text, sizeof text,
                      "; sphere: %zu of %zu exact samples below their error bound, drawn black",
                      table_below, 3 * r.table.samples);
        r.summary += text;
      }
    };
    const double tolerance = kRendererLitTolerance;
    if (r.has_lit)  // normalized diffusion: a fraction of a second for all its columns
      compute_renderer_lit(cheap_lit_missing, media, radius, r.lit[0].angle_deg, tolerance, cancel);
    for (RendererCurves* k : costly_lit_missing) {  // seconds to minutes each: in stages
      std::function<void(double)> stage;
      if (on_stage) {
        stage = [&](double fraction) {
          char percent[64];
          std::snprintf(percent, sizeof percent, " (%s %.0f%%)", renderer_column_name(k->column),
                        100 * fraction);
          progress = percent;
          r.renderer_done = fraction;
          finish();
          on_stage(r);
        };
        std::size_t so_far = 0;  // a newer request continues where a stage stopped
        for (const std::vector<double>& v : k->lit_partial) so_far += v.size();
        stage(double(so_far) / double(media.size() * r.lit[0].angle_deg.size()));
      }
      compute_renderer_lit({k}, media, radius, r.lit[0].angle_deg, tolerance, cancel, stage);
      progress.clear();
      r.renderer_done = 1;
    }
    finish();
  } catch (const Cancelled&) {
    throw;
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  return r;
}

ComputeWorker::ComputeWorker(std::function<void()> on_finished)
    : on_finished_(std::move(on_finished)), thread_([this] { run(); }) {}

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
    // A stage is shown like a result, unless something newer waits (latest wins); the
    // whole result of the same generation replaces it.
    auto stage = [&](const ComputeResult& partial) {
      std::unique_lock<std::mutex> stage_lock(mutex_);
      if (pending_ || (done_ && done_->generation > partial.generation)) return;
      done_ = partial;
      if (on_finished_) {
        stage_lock.unlock();
        on_finished_();
      }
    };
    std::optional<ComputeResult> result;
    try {
      result = compute_explorer(request, &cancel_, stage);
    } catch (const Cancelled&) {  // superseded: the newer request is already pending
    }
    lock.lock();
    working_ = false;
    // Newer than what is waiting to be shown: replace it (latest wins).
    if (result && (!done_ || done_->generation <= result->generation)) done_ = std::move(result);
    if (on_finished_) {
      lock.unlock();
      on_finished_();
      lock.lock();
    }
  }
}

}  // namespace sss
