// The tables behind the CSV commands profile, lit and mc: each command computes a table
// (its '#' metadata lines and named columns) from the parsed arguments, and the CSV is that
// table printed. The command line and the Python module (python/) call the same functions,
// so they validate alike and give the same numbers.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "agreement_text.h"
#include "command_support.h"

namespace sss {
struct McEstimate;
}

namespace sss::cli {

class Arguments;

// One '#' line: `text` as printed after "# "; `key` names it ("medium", "series", "column
// pbd", ...); `values` are numbers the line shows rounded or not as key=value (mc's
// estimates, at full precision).
struct MetaLine {
  std::string key, text;
  std::vector<std::pair<std::string, double>> values;
};

// A column of numbers or (is_text) of words. Numbers are written by csv_number (the
// shortest text that reads back as the same double); with nan_empty, NaN is an empty cell
// (mc's columns: no sphere solution).
struct TableColumn {
  std::string name;
  bool is_text = false;
  std::vector<double> numbers;
  std::vector<std::string> texts;
  bool nan_empty = false;
};

struct CommandTable {
  std::vector<MetaLine> meta;
  std::vector<TableColumn> columns;
  bool fell_back = false;  // --backend opencl ran on the CPU (the log says why)

  std::size_t rows() const;
  // Adds `block`'s lines ("# label: ...\n" as command_support writes them), keyed by label.
  void add_lines(const std::string& block);
  void add(std::string key, std::string text,
           std::vector<std::pair<std::string, double>> values = {});
  void add_numbers(std::string name, std::vector<double> values, bool nan_empty = false);
  void add_texts(std::string name, std::vector<std::string> values);
};

// The Monte Carlo commands' columns mc<suffix> and mc_stderr<suffix> (values and standard
// errors of `estimates`), and their '# timing:' line ("<ran_on>: S s, P photons/s").
void add_mc_columns(CommandTable& table, const std::string& suffix,
                    const std::vector<McEstimate>& estimates, bool nan_empty = false);
void add_mc_timing(CommandTable& table, const std::string& ran_on, double seconds,
                   std::uint64_t photons);

// The CSV: "# " + each meta line, the header, one row per sample.
void write_csv(const CommandTable& table, std::ostream& out);

// The lines `profile` and `lit` begin with: the title, the command, the medium and derived
// quantities, the model (unless the paper's), the renderer columns.
CommandTable table_head(const std::string& title, const std::string& command,
                        const std::vector<std::string>& args, const ResolvedMedium& medium,
                        const MediumQuantities& quantities, const SphereModel& model,
                        const std::vector<RendererColumn>& renderer);

// Adds the '# below_error samples: N of M' line; returns the exact_status column: ok where
// exact exceeds exact_error (Profile::significant), else below_error.
std::vector<std::string> add_below_error(CommandTable& table, const std::vector<double>& exact,
                                         const std::vector<double>& exact_error);

// A computation that ran but failed (the series did not converge): exit status 1.
class ComputationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a table computation may use beyond its arguments: `log` receives what the command
// line prints on stderr (the OpenCL fallback, build logs); `cancel`, when set, makes the
// computation throw Cancelled (sphere_series.h) at its next check; `progress` gets mc's
// photons done.
struct TableContext {
  std::ostream* log = nullptr;
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;
};

// choose_summer (command_support.h) for --backend etc., its messages to the context's log.
std::unique_ptr<SeriesSummer> choose_summer(const std::string& command,
                                            const ResolvedBackend& backend,
                                            const TableContext& context);

using TableFunction = CommandTable (*)(const std::vector<std::string>& args,
                                       const Arguments& arguments, const TableContext& context);

// A table command's command line: --help prints `help`, else the table's CSV goes to `out`
// and the log to `err`; errors as guarded() reports them.
// The flags (options without a value) of a table command with these value options:
// "help", and "single-scattering" where the command takes a sphere model (--source).
std::vector<std::string> table_flags(const std::vector<std::string>& options);

int run_table_command(const std::string& command, const char* help,
                      const std::vector<std::string>& options, TableFunction table,
                      const std::vector<std::string>& args, TableContext context,
                      std::ostream& out, std::ostream& err);

// The value options of each command ("--help" is a flag of the command line only).
const std::vector<std::string>& profile_options();
const std::vector<std::string>& lit_options();
const std::vector<std::string>& mc_options();
const std::vector<std::string>& curvature_table_options();

// The tables. `args` is the argument vector `arguments` was parsed from (for the
// '# command' line). Bad input throws UsageError or ParameterError, as the command line
// reports them.
CommandTable profile_table(const std::vector<std::string>& args, const Arguments& arguments,
                           const TableContext& context);
CommandTable lit_table(const std::vector<std::string>& args, const Arguments& arguments,
                       const TableContext& context);
// curvature-table's C(s, kappa) as columns kappa_per_mm, distance_mm and one per channel
// (the Python module's; the command line writes CSV/EXR files instead).
CommandTable curvature_table_table(const std::vector<std::string>& args, const Arguments& arguments,
                                   const TableContext& context);
CommandTable mc_table(const std::vector<std::string>& args, const Arguments& arguments,
                      const TableContext& context);

}  // namespace sss::cli
