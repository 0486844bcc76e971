// What the commands share: the OpenCL-or-CPU choice with its fallback message, and the
// mapping of exceptions to messages and exit codes (2 bad input, 1 failed computation).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <ostream>
#include <string>

#include "monte_carlo_ellipsoid.h"

#include "medium.h"
#include "renderer/renderer_models.h"
#include "series_summer.h"
#include "sphere/sphere_model.h"

namespace sss::cli {

class Arguments;

// One channel's medium and radius as `profile` and `lit` take them: --material NAME
// [--channel r|g|b], overridden by --sigma-s/--sigma-a/--eta, and --radius (validated).
struct ResolvedMedium {
  Medium medium;
  std::string material_note;  // "Skin1 channel r", or empty
  double radius_mm = 0;
};
ResolvedMedium resolve_medium(const Arguments& a);
// --shape ellipsoid:A,B,C (mm): UsageError naming what is wrong (mc_ellipsoid.cpp).
Ellipsoid parse_ellipsoid(const std::string& spec);

// --channel r|g|b (either case) as 0, 1, 2; UsageError otherwise.
int channel_index(const std::string& channel);

// --backend cpu|opencl, --precision double|float, --device N, checked against each other.
struct ResolvedBackend {
  std::string backend = "cpu", precision = "double";
  int device = -1;
};
ResolvedBackend resolve_backend(const Arguments& a);

// --source point|beam and --boundary extrapolated|robin: the exact sphere solution of
// `profile`, `lit` and `mc` (sphere/sphere_model.h); the paper's point/extrapolated when
// neither is given.
SphereModel resolve_model(const Arguments& a);

// --models LIST: renderer models (renderer/renderer_models.h) as comma-separated names, pbd,
// burley, directional-dipole, or 'all'; their columns in that order (none without it).
std::vector<RendererColumn> resolve_renderer_columns(const Arguments& a);

// One '# column NAME:' line per renderer column, saying what it is.
void write_renderer_lines(const std::vector<RendererColumn>& columns, std::ostream& out);

// The '# model:' metadata line: "# model: beam/robin (beam of sources ...; ...)".
void write_model_line(const SphereModel& m, std::ostream& out);

// The '# medium:' and '# derived:' metadata lines of the CSV commands.
void write_medium_lines(const ResolvedMedium& r, const MediumQuantities& q, std::ostream& out);

// Writes a command's whole output at once (built in a buffer, so that nothing reaches
// stdout unless everything succeeded); 0, or 1 with a message when it cannot be written.
int write_output(const std::string& command, const std::string& text, std::ostream& out,
                 std::ostream& err);

// A CSV number: the shortest text that reads back as the same double (std::to_chars:
// "0.1", "1e-05", "inf", "nan").
std::string csv_number(double v);
// The same, written at `at`, which has room for kCsvNumberMax characters; returns the end.
// The longest shortest form is 24 characters, "-2.2250738585072014e-308".
constexpr std::size_t kCsvNumberMax = 32;
char* put_csv_number(char* at, double v);

// The option that sets a core parameter, for messages ("sigma_s" -> "--sigma-s").
std::string option_for(const std::string& parameter);

// Null for the CPU; for "opencl" the device's summer, or null after saying on `err` why
// the CPU path runs instead. Build options and logs go to `err`.
std::unique_ptr<SeriesSummer> choose_summer(const std::string& command, const std::string& backend,
                                            const std::string& precision, int device,
                                            std::ostream& err);

// Replaces section `name` of the README at `readme` by `body` (readme_section.h); a
// UsageError naming --readme when the file cannot be read or lacks the markers.
void rewrite_readme_section(const std::string& readme, const std::string& name,
                            const std::string& body);

// Runs `body`; a UsageError or ParameterError becomes "sss-explorer COMMAND: message" and
// status 2, any other exception status 1.
int guarded(const std::string& command, std::ostream& err, const std::function<int()>& body);

}  // namespace sss::cli
