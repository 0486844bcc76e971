// sss-explorer lut: Penner's pre-integrated skin table (Penner & Borshukov, GPU Pro 2,
// 2011) of a sphere under a distant light, B/E0 against N.L and curvature, per RGB
// channel, for the exact kernel, the dipole on the sphere or Penner's own ring integral,
// as EXR, 16-bit PNG or CSV with a JSON beside it.
#include <chrono>
#include <cmath>
#include <utility>

#include "arguments.h"
#include "command_support.h"
#include "commands.h"
#include "lighting/preintegrated_lut.h"
#include "band_factor_file.h"
#include "lut_file.h"
#include "materials.h"
#include "parameter_error.h"

namespace sss::cli {

const char* const kLutHelp = R"(NAME
    sss-explorer lut - Penner's pre-integrated skin table: B/E0 against N.L and curvature

SYNOPSIS
    sss-explorer lut (--material NAME | --sigma-s S[,S,S] --sigma-a A[,A,A]) [--eta E] [--g G]
                     --model exact|dipole|penner|best --out FILE.exr|FILE.png|FILE.csv
                     [--width W --height H] [--min-radius R --max-radius R]
                     [--tolerance T] [--backend cpu|opencl] [--precision double|float]
                     [--device N]
    sss-explorer lut ... --model exact|best|dipole --sh L --out FILE.exr|FILE.csv
                     [--height H] [--min-radius R --max-radius R]

DESCRIPTION
    The look-up table of pre-integrated skin shading (Penner & Borshukov, "Pre-Integrated
    Skin Shading", GPU Pro 2, 2011): for a sphere of radius R0 under a distant collimated
    light, the exitance per unit irradiance B/E0 of each RGB channel at the angle
    gamma = acos(N.L) from the light, tabulated against N.L (columns) and the curvature
    1/R0 (rows). A shader looks it up at u = N.L/2 + 1/2 and
    v = (1/R0 - 1/max-radius)/(1/min-radius - 1/max-radius).

    Models (all the same quantity, B/E0, dimensionless):
      exact   the exact sphere kernel: `sss-explorer lit`'s exact column,
              alpha' R0^2 Int R(theta) Ft(eta, mu_i) max(mu_i, 0) dOmega_i
      dipole  the paper's dipole on the sphere (3-D distances): lit's dipole column
      best    the exact kernel of the best model, beam/robin (the one closest to photon
              transport on the README's scoreboards): lit's exact column with
              --source beam --boundary robin; checked against `mc --light directional`
              by bench/lut_best_check.sh
      penner  Penner's ring integral of a planar profile, as he built it:
                D(theta, r) = Int q(cos(theta + x)) R(2 r sin(|x|/2)) dx
                              / Int R(2 r sin(|x|/2)) dx,   x in [-pi, pi]
              theta = acos(N.L), r = R0, R the planar dipole (eq. 5), q(mu) =
              mu Ft(eta, mu) for mu > 0 else 0 (the entering power; Penner's own q is
              the clamped cosine), times Jensen's total diffuse reflectance of the
              half-space alpha' (e^(-k z0) + e^(-k (z0 + 2 zb)))/2. So normalised its flat
              limit R0 -> inf is lit's `local` column, Ft(eta, N.L) max(N.L, 0) times
              that reflectance, exactly, and at N.L = 1 on a large sphere it is
              Ft(eta, 1) times it.
    exact and dipole are computed with one `lit` computation per row (every column's
    angle at once); penner by adaptive Gauss-Kronrod quadrature with breaks where the
    clamp starts and panels graded towards x = 0, where R peaks.

AXES
    Both at cell centres (texel centres):
      column i = 0 .. W-1:  N.L = -1 + (2 i + 1)/W          (column 0: the dark side)
      row j = 0 .. H-1:     1/R0 = c_min + (j + 1/2)(c_max - c_min)/H,
                            c_min = 1/max-radius, c_max = 1/min-radius
    uniform in curvature; row 0 is the flattest (largest radius) and is the first row in
    memory and the top row of the image. Every row's radius lies strictly between
    min-radius and max-radius.

SH BAND FACTORS (--sh L)
    For engines that light by spherical harmonics (issue #22): under an environment
    L = Sum L_lm Y_lm a sphere's exitance is Sum_l beta_l Sum_m L_lm Y_lm(n), beta_l =
    2 pi Int B(t) P_l(t) dt of the distant light's response B (`sss-explorer env`). --sh L
    writes beta_l(R0)/beta_l(inf) for l = 0..L (columns) on the same curvature rows, per
    channel: the factor by which band l of the flat surface's response changes with
    curvature. The JSON beside it gives the flat beta_l(inf), Lambert's A_l (pi, 2 pi/3,
    pi/4, 0, -pi/24, ...) and energy-conserving wrap shading's beta_l (w = 1/2). Where
    |beta_l(inf)| < 1e-3 beta_0(inf) (odd l >= 3) the ratio is ill-conditioned: written
    as 0 and listed ("ill_conditioned"). Models exact, best or dipole; CSV rows
    l,radius_mm,r,g,b or EXR (L + 1 wide); no PNG (factors may be negative).

OPTIONS
    --material NAME    a Jensen et al. 2001 material, its r, g, b coefficients and eta
                       (case-insensitive)
    --sigma-s LIST     reduced scattering, mm^-1, one value (grey) or r,g,b, in [0.01, 100]
    --sigma-a LIST     absorption, mm^-1, one value or r,g,b, in [0, 10]
    --eta E            relative refractive index, in [1, 2] (default: the material's, 1.3)
    --g G              Henyey-Greenstein anisotropy, in [0, 0.99] (default 0); the table's
                       models are diffusion models and see only sigma_s', so G is
                       recorded in the metadata and changes no value
    --model M          exact, dipole, penner or best
    --out FILE         FILE.exr (linear 32-bit float RGB), FILE.png (16-bit RGB, value
                       = code/65535 x png_scale, png_scale the table's maximum, given in
                       the JSON and the PNG's Comment) or FILE.csv (rows
                       n_dot_l,radius_mm,r,g,b after '#' metadata lines). FILE.json (the
                       same stem) is written beside it: axes, medium, eta, model,
                       normalisation, units, png_scale, and this command line.
    --width W          columns, in [2, 4096]; default 128
    --height H         rows, in [2, 4096]; default 64
    --min-radius R     mm, at least 1.01 z0 of every channel and below --max-radius;
                       default 2
    --max-radius R     mm, at most 1e4; default 200
    --tolerance T      relative accuracy where B is at least 1e-3 of its peak, in
                       [1e-12, 1e-3]; default 1e-7 (as for `lit`)
    --backend, --precision, --device
                       where exact and dipole sum their correction series, as for `lit`
    --help             this text

EXIT STATUS
    0 on success (the files written are named on stderr); 2 on invalid input, with a
    message naming the option, its value and the valid range, and nothing written; 1
    when the computation fails or a file cannot be written.
)";

namespace {

const std::vector<std::string> kValueOptions = {
    "material",   "sigma-s",    "sigma-a",   "eta",     "model",     "out",    "width",
    "height",     "min-radius", "max-radius", "tolerance", "backend", "precision", "device",
    "g",          "sh"};

// --material NAME (its three channels and η), or --sigma-s/--sigma-a lists of one value
// or three; --eta overrides either.
struct LutMedium {
  std::vector<Medium> rgb = std::vector<Medium>(3);
  std::string material;  // empty for explicit coefficients
};

LutMedium resolve_lut_medium(const Arguments& a) {
  LutMedium r;
  const bool coefficients = a.has("sigma-s") || a.has("sigma-a");
  if (const auto name = a.text("material")) {
    if (coefficients) throw UsageError("give --material or --sigma-s/--sigma-a, not both");
    const Material* m = find_material(*name);
    if (!m)
      throw UsageError("--material: unknown material '" + *name + "' (known: " +
                       material_names() + ")");
    for (int c = 0; c < 3; ++c) r.rgb[c] = m->channel(c);
    r.material = m->name;
  } else {
    if (!a.has("sigma-s") || !a.has("sigma-a"))
      throw UsageError("give --material NAME, or both --sigma-s and --sigma-a");
    const std::pair<const char*, double Medium::*> lists[] = {
        {"sigma-s", &Medium::sigma_s_per_mm}, {"sigma-a", &Medium::sigma_a_per_mm}};
    for (const auto& [option, field] : lists) {
      std::vector<double> v = a.number_list(option);
      if (v.size() == 1) v.assign(3, v[0]);
      if (v.size() != 3)
        throw UsageError(std::string("--") + option + " takes one value or three (r,g,b)");
      for (int c = 0; c < 3; ++c) r.rgb[c].*field = v[c];
    }
  }
  if (const auto eta = a.number("eta"))
    for (Medium& m : r.rgb) m.eta = *eta;
  // The table's models are diffusion models: they see only σs' (g is validated and kept
  // for the record, issue #21).
  if (const auto g = a.number("g"))
    for (Medium& m : r.rgb) m.g = *g;
  return r;
}

std::size_t size_option(const Arguments& a, const char* name, std::size_t fallback) {
  const auto v = a.integer(name);
  if (!v) return fallback;
  if (*v < static_cast<long long>(LutSpec::kMinSize) ||
      *v > static_cast<long long>(LutSpec::kMaxSize))
    throw ParameterError(name, static_cast<double>(*v),
                         "[" + std::to_string(LutSpec::kMinSize) + ", " +
                             std::to_string(LutSpec::kMaxSize) + "]",
                         "");
  return static_cast<std::size_t>(*v);
}

struct ResolvedLut {
  LutMedium medium;
  LutSpec spec;
  std::string out;
  ResolvedBackend backend;
};

ResolvedLut resolve(const Arguments& a) {
  ResolvedLut r;
  r.medium = resolve_lut_medium(a);
  const auto model = a.text("model");
  if (!model) throw UsageError(std::string("missing --model (") + lut_model_names() + ")");
  const auto parsed = parse_lut_model(*model);
  if (!parsed)
    throw UsageError("--model: '" + *model + "' is not one of " + lut_model_names());
  r.spec.model = *parsed;
  const auto out = a.text("out");
  if (!out || out->empty()) throw UsageError("missing --out FILE.exr|FILE.png|FILE.csv");
  if (!lut_format_for(*out))
    throw UsageError("--out: '" + *out + "' does not end in .exr, .png or .csv");
  r.out = *out;
  r.spec.width = size_option(a, "width", r.spec.width);
  r.spec.height = size_option(a, "height", r.spec.height);
  r.spec.min_radius_mm = a.number("min-radius").value_or(r.spec.min_radius_mm);
  r.spec.max_radius_mm = a.number("max-radius").value_or(r.spec.max_radius_mm);
  r.spec.tolerance = a.number("tolerance").value_or(r.spec.tolerance);
  r.backend = resolve_backend(a);
  validate_lut(r.medium.rgb, r.spec);  // ParameterError naming the option
  return r;
}

// lut --sh L: the band factors (lighting/band_factors.h) instead of the N.L table.
int run_band_factors(const std::vector<std::string>& args, const Arguments& a, std::ostream& err) {
  if (a.has("width"))
    throw UsageError("--width is for the N.L table; with --sh the columns are the orders l = 0..L");
  const LutMedium medium = resolve_lut_medium(a);
  BandFactorSpec spec;
  const auto model = a.text("model");
  if (!model) throw UsageError("missing --model (exact, best, dipole)");
  const auto parsed = parse_lut_model(*model);
  if (!parsed || *parsed == LutModel::penner)
    throw UsageError("--model: '" + *model + "' is not one of exact, best, dipole (with --sh)");
  spec.model = *parsed;
  const long long order = *a.integer("sh");
  if (order < 0 || order > 64) throw ParameterError("sh", double(order), "[0, 64]", "");
  spec.order = static_cast<int>(order);
  spec.height = size_option(a, "height", spec.height);
  spec.min_radius_mm = a.number("min-radius").value_or(spec.min_radius_mm);
  spec.max_radius_mm = a.number("max-radius").value_or(spec.max_radius_mm);
  spec.tolerance = a.number("tolerance").value_or(spec.tolerance);
  const auto out = a.text("out");
  if (!out || out->empty()) throw UsageError("missing --out FILE.exr|FILE.csv");
  const auto format = lut_format_for(*out);
  if (!format || *format == LutFormat::png)
    throw UsageError("--out: '" + *out + "' does not end in .exr or .csv (--sh: no PNG, factors "
                     "may be negative)");
  if (a.has("backend") || a.has("precision") || a.has("device"))
    throw UsageError("--sh runs on the CPU (no --backend, --precision, --device)");
  const auto start = std::chrono::steady_clock::now();
  const BandFactors table = band_factors(medium.rgb, spec);
  LutFileInfo info;
  info.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  info.command = "sss-explorer lut " + quote_command_line(args);
  info.material = medium.material;
  std::vector<std::string> written;
  std::string why;
  if (!write_band_factor_files(*out, table, info, &written, &why)) {
    err << "sss-explorer lut: " << why << "\n";
    return 1;
  }
  std::size_t ill = 0;
  for (char c : table.ill_conditioned) ill += c != 0;
  err << "sss-explorer lut: wrote " << written[0] << " and " << written[1] << " (orders 0.."
      << spec.order << " x " << spec.height << " radii, model " << lut_model_name(spec.model)
      << ", " << format_number(std::round(info.seconds * 1000) / 1000) << " s)\n";
  if (ill > 0)
    err << "sss-explorer lut: " << ill << " (order, channel) pairs have |beta_l(inf)| < 1e-3 "
        << "beta_0(inf) and are written as 0 (listed in the JSON)\n";
  return 0;
}

}  // namespace

int run_lut(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return guarded("lut", err, [&] {
    const Arguments a(args, kValueOptions, {"help"});
    if (a.has("help")) {
      out << kLutHelp;
      return 0;
    }
    if (a.has("sh")) return run_band_factors(args, a, err);
    const ResolvedLut r = resolve(a);
    const auto summer =
        choose_summer("lut", r.backend.backend, r.backend.precision, r.backend.device, err);
    const auto start = std::chrono::steady_clock::now();
    const PreintegratedLut lut = preintegrated_lut(r.medium.rgb, r.spec, summer.get());
    LutFileInfo info;
    info.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    info.command = "sss-explorer lut " + quote_command_line(args);
    info.material = r.medium.material;
    std::vector<std::string> written;
    std::string why;
    if (!write_lut_files(r.out, lut, info, &written, &why)) {
      err << "sss-explorer lut: " << why << "\n";
      return 1;
    }
    err << "sss-explorer lut: wrote " << written[0] << " and " << written[1] << " ("
        << lut.spec.width << "x" << lut.spec.height << ", model " << lut_model_name(r.spec.model)
        << ", max B/E0 " << format_number(lut.max_value()) << ", " << format_number(
               std::round(info.seconds * 1000) / 1000)
        << " s)\n";
    if (lut.below_error > 0)
      err << "sss-explorer lut: " << lut.below_error << " of " << lut.value.size()
          << " cells are not above their error estimate (at most "
          << format_number(lut.max_error()) << " B/E0) and are written as 0\n";
    return 0;
  });
}

}  // namespace sss::cli
