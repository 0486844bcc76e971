#include "app/session.h"

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "materials.h"
#include "parameter_error.h"
#include "text_quoting.h"

namespace sss {
namespace {

namespace pt = boost::property_tree;

std::string num(double v) { return std::isinf(v) ? "\"inf\"" : format_number(v); }
std::string flag(bool b) { return b ? "true" : "false"; }
template <std::size_t N>
std::string list(const std::array<double, N>& v, std::size_t n = N) {
  std::string s = "[";
  for (std::size_t i = 0; i < n; ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

const char* const kSources[] = {"pencil", "distant", "environment"};
const char* const kTones[] = {"drago", "aces", "linear"};

struct Reader {
  const pt::ptree& tree;
  std::string where;
  [[noreturn]] void bad(const std::string& field, const std::string& why) const {
    throw SessionError(where + ": field '" + field + "': " + why);
  }
  std::string text(const std::string& field, const std::string& fallback) const {
    const auto v = tree.get_child_optional(field);
    if (!v) return fallback;
    if (!v->empty()) bad(field, "expected a value, not a list or an object");
    return v->data();
  }
  double number(const std::string& field, double fallback, double lo, double hi) const {
    const auto v = tree.get_child_optional(field);
    if (!v) return fallback;
    return to_number(field, v->data(), lo, hi);
  }
  double to_number(const std::string& field, const std::string& t, double lo, double hi) const {
    if (t == "inf") return INFINITY;
    char* end = nullptr;
    const double x = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || std::isnan(x)) bad(field, "'" + t + "' is not a number");
    if (x < lo || x > hi)
      bad(field, format_number(x) + " is outside the valid range [" + format_number(lo) + ", " +
                     format_number(hi) + "]");
    return x;
  }
  bool boolean(const std::string& field, bool fallback) const {
    const std::string t = text(field, fallback ? "true" : "false");
    if (t != "true" && t != "false") bad(field, "'" + t + "' is not true or false");
    return t == "true";
  }
  std::vector<double> numbers(const std::string& field, double lo, double hi) const {
    std::vector<double> out;
    const auto v = tree.get_child_optional(field);
    if (!v) return out;
    for (const auto& [key, child] : *v) {
      if (!key.empty()) bad(field, "expected a list");
      out.push_back(to_number(field, child.data(), lo, hi));
    }
    return out;
  }
  template <std::size_t N>
  int choice(const std::string& field, const char* const (&names)[N], int fallback) const {
    const std::string t = text(field, names[fallback]);
    for (std::size_t i = 0; i < N; ++i)
      if (t == names[i]) return int(i);
    std::string all;
    for (const char* n : names) all += (all.empty() ? "" : ", ") + std::string(n);
    bad(field, "'" + t + "' is not one of " + all);
  }
};

// The exact side's model from its label ("beam/robin/grosjean/ff+ss").
SphereModel model_from_label(const Reader& r, const std::string& label) {
  SphereModel m;
  std::string rest = label;
  if (rest.size() >= 3 && rest.compare(rest.size() - 3, 3, "+ss") == 0) {
    m.single_scattering = true;
    rest.resize(rest.size() - 3);
  }
  std::vector<std::string> parts;
  std::stringstream in(rest);
  for (std::string p; std::getline(in, p, '/');) parts.push_back(p);
  if (parts.size() < 2) r.bad("model", "'" + label + "' is not source/boundary[/grosjean][/ff][+ss]");
  const auto source = source_from_name(parts[0]);
  const auto boundary = boundary_from_name(parts[1]);
  if (!source || !boundary) r.bad("model", "'" + label + "': unknown source or boundary");
  m.source = *source;
  m.boundary = *boundary;
  for (std::size_t i = 2; i < parts.size(); ++i) {
    if (parts[i] == "grosjean") m.diffusion = DiffusionCoefficient::grosjean;
    else if (parts[i] == "ff") m.exitance = Exitance::flux_fluence;
    else r.bad("model", "'" + label + "': unknown option '" + parts[i] + "'");
  }
  return m;
}

std::optional<RendererColumn> column_from_name(const Reader& r, const std::string& field,
                                               const std::string& name) {
  for (RendererColumn c : ui::all_renderer_columns())
    if (name == renderer_column_name(c)) return c;
  r.bad(field, "'" + name + "' is not a renderer column");
}

}  // namespace

std::string session_json(const ui::ExplorerParams& p, const gl::SphereCamera* camera,
                         const std::string& extra) {
  std::ostringstream j;
  std::string overlays;
  for (RendererColumn c : p.renderer_overlays)
    overlays += (overlays.empty() ? "" : ", ") + std::string("\"") + renderer_column_name(c) + "\"";
  j << "{\n  \"session\": 1"
    << ",\n  \"material\": " << json_string(p.material >= 0 ? jensen_materials()[p.material].name : "custom")
    << ",\n  \"rgb\": " << flag(p.rgb) << ",\n  \"linked\": " << flag(p.linked)
    << ",\n  \"sigma_s_per_mm\": " << list(p.sigma_s_per_mm, p.rgb ? 3 : 1)
    << ",\n  \"sigma_a_per_mm\": " << list(p.sigma_a_per_mm, p.rgb ? 3 : 1)
    << ",\n  \"eta\": " << num(p.eta) << ",\n  \"g\": " << num(p.g)
    << ",\n  \"radius_mm\": " << (p.half_space ? std::string("\"inf\"") : num(p.radius_mm))
    << ",\n  \"model\": " << json_string(model_label(p.model))
    << ",\n  \"right_half\": " << json_string(ui::right_half_name(p))
    << ",\n  \"renderer_overlays\": [" << overlays << "]"
    << ",\n  \"sphere_source\": \"" << kSources[p.sphere_source] << "\""
    << ",\n  \"light_polar_deg\": " << num(p.light_polar_deg)
    << ",\n  \"light_azimuth_deg\": " << num(p.light_azimuth_deg)
    << ",\n  \"environment\": " << json_string(p.environment)
    << ",\n  \"environment_rotation_deg\": " << num(p.environment_rotation_deg)
    << ",\n  \"tone_map\": \"" << kTones[p.tone_map] << "\""
    << ",\n  \"specular\": " << flag(p.specular) << ",\n  \"roughness\": " << num(p.roughness)
    << ",\n  \"ellipsoid\": " << flag(p.ellipsoid) << ",\n  \"axes_mm\": " << list(p.axes_mm)
    << ",\n  \"exposure_stops\": " << num(p.exposure)
    << ",\n  \"tolerance\": " << num(std::pow(10.0, double(p.log10_tolerance)))
    << ",\n  \"backend\": \"" << (p.backend == -1 ? "auto" : p.backend == 1 ? "opencl" : "cpu") << "\""
    << ",\n  \"precision\": \"" << (p.precision ? "float" : "double") << "\""
    << ",\n  \"device\": " << p.device << ",\n  \"show_planar\": " << flag(p.show_planar)
    << ",\n  \"log_distance\": " << flag(p.log_distance) << ",\n  \"log_terminator\": " << flag(p.log_terminator)
    << ",\n  \"monte_carlo\": " << flag(p.monte_carlo);
  if (camera)
    j << ",\n  \"camera\": {\"zoom\": " << num(camera->zoom) << ", \"centre\": " << list(camera->centre)
      << ", \"rotation\": " << list(camera->orientation()) << "}";
  if (!extra.empty()) j << ",\n" << extra;
  j << "\n}\n";
  return j.str();
}

Session parse_session(const std::string& text, const std::string& where) {
  pt::ptree tree;
  try {
    std::istringstream in(text);
    pt::read_json(in, tree);
  } catch (const pt::json_parser_error& e) {
    throw SessionError(where + ": not JSON (" + e.message() + ", line " + std::to_string(e.line()) + ")");
  }
  static const std::set<std::string> known = {
      "session", "material", "rgb", "linked", "sigma_s_per_mm", "sigma_a_per_mm", "eta", "g",
      "radius_mm", "model", "right_half", "renderer_overlays", "sphere_source", "light_polar_deg",
      "light_azimuth_deg", "environment", "environment_rotation_deg", "tone_map", "specular",
      "roughness", "ellipsoid", "axes_mm", "exposure_stops", "tolerance", "backend", "precision",
      "device", "show_planar", "log_distance", "log_terminator", "monte_carlo", "camera", "snapshots",
      // export's own, ignored: what made the files and where they are
      "command", "files", "note", "reflectance_units"};
  for (const auto& [key, child] : tree)
    if (!known.count(key)) throw SessionError(where + ": unknown field '" + key + "'");
  const Reader r{tree, where};
  Session s;
  ui::ExplorerParams& p = s.params;
  const std::string material = r.text("material", "custom");
  if (material == "custom") {
    p.material = -1;
  } else {
    const Material* m = find_material(material);
    if (!m) r.bad("material", "unknown material '" + material + "' (known: " + material_names() + ")");
    p.material = int(m - jensen_materials().data());
    p.sigma_s_per_mm = m->sigma_s_per_mm;
    p.sigma_a_per_mm = m->sigma_a_per_mm;
    p.eta = m->eta;
  }
  p.rgb = r.boolean("rgb", p.rgb);
  p.linked = r.boolean("linked", p.linked);
  for (auto [field, target, lo, hi] :
       {std::tuple{"sigma_s_per_mm", &p.sigma_s_per_mm, Domain::kSigmaSMin, Domain::kSigmaSMax},
        std::tuple{"sigma_a_per_mm", &p.sigma_a_per_mm, Domain::kSigmaAMin, Domain::kSigmaAMax}}) {
    const std::vector<double> v = r.numbers(field, lo, hi);
    if (v.empty()) continue;
    if (v.size() != 1 && v.size() != 3) r.bad(field, "expected one value or three (r, g, b)");
    for (int c = 0; c < 3; ++c) (*target)[c] = v[v.size() == 3 ? c : 0];
  }
  p.eta = r.number("eta", p.eta, Domain::kEtaMin, Domain::kEtaMax);
  p.g = r.number("g", p.g, Domain::kGMin, Domain::kGMax);
  const double radius = r.number("radius_mm", p.radius_mm, 0.5, INFINITY);
  if (std::isinf(radius)) p.half_space = true;
  else {
    if (radius > Domain::kRadiusMax) r.bad("radius_mm", format_number(radius) + " is outside the valid range [0.5, 1e4] or \"inf\"");
    p.radius_mm = radius;
    p.half_space = false;
  }
  p.model = model_from_label(r, r.text("model", model_label(p.model)));
  const std::string right = r.text("right_half", "dipole");
  p.right_half = right == "dipole" ? std::nullopt : column_from_name(r, "right_half", right);
  if (const auto overlays = tree.get_child_optional("renderer_overlays")) {
    p.renderer_overlays.clear();
    for (const auto& [key, child] : *overlays)
      ui::set_overlaid(p, *column_from_name(r, "renderer_overlays", child.data()), true);
  }
  p.sphere_source = r.choice("sphere_source", kSources, p.sphere_source);
  p.light_polar_deg = float(r.number("light_polar_deg", p.light_polar_deg, 0, 180));
  p.light_azimuth_deg = float(r.number("light_azimuth_deg", p.light_azimuth_deg, -180, 180));
  p.environment = r.text("environment", p.environment);
  p.environment_rotation_deg = float(r.number("environment_rotation_deg", p.environment_rotation_deg, -180, 180));
  p.tone_map = r.choice("tone_map", kTones, p.tone_map);
  p.specular = r.boolean("specular", p.specular);
  p.roughness = float(r.number("roughness", p.roughness, 0.02, 1));
  p.ellipsoid = r.boolean("ellipsoid", p.ellipsoid);
  const std::vector<double> axes = r.numbers("axes_mm", 0.1, 1e4);
  if (!axes.empty()) {
    if (axes.size() != 3) r.bad("axes_mm", "expected three semi-axes");
    p.axes_mm = {axes[0], axes[1], axes[2]};
  }
  p.exposure = float(r.number("exposure_stops", p.exposure, -8, 8));
  p.log10_tolerance = float(std::log10(r.number("tolerance", std::pow(10.0, double(p.log10_tolerance)), 1e-16, 1e-4)));
  const char* const backends[] = {"auto", "cpu", "opencl"};
  p.backend = r.choice("backend", backends, p.backend + 1) - 1;
  const char* const precisions[] = {"double", "float"};
  p.precision = r.choice("precision", precisions, p.precision);
  p.device = int(r.number("device", p.device, 0, 1000));
  p.show_planar = r.boolean("show_planar", p.show_planar);
  p.log_distance = r.boolean("log_distance", p.log_distance);
  p.log_terminator = r.boolean("log_terminator", p.log_terminator);
  p.monte_carlo = r.boolean("monte_carlo", p.monte_carlo);
  if (const auto camera = tree.get_child_optional("camera")) {
    const Reader c{*camera, where + ": camera"};
    s.camera.zoom = c.number("zoom", 1, gl::SphereCamera::kZoomMin, gl::SphereCamera::kZoomMax);
    const std::vector<double> centre = c.numbers("centre", -1e6, 1e6);
    if (centre.size() == 2) s.camera.centre = {centre[0], centre[1]};
    const std::vector<double> rot = c.numbers("rotation", -1.0000001, 1.0000001);
    if (!rot.empty()) {
      if (rot.size() != 9) c.bad("rotation", "expected nine numbers (row-major)");
      std::array<double, 9> m;
      std::copy(rot.begin(), rot.end(), m.begin());
      s.camera.set_orientation(m);
    }
    s.has_camera = true;
  }
  if (const auto snapshots = tree.get_child_optional("snapshots")) {
    for (const auto& [key, snap] : *snapshots) {
      const std::string name = snap.get<std::string>("name", "");
      const auto view = snap.get_child_optional("view");
      if (name.empty() || !view) throw SessionError(where + ": field 'snapshots': each needs a name and a view");
      std::ostringstream text;
      pt::write_json(text, *view);
      s.snapshots.push_back({name, parse_session(text.str(), where + ": snapshot '" + name + "'").params});
    }
  }
  // The preset is kept only while its coefficients and η are the material's.
  if (p.material >= 0) {
    const Material& m = jensen_materials()[p.material];
    if (p.sigma_s_per_mm != m.sigma_s_per_mm || p.sigma_a_per_mm != m.sigma_a_per_mm || p.eta != m.eta)
      p.material = -1;
  }
  return s;
}

Session read_session(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SessionError("--session " + path + ": cannot be opened");
  std::stringstream text;
  text << in.rdbuf();
  return parse_session(text.str(), "--session " + path);
}

}  // namespace sss
