// The sss-explorer command line: subcommands write to `out` only when they succeed;
// errors go to `err` and give a non-zero status.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace sss::cli {

// args excludes the program name.
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

using CommandFunction = int (*)(const std::vector<std::string>&, std::ostream&, std::ostream&);

struct Command {
  const char* name;
  CommandFunction run;
  const char* const* help;  // null: no manual page
};

// The commands that render (GL, OSMesa, GLFW, ImGui): render, screenshot, export, figure,
// bench, and "window", the main job. They live in sss_cli_gl (rendering_commands.cpp), which
// the sss-explorer binary loads as a module (lib/sss-explorer-gl.so, or $SSS_GL_MODULE) the
// first time one of them runs; a program that links sss_cli_gl itself (the tests) hands its
// table over with use_rendering_commands.
const std::vector<Command>& rendering_commands();  // sss_cli_gl
void use_rendering_commands(const std::vector<Command>& table);

// The main job: the window, or where there is no display, a headless screenshot.
int run_main_job(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

int run_profile(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_screenshot(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_sweep(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_export(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_render(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_bench(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_figure(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_mc(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_lit(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_lut(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_env(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_curvature_table(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_devices(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

extern const char* const kProfileHelp;
extern const char* const kMainHelp;
extern const char* const kRenderHelp;
extern const char* const kScreenshotHelp;
extern const char* const kExportHelp;
extern const char* const kSweepHelp;
extern const char* const kBenchHelp;
extern const char* const kFigureHelp;
extern const char* const kMcHelp;
extern const char* const kLitHelp;
extern const char* const kLutHelp;
extern const char* const kEnvHelp;
extern const char* const kCurvatureTableHelp;

}  // namespace sss::cli
