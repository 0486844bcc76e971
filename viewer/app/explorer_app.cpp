#include "app/explorer_app.h"

#include <fstream>
#include <regex>

#include "app/view_commands.h"
#include "text_quoting.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/figure_export.h"
#include "controls_panel.h"
#include "speed_panel.h"
#include "sphere_toolbar.h"

#include <stdexcept>
#include "opencl_probe.h"
#include "opencl_series.h"

namespace sss {

SphereTable live_against_snapshot(const SphereTable& live, const SphereTable& snap);  // below


namespace {

// The pencil beam's default framing: the cap where the glow is at least this fraction of
// its peak. Drago's mapping (bias 0.85) shows 1e-4 of the peak as about 22 of 255 levels
// at exposure 0, just above black, so the frame's edge is where the glow fades out.
constexpr double kGlowFraction = 1e-4;

// The three panels tile the window.
constexpr ImGuiWindowFlags kFixedWindow =
    ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;

}  // namespace

ExplorerApp::ExplorerApp() : log(&std::cerr) {}

bool ExplorerApp::init(const gl::Api& api, bool synchronous, std::string* error,
                       std::function<void()> on_result) {
  api_ = &api;
  if (!sphere_.init(api, error) || !mc_sphere_.init(api, error) || !imgui_.init(api, error))
    return false;
  if (!synchronous) worker_ = std::make_unique<ComputeWorker>(std::move(on_result));
  // The window's frames go on while the probe runs (a hanging driver: up to its time
  // limit); the CPU computes meanwhile.
  if (!synchronous && params.backend == -1)
    probe_ = std::async(std::launch::async, [] { return &opencl_probe(); });
  reflectance_view_.y_decades = 8;
  ratio_view_.log_y = false;
  terminator_view_.y_decades = 8;
  terminator_view_.hover_x_format = terminator_ratio_view_.hover_x_format = "gamma = %.4g deg";
  terminator_ratio_view_.log_y = false;
  return true;
}

bool ExplorerApp::animating() const {
  const ImGuiIO& io = ImGui::GetIO();
  bool mouse_held = false;
  for (bool down : io.MouseDown) mouse_held |= down;
  return busy() || mc_.running() || speed_.data(params).running || figures_.running() ||
         sphere_held_ || mouse_held || ImGui::IsAnyItemActive();
}

gl::Vec3 ExplorerApp::light_direction() const {
  return gl::light_direction(params.light_polar_deg, params.light_azimuth_deg);
}

void ExplorerApp::orbit_camera(double dx_px, double dy_px, double view_width, double view_height) {
  camera_.orbit(dx_px, dy_px, view_width, view_height);
  camera_auto_ = false;
}

void ExplorerApp::zoom_camera(double factor, double px, double py, double view_width,
                              double view_height) {
  camera_.zoom_about(factor, px, py, view_width, view_height);
  camera_auto_ = false;
}

void ExplorerApp::frame_default() {
  camera_auto_ = true;
  framed_source_ = params.sphere_source;
  if (params.sphere_source == ui::ExplorerParams::pencil_beam && shown_ && shown_->has_sphere)
    camera_.frame_cap(glow_half_angle_rad(shown_->table, kGlowFraction));
  else
    camera_.reset();
}

void ExplorerApp::resolve_backend() {
  if (params.backend != -1) return;
  const OpenClProbe* probe = nullptr;
  if (probe_.valid()) {
    if (probe_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
    probe = probe_.get();
  } else {
    probe = &opencl_probe();  // cached after the first call in the process
  }
  const OpenClAutoChoice choice = choose_opencl_gpu(*probe);
  if (choice.device >= 0) {
    params.backend = 1;
    params.device = choice.device;
    auto_note_ = "OpenCL on " + choice.name + " (chosen automatically: a GPU with fp64)";
  } else {
    params.backend = 0;
    auto_note_ = "CPU (chosen automatically: " + choice.why + ")";
    // What was computed before the choice ran on the CPU: it stands for it.
    if (requested_.backend == -1) requested_.backend = 0;
    if (shown_ && shown_->params.backend == -1) shown_->params.backend = 0;
  }
  auto_backend_ = params.backend;
  auto_device_ = params.device;
  if (!probe->ok) note_opencl_unavailable(probe->error);
}

void ExplorerApp::note_opencl_unavailable(const std::string& why) {
  if (!log || logged_fallback_ == why) return;
  *log << "sss-explorer: OpenCL unavailable: " << why << "; computing on the CPU\n";
  logged_fallback_ = why;
}

std::string ExplorerApp::status_line() const {
  std::string line = (status_.computing ? "[computing] " : "") + status_.backend +
                     (status_.summary.empty() ? "" : "; " + status_.summary);
  if (reproducible) line = std::regex_replace(line, std::regex("[0-9]+(\\.[0-9]+)? ms"), "– ms");
  return line;
}

void ExplorerApp::request(bool preview) {
  ComputeRequest r;
  r.params = params;
  r.preview = preview;
  r.generation = ++generation_;
  r.lit = params.sphere_source == ui::ExplorerParams::distant_light;
  r.environment = params.sphere_source == ui::ExplorerParams::environment_light;
  const float fb_scale = ImGui::GetIO().DisplayFramebufferScale.x;
  r.sphere_radius_px = std::max(64.0f, sphere_rect_[2] * fb_scale * 0.46f);
  // A change of the renderer models only keeps the exact and dipole results on screen.
  if (shown_ && reusable(*shown_, r)) r.previous = std::make_shared<const ComputeResult>(*shown_);
  requested_ = params;
  requested_lit_ = r.lit;
  requested_env_ = r.environment;
  status_.computing = true;
  if (worker_) {
    worker_->submit(r);
  } else {
    adopt(compute_explorer(r));
  }
}

void ExplorerApp::adopt(ComputeResult result) {
  status_.computing = busy();
  if (!result.error.empty()) {
    status_.error = result.error;  // keep showing the last good result
    return;
  }
  if (result.params.backend == -1 && params.backend == 0) result.params.backend = 0;  // as above
  if (!result.opencl_fallback.empty()) note_opencl_unavailable(result.opencl_fallback);
  status_.error.clear();
  status_.preview = result.preview;
  status_.summary = result.summary;
  shown_ = std::move(result);
  uploaded_ = false;
  if (camera_auto_) frame_default();  // a new radius moves the glow's edge
}

void ExplorerApp::update_monte_carlo() {
  if (!params.monte_carlo || !shown_) {
    if (mc_on_) mc_.sample({}, 0);
    mc_on_ = false;
    mc_series_.clear();
    mc_sphere_ready_ = false;
    mc_message_.clear();
    return;
  }
  // Under the distant light the photons come from the light and are tallied by γ.
  const bool lit = params.sphere_source == ui::ExplorerParams::distant_light && shown_->has_sphere;
  if (!mc_on_ || mc_generation_ != shown_->generation || mc_lit_ != lit) {
    if (shown_->preview) return;  // sample the full result's parameters, not a drag's
    const ui::ExplorerParams& p = shown_->params;
    std::vector<McOptions> channels;
    const double radius = p.half_space ? INFINITY : p.radius_mm;
    const double d_max = shown_->reflectance.empty() ? 10.0 : shown_->reflectance.front().x.back();
    for (int c = 0; c < (p.rgb ? 3 : 1); ++c) {
      McOptions o;
      o.sigma_s_per_mm = p.sigma_s_per_mm[c];
      o.sigma_a_per_mm = p.sigma_a_per_mm[c];
      o.eta = p.eta;
      o.g = p.g;  // the walk scatters with σs = σs'/(1 − g)
      o.radius_mm = radius;
      if (lit) {  // rings of 4° every 5°, as in the figure `terminator`
        o.light = McLight::directional;
        for (int i = 0; i <= 36; ++i) o.ring_angles_deg.push_back(5.0 * i);
        o.ring_width_deg = 4;
      } else {
        for (int i = 0; i <= 40; ++i) o.ring_edges_mm.push_back(d_max * i / 40.0);
      }
      channels.push_back(o);
    }
    mc_lit_ = lit;
    mc_message_.clear();
    try {
      for (const McOptions& o : channels) validate(o);
    } catch (const std::exception& e) {
      mc_message_ = std::string("Monte Carlo: ") + e.what();
      channels.clear();
    }
    mc_.sample(channels, 20'000'000);
    mc_on_ = true;
    mc_generation_ = shown_->generation;
    mc_photons_ = 0;
    mc_series_.clear();
    mc_sphere_ready_ = false;
  }
  const auto snap = mc_.snapshot();
  if (!snap || snap->generation == 0 || snap->photons == mc_photons_) return;
  mc_photons_ = snap->photons;
  mc_series_.clear();
  const bool rgb = snap->channels.size() == 3;
  if (mc_lit_) {
    adopt_lit_monte_carlo(*snap);
    return;
  }
  // MC measures T0 α' R per unit incident power: divided by T0 α' it is the plotted R.
  std::vector<std::vector<double>> r_d(snap->channels.size());
  for (std::size_t c = 0; c < snap->channels.size(); ++c) {
    const McOptions& o = snap->channels[c];
    const McResult& m = snap->results[c];
    const double albedo = o.sigma_s_per_mm / (o.sigma_s_per_mm + o.sigma_a_per_mm);
    const double scale = 1 / (entry_transmittance(o.eta) * albedo);
    ui::PlotSeries series;
    series.label = std::string("Monte Carlo ") + (rgb ? (c == 0 ? "r" : c == 1 ? "g" : "b") : "");
    series.colour = shown_->reflectance[2 * c].colour;
    series.line = false;
    series.marker = ui::PlotMarker::circle;
    for (std::size_t i = 0; i < m.exitance.size(); ++i) {
      series.x.push_back(m.ring_centre_mm[i]);
      series.y.push_back(m.exitance[i].value > 0 ? m.exitance[i].value * scale : NAN);
      series.y_error.push_back(m.exitance[i].standard_error * scale);
      r_d[c].push_back(albedo * series.y.back());
    }
    mc_series_.push_back(std::move(series));
  }
  char text[160];
  std::snprintf(text, sizeof text, "Monte Carlo: %.3g photons per channel, %.3g photons/s",
                double(snap->photons), snap->photons_per_second);
  mc_message_ = text;
  if (!shown_->has_sphere) return;
  // The third sphere: its θ table from the rings (linear between ring centres).
  const McResult& m0 = snap->results[0];
  mc_table_ = SphereTable{};
  mc_table_.samples = 256;
  mc_table_.exact_rgb.assign(3 * mc_table_.samples, 0.0f);
  mc_table_.dipole_rgb.assign(3 * mc_table_.samples, 0.0f);
  const std::vector<double>& centres = m0.ring_centre_mm;
  for (std::size_t i = 0; i < mc_table_.samples; ++i) {
    const double t = double(i) / double(mc_table_.samples - 1);
    const double s = shown_->params.radius_mm * 0.5 * M_PI * t * t;
    const std::size_t j = std::min<std::size_t>(
        centres.size() - 1, std::size_t(std::upper_bound(centres.begin(), centres.end(), s) - centres.begin()));
    const std::size_t k = j == 0 ? 0 : j - 1;
    const double f = j == k ? 0.0 : std::clamp((s - centres[k]) / (centres[j] - centres[k]), 0.0, 1.0);
    for (int c = 0; c < 3; ++c) {
      const auto& v = r_d[rgb ? c : 0];
      const double a = std::isfinite(v[k]) ? v[k] : 0.0, b = std::isfinite(v[j]) ? v[j] : 0.0;
      mc_table_.exact_rgb[3 * i + c] = mc_table_.dipole_rgb[3 * i + c] = float(a + f * (b - a));
    }
  }
  mc_table_.peak_luminance = shown_->table.peak_luminance;  // the exact sphere's scale
  mc_sphere_ready_ = true;
  mc_uploaded_ = false;
}

// The distant light's photons: points on the terminator plot (already B/E0), and the third
// sphere lit by the same light from a table over the rings' angles.
void ExplorerApp::adopt_lit_monte_carlo(const McSnapshot& snap) {
  const bool rgb = snap.channels.size() == 3;
  const std::vector<double>& angles = snap.results[0].ring_angle_deg;
  mc_lit_table_ = LitTable{};
  mc_lit_table_.angle_deg = angles;
  mc_lit_table_.exact_rgb.assign(3 * angles.size(), 0.0f);
  for (std::size_t c = 0; c < snap.channels.size(); ++c) {
    const McResult& m = snap.results[c];
    ui::PlotSeries series;
    series.label = std::string("Monte Carlo ") + (rgb ? (c == 0 ? "r" : c == 1 ? "g" : "b") : "");
    series.colour = shown_->terminator.empty() ? 0xffffffff : shown_->terminator[3 * c].colour;
    series.line = false;
    series.marker = ui::PlotMarker::circle;
    for (std::size_t i = 0; i < m.exitance.size(); ++i) {
      const double v = m.exitance[i].value;
      series.x.push_back(m.ring_angle_deg[i]);
      series.y.push_back(v > 0 ? v : NAN);
      series.y_error.push_back(m.exitance[i].standard_error);
      for (int k = 0; k < 3; ++k)
        if (rgb ? k == int(c) : true) mc_lit_table_.exact_rgb[3 * i + k] = float(std::max(v, 0.0));
    }
    mc_series_.push_back(std::move(series));
  }
  mc_lit_table_.dipole_rgb = mc_lit_table_.exact_rgb;
  mc_lit_table_.peak_luminance = shown_->lit_table.peak_luminance;  // the exact sphere's scale
  char text[160];
  std::snprintf(text, sizeof text, "Monte Carlo (distant light): %.3g photons per channel, %.3g photons/s",
                double(snap.photons), snap.photons_per_second);
  mc_message_ = text;
  mc_sphere_ready_ = shown_->has_lit;
  mc_uploaded_ = false;
}

void ExplorerApp::build_ui() {
  resolve_backend();
  if (worker_)
    if (auto done = worker_->take()) adopt(std::move(*done));
  const bool chosen = params.backend == auto_backend_ &&
                      (params.backend == 0 || params.device == auto_device_);
  const bool fell_back = params.backend == 1 && shown_ && shown_->params.backend == 1 &&
                         !shown_->opencl_fallback.empty();
  status_.backend = params.backend == -1 ? "backend: CPU until OpenCL has been asked for a GPU"
                    : fell_back ? "backend: CPU (OpenCL unavailable: " + shown_->opencl_fallback + ")"
                    : chosen && !auto_note_.empty() ? "backend: " + auto_note_
                    : params.backend == 0 ? "backend: CPU"
                                          : "backend: OpenCL device " + std::to_string(params.device);
  update_monte_carlo();
  ImGuiIO& io = ImGui::GetIO();
  if (!io.WantTextInput) {
    // ImGui 1.86 indexes keys by the platform's codes (GLFW's here).
    if (ImGui::IsKeyPressed(GLFW_KEY_F1) || ImGui::IsKeyPressed(GLFW_KEY_H)) show_help = !show_help;
    if (ImGui::IsKeyPressed(GLFW_KEY_F2)) show_speed = !show_speed;
    if (ImGui::IsKeyPressed(GLFW_KEY_R))
      for (ui::PlotView* v : {&reflectance_view_, &ratio_view_, &terminator_view_, &terminator_ratio_view_})
        v->auto_fit = true;
    if (ImGui::IsKeyPressed(GLFW_KEY_KP_ADD) || ImGui::IsKeyPressed(GLFW_KEY_EQUAL))
      params.exposure = std::min(8.0f, params.exposure + 0.5f);
    if (ImGui::IsKeyPressed(GLFW_KEY_KP_SUBTRACT) || ImGui::IsKeyPressed(GLFW_KEY_MINUS))
      params.exposure = std::max(-8.0f, params.exposure - 0.5f);
    if (ImGui::IsKeyPressed(GLFW_KEY_C) && !io.KeyCtrl) show_commands = !show_commands;
    if (ImGui::IsKeyPressed(GLFW_KEY_B) && !io.KeyCtrl) take_snapshot("");
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Z)) io.KeyShift ? redo() : undo();
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Y)) redo();
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_S)) ImGui::OpenPopup("Save session");
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_O)) ImGui::OpenPopup("Open session");
  }
  session_popups();
  const float w = io.DisplaySize.x, h = io.DisplaySize.y;
  const float ui_scale = ImGui::GetFontSize() / 13.0f;  // 13 px: ImGui's default font
  const float left = std::clamp(w * 0.32f, 300.0f * ui_scale, 460.0f * ui_scale);
  const float sphere_side = std::min(left, h * 0.5f);

  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(left, h - sphere_side));
  ImGui::Begin("Controls", nullptr, kFixedWindow);
  ImGui::PushItemWidth(-150);
  // OpenCL is touched only once the user picks it: a CPU session never loads an ICD.
  if (params.backend == 1 && opencl_devices_ < 0)
    opencl_devices_ = static_cast<int>(opencl_devices().size());
  const ui::ControlsResult c = ui::draw_controls(params, status_, std::max(0, opencl_devices_),
                                                 user_materials_.materials,
                                                 user_materials_.error.empty() ? materials_note_ : user_materials_.error);
  if (!c.save_material.empty()) {
    std::string why;
    materials_note_ = save_user_material(user_materials_, c.save_material, params, &why)
                          ? "saved '" + c.save_material + "' to " + user_materials_.path
                          : why;
  }
  ImGui::PopItemWidth();
  show_speed ^= c.toggle_speed_panel;
  if (!c.named_figure.empty()) {
    figure_message_.clear();
    if (!status_.error.empty()) figure_message_ = "fix the parameters before exporting a figure";
    else figures_.launch(figure_arguments(params, c.named_figure, "sss-figures"));
  }
  ImGui::TextDisabled("F1: help");
  ImGui::End();

  ImGui::SetNextWindowPos(ImVec2(0, h - sphere_side));
  ImGui::SetNextWindowSize(ImVec2(left, sphere_side));
  sphere_panel();

  ImGui::SetNextWindowPos(ImVec2(left, 0));
  ImGui::SetNextWindowSize(ImVec2(w - left, h));
  plot_panel();

  if (show_speed) {
    ImGui::SetNextWindowPos(ImVec2(w - 10, h - 10), ImGuiCond_FirstUseEver, ImVec2(1, 1));
    ImGui::SetNextWindowSize(ImVec2(470 * ui_scale, 0), ImGuiCond_FirstUseEver);
    ImGui::Begin("Speed / accuracy", &show_speed);
    if (ui::draw_speed_panel(speed_.data(params))) speed_.start(params);
    ImGui::End();
  }
  if (show_commands) {
    ImGui::SetNextWindowPos(ImVec2(w * 0.5f, h * 0.5f), ImGuiCond_FirstUseEver, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSize(ImVec2(w * 0.7f, 0), ImGuiCond_FirstUseEver);
    ImGui::Begin("Commands behind the view", &show_commands);
    int k = 0;
    for (const ViewCommand& v : view_commands(params, shown_ ? &*shown_ : nullptr)) {
      ImGui::PushID(k++);
      if (ImGui::SmallButton("copy")) ImGui::SetClipboardText(v.command.c_str());
      ImGui::SameLine();
      ImGui::TextUnformatted(v.what.c_str());
      ImGui::PushTextWrapPos(0);
      ImGui::TextDisabled("%s", v.command.size() > 600 ? (v.command.substr(0, 600) + " ...").c_str() : v.command.c_str());
      ImGui::PopTextWrapPos();
      ImGui::PopID();
    }
    ImGui::End();
  }
  if (show_help) {
    ImGui::SetNextWindowPos(ImVec2(w * 0.5f, h * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    ImGui::Begin("Help", &show_help, ImGuiWindowFlags_AlwaysAutoResize);
    ImGui::Text("Ctrl+Z      undo a parameter change (a slider drag is one step)");
    ImGui::Text("Ctrl+Shift+Z, Ctrl+Y  redo");
    ImGui::Text("Ctrl+S      save the session (JSON: the whole view, camera included)");
    ImGui::Text("Ctrl+O      open a session");
    ImGui::Text("C           the commands behind the view, with copy buttons");
    ImGui::Text("B           snapshot the exact curves (A/B), dimmed beside the live ones");
    ImGui::Text("F1 / H      this help");
    ImGui::Text("R           reset the plots' zoom");
    ImGui::Text("+ / -       exposure up / down half a stop");
    ImGui::Text("Ctrl+click  type a slider's value");
    ImGui::Text("wheel       zoom the distance axis; double-click resets");
    ImGui::Text("sphere      drag: orbit, wheel: zoom, double-click: default framing;");
    ImGui::Text("            right-drag: move the distant light");
    ImGui::Text("F2          speed/accuracy of each configuration, here");
    ImGui::Text("F12         screenshot to sss-explorer-screenshot.png");
    ImGui::End();
  }

  // Recompute for a change that needs it (not the exposure, not the light: uniforms),
  // and at the end of a drag for the full-accuracy result. The pencil table is always
  // there; the distant light's only once asked for.
  const bool lit_missing =
      (params.sphere_source == ui::ExplorerParams::distant_light && !requested_lit_) ||
      (params.sphere_source == ui::ExplorerParams::environment_light && !requested_env_);
  record_history(c.dragging);
  const bool changed = !params.same_computation(requested_) || lit_missing;
  if (camera_auto_ && framed_source_ != params.sphere_source) frame_default();
  if (first_ || changed || (was_dragging_ && !c.dragging)) {
    request(c.dragging);
    first_ = false;
  }
  was_dragging_ = c.dragging;
  export_requested |= c.export_figure;
}

void ExplorerApp::sphere_panel() {
  // Titled with what the right half shows (the result on screen's); one window whatever
  // the title. Under the light a costly renderer model's half comes later: the dipole till then.
  std::string right = ui::right_half_name(shown_ ? shown_->params : params);
  if (lit_shown() && shown_->params.right_half && !shown_->lit_right_half)
    right = "dipole (" + right + " pending)";
  const bool shape = params.ellipsoid && params.sphere_source != ui::ExplorerParams::environment_light;
  const std::string title =
      (shape ? std::string("Ellipsoid: left curvature-aware (directional rule), right planar (home view)")
             : "Sphere: left exact, right " + right) + "###Sphere";
  ImGui::Begin(title.c_str(), nullptr,
               kFixedWindow | ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoScrollbar |
                   ImGuiWindowFlags_NoScrollWithMouse);
  const ui::SphereToolbarResult bar = ui::draw_sphere_toolbar(params, kGlowFraction);
  const bool lit = params.sphere_source == ui::ExplorerParams::distant_light;
  if (bar.fit_glow) frame_default();
  if (bar.whole_sphere) {
    camera_.reset();
    camera_auto_ = lit;  // the light's default framing is the whole sphere
  }
  const ImVec2 at = ImGui::GetCursorScreenPos(), room = ImGui::GetContentRegionAvail();
  sphere_rect_[0] = at.x;
  sphere_rect_[1] = at.y;
  sphere_rect_[2] = room.x;
  sphere_rect_[3] = room.y;
  // The split sphere fills the panel, or 0.72 of its side top left beside the Monte Carlo
  // sphere (0.42, bottom right).
  const float side = std::min(room.x, room.y);
  const float view = mc_sphere_ready_ ? 0.72f * side : 0.0f;
  view_rect_[0] = at.x;
  view_rect_[1] = at.y;
  view_rect_[2] = mc_sphere_ready_ ? view : room.x;
  view_rect_[3] = mc_sphere_ready_ ? view : room.y;
  if (shown_ && !shown_->has_sphere) ImGui::TextWrapped("Half-space: no sphere to show.");
  if (mc_sphere_ready_)
    ImGui::GetWindowDrawList()->AddText(ImVec2(at.x + 0.6f * side, at.y + 0.55f * side),
                                        IM_COL32(220, 220, 225, 255), "Monte Carlo");
  if (room.x > 8 && room.y > 8) {
    // The camera and the light change uniforms only: nothing here asks for a computation.
    ImGui::SetCursorScreenPos(at);
    ImGui::InvisibleButton("sphere view", ImVec2(view_rect_[2], view_rect_[3]),
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
    const ImGuiIO& io = ImGui::GetIO();
    const double vw = view_rect_[2], vh = view_rect_[3];
    const double mx = io.MousePos.x - view_rect_[0], my = io.MousePos.y - view_rect_[1];
    sphere_held_ = ImGui::IsItemActive();
    if (ImGui::IsItemHovered() && io.MouseWheel != 0)
      zoom_camera(std::pow(1.2, io.MouseWheel), mx, my, vw, vh);
    if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(0)) frame_default();
    if (sphere_held_ && ImGui::IsMouseDown(0) && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0))
      orbit_camera(io.MouseDelta.x, io.MouseDelta.y, vw, vh);
    if (params.sphere_source == ui::ExplorerParams::environment_light && sphere_held_ &&
        ImGui::IsMouseDown(1) && io.MouseDelta.x != 0) {  // turn the environment
      float turn = params.environment_rotation_deg + 180.0f * io.MouseDelta.x / float(vw);
      while (turn > 180.0f) turn -= 360.0f;
      while (turn < -180.0f) turn += 360.0f;
      params.environment_rotation_deg = turn;
    }
    if (lit && sphere_held_ && ImGui::IsMouseDown(1)) {  // the point under the cursor faces the light
      const gl::Vec3 towards = camera_.to_world(
          gl::SphereCamera::normal_through(camera_.image_point(mx, my, vw, vh)));
      double polar = 0, azimuth = 0;
      gl::light_angles(towards, &polar, &azimuth);
      params.light_polar_deg = static_cast<float>(polar);
      params.light_azimuth_deg = static_cast<float>(azimuth);
    }
    if (shown_ && shown_->has_sphere) {  // the scale of a zoomed view
      char field[64];
      std::snprintf(field, sizeof field, "view %.3g mm across",
                    vw * camera_.radii_per_pixel(vw, vh) * shown_->params.radius_mm);
      ImGui::GetWindowDrawList()->AddText(
          ImVec2(at.x + 4, at.y + float(vh) - ImGui::GetTextLineHeight() - 2),
          IM_COL32(170, 170, 180, 255), field);
    }
    if (lit && shown_ && shown_->has_sphere) {
      // The sub-light point: filled where it faces the camera, a ring behind the sphere.
      const gl::Vec3 l = camera_.to_camera(light_direction());
      const double k = camera_.radii_per_pixel(vw, vh);
      const ImVec2 mark(float(view_rect_[0] + 0.5 * vw + (l.x - camera_.centre[0]) / k),
                        float(view_rect_[1] + 0.5 * vh - (l.y - camera_.centre[1]) / k));
      ImDrawList* draw = ImGui::GetWindowDrawList();
      const float r = 5 * ImGui::GetFontSize() / 13.0f;
      draw->PushClipRect(at, ImVec2(at.x + float(vw), at.y + float(vh)), true);
      if (l.z >= 0) draw->AddCircleFilled(mark, r, IM_COL32(255, 220, 90, 230));
      draw->AddCircle(mark, r + 1, IM_COL32(255, 220, 90, 255), 16, 1.5f);
      draw->PopClipRect();
    }
  }
  ImGui::End();
}

void ExplorerApp::plot_panel() {
  ImGui::Begin("Reflectance", nullptr, kFixedWindow);
  plot_rect_[0] = ImGui::GetWindowPos().x;
  plot_rect_[1] = ImGui::GetWindowPos().y;
  plot_rect_[2] = ImGui::GetWindowSize().x;
  plot_rect_[3] = ImGui::GetWindowSize().y;
  const bool lit = params.sphere_source == ui::ExplorerParams::distant_light;
  const bool env = params.sphere_source == ui::ExplorerParams::environment_light;
  const float spacing = ImGui::GetStyle().ItemSpacing.x;
  // With the distant light the terminator plots stand beside the profiles, with an
  // environment the band factors.
  const float all_w = ImGui::GetContentRegionAvail().x;
  const float plot_w = lit || env ? (all_w - spacing) / 2 : all_w;
  // The plots leave room for the lines below them, the status wrapped at the window's width
  // (three lines or more with the distant light and renderer models).
  const std::string figure = figure_message_.empty() ? figures_.status() : figure_message_;
  auto text_height = [&](const std::string& text) {
    if (text.empty()) return 0.0f;
    return ImGui::CalcTextSize(text.c_str(), nullptr, false, all_w).y +
           ImGui::GetStyle().ItemSpacing.y;
  };
  const float footer_h =
      text_height(status_.error.empty() ? "" : status_.error + " (showing the last good result)") +
      text_height(status_line()) + text_height(figure) + text_height(mc_message_) +
      text_height(shown_ ? shown_->needs : std::string()) + ImGui::GetFrameHeightWithSpacing();
  const float plot_h = std::max(4 * ImGui::GetTextLineHeightWithSpacing(),
                                ImGui::GetContentRegionAvail().y - footer_h);
  static const std::vector<ui::PlotSeries> none;
  std::vector<ui::PlotSeries> curves;
  if (shown_) {
    curves = shown_->reflectance;
    curves.insert(curves.end(), shown_->renderer_reflectance.begin(),
                  shown_->renderer_reflectance.end());
    if (!mc_lit_) curves.insert(curves.end(), mc_series_.begin(), mc_series_.end());
    for (const Snapshot& snap : snapshots_)
      for (ui::PlotSeries e : snap.exact) {  // dimmed, dotted, beside the live curves
        e.colour = (e.colour & 0x00ffffffu) | 0x70000000u;
        e.dotted = true;
        curves.push_back(std::move(e));
      }
  }
  std::vector<ui::PlotSeries> ratios = shown_ ? shown_->ratio : std::vector<ui::PlotSeries>{};
  for (ui::PlotSeries& r : snapshot_ratios()) ratios.push_back(std::move(r));
  if (reflectance_view_.log_x != params.log_distance)  // a zoom may not survive the change
    reflectance_view_.auto_fit = ratio_view_.auto_fit = true;
  reflectance_view_.log_x = ratio_view_.log_x = params.log_distance;
  ImGui::BeginGroup();
  ui::draw_plot("reflectance", shown_ ? curves : none, reflectance_view_, plot_w,
                plot_h * 0.62f, "geodesic distance s (mm)", "R (mm^-2, per unit power)");
  ui::draw_plot("ratio", shown_ ? ratios : none, ratio_view_, plot_w, plot_h * 0.38f,
                "geodesic distance s (mm)", snapshots_.empty() ? "exact / dipole" : "exact / dipole, live / snapshot");
  ImGui::EndGroup();
  if (lit) {
    ImGui::SameLine();
    ImGui::BeginGroup();
    const bool ready = lit_shown();
    const float toggle_h = ImGui::GetFrameHeightWithSpacing();
    ImGui::Checkbox("log B", &params.log_terminator);
    ImGui::SameLine();
    ImGui::TextDisabled(ready && shown_->renderer_pending
                            ? "distant light: exact solid, dipole dashed, local dotted; renderer models pending"
                        : ready ? "distant light: exact solid, dipole dashed, local dotted"
                        : shown_ && !shown_->has_sphere ? "half-space: no terminator to show"
                                                        : "distant light: computing...");
    if (terminator_view_.log_y != params.log_terminator) terminator_view_.auto_fit = true;
    terminator_view_.log_y = params.log_terminator;
    std::vector<ui::PlotSeries> terminator_curves;
    if (ready) {
      terminator_curves = shown_->terminator;
      for (const Snapshot& snap : snapshots_)
        for (ui::PlotSeries e : snap.terminator) {
          e.colour = (e.colour & 0x00ffffffu) | 0x70000000u;
          e.dotted = true;
          terminator_curves.push_back(std::move(e));
        }
      terminator_curves.insert(terminator_curves.end(), shown_->renderer_terminator.begin(),
                               shown_->renderer_terminator.end());
      if (mc_lit_) terminator_curves.insert(terminator_curves.end(), mc_series_.begin(), mc_series_.end());
    }
    ui::draw_plot("terminator", terminator_curves, terminator_view_, plot_w,
                  plot_h * 0.62f - toggle_h, "angle to the light gamma (deg)",
                  "B / E0 (exitance per irradiance)");
    ui::draw_plot("terminator ratio", ready ? shown_->terminator_ratio : none,
                  terminator_ratio_view_, plot_w, plot_h * 0.38f,
                  "angle to the light gamma (deg)", "exact / dipole");
    ImGui::EndGroup();
  }
  if (env) {
    ImGui::SameLine();
    ImGui::BeginGroup();
    const bool ready = environment_shown();
    ImGui::TextDisabled(ready ? "band factors beta_l(R0)/beta_l(flat): exact o, dipole [] (dashed)"
                        : shown_ && !shown_->has_sphere ? "half-space: every band factor is 1"
                                                        : "environment: computing...");
    ui::draw_plot("bands", ready ? shown_->bands : none, bands_view_, plot_w,
                  plot_h - ImGui::GetFrameHeightWithSpacing(), "SH order l",
                  "beta_l(R0) / beta_l(flat)");
    ImGui::EndGroup();
  }
  if (!status_.error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 110, 90, 255));
    ImGui::TextWrapped("%s (showing the last good result)", status_.error.c_str());
    ImGui::PopStyleColor();
  }
  if (ImGui::SmallButton("Snapshot (B)")) take_snapshot("");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Keep these exact curves, dimmed, beside the live ones (A/B)");
  if (!snapshots_.empty()) {
    ImGui::SameLine();
    if (ImGui::Checkbox("sphere: live | last snapshot", &sphere_against_snapshot)) uploaded_ = false;
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("The split sphere's right half shows the last snapshot's exact solution\n"
                        "(pencil beam) instead of the dipole");
  }
  for (std::size_t i = 0; i < snapshots_.size(); ++i) {
    ImGui::SameLine();
    ImGui::PushID(int(i));
    if (ImGui::SmallButton(("x " + snapshots_[i].name).c_str())) remove_snapshot(i), uploaded_ = false;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Remove this snapshot");
    ImGui::PopID();
  }
  ImGui::TextWrapped("%s", status_line().c_str());
  if (shown_ && !shown_->needs.empty()) ImGui::TextDisabled("%s", shown_->needs.c_str());
  if (!figure.empty()) ImGui::TextDisabled("%s", figure.c_str());
  if (!mc_message_.empty()) ImGui::TextDisabled("%s", mc_message_.c_str());
  ImGui::End();
}

std::vector<std::string> ExplorerApp::export_figure(const std::vector<unsigned char>& rgba,
                                                    int width, int height,
                                                    const std::string& prefix) {
  if (!shown_) throw std::runtime_error("nothing computed yet to export");
  if (!status_.error.empty())
    throw std::runtime_error("the parameters are invalid (" + status_.error +
                             "); fix them before exporting");
  if (shown_->preview || busy() || !shown_->params.same_computation(params))
    throw std::runtime_error("the full-accuracy result for these parameters is not ready yet");
  const ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
  const int x0 = std::clamp(int(plot_rect_[0] * scale.x), 0, width);
  const int y0 = std::clamp(int(plot_rect_[1] * scale.y), 0, height);
  const int x1 = std::clamp(int((plot_rect_[0] + plot_rect_[2]) * scale.x), x0, width);
  const int y1 = std::clamp(int((plot_rect_[1] + plot_rect_[3]) * scale.y), y0, height);
  std::vector<unsigned char> crop(static_cast<std::size_t>(x1 - x0) * (y1 - y0) * 4);
  for (int y = y0; y < y1; ++y)
    std::copy(&rgba[(static_cast<std::size_t>(y) * width + x0) * 4],
              &rgba[(static_cast<std::size_t>(y) * width + x1) * 4],
              &crop[static_cast<std::size_t>(y - y0) * (x1 - x0) * 4]);
  ui::ExplorerParams computed = shown_->params;
  if (computed.backend == -1) computed.backend = 0;  // computed before the choice: on the CPU
  return write_figure(computed, *shown_, crop, x1 - x0, y1 - y0, prefix, width, height);
}

void ExplorerApp::render(int fb_width, int fb_height) {
  const gl::Api& gl = *api_;
  gl.Disable(GL_SCISSOR_TEST);
  gl.Viewport(0, 0, fb_width, fb_height);
  gl.ClearColor(0.08f, 0.08f, 0.09f, 1.0f);
  gl.Clear(GL_COLOR_BUFFER_BIT);
  const ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
  if (shown_ && shown_->has_sphere && sphere_rect_[2] > 8 && sphere_rect_[3] > 8) {
    if (!uploaded_) {
      const bool against = sphere_against_snapshot && !snapshots_.empty() && snapshots_.back().table.samples > 1;
      sphere_.upload(against ? live_against_snapshot(shown_->table, snapshots_.back().table) : shown_->table);
      if (shown_->has_lit) sphere_.upload(shown_->lit_table);
      if (shown_->has_environment) sphere_.upload(shown_->environment);
      if (shown_->has_shape) {
        if (shown_->shape_pencil.distances > 0) sphere_.upload(shown_->shape_pencil);
        if (shown_->shape_lit.angles > 0) sphere_.upload(shown_->shape_lit);
      }
      uploaded_ = true;
    }
    gl.Disable(GL_BLEND);
    // Framebuffer pixels, origin bottom left, of an ImGui rectangle.
    auto viewport = [&](const float* r, int* out) {
      out[0] = static_cast<int>(r[0] * scale.x);
      out[1] = static_cast<int>(fb_height - (r[1] + r[3]) * scale.y);
      out[2] = static_cast<int>(r[2] * scale.x);
      out[3] = static_cast<int>(r[3] * scale.y);
    };
    int v[4], panel[4];
    viewport(view_rect_, v);
    viewport(sphere_rect_, panel);
    sphere_.set_tone_map(environment_shown() ? static_cast<gl::ToneMap>(params.tone_map)
                                             : gl::ToneMap::drago);
    if (shown_->has_shape && params.ellipsoid && !environment_shown()) {
      const double axes[3] = {shown_->params.axes_mm[0], shown_->params.axes_mm[1], shown_->params.axes_mm[2]};
      if (lit_shown() && shown_->shape_lit.angles > 0)
        sphere_.draw_ellipsoid_lit(v[0], v[1], v[2], v[3], params.exposure, axes, light_direction());
      else if (!lit_shown() && shown_->shape_pencil.distances > 0)
        sphere_.draw_ellipsoid(v[0], v[1], v[2], v[3], params.exposure, axes);
    } else if (environment_shown()) {
      gl::Specular layer;
      layer.on = params.specular;
      layer.roughness = params.roughness;
      layer.eta = shown_->params.eta;
      sphere_.draw_environment(v[0], v[1], v[2], v[3], params.exposure, camera_,
                               params.environment_rotation_deg, layer);
    } else if (lit_shown()) {
      sphere_.draw_lit(v[0], v[1], v[2], v[3], params.exposure, camera_, light_direction());
    } else {
      sphere_.draw(v[0], v[1], v[2], v[3], params.exposure, camera_);
    }
    sphere_.set_tone_map(gl::ToneMap::drago);
    if (mc_sphere_ready_) {  // 0.42 of the side bottom right: no overlap with the 0.72
      const int side = std::min(panel[2], panel[3]), small = int(0.42 * side);
      if (!mc_uploaded_) {
        if (mc_lit_)
          mc_sphere_.upload(mc_lit_table_);
        else
          mc_sphere_.upload(mc_table_);
        mc_uploaded_ = true;
      }
      if (mc_lit_) {  // the whole sphere is tabled: the same camera and light as the main view
        mc_sphere_.draw_lit(panel[0] + side - small, panel[1] + panel[3] - side, small, small,
                            params.exposure, camera_, light_direction());
      } else {
      // Its table covers the hemisphere seen along the beam: the zoom, not the orbit.
      gl::SphereCamera along_beam;
      along_beam.zoom = camera_.zoom;
      along_beam.centre = camera_.centre;
      mc_sphere_.draw(panel[0] + side - small, panel[1] + panel[3] - side, small, small,
                      params.exposure, along_beam);
      }
    }
  }
  imgui_.render(ImGui::GetDrawData(), fb_width, fb_height);
}

void ExplorerApp::record_history(bool dragging) {
  if (dragging) return;  // a drag is one step: recorded once it ends
  if (!history_.empty() && history_[history_at_] == params) return;
  history_.resize(history_.empty() ? 0 : history_at_ + 1);  // a new change drops the redo tail
  history_.push_back(params);
  history_at_ = history_.size() - 1;
  constexpr std::size_t kMaxHistory = 500;
  if (history_.size() > kMaxHistory) {
    history_.erase(history_.begin());
    --history_at_;
  }
}

bool ExplorerApp::undo() {
  if (history_.empty() || history_at_ == 0) return false;
  params = history_[--history_at_];
  return true;
}

bool ExplorerApp::redo() {
  if (history_at_ + 1 >= history_.size()) return false;
  params = history_[++history_at_];
  return true;
}

std::string ExplorerApp::session_text() const {
  std::string extra;
  if (!snapshots_.empty()) {
    extra = "  \"snapshots\": [";
    for (std::size_t i = 0; i < snapshots_.size(); ++i) {
      std::string view = session_json(snapshots_[i].params, nullptr);
      while (!view.empty() && view.back() == '\n') view.pop_back();
      extra += std::string(i ? "," : "") + "\n    {\"name\": " + json_string(snapshots_[i].name) + ", \"view\": " + view + "}";
    }
    extra += "\n  ]";
  }
  return session_json(params, &camera_, extra);
}

void ExplorerApp::apply_session(const Session& session) {
  params = session.params;
  // The snapshots' curves again, from the views they were taken of (the pencil beam's).
  snapshots_.clear();
  for (const auto& [name, view] : session.snapshots) {
    ComputeRequest r;
    r.params = view;
    const ComputeResult result = compute_explorer(r);
    if (!result.error.empty()) continue;
    Snapshot snap;
    snap.name = name;
    snap.params = view;
    for (const ui::PlotSeries& s : result.reflectance)
      if (s.label.rfind("exact", 0) == 0) {
        ui::PlotSeries e = s;
        e.label = name + ": " + s.label;
        snap.exact.push_back(std::move(e));
      }
    snap.table = result.table;
    snapshots_.push_back(std::move(snap));
  }
  if (session.has_camera) {
    camera_ = session.camera;
    camera_auto_ = false;
  }
}

bool ExplorerApp::save_session(const std::string& path, std::string* error) const {
  std::ofstream out(path, std::ios::binary);
  out << session_text();
  out.close();
  if (!out && error) *error = "cannot write " + path;
  return static_cast<bool>(out);
}

bool ExplorerApp::load_session(const std::string& path) {
  try {
    apply_session(read_session(path));
    status_.error.clear();
    return true;
  } catch (const SessionError& e) {
    status_.error = e.what();  // the view stays as it was
    return false;
  }
}

void ExplorerApp::session_popups() {
  for (const char* title : {"Save session", "Open session"}) {
    if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) continue;
    const bool save = title[0] == 'S';
    ImGui::TextUnformatted(save ? "Save the view (everything but the plots' zoom) as JSON:"
                                : "Open a session (a file saved here, or export's JSON):");
    ImGui::SetNextItemWidth(420);
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    const bool enter = ImGui::InputText("##path", session_path_, sizeof session_path_,
                                        ImGuiInputTextFlags_EnterReturnsTrue);
    if (ImGui::Button(save ? "Save" : "Open") || enter) {
      std::string why;
      if (save ? save_session(session_path_, &why) : load_session(session_path_)) {
        figure_message_ = std::string(save ? "saved the session to " : "opened the session ") + session_path_;
      } else if (save) {
        status_.error = why;
      }
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
}

bool ExplorerApp::take_snapshot(const std::string& name) {
  if (!shown_ || shown_->preview) return false;
  Snapshot snap;
  snap.name = name.empty() ? std::string(1, char('A' + snapshots_.size() % 26)) : name;
  snap.params = shown_->params;
  for (const ui::PlotSeries& s : shown_->reflectance)
    if (s.label.rfind("exact", 0) == 0) {
      ui::PlotSeries e = s;
      e.label = snap.name + ": " + s.label;
      snap.exact.push_back(std::move(e));
    }
  for (const ui::PlotSeries& s : shown_->terminator)
    if (s.label.rfind("exact", 0) == 0) {
      ui::PlotSeries e = s;
      e.label = snap.name + ": " + s.label;
      snap.terminator.push_back(std::move(e));
    }
  snap.table = shown_->table;
  snapshots_.push_back(std::move(snap));
  uploaded_ = false;
  return true;
}

// The live pencil table with the snapshot's exact values on its right half, resampled onto
// the live samples (θ = θ_max t², linear in t) and normalised to the brighter of the two.
SphereTable live_against_snapshot(const SphereTable& live, const SphereTable& snap) {
  SphereTable t = live;
  const std::size_t n = live.samples, m = snap.samples;
  if (n < 2 || m < 2) return t;
  for (std::size_t i = 0; i < n; ++i) {
    const double theta = live.theta_max_rad * std::pow(double(i) / double(n - 1), 2);
    const double u = std::sqrt(std::min(1.0, theta / snap.theta_max_rad)) * double(m - 1);
    const std::size_t k = std::min(m - 2, std::size_t(u));
    const double f = u - double(k);
    for (int c = 0; c < 3; ++c)
      t.dipole_rgb[3 * i + c] = float((1 - f) * snap.exact_rgb[3 * k + c] + f * snap.exact_rgb[3 * (k + 1) + c]);
  }
  t.peak_luminance = std::max(live.peak_luminance, snap.peak_luminance);
  return t;
}

std::vector<ui::PlotSeries> ExplorerApp::snapshot_ratios() const {
  std::vector<ui::PlotSeries> out;
  if (!shown_) return out;
  std::vector<const ui::PlotSeries*> live;
  for (const ui::PlotSeries& s : shown_->reflectance)
    if (s.label.rfind("exact", 0) == 0) live.push_back(&s);
  for (const Snapshot& snap : snapshots_)
    for (std::size_t c = 0; c < std::min(live.size(), snap.exact.size()); ++c) {
      const ui::PlotSeries& a = *live[c];
      const ui::PlotSeries& b = snap.exact[c];
      ui::PlotSeries r{"live/" + snap.name + " " + a.label.substr(a.label.rfind(' ') + 1),
                       (a.colour & 0x00ffffffu) | 0x90000000u, false, {}, {}};
      r.dotted = true;
      for (std::size_t i = 0; i < a.x.size(); ++i) {
        // b at a.x[i], linear in s and in log R between b's samples; NaN outside them.
        const auto hi = std::lower_bound(b.x.begin(), b.x.end(), a.x[i]);
        double v = NAN;
        if (hi != b.x.end()) {
          const std::size_t k = std::size_t(hi - b.x.begin());
          if (b.x[k] == a.x[i]) v = b.y[k];
          else if (k > 0 && b.y[k] > 0 && b.y[k - 1] > 0) {
            const double f = (a.x[i] - b.x[k - 1]) / (b.x[k] - b.x[k - 1]);
            v = std::exp((1 - f) * std::log(b.y[k - 1]) + f * std::log(b.y[k]));
          }
        }
        r.x.push_back(a.x[i]);
        r.y.push_back(v > 0 ? a.y[i] / v : NAN);
      }
      out.push_back(std::move(r));
    }
  return out;
}

}  // namespace sss
