// The sss-explorer command line: subcommands write to `out` only when they succeed;
// errors go to `err` and give a non-zero status.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace sss::cli {

// args excludes the program name.
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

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

}  // namespace sss::cli
