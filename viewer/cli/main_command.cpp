#include "commands.h"

#include "opencl_series.h"

#include <dlfcn.h>
#include <unistd.h>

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
    sss-explorer [--session FILE]      the explorer window (with a saved session); with no
                                       display, a headless screenshot of it
    sss-explorer render [options]      the split shaded sphere to a PNG, headless (OSMesa)
    sss-explorer screenshot [options]  the whole explorer window to a PNG, headless
    sss-explorer export [options]      the figure: plot PNG, data CSV, parameters JSON
    sss-explorer sweep [options]       the whole domain on a grid: NaN/Inf, bounds, error
    sss-explorer bench [options]       speed against error, beside a naive baseline
    sss-explorer figure NAME [options] the paper's figures and the curvature map
    sss-explorer mc [options]          Monte Carlo photon transport beside both models
    sss-explorer env [options]         the sphere under an environment (uniform, a sun,
                                       RH01's, a sky, an HDR image): exitance map
    sss-explorer curvature-table [options]
                                       the curvature correction of the planar profile
                                       over distance and curvature, for renderers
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

namespace {

// Every command in the order `help` lists them; `rendering` ones are in the GL module.
struct CommandName {
  const char* name;
  bool rendering;
};
constexpr CommandName kCommandNames[] = {
    {"profile", false}, {"lit", false}, {"render", true}, {"screenshot", true},
    {"export", true},   {"sweep", false}, {"bench", true}, {"figure", true},
    {"mc", false},      {"lut", false}, {"env", false}, {"curvature-table", false},
    {"devices", false}};

const std::vector<Command>& computing_commands() {
  static const std::vector<Command> table = {
      {"profile", run_profile, &kProfileHelp}, {"lit", run_lit, &kLitHelp},
      {"sweep", run_sweep, &kSweepHelp},       {"mc", run_mc, &kMcHelp},
      {"lut", run_lut, &kLutHelp},             {"env", run_env, &kEnvHelp},
      {"curvature-table", run_curvature_table, &kCurvatureTableHelp},
      {"devices", run_devices, nullptr},
  };
  return table;
}

const std::vector<Command>* g_rendering_commands = nullptr;

// The GL module: $SSS_GL_MODULE, else lib/ beside the binary's bin/, else the build tree's.
std::string rendering_module_path() {
  if (const char* path = std::getenv("SSS_GL_MODULE"); path && *path) return path;
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    const std::string binary(exe, static_cast<std::size_t>(n));
    const std::string beside =
        binary.substr(0, binary.rfind('/')) + "/../lib/sss-explorer-gl.so";
    if (access(beside.c_str(), R_OK) == 0) return beside;
  }
  return SSS_GL_MODULE_BUILD_PATH;
}

// The rendering commands, loading the module the first time; null with `why`.
const std::vector<Command>* rendering_command_table(std::string* why) {
  if (g_rendering_commands) return g_rendering_commands;
  const std::string path = rendering_module_path();
  void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!module) {
    *why = "cannot load the rendering module: " + std::string(dlerror());
    return nullptr;
  }
  using Entry = const std::vector<Command>* (*)();
  const auto entry = reinterpret_cast<Entry>(dlsym(module, "sss_rendering_commands"));
  if (!entry) {
    *why = "the rendering module " + path + " has no sss_rendering_commands";
    return nullptr;
  }
  g_rendering_commands = entry();
  return g_rendering_commands;
}

const Command* computing_command(const std::string& name) {
  for (const Command& c : computing_commands())
    if (name == c.name) return &c;
  return nullptr;
}

bool is_rendering_command(const std::string& name) {
  if (name == "window") return true;
  for (const CommandName& c : kCommandNames)
    if (c.rendering && name == c.name) return true;
  return false;
}

// The command `name` (null when unknown or its module cannot be loaded, with `why`).
const Command* find_command(const std::string& name, std::string* why) {
  if (const Command* c = computing_command(name)) return c;
  if (!is_rendering_command(name)) return nullptr;
  const std::vector<Command>* table = rendering_command_table(why);
  if (!table) return nullptr;
  for (const Command& c : *table)
    if (name == c.name) return &c;
  *why = "the rendering module lacks the command '" + name + "'";
  return nullptr;
}

// The names, or only those with a manual page (every rendering command has one).
std::string command_names(bool with_help_only) {
  std::string names;
  for (const CommandName& c : kCommandNames) {
    const Command* computing = computing_command(c.name);
    if (with_help_only && !c.rendering && !(computing && computing->help)) continue;
    names += (names.empty() ? "" : ", ") + std::string(c.name);
  }
  return names;
}

}  // namespace

void use_rendering_commands(const std::vector<Command>& table) { g_rendering_commands = &table; }

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const std::string command = args.empty() ? "window" : args[0];
  const std::vector<std::string> rest(args.empty() ? args.begin() : args.begin() + 1, args.end());
  std::string why;
  if (command == "help" || command == "--help" || command == "-h") {
    if (rest.empty()) {
      out << kMainHelp;
      return 0;
    }
    const Command* c = rest[0] == "window" ? nullptr : find_command(rest[0], &why);
    if (c && c->help) {
      out << *c->help;
      return 0;
    }
    if (!why.empty()) {
      err << "sss-explorer help " << rest[0] << ": " << why << "\n";
      return 1;
    }
    err << "sss-explorer help: unknown command '" << rest[0] << "' (commands: "
        << command_names(true) << ")\n";
    return 2;
  }
  if (command == "--session") {  // the window (or its headless screenshot) with a session
    if (const Command* c = find_command("window", &why)) return c->run(args, out, err);
  }
  if (const Command* c = find_command(command, &why)) return c->run(rest, out, err);
  if (!why.empty()) {
    err << "sss-explorer " << command << ": " << why << "\n";
    return 1;
  }
  err << "sss-explorer: unknown command '" << command << "' (commands: " << command_names(false)
      << ", help)\n";
  return 2;
}

}  // namespace sss::cli
