// sss-explorer env: the sphere under an environment (issue #22), the exitance over its
// normals as a latitude-longitude map, CSV (one channel, every column) or EXR (RGB of one
// column).
#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>

#include <tinyexr.h>

#include "arguments.h"
#include "command_support.h"
#include "command_tables.h"
#include "commands.h"
#include "environment_options.h"
#include "lighting/distant_light.h"
#include "lighting/environment_response.h"
#include "materials.h"
#include "parameter_error.h"
#include "renderer/renderer_models.h"

namespace sss::cli {

const char* const kEnvHelp = R"(NAME
    sss-explorer env - a sphere under an environment: exitance over its normals

SYNOPSIS
    sss-explorer env (--sigma-s S --sigma-a A | --material NAME [--channel r|g|b])
                     --radius R [--eta E] [--g G] --env SPEC [--env-rotation DEG]
                     [--width W --height H] --out FILE.csv|FILE.exr [--column NAME]
                     [--source point|beam] [--boundary extrapolated|robin]
                     [--diffusion classical|grosjean] [--exitance flux|flux-fluence]
                     [--models pbd,burley,directional-dipole|all] [--sh-order L]
                     [--tolerance T]

DESCRIPTION
    Every model's response to a distant light is zonal: B(gamma), `sss-explorer lit`'s
    exitance per unit irradiance at the angle gamma between the normal and the light. An
    environment of radiance L(w) = Sum L_lm Y_lm(w) (real spherical harmonics in the
    basis of Ramamoorthi & Hanrahan 2001) plus suns of irradiance E_s from w_s gives, by
    Funk-Hecke,
        B(n) = Sum_l beta_l Sum_m L_lm Y_lm(n) + Sum_s E_s B(acos(n.w_s)),
        beta_l = 2 pi Int_-1^1 B(t) P_l(t) dt,
    beta_l by Gauss-Legendre over lit's values on four panels of t = cos gamma, split
    at -1/2, 0 and 1/2 where wrap shading and `local` have kinks (48 nodes each; the
    difference from 24 is the error estimate), and the suns exactly, as lit at their
    angles. A Lambertian surface has beta = (pi, 2 pi/3, pi/4, 0, ...).

ENVIRONMENTS (--env SPEC)
    uniform          radiance 1 sr^-1 from every direction
    sun:T,P          a distant light of irradiance 1 from polar angle T, azimuth P
                     (degrees): direction (sin T cos P, sin T sin P, cos T); the values
                     are lit's B/E0 at the angle from it
    rh01:NAME        the nine radiance coefficients of Ramamoorthi & Hanrahan 2001's
                     Table 1, as printed, in their basis and axes: grace (Grace
                     Cathedral), eucalyptus (Eucalyptus Grove), stpeters (St. Peter's)
    sky:T,P          a sun of irradiance 1 (T < 90) over a sky of radiance
                     k c (1 + 2 cos theta)/3 above the horizon, k = 1.8/(7 pi) (sky
                     irradiance on a horizontal plane 0.2), c = 0.55, 0.75, 1 (r, g, b)
    FILE.hdr|.exr    an equirectangular radiance image (Radiance HDR by stb_image, OpenEXR
                     by tinyexr), +z up: row 0 at the top (+z), pixel centres at theta =
                     (j + 1/2) 180/H, phi = -180 + (i + 1/2) 360/W (the image's centre faces
                     +x). Connected pixels above 50x the mean luminance (up to 8 groups)
                     become suns at their power-weighted direction; the rest is projected
                     to order --sh-order (default 24, in [0, 64]), its truncation estimated
                     by Parseval
    --env-rotation DEG turns the environment about +z (what came from azimuth phi comes
    from phi + DEG).

OPTIONS
    --sigma-s, --sigma-a, --eta, --g, --radius, --material, --channel
                       as for `sss-explorer lit`; --channel picks the material's channel
                       and the environment's colour for the CSV (r by default)
    --width W, --height H
                       the map of normals, each in [2, 4096]; default 64 x 32
    --out FILE         FILE.csv: rows theta_deg,phi_deg,exact,dipole,local,wrap, then
                       the --models columns, exact_error, exact_status (as lit's); wrap
                       is energy-conserving wrap shading (Sloan et al. 2010),
                       max(0, cos gamma + 1/2)/(3/2)^2 times the half-space's total
                       diffuse reflectance and the mean transmittance Tbar (what
                       `local` returns under uniform light); FILE.exr:
                       the --column's three channels (the material's r, g, b under the
                       environment's r, g, b; a grey medium under all three), linear float
    --column NAME      for EXR: exact (default), dipole, local, wrap or a --models column
    --source, --boundary, --diffusion, --exitance, --models, --tolerance
                       the exact column's model and the renderer columns, as for lit
    --help             this text

OUTPUT
    The exitance per unit radiance of the environment as given (uniform: radiance 1;
    sun: irradiance 1, so the values are lit's B/E0; rh01 and files: their radiance),
    with alpha' and the entry's Fresnel transmittance included, no exit factor. CSV '#'
    lines give the command, the medium, the environment and its orders, the model.

EXIT STATUS
    0 on success (the file written is named on stderr); 2 on invalid input, with a
    message naming the option, its value and the valid range, and nothing written; 1
    when the computation fails or the file cannot be written.
)";

namespace {

const std::vector<std::string> kValueOptions = {
    "sigma-s", "sigma-a", "eta",    "g",        "radius",    "material", "channel",
    "env",     "env-rotation", "width", "height", "out",   "column",   "source",
    "boundary", "diffusion", "exitance", "models", "sh-order", "tolerance"};

struct ResolvedEnv {
  std::vector<Medium> rgb;     // three media: the material's channels, or one medium thrice
  std::size_t channel = 0;     // the CSV's
  std::string material_note;
  double radius_mm = 0;
  Environment environment;
  std::string spec;
  double rotation_deg = 0;
  std::size_t width = 64, height = 32;
  std::string out, column = "exact";
  bool exr = false;
  LitOptions options;
  std::vector<RendererColumn> renderer;
};

std::size_t size_option(const Arguments& a, const char* name, std::size_t fallback) {
  const auto v = a.integer(name);
  if (!v) return fallback;
  if (*v < 2 || *v > 4096) throw ParameterError(name, static_cast<double>(*v), "[2, 4096]", "");
  return static_cast<std::size_t>(*v);
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

ResolvedEnv resolve(const Arguments& a) {
  ResolvedEnv r;
  const ResolvedMedium m = resolve_medium(a);  // validates the medium and radius
  r.radius_mm = m.radius_mm;
  r.material_note = m.material_note;
  if (const auto name = a.text("material")) {
    const Material* mat = find_material(*name);
    r.channel = channel_index(a.text("channel").value_or("r"));
    for (int c = 0; c < 3; ++c) {
      Medium ch = mat->channel(c);
      ch.eta = m.medium.eta;
      ch.g = m.medium.g;
      r.rgb.push_back(ch);
    }
    r.rgb[r.channel] = m.medium;  // with any --sigma-s/--sigma-a override
  } else {
    r.rgb.assign(3, m.medium);
  }
  r.width = size_option(a, "width", r.width);
  r.height = size_option(a, "height", r.height);
  const auto out = a.text("out");
  if (!out || out->empty()) throw UsageError("missing --out FILE.csv|FILE.exr");
  if (!ends_with(*out, ".csv") && !ends_with(*out, ".exr"))
    throw UsageError("--out: '" + *out + "' does not end in .csv or .exr");
  r.out = *out;
  r.exr = ends_with(*out, ".exr");
  r.column = a.text("column").value_or("exact");
  if (!r.exr && a.has("column")) throw UsageError("--column is for --out FILE.exr");
  if (const auto t = a.number("tolerance")) r.options.tolerance = *t;
  require_in_range("tolerance", r.options.tolerance, 1e-12, 1e-3, "");
  r.options.model = resolve_model(a);
  if (r.options.model.single_scattering)
    throw UsageError("--single-scattering: not computed under a distant light yet (issue #21)");
  r.renderer = resolve_renderer_columns(a);
  const ResolvedEnvironment e = resolve_environment(a);
  r.environment = e.environment;
  r.spec = e.spec;
  r.rotation_deg = e.rotation_deg;
  return r;
}

std::string csv_number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

bool write_csv_map(const ResolvedEnv& r, const std::vector<std::string>& args,
                   const EnvironmentMap& map, double seconds, std::string* why) {
  std::ofstream f(r.out, std::ios::binary);
  f << "# sss-explorer env: a sphere under an environment, the exact diffusion solution"
       " (arXiv 1010.2623) beside the dipole [JMLH01]\n";
  f << "# command: sss-explorer env " << quote_command_line(args) << "\n";
  const Medium& m = r.rgb[r.channel];
  f << "# medium: sigma_s'=" << format_number(m.sigma_s_per_mm)
    << " mm^-1, sigma_a=" << format_number(m.sigma_a_per_mm) << " mm^-1, eta="
    << format_number(m.eta) << ", g=" << format_number(m.g) << ", radius="
    << format_number(r.radius_mm) << " mm"
    << (r.material_note.empty() ? "" : " (" + r.material_note + ")") << "\n";
  if (r.options.model != SphereModel{})
    f << "# model: " << model_label(r.options.model) << " (" << model_description(r.options.model)
      << ")\n";
  f << "# environment: " << r.environment.description << "; channel " << "rgb"[r.channel]
    << (r.rotation_deg != 0 ? "; rotated " + format_number(r.rotation_deg) + " deg about +z" : "")
    << "\n";
  f << "# environment orders: smooth part to l=" << r.environment.lmax << ", "
    << r.environment.suns.size() << " sun(s) exactly as lit\n";
  f << "# map: " << map.width << "x" << map.height
    << " normals at pixel centres theta = (j + 1/2) 180/H, phi = -180 + (i + 1/2) 360/W; "
       "rows theta-major\n";
  f << "# units: exitance per unit environment radiance as given (sun: irradiance 1, "
       "lit's B/E0); alpha' and the entry's Fresnel transmittance included, no exit factor\n";
  std::size_t below = 0;
  for (std::size_t k = 0; k < map.values[0].size(); ++k)
    below += !(map.values[0][k] > map.errors[0][k]);
  f << "# below_error samples: " << below << " of " << map.values[0].size() << "\n";
  f << "# seconds: " << format_number(std::round(seconds * 1000) / 1000) << "\n";
  f << "theta_deg,phi_deg";
  for (const std::string& n : map.names) f << ',' << n;
  f << ",exact_error,exact_status\n";
  for (std::size_t k = 0; k < map.theta_deg.size(); ++k) {
    f << csv_number(map.theta_deg[k]) << ',' << csv_number(map.phi_deg[k]);
    for (const auto& col : map.values) f << ',' << csv_number(col[k]);
    f << ',' << csv_number(map.errors[0][k]) << ','
      << (map.values[0][k] > map.errors[0][k] ? "ok" : "below_error") << '\n';
  }
  f.close();
  if (!f) *why = "cannot write " + r.out;
  return static_cast<bool>(f);
}

bool write_exr_map(const ResolvedEnv& r, const std::vector<EnvironmentMap>& maps,
                   std::string* why) {
  const std::size_t col = static_cast<std::size_t>(
      std::find(maps[0].names.begin(), maps[0].names.end(), r.column) - maps[0].names.begin());
  std::vector<float> rgb(3 * maps[0].width * maps[0].height);
  for (std::size_t k = 0; k < rgb.size() / 3; ++k)
    for (int c = 0; c < 3; ++c) rgb[3 * k + c] = static_cast<float>(maps[c].values[col][k]);
  const char* message = nullptr;
  const int status = SaveEXR(rgb.data(), static_cast<int>(maps[0].width),
                             static_cast<int>(maps[0].height), 3, 0, r.out.c_str(), &message);
  if (status == TINYEXR_SUCCESS) return true;
  *why = "cannot write " + r.out + (message ? std::string(" (") + message + ")" : "");
  if (message) FreeEXRErrorMessage(message);
  return false;
}

}  // namespace

int run_env(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return guarded("env", err, [&] {
    const Arguments a(args, kValueOptions, {"help"});
    if (a.has("help")) {
      out << kEnvHelp;
      return 0;
    }
    const ResolvedEnv r = resolve(a);
    const auto start = std::chrono::steady_clock::now();
    std::vector<EnvironmentMap> maps;
    for (std::size_t c = 0; c < 3; ++c) {
      if (!r.exr && c != r.channel) {
        maps.emplace_back();
        continue;
      }
      maps.push_back(environment_map(r.environment, c,
                                     lit_zonal_columns(r.rgb[c], r.radius_mm, r.options, r.renderer),
                                     r.width, r.height));
    }
    const EnvironmentMap& shown = maps[r.channel];
    if (r.exr &&
        std::find(shown.names.begin(), shown.names.end(), r.column) == shown.names.end()) {
      std::string known;
      for (const std::string& n : shown.names) known += (known.empty() ? "" : ", ") + n;
      throw UsageError("--column: '" + r.column + "' is not one of " + known);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::string why;
    const bool ok = r.exr ? write_exr_map(r, maps, &why) : write_csv_map(r, args, shown, seconds, &why);
    if (!ok) {
      err << "sss-explorer env: " << why << "\n";
      return 1;
    }
    err << "sss-explorer env: wrote " << r.out << " (" << r.width << "x" << r.height << ", "
        << format_number(std::round(seconds * 1000) / 1000) << " s)\n";
    return 0;
  });
}

}  // namespace sss::cli
