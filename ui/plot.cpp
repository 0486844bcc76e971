#include "plot.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sss::ui {
namespace {

double to_axis(double v, bool log) { return log ? std::log10(v) : v; }
double from_axis(double a, bool log) { return log ? std::pow(10.0, a) : a; }

// Tick positions in axis units: decades on log axes, 1-2-5 steps on linear ones.
std::vector<double> ticks(double lo, double hi, bool log) {
  std::vector<double> out;
  if (!(hi > lo)) return out;
  if (log) {
    const double step = std::max(1.0, std::ceil((hi - lo) / 8));
    for (double d = std::ceil(lo / step) * step; d <= hi + 1e-9; d += step) out.push_back(d);
    return out;
  }
  const double raw = (hi - lo) / 6, mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / mag < 2 ? 2 * mag : raw / mag < 5 ? 5 * mag : 10 * mag;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
    out.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return out;
}

std::string tick_label(double axis_value, bool log) {
  char buffer[32];
  if (log) {
    std::snprintf(buffer, sizeof buffer, "1e%d", static_cast<int>(std::lround(axis_value)));
  } else {
    std::snprintf(buffer, sizeof buffer, "%g", axis_value);
  }
  return buffer;
}

// Linear interpolation of a series at x (NaN outside its range).
double value_at(const PlotSeries& s, double x) {
  if (s.x.empty() || x < s.x.front() || x > s.x.back()) return NAN;
  const auto it = std::lower_bound(s.x.begin(), s.x.end(), x);
  const std::size_t i = static_cast<std::size_t>(it - s.x.begin());
  if (i == 0) return s.y[0];
  const double f = (x - s.x[i - 1]) / (s.x[i] - s.x[i - 1]);
  return s.y[i - 1] + f * (s.y[i] - s.y[i - 1]);
}

}  // namespace

void fit_view(const std::vector<PlotSeries>& series, PlotView& view) {
  double x0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY, y0 = INFINITY;
  for (const PlotSeries& s : series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (view.log_x && !(s.x[i] > 0)) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      if (view.log_y && !(s.y[i] > 0)) continue;
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  if (!(x1 > x0)) x0 = 0, x1 = 1;
  if (!(y1 > -INFINITY)) y0 = 1e-6, y1 = 1;
  view.x_min = x0;
  view.x_max = x1;
  if (view.log_y) {
    view.y_max = std::pow(10.0, std::ceil(std::log10(y1)));
    view.y_min = std::max(y0, view.y_max * std::pow(10.0, -view.y_decades));
    view.y_min = std::pow(10.0, std::floor(std::log10(view.y_min)));
  } else {
    view.y_min = std::min(0.0, y0);
    view.y_max = y1 > view.y_min ? y1 * 1.05 : view.y_min + 1;
  }
}

void draw_plot(const char* id, const std::vector<PlotSeries>& series, PlotView& view,
               float width, float height, const char* x_label, const char* y_label) {
  if (view.auto_fit) fit_view(series, view);
  ImGui::PushID(id);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float scale = ImGui::GetFontSize() / 13.0f;  // margins follow the font (HiDPI)
  const float left = 62 * scale, bottom = 36 * scale, top = 22 * scale, right = 10 * scale;
  const ImVec2 p0(origin.x + left, origin.y + top);
  const ImVec2 p1(origin.x + width - right, origin.y + height - bottom);
  ImGui::InvisibleButton("canvas", ImVec2(width, height));
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(p0, p1, IM_COL32(24, 24, 28, 255));
  draw->AddRect(p0, p1, IM_COL32(120, 120, 130, 255));

  const double ax0 = to_axis(view.x_min, view.log_x), ax1 = to_axis(view.x_max, view.log_x);
  const double ay0 = to_axis(view.y_min, view.log_y), ay1 = to_axis(view.y_max, view.log_y);
  auto sx = [&](double x) { return p0.x + float((to_axis(x, view.log_x) - ax0) / (ax1 - ax0)) * (p1.x - p0.x); };
  auto sy = [&](double y) { return p1.y - float((to_axis(y, view.log_y) - ay0) / (ay1 - ay0)) * (p1.y - p0.y); };

  const ImU32 grid = IM_COL32(70, 70, 80, 255), text = IM_COL32(210, 210, 215, 255);
  for (double t : ticks(ax0, ax1, view.log_x)) {
    const float x = sx(from_axis(t, view.log_x));
    draw->AddLine(ImVec2(x, p0.y), ImVec2(x, p1.y), grid);
    const std::string label = tick_label(t, view.log_x);
    draw->AddText(ImVec2(x - ImGui::CalcTextSize(label.c_str()).x / 2, p1.y + 3), text, label.c_str());
  }
  for (double t : ticks(ay0, ay1, view.log_y)) {
    const float y = sy(from_axis(t, view.log_y));
    draw->AddLine(ImVec2(p0.x, y), ImVec2(p1.x, y), grid);
    const std::string label = tick_label(t, view.log_y);
    draw->AddText(ImVec2(p0.x - 6 - ImGui::CalcTextSize(label.c_str()).x, y - 7), text, label.c_str());
  }
  draw->AddText(ImVec2((p0.x + p1.x) / 2 - ImGui::CalcTextSize(x_label).x / 2,
                       p1.y + 4 + ImGui::GetTextLineHeight()), text, x_label);
  draw->AddText(ImVec2(origin.x + 2, origin.y), text, y_label);

  draw->PushClipRect(p0, p1, true);
  for (const PlotSeries& s : series) {
    ImVec2 previous;
    bool have = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const bool drawable = (!view.log_y || s.y[i] > 0) && (!view.log_x || s.x[i] > 0) &&
                            std::isfinite(s.y[i]);
      if (!drawable) {
        have = false;
        continue;
      }
      const ImVec2 p(sx(s.x[i]), sy(s.y[i]));
      if (have && (!s.dashed || (i / 3) % 2 == 0)) draw->AddLine(previous, p, s.colour, 1.8f);
      previous = p;
      have = true;
    }
  }
  draw->PopClipRect();

  // Legend, top right.
  float ly = p0.y + 6;
  for (const PlotSeries& s : series) {
    const float lx = p1.x - 170 * scale;
    if (s.dashed) {
      for (int d = 0; d < 3; ++d)
        draw->AddLine(ImVec2(lx + 8.0f * d, ly + 7), ImVec2(lx + 8.0f * d + 5, ly + 7), s.colour, 2.0f);
    } else {
      draw->AddLine(ImVec2(lx, ly + 7), ImVec2(lx + 22, ly + 7), s.colour, 2.0f);
    }
    draw->AddText(ImVec2(lx + 28, ly), text, s.label.c_str());
    ly += ImGui::GetTextLineHeight() + 3;
  }

  if (hovered) {
    ImGuiIO& io = ImGui::GetIO();
    const double mouse_axis = ax0 + (io.MousePos.x - p0.x) / (p1.x - p0.x) * (ax1 - ax0);
    const double x = from_axis(mouse_axis, view.log_x);
    if (io.MouseWheel != 0) {  // zoom the distance axis around the cursor
      view.auto_fit = false;
      const double f = std::pow(0.85, io.MouseWheel);
      const double n0 = mouse_axis + (ax0 - mouse_axis) * f, n1 = mouse_axis + (ax1 - mouse_axis) * f;
      view.x_min = from_axis(n0, view.log_x);
      view.x_max = from_axis(n1, view.log_x);
    }
    if (ImGui::IsMouseDoubleClicked(0)) view.auto_fit = true;
    draw->AddLine(ImVec2(io.MousePos.x, p0.y), ImVec2(io.MousePos.x, p1.y), IM_COL32(200, 200, 90, 160));
    ImGui::BeginTooltip();
    ImGui::Text("s = %.4g mm", x);
    for (const PlotSeries& s : series) {
      const double v = value_at(s, x);
      if (std::isfinite(v)) ImGui::Text("%-22s %.5g", s.label.c_str(), v);
    }
    ImGui::TextDisabled("wheel: zoom, double-click: reset");
    ImGui::EndTooltip();
  }
  ImGui::PopID();
}

}  // namespace sss::ui
