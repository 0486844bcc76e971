#include "commands.h"

#include "app/window_main.h"
#include "opencl_series.h"

#include <cstdlib>
#include <string>
#include <vector>

namespace sss::cli {

const char* const kMainHelp = R"(NAME
    sss-explorer - subsurface-scattering reflectance of translucent spheres

SYNOPSIS
    sss-explorer profile [options]     exact sphere solution beside the dipole, as CSV
    sss-explorer lit [options]         the sphere under a distant light: exitance
                                       against the angle from the light, as CSV
    sss-explorer lut [options]         Penner's pre-integrated skin table (N.L against
                                       curvature, per channel) as EXR, PNG or CSV
    sss-explorer                       the explorer window; with no display, a headless
                                       screenshot of it (the path is printed)
    sss-explorer render [options]      the split shaded sphere to a PNG, headless (OSMesa)
    sss-explorer screenshot [options]  the whole explorer window to a PNG, headless
    sss-explorer export [options]      the figure: plot PNG, data CSV, parameters JSON
    sss-explorer sweep [options]       the whole domain on a grid: NaN/Inf, bounds, error
    sss-explorer bench [options]       speed against error, beside a naive baseline
    sss-explorer figure NAME [options] the paper's figures and the curvature map
    sss-explorer mc [options]          Monte Carlo photon transport beside both models
    sss-explorer devices               the OpenCL devices, with their indices
    sss-explorer help [COMMAND]        this text, or a command's options

DESCRIPTION
    Evaluates the exact diffusion-theory reflectance of a sphere (arXiv 1010.2623, a
    Legendre series of modified Bessel functions, with the sign of its image series
    fixed) beside the dipole model of Jensen et al. 2001. Reflectance is the radiant
    exitance per unit source power, R = -D dPhi/dn, in mm^-2 (the paper's eq. (5)
    convention); Jensen's R_d is the reduced albedo times it.

    Run `sss-explorer help profile` for the options of a command.
)";

int run_devices(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (!args.empty()) {
    err << "sss-explorer devices: takes no arguments\n";
    return 2;
  }
  std::string error;
  const std::vector<OpenClDevice> devices = opencl_devices(&error);
  if (devices.empty()) {
    err << "sss-explorer devices: " << error << "\n";
    return 1;
  }
  out << "index,platform,device,type,compute_units,fp64,version\n";
  for (const OpenClDevice& d : devices)
    out << d.index << ',' << d.platform << ',' << d.name << ',' << d.type << ','
        << d.compute_units << ',' << (d.fp64 ? "yes" : "no") << ',' << d.version << '\n';
  return 0;
}

// No command: the window, or where there is no display, a headless screenshot.
int run_main_job(std::ostream& out, std::ostream& err) {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((display && *display) || (wayland && *wayland)) {
    const int status = run_window(err);
    if (status != 3) return status;
  }
  const std::string path = "sss-explorer-screenshot.png";
  err << "sss-explorer: no display; rendering the explorer headless instead\n";
  return run_screenshot({"--material", "Skin1", "--radius", "10", "--width", "1400",
                         "--height", "880", "--out", path},
                        out, err);
}

namespace {

using CommandFunction = int (*)(const std::vector<std::string>&, std::ostream&, std::ostream&);

struct Command {
  const char* name;
  CommandFunction run;
  const char* const* help;  // null: no manual page
};

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"profile", run_profile, &kProfileHelp}, {"lit", run_lit, &kLitHelp},
      {"render", run_render, &kRenderHelp},    {"screenshot", run_screenshot, &kScreenshotHelp},
      {"export", run_export, &kExportHelp},    {"sweep", run_sweep, &kSweepHelp},
      {"bench", run_bench, &kBenchHelp},       {"figure", run_figure, &kFigureHelp},
      {"mc", run_mc, &kMcHelp},                {"lut", run_lut, &kLutHelp},
      {"devices", run_devices, nullptr},
  };
  return table;
}

std::string command_names(bool with_help_only) {
  std::string names;
  for (const Command& c : commands()) {
    if (with_help_only && !c.help) continue;
    names += (names.empty() ? "" : ", ") + std::string(c.name);
  }
  return names;
}

}  // namespace

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.empty()) return run_main_job(out, err);
  const std::string& command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  for (const Command& c : commands())
    if (command == c.name) return c.run(rest, out, err);
  if (command == "help" || command == "--help" || command == "-h") {
    if (rest.empty()) {
      out << kMainHelp;
      return 0;
    }
    for (const Command& c : commands()) {
      if (rest[0] == c.name && c.help) {
        out << *c.help;
        return 0;
      }
    }
    err << "sss-explorer help: unknown command '" << rest[0] << "' (commands: "
        << command_names(true) << ")\n";
    return 2;
  }
  err << "sss-explorer: unknown command '" << command << "' (commands: " << command_names(false)
      << ", help)\n";
  return 2;
}

}  // namespace sss::cli
