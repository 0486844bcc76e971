#include "commands.h"

namespace sss::cli {

const char* const kMainHelp = R"(NAME
    sss-explorer - subsurface-scattering reflectance of translucent spheres

SYNOPSIS
    sss-explorer profile [options]     exact sphere solution beside the dipole, as CSV
    sss-explorer help [COMMAND]        this text, or a command's options

DESCRIPTION
    Evaluates the exact diffusion-theory reflectance of a sphere (arXiv 1010.2623, a
    Legendre series of modified Bessel functions, with the sign of its image series
    fixed) beside the dipole model of Jensen et al. 2001. Reflectance is the radiant
    exitance per unit source power, R = -D dPhi/dn, in mm^-2 (the paper's eq. (5)
    convention); Jensen's R_d is the reduced albedo times it.

    Run `sss-explorer help profile` for the options of a command.
)";

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.empty()) {
    err << kMainHelp;
    return 2;
  }
  const std::string& command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (command == "profile") return run_profile(rest, out, err);
  if (command == "help" || command == "--help" || command == "-h") {
    if (rest.empty()) {
      out << kMainHelp;
    } else if (rest[0] == "profile") {
      out << kProfileHelp;
    } else {
      err << "sss-explorer help: unknown command '" << rest[0] << "' (commands: profile)\n";
      return 2;
    }
    return 0;
  }
  err << "sss-explorer: unknown command '" << command
      << "' (commands: profile, help)\n";
  return 2;
}

}  // namespace sss::cli
