#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>

#include "arguments.h"
#include "command_support.h"
#include "commands.h"
#include "app/headless_screenshot.h"
#include "app/session.h"
#include "app/view_commands.h"
#include "environment_options.h"
#include "headless/headless_render.h"
#include "materials.h"
#include "opencl_series.h"
#include "parameter_error.h"
#include "png_file.h"
#include "series_summer.h"
#include "app/renderer_overlays.h"
#include "renderer/renderer_models.h"
#include "sphere_table.h"

namespace sss::cli {

const char* const kScreenshotHelp = R"(NAME
    sss-explorer screenshot - the whole explorer window (panels, curves, sphere) to a PNG,
    headless

SYNOPSIS
    sss-explorer screenshot (--material NAME | --sigma-s S[,S,S] --sigma-a A[,A,A])
                            --radius R [--eta E] --width W --height H --out FILE.png
                            [--exposure EV] [--light THETA] [--backend cpu|opencl]
                            [--precision double|float] [--device N]
                            [--source point|beam] [--boundary extrapolated|robin]
                            [--env SPEC [--env-rotation DEG]] [--shape ellipsoid:A,B,C]
    sss-explorer screenshot --session FILE --width W --height H --out FILE.png [overrides]

DESCRIPTION
    Runs the explorer's own panels and renderers offscreen through OSMesa for a few
    frames, computing synchronously, and writes the window as it would appear. Options
    as for `render`; with --light the sphere view is in its distant-light mode (the light
    THETA degrees from the view direction, towards the top) and the terminator plots
    stand beside the profiles; with --env SPEC [--env-rotation DEG] it is in its
    environment mode (the specs of `sss-explorer env`) with the band-factor plot beside
    them. --source and --boundary choose the exact model as for `profile` (the window's
    Model panel). --session FILE (the window's Ctrl+S, or export's JSON) takes the whole
    view from a session; --radius, --exposure, --light, --source/--boundary, --env,
    --shape and --backend given beside it override it.
)";

const char* const kRenderHelp = R"(NAME
    sss-explorer render - the split shaded sphere (paper Fig. 1) to a PNG, headless

SYNOPSIS
    sss-explorer render (--material NAME | --sigma-s S[,S,S] --sigma-a A[,A,A])
                        --radius R [--eta E] --width W --height H --out FILE.png
                        [--exposure EV] [--light THETA] [--right MODEL]
                        [--backend cpu|opencl] [--precision double|float] [--device N]

DESCRIPTION
    A pencil beam enters the sphere at the image centre along the view direction
    (orthographic view). The left half shows the exact diffusion solution, the right half
    the paper's dipole on the sphere, both as Jensen's R_d = albedo x R per channel, with
    Drago et al. 2003 adaptive logarithmic tone mapping (bias 0.85) normalised to the
    brighter entry-point luminance. Rendered through OSMesa (no display needed) with the
    same renderer as the window. The profile is computed only where the image needs it:
    a table over theta with two samples per pixel of sphere radius, dense near the entry.
    Exact samples below their error bound (far from the entry) are drawn black.

    With --light THETA the sphere is lit instead by a distant collimated light THETA
    degrees from the view direction, tilted towards the top of the image: 0 lights it from
    the camera, 90 lights the top half with the terminator along the horizontal centre
    line and the dark bottom below, 180 lights it from behind. Each half shows B/E0, the
    exitance per unit irradiance of its model (PHYSICS.md section 7: the kernel integrated
    over the lit surface with the Fresnel transmittance into the sphere, albedo
    included), at the angle gamma between the normal and the light, looked up in a table
    over gamma that is dense around the terminator; a Lambertian exit (radiance B E0/pi)
    for both halves, the same tone mapping normalised to the brighter peak. The table
    interpolates linearly between the angles: ~2e-4 of B where B is smooth.

OPTIONS
    --material NAME    a Jensen et al. 2001 material (RGB coefficients), case-insensitive
    --sigma-s LIST     reduced scattering, mm^-1, one value (grey) or r,g,b, in [0.01, 100]
    --sigma-a LIST     absorption, mm^-1, one value or r,g,b, in [0, 10]
    --eta E            relative refractive index, in [1, 2] (default: the material's, 1.3)
    --radius R         sphere radius, mm, in [1.01 z0, 1e4] for every channel
    --width W, --height H   image size in pixels, in [16, 8192]
    --out FILE         PNG to write
    --exposure EV      stops added before tone mapping, in [-20, 20]; default 0
    --light THETA      a distant light THETA degrees from the view direction, towards the
                       top of the image, in [0, 180]; default: the pencil beam
    --right MODEL      what the right half shows: dipole (default, the paper's dipole on
                       the sphere) or a renderer model's column (pbd, pbd_multiple,
                       burley, burley_diffuse, burley_dmfp, directional-dipole; see
                       `profile --help`), at the chord as renderers evaluate it; under
                       --light, pbd and directional-dipole take seconds per channel
    --backend, --precision, --device   as for `profile`
    --env SPEC         under an environment instead (issue #22; the specs of `sss-explorer
                       env`): each half B(n) = Sum beta_l L_lm Y_lm(n) + Sum_s E_s B(gamma_s)
                       of its model, the environment's +z up on the image and its +x (a
                       latitude-longitude image's centre) towards the camera
    --env-rotation DEG turns the environment about its +z, in [-360, 360]
    --session FILE     the view of a session (the window's Ctrl+S, or export's JSON): its
                       medium, radius or shape, light, environment, right half and exposure
                       as these options; the options given beside it replace the session's
    --tone T           drago (default), aces (ACES filmic, Narkowicz 2015) or linear, after
                       --exposure, the peak at 1 at 0 EV (Drago: at its L_d,max)
    --shape ellipsoid:A,B,C
                       an ellipsoid of semi-axes A, B, C mm seen along its C axis (issue #23),
                       instead of the sphere (no --radius): left half the curvature-aware
                       model as an engine would shade it (the planar profile times the
                       curvature correction at the directional curvature towards each exit,
                       or under --light the lit sphere table at each point's curvature
                       along the light's gradient), right half the planar one;
                       --model paper|best picks the model
    --specular ROUGH   add a specular layer (with --env): GGX with the exact Fresnel
                       reflectance of eta, each sun exactly, the smooth part at the mirror
                       direction with band l attenuated by exp(-(alpha l)^2/2), alpha =
                       ROUGH^2; ROUGH in [0.02, 1]

EXIT STATUS
    0 on success (the path written is printed on stderr); 2 on invalid input; 1 when no
    OpenGL context can be made or the file cannot be written.
)";

namespace {

std::vector<double> channel_values(const Arguments& a, const std::string& name) {
  std::vector<double> v = a.number_list(name);
  if (v.size() == 1) v.assign(3, v[0]);
  if (v.size() != 3) throw UsageError("--" + name + " takes one value or three (r,g,b)");
  return v;
}

}  // namespace

namespace {

// The options render and screenshot share, resolved.
struct Scene {
  std::vector<Medium> rgb = std::vector<Medium>(3);
  int material = -1;
  std::string what;
  double radius = 0, exposure = 0;
  long long width = 0, height = 0;
  std::string path, backend = "cpu", precision = "double";
  int device = -1;
  std::optional<double> light_polar_deg;  // --light: the distant light, else the pencil beam
};

Scene resolve_scene(const Arguments& a, bool needs_radius = true) {
  Scene sc;
  if (const auto name = a.text("material")) {
    const Material* m = find_material(*name);
    if (!m)
      throw UsageError("--material: unknown material '" + *name + "' (known: " +
                       material_names() + ")");
    for (int c = 0; c < 3; ++c) sc.rgb[c] = m->channel(c);
    sc.material = static_cast<int>(m - jensen_materials().data());
    sc.what = m->name;
    if (a.has("sigma-s") || a.has("sigma-a"))
      throw UsageError("give --material or --sigma-s/--sigma-a, not both");
  } else {
    if (!a.has("sigma-s") || !a.has("sigma-a"))
      throw UsageError("give --material, or both --sigma-s and --sigma-a");
    const auto s = channel_values(a, "sigma-s"), ab = channel_values(a, "sigma-a");
    for (int c = 0; c < 3; ++c) sc.rgb[c] = {s[c], ab[c], 1.3};
    sc.what = "custom medium";
  }
  if (const auto eta = a.number("eta"))
    for (Medium& m : sc.rgb) m.eta = *eta;
  const auto radius = a.number("radius");
  if (!radius && needs_radius) throw UsageError("missing --radius");
  sc.radius = radius.value_or(10);
  const auto width = a.integer("width"), height = a.integer("height");
  if (!width || !height) throw UsageError("missing --width or --height");
  if (*width < 16 || *width > 8192)
    throw ParameterError("width", double(*width), "[16, 8192] pixels", "");
  if (*height < 16 || *height > 8192)
    throw ParameterError("height", double(*height), "[16, 8192] pixels", "");
  sc.width = *width;
  sc.height = *height;
  const auto path = a.text("out");
  if (!path || path->empty()) throw UsageError("missing --out FILE.png");
  sc.path = *path;
  sc.exposure = a.number("exposure").value_or(0.0);
  require_in_range("exposure", sc.exposure, -20, 20, "stops");
  if (const auto light = a.number("light")) {
    require_in_range("light", *light, 0, 180, "degrees");
    sc.light_polar_deg = *light;
  }
  for (const Medium& m : sc.rgb) {
    validate(m);
    validate_radius(m, sc.radius);
  }
  if (std::isinf(sc.radius)) throw UsageError("--radius: a rendered sphere needs a finite radius");
  sc.backend = a.text("backend").value_or("cpu");
  sc.precision = a.text("precision").value_or("double");
  if (sc.backend != "cpu" && sc.backend != "opencl")
    throw UsageError("--backend: '" + sc.backend + "' is not one of cpu, opencl");
  if (sc.precision != "double" && sc.precision != "float")
    throw UsageError("--precision: '" + sc.precision + "' is not one of double, float");
  sc.device = static_cast<int>(a.integer("device").value_or(-1));
  return sc;
}

const std::vector<std::string> kSceneOptions = {"material", "sigma-s",   "sigma-a", "eta",
                                                "radius",   "width",     "height",  "out",
                                                "exposure", "backend",   "precision",
                                                "device",   "light"};

}  // namespace

// screenshot --session FILE: the session's view (app/session.h), the options given beside it
// overriding it: the size and path (required), the radius, exposure, light, model,
// environment, shape and backend.
int screenshot_session(const Arguments& a, std::ostream& err) {
  Session s;
  try {
    s = read_session(*a.text("session"));
  } catch (const SessionError& e) {
    throw UsageError(e.what());
  }
  ui::ExplorerParams p = s.params;
  if (a.has("material") || a.has("sigma-s") || a.has("sigma-a") || a.has("eta"))
    throw UsageError("--session: the medium comes from the session (edit it there, or leave --session out)");
  const auto width = a.integer("width"), height = a.integer("height");
  if (!width || !height) throw UsageError("missing --width or --height");
  if (*width < 16 || *width > 8192) throw ParameterError("width", double(*width), "[16, 8192] pixels", "");
  if (*height < 16 || *height > 8192) throw ParameterError("height", double(*height), "[16, 8192] pixels", "");
  const auto path = a.text("out");
  if (!path || path->empty()) throw UsageError("missing --out FILE.png");
  if (const auto r = a.number("radius")) {
    p.half_space = std::isinf(*r);
    if (!p.half_space) p.radius_mm = *r;
  }
  if (const auto e = a.number("exposure")) {
    require_in_range("exposure", *e, -8, 8, "stops");
    p.exposure = float(*e);
  }
  if (const auto light = a.number("light")) {
    require_in_range("light", *light, 0, 180, "degrees");
    p.sphere_source = ui::ExplorerParams::distant_light;
    p.light_polar_deg = float(*light);
    p.light_azimuth_deg = 0;
  }
  if (a.has("source") || a.has("boundary")) p.model = resolve_model(a);
  if (a.has("shape")) {
    const Ellipsoid e = parse_ellipsoid(*a.text("shape"));
    p.ellipsoid = true;
    p.axes_mm = {e.a, e.b, e.c};
  }
  if (a.has("env")) {
    const ResolvedEnvironment env = resolve_environment(a);
    p.sphere_source = ui::ExplorerParams::environment_light;
    p.environment = env.spec;
    p.environment_rotation_deg = float(env.rotation_deg);
  }
  if (const auto b = a.text("backend")) p.backend = *b == "opencl" ? 1 : 0;
  for (int c = 0; c < (p.rgb ? 3 : 1); ++c) {
    const Medium m{p.sigma_s_per_mm[c], p.sigma_a_per_mm[c], p.eta, p.g};
    validate(m);
    if (!p.half_space) validate_radius(m, p.radius_mm);
  }
  const Image image = screenshot_headless(p, int(*width), int(*height));
  if (!write_png(*path, image.width, image.height, image.rgba)) {
    err << "sss-explorer screenshot: cannot write " << *path << "\n";
    return 1;
  }
  err << "sss-explorer screenshot: wrote " << *path << " (" << image.width << "x" << image.height
      << ", the explorer window, session " << *a.text("session") << "; GL: " << image.renderer << ")\n";
  return 0;
}

int run_screenshot(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return guarded("screenshot", err, [&] {
    std::vector<std::string> options = kSceneOptions;
    options.insert(options.end(), {"source", "boundary", "env", "env-rotation", "sh-order", "shape",
                                   "session"});
    const Arguments a(args, options, {"help"});
    if (a.has("help")) {
      out << kScreenshotHelp;
      return 0;
    }
    if (a.has("session")) return screenshot_session(a, err);
    const Scene sc = resolve_scene(a);
    ui::ExplorerParams p;
    p.material = sc.material;
    p.rgb = !(a.has("sigma-s") && a.number_list("sigma-s").size() == 1 &&
              a.number_list("sigma-a").size() == 1);
    p.linked = false;
    if (p.material >= 0 && a.has("eta") && sc.rgb[0].eta != jensen_materials()[p.material].eta)
      p.material = -1;  // η overridden: no longer the preset
    for (int c = 0; c < 3; ++c) {
      p.sigma_s_per_mm[c] = sc.rgb[c].sigma_s_per_mm;
      p.sigma_a_per_mm[c] = sc.rgb[c].sigma_a_per_mm;
    }
    p.eta = sc.rgb[0].eta;
    p.radius_mm = sc.radius;
    p.exposure = static_cast<float>(sc.exposure);
    p.backend = sc.backend == "opencl";
    p.precision = sc.precision == "float";
    p.device = std::max(0, sc.device);
    p.model = resolve_model(a);
    if (sc.light_polar_deg) {
      p.sphere_source = ui::ExplorerParams::distant_light;
      p.light_polar_deg = static_cast<float>(*sc.light_polar_deg);
      p.light_azimuth_deg = 0;  // towards the top of the (home) view
    }
    if (a.has("shape")) {
      if (a.has("env")) throw UsageError("give --shape or --env, not both");
      const Ellipsoid e = parse_ellipsoid(*a.text("shape"));
      p.ellipsoid = true;
      p.axes_mm = {e.a, e.b, e.c};
    }
    if (a.has("env")) {
      if (sc.light_polar_deg) throw UsageError("give --light or --env, not both");
      const ResolvedEnvironment env = resolve_environment(a);  // a bad spec: exit 2
      p.sphere_source = ui::ExplorerParams::environment_light;
      p.environment = env.spec;
      p.environment_rotation_deg = static_cast<float>(env.rotation_deg);
    }
    const Image image = screenshot_headless(p, static_cast<int>(sc.width), static_cast<int>(sc.height));
    if (!write_png(sc.path, image.width, image.height, image.rgba)) {
      err << "sss-explorer screenshot: cannot write " << sc.path << "\n";
      return 1;
    }
    err << "sss-explorer screenshot: wrote " << sc.path << " (" << image.width << "x"
        << image.height << ", the explorer window, " << sc.what << ", R0 = "
        << format_number(sc.radius) << " mm; GL: " << image.renderer << ")\n";
    return 0;
  });
}

const char* const kExportHelp = R"(NAME
    sss-explorer export - the explorer's figure: the plot as PNG, its data as CSV, the
    parameters and this command as JSON

SYNOPSIS
    sss-explorer export (--material NAME | --sigma-s S[,S,S] --sigma-a A[,A,A])
                        --radius R|inf [--eta E] [--tolerance T] [--exposure EV]
                        [--log-distance] [--planar] [--backend cpu|opencl]
                        [--precision double|float] [--device N]
                        [--source point|beam] [--boundary extrapolated|robin]
                        [--g G] [--diffusion classical|grosjean] [--single-scattering]
                        [--exitance flux|flux-fluence]
                        [--width W --height H] --out PREFIX
    sss-explorer export --session FILE [--radius R] [--exposure EV] [--tolerance T]
                        [--width W --height H] --out PREFIX

DESCRIPTION
    Runs the explorer headless (OSMesa, W x H, default 1400 x 880) and writes PREFIX.png (the plot
    panel), PREFIX.csv (distance, and per channel exact, its error bound and status,
    dipole, planar dipole; every parameter and unit in the header) and PREFIX.json (the
    parameters and the command that regenerates all three). The window's "Export figure"
    button writes the same three files and records this command. --source,
    --boundary, --diffusion, --exitance and --single-scattering choose the exact curve's model and
    --g the anisotropy, as for `profile` (the defaults are the paper's); the window's
    choices are recorded in the command.
)";

int run_export(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return guarded("export", err, [&] {
    const Arguments a(args,
                      {"material", "sigma-s", "sigma-a", "eta", "radius", "tolerance",
                       "exposure", "backend", "precision", "device", "out", "width", "height",
                       "source", "boundary", "g", "diffusion", "exitance", "session"},
                      {"help", "log-distance", "planar", "single-scattering"});
    if (a.has("help")) {
      out << kExportHelp;
      return 0;
    }
    ui::ExplorerParams p;
    p.linked = false;
    const bool from_session = a.has("session");
    if (from_session) {  // the session's view; the medium and model from it, not from options
      for (const char* o : {"material", "sigma-s", "sigma-a", "eta", "g", "source", "boundary", "diffusion", "exitance"})
        if (a.has(o)) throw UsageError(std::string("--") + o + ": the medium and model come from --session");
      try {
        p = read_session(*a.text("session")).params;
      } catch (const SessionError& e) {
        throw UsageError(e.what());
      }
    } else if (const auto name = a.text("material")) {
      const Material* m = find_material(*name);
      if (!m) throw UsageError("--material: unknown material '" + *name + "'");
      p.material = static_cast<int>(m - jensen_materials().data());
      p.sigma_s_per_mm = m->sigma_s_per_mm;
      p.sigma_a_per_mm = m->sigma_a_per_mm;
      p.eta = m->eta;
    } else {
      if (!a.has("sigma-s") || !a.has("sigma-a"))
        throw UsageError("give --material, or both --sigma-s and --sigma-a");
      const auto s = a.number_list("sigma-s"), ab = a.number_list("sigma-a");
      if (s.size() != ab.size() || (s.size() != 1 && s.size() != 3))
        throw UsageError("--sigma-s and --sigma-a take one value each or three each");
      p.material = -1;
      p.rgb = s.size() == 3;
      for (int c = 0; c < 3; ++c) {
        p.sigma_s_per_mm[c] = s[p.rgb ? c : 0];
        p.sigma_a_per_mm[c] = ab[p.rgb ? c : 0];
      }
    }
    if (const auto eta = a.number("eta")) {
      if (p.material >= 0 && *eta != p.eta) p.material = -1;  // no longer the preset
      p.eta = *eta;
    }
    if (!from_session) p.g = a.number("g").value_or(0.0);
    const auto radius = a.number("radius");
    if (!radius && !from_session) throw UsageError("missing --radius");
    if (radius) {
      p.half_space = std::isinf(*radius);
      p.radius_mm = p.half_space ? 10.0 : *radius;
    }
    if (const auto t = a.number("tolerance"); t || !from_session) {
      const double tolerance = t.value_or(1e-16);
      require_in_range("tolerance", tolerance, 1e-16, 1e-4, "");
      p.log10_tolerance = static_cast<float>(std::log10(tolerance));
    }
    if (const auto e = a.number("exposure"); e || !from_session) {
      p.exposure = static_cast<float>(e.value_or(0.0));
      require_in_range("exposure", p.exposure, -8, 8, "stops");
    }
    if (!from_session || a.has("log-distance")) p.log_distance = a.has("log-distance");
    if (!from_session || a.has("planar")) p.show_planar = a.has("planar");
    if (!from_session) p.model = resolve_model(a);
    const std::string backend = a.text("backend").value_or("cpu");
    const std::string precision = a.text("precision").value_or("double");
    if (backend != "cpu" && backend != "opencl")
      throw UsageError("--backend: '" + backend + "' is not one of cpu, opencl");
    if (precision != "double" && precision != "float")
      throw UsageError("--precision: '" + precision + "' is not one of double, float");
    if (!from_session || a.has("backend")) p.backend = backend == "opencl";
    if (!from_session || a.has("precision")) p.precision = precision == "float";
    if (from_session && p.backend == -1) p.backend = 0;  // "auto": the export computes on the CPU
    const long long width = a.integer("width").value_or(1400), height = a.integer("height").value_or(880);
    if (width < 320 || width > 8192) throw ParameterError("width", double(width), "[320, 8192] pixels", "");
    if (height < 240 || height > 8192) throw ParameterError("height", double(height), "[240, 8192] pixels", "");
    if (!from_session || a.has("device")) p.device = static_cast<int>(a.integer("device").value_or(0));
    const auto prefix = a.text("out");
    if (!prefix || prefix->empty()) throw UsageError("missing --out PREFIX");
    for (int c = 0; c < (p.rgb ? 3 : 1); ++c) {
      const Medium m{p.sigma_s_per_mm[c], p.sigma_a_per_mm[c], p.eta, p.g};
      validate(m);
      validate_radius(m, p.half_space ? INFINITY : p.radius_mm);
    }
    std::vector<std::string> written;
    screenshot_headless(p, int(width), int(height), 3, [&](ExplorerApp& app, const Image& image) {
      if (!app.status().error.empty()) throw std::runtime_error(app.status().error);
      written = app.export_figure(image.rgba, image.width, image.height, *prefix);
    });
    for (const std::string& f : written) err << "sss-explorer export: wrote " << f << "\n";
    return 0;
  });
}

int run_render(const std::vector<std::string>& given, std::ostream& out, std::ostream& err) {
  return guarded("render", err, [&] {
    // --session FILE: the session's sphere as render's options (app/view_commands.h), those
    // given beside it replacing the session's.
    std::vector<std::string> args = given;
    for (std::size_t i = 0; i + 1 < given.size(); ++i) {
      if (given[i] != "--session") continue;
      Session s;
      try {
        s = read_session(given[i + 1]);
      } catch (const SessionError& e) {
        throw UsageError(e.what());
      }
      std::vector<std::string> explicit_args(given.begin(), given.begin() + i);
      explicit_args.insert(explicit_args.end(), given.begin() + i + 2, given.end());
      auto has = [&](const std::string& option) {
        return std::find(explicit_args.begin(), explicit_args.end(), option) != explicit_args.end();
      };
      const bool medium = has("--material") || has("--sigma-s") || has("--sigma-a");
      args.clear();
      const std::vector<std::string> from = render_arguments(s.params);
      for (std::size_t k = 0; k < from.size(); k += 2) {  // option, value pairs
        const bool is_medium = from[k] == "--material" || from[k] == "--sigma-s" || from[k] == "--sigma-a";
        if (has(from[k]) || (medium && is_medium)) continue;
        args.push_back(from[k]);
        args.push_back(from[k + 1]);
      }
      args.insert(args.end(), explicit_args.begin(), explicit_args.end());
      break;
    }
    std::vector<std::string> options = kSceneOptions;
    options.insert(options.end(), {"right", "env", "env-rotation", "sh-order", "tone", "specular",
                                   "shape", "model"});
    const Arguments a(args, options, {"help"});
    if (a.has("help")) {
      out << kRenderHelp;
      return 0;
    }
    if (a.has("shape")) {
      if (a.has("radius")) throw UsageError("--radius is not for --shape (the semi-axes set the size)");
      if (a.has("env") || a.has("right")) throw UsageError("--shape: --env and --right are not drawn yet");
      const Scene sc = resolve_scene(a, false);
      const Ellipsoid e = parse_ellipsoid(*a.text("shape"));
      const double axes[3] = {e.a, e.b, e.c};
      SphereModel model;
      if (const auto m = a.text("model")) {
        const auto preset = preset_from_name(*m);
        if (!preset) throw UsageError("--model: '" + *m + "' is not one of paper, best");
        model = preset_model(*preset);
      }
      Image image;
      std::ostringstream details;
      if (sc.light_polar_deg) {
        const ShapeLitTable lit = ellipsoid_lit_table(sc.rgb, model, e);
        image = render_ellipsoid_headless(axes, nullptr, &lit, int(sc.width), int(sc.height),
                                          float(sc.exposure), *sc.light_polar_deg);
        details << "a distant light " << format_number(*sc.light_polar_deg) << " deg from the view";
      } else {
        const ShapePencilTable pencil = ellipsoid_pencil_table(sc.rgb, model, e);
        image = render_ellipsoid_headless(axes, &pencil, nullptr, int(sc.width), int(sc.height),
                                          float(sc.exposure), -1);
        details << "the pencil beam at the pole, the near half shown to s = "
                << format_number(pencil.max_distance_mm) << " mm";
      }
      if (!write_png(sc.path, image.width, image.height, image.rgba)) {
        err << "sss-explorer render: cannot write " << sc.path << "\n";
        return 1;
      }
      err << "sss-explorer render: wrote " << sc.path << " (" << image.width << "x" << image.height
          << ", " << sc.what << ", ellipsoid " << format_number(e.a) << ", " << format_number(e.b)
          << ", " << format_number(e.c) << " mm, model " << model_label(model) << "; " << details.str()
          << "; left curvature-aware (directional rule), right planar; GL: " << image.renderer << ")\n";
      return 0;
    }
    const Scene sc = resolve_scene(a);
    int tone = 0;
    if (const auto t = a.text("tone")) {
      if (*t == "aces") tone = 1;
      else if (*t == "linear") tone = 2;
      else if (*t != "drago") throw UsageError("--tone: '" + *t + "' is not one of drago, aces, linear");
    }
    if (a.has("env")) {
      if (sc.light_polar_deg) throw UsageError("give --light or --env, not both");
      const ResolvedEnvironment env = resolve_environment(a);
      std::optional<RendererColumn> env_right;
      const std::string env_right_name = a.text("right").value_or("dipole");
      if (env_right_name != "dipole") {
        std::string names = "dipole";
        for (RendererColumn c : renderer_columns(all_renderer_models())) {
          names += std::string(", ") + renderer_column_name(c);
          if (env_right_name == renderer_column_name(c)) env_right = c;
        }
        if (!env_right) throw UsageError("--right: '" + env_right_name + "' is not one of " + names);
      }
      double roughness = 0.3;
      if (const auto r = a.number("specular")) {
        require_in_range("specular", *r, 0.02, 1.0, "");
        roughness = *r;
      }
      const auto summer = choose_summer("render", sc.backend, sc.precision, sc.device, err);
      const EnvironmentShading shading = make_environment_shading(
          sc.rgb, sc.radius, env.environment, {}, summer.get(), env_right, kRendererLitTolerance);
      const Image image = render_environment_sphere_headless(
          shading, static_cast<int>(sc.width), static_cast<int>(sc.height),
          static_cast<float>(sc.exposure), env.rotation_deg, tone, a.has("specular"), roughness,
          sc.rgb[0].eta);
      if (!write_png(sc.path, image.width, image.height, image.rgba)) {
        err << "sss-explorer render: cannot write " << sc.path << "\n";
        return 1;
      }
      err << "sss-explorer render: wrote " << sc.path << " (" << image.width << "x" << image.height
          << ", " << sc.what << ", R0 = " << format_number(sc.radius) << " mm; environment "
          << shading.description << "; left exact, right " << env_right_name << "; SH to l="
          << shading.lmax << " (diffuse to " << shading.diffuse_lmax << "), "
          << shading.suns.size() << " sun(s); GL: " << image.renderer << ")\n";
      return 0;
    }
    if (a.has("env-rotation") || a.has("sh-order") || a.has("specular"))
      throw UsageError("--env-rotation, --sh-order and --specular go with --env");
    if (tone != 0) throw UsageError("--tone goes with --env (the pencil and lit renders are Drago's)");
    // --right: the dipole, or one renderer column on the right half.
    std::optional<RendererColumn> right;
    const std::string right_name = a.text("right").value_or("dipole");
    if (right_name != "dipole") {
      std::string names = "dipole";
      for (RendererColumn c : renderer_columns(all_renderer_models())) {
        names += std::string(", ") + renderer_column_name(c);
        if (right_name == renderer_column_name(c)) right = c;
      }
      if (!right) throw UsageError("--right: '" + right_name + "' is not one of " + names);
    }
    const int width = static_cast<int>(sc.width), height = static_cast<int>(sc.height);
    const float exposure = static_cast<float>(sc.exposure);
    Image image;
    std::ostringstream details;  // what was drawn, for the line on stderr
    const auto summer = choose_summer("render", sc.backend, sc.precision, sc.device, err);
    if (sc.light_polar_deg) {
      LitTable table = make_lit_table(sc.rgb, sc.radius, {}, summer.get());
      if (right) {
        std::vector<std::vector<double>> lit;
        LitColumnOptions lo;
        lo.tolerance = kRendererLitTolerance;
        for (const Medium& m : sc.rgb)
          lit.push_back(renderer_lit_columns(m, sc.radius, table.angle_deg, {*right}, lo)[0].values);
        put_right_half(table, lit);
      }
      image = render_lit_sphere_headless(table, width, height, exposure, *sc.light_polar_deg);
      details << "a distant light " << format_number(*sc.light_polar_deg)
              << " deg from the view, towards the top; left exact, right " << right_name << "; "
              << table.samples() << " table angles, " << table.terms << " series terms, "
              << table.below_error << " exact samples below their error bound";
    } else {
      const double radius_px = 0.46 * static_cast<double>(std::min(sc.width, sc.height));
      SphereTable table =
          make_sphere_table(sc.rgb, sc.radius, table_samples_for(radius_px), {}, summer.get());
      if (right) {
        std::vector<RendererMedium> media;
        for (const Medium& m : sc.rgb) media.push_back(renderer_medium(m));
        put_right_half(table, media, sc.radius, *right);
      }
      image = render_sphere_headless(table, width, height, exposure);
      details << "left exact, right " << right_name << "; " << table.samples << " table samples, "
              << table.terms << " series terms, " << table.below_error
              << " exact samples below their error bound";
    }
    if (!write_png(sc.path, image.width, image.height, image.rgba)) {
      err << "sss-explorer render: cannot write " << sc.path << "\n";
      return 1;
    }
    err << "sss-explorer render: wrote " << sc.path << " (" << image.width << "x" << image.height
        << ", " << sc.what << ", R0 = " << format_number(sc.radius) << " mm; " << details.str()
        << "; GL: " << image.renderer << ")\n";
    return 0;
  });
}

}  // namespace sss::cli
