#include "command_tables.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <cstdio>
#include <sstream>

#include "arguments.h"
#include "command_support.h"
#include "numerics/parallel_for.h"

namespace sss::cli {

std::size_t CommandTable::rows() const {
  if (columns.empty()) return 0;
  const TableColumn& c = columns.front();
  return c.is_text ? c.texts.size() : c.numbers.size();
}

void CommandTable::add_lines(const std::string& block) {
  std::istringstream in(block);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("# ", 0) == 0) line.erase(0, 2);
    const std::size_t colon = line.find(':');
    add(colon == std::string::npos ? line : line.substr(0, colon), line);
  }
}

void CommandTable::add(std::string key, std::string text,
                       std::vector<std::pair<std::string, double>> values) {
  meta.push_back({std::move(key), std::move(text), std::move(values)});
}

void CommandTable::add_numbers(std::string name, std::vector<double> values, bool nan_empty) {
  TableColumn c;
  c.name = std::move(name);
  c.numbers = std::move(values);
  c.nan_empty = nan_empty;
  columns.push_back(std::move(c));
}

void CommandTable::add_texts(std::string name, std::vector<std::string> values) {
  TableColumn c;
  c.name = std::move(name);
  c.is_text = true;
  c.texts = std::move(values);
  columns.push_back(std::move(c));
}

void write_csv(const CommandTable& table, std::ostream& out) {
  std::string head;
  for (const MetaLine& m : table.meta) head.append("# ").append(m.text).push_back('\n');
  for (std::size_t k = 0; k < table.columns.size(); ++k)
    head.append(k ? "," : "").append(table.columns[k].name);
  head.push_back('\n');
  out << head;
  // The rows in blocks, formatted on every hardware thread (the shortest form costs ~70 ns
  // a number, most of a long profile's time) and written in order. Each cell takes at most
  // kCsvNumberMax characters or its column's longest word, then ',' or '\n'.
  std::size_t row_max = 0;
  for (const TableColumn& c : table.columns) {
    std::size_t cell = kCsvNumberMax;
    for (const std::string& t : c.texts) cell = std::max(cell, t.size());
    row_max += cell + 1;
  }
  constexpr std::size_t kBlockRows = 512, kBlocksPerRound = 8;  // ~1 MB in flight
  std::vector<std::unique_ptr<char[]>> blocks(kBlocksPerRound);   // not zeroed: written first
  std::vector<std::size_t> used(kBlocksPerRound);
  const std::size_t rows = table.rows();
  for (std::size_t round = 0; round < rows; round += kBlockRows * kBlocksPerRound) {
    const std::size_t n_blocks =
        std::min(kBlocksPerRound, (rows - round + kBlockRows - 1) / kBlockRows);
    parallel_for(n_blocks, [&](std::size_t b) {
      const std::size_t first = round + b * kBlockRows;
      const std::size_t last = std::min(rows, first + kBlockRows);
      if (!blocks[b]) blocks[b].reset(new char[kBlockRows * row_max]);
      char* const begin = blocks[b].get();
      char* p = begin;
      for (std::size_t i = first; i < last; ++i) {
        for (const TableColumn& c : table.columns) {
          if (c.is_text) p = std::copy(c.texts[i].begin(), c.texts[i].end(), p);
          else if (!(c.nan_empty && std::isnan(c.numbers[i]))) p = put_csv_number(p, c.numbers[i]);
          *p++ = ',';
        }
        p[-1] = '\n';
      }
      used[b] = static_cast<std::size_t>(p - begin);
    });
    for (std::size_t b = 0; b < n_blocks; ++b) out.write(blocks[b].get(), used[b]);
  }
}

CommandTable table_head(const std::string& title, const std::string& command,
                        const std::vector<std::string>& args, const ResolvedMedium& medium,
                        const MediumQuantities& quantities, const SphereModel& model,
                        const std::vector<RendererColumn>& renderer) {
  CommandTable t;
  t.add("title", title);
  t.add("command", "command: sss-explorer " + command + " " + quote_command_line(args));
  std::ostringstream lines;
  write_medium_lines(medium, quantities, lines);
  if (model != SphereModel{}) write_model_line(model, lines);
  write_renderer_lines(renderer, lines);
  t.add_lines(lines.str());
  return t;
}

std::vector<std::string> add_below_error(CommandTable& table, const std::vector<double>& exact,
                                         const std::vector<double>& exact_error) {
  std::vector<std::string> status;
  std::size_t unresolved = 0;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    const bool significant = exact[i] > exact_error[i];
    status.push_back(significant ? "ok" : "below_error");
    unresolved += !significant;
  }
  table.add("below_error",
            "below_error samples: " + std::to_string(unresolved) + " of " +
                std::to_string(exact.size()),
            {{"count", double(unresolved)}, {"total", double(exact.size())}});
  return status;
}

std::unique_ptr<SeriesSummer> choose_summer(const std::string& command,
                                            const ResolvedBackend& backend,
                                            const TableContext& context) {
  std::ostringstream discarded;
  return choose_summer(command, backend.backend, backend.precision, backend.device,
                       context.log ? *context.log : discarded);
}

int run_table_command(const std::string& command, const char* help,
                      const std::vector<std::string>& options, TableFunction table,
                      const std::vector<std::string>& args, TableContext context,
                      std::ostream& out, std::ostream& err) {
  return guarded(command, err, [&] {
    const Arguments a(args, options, {"help"});
    if (a.has("help")) {
      out << help;
      return 0;
    }
    context.log = &err;
    // The table is complete before the first byte is written: bad input or a failed
    // computation prints nothing on stdout.
    const CommandTable t = table(args, a, context);
    write_csv(t, out);
    out.flush();
    if (out) return 0;
    err << "sss-explorer " << command << ": cannot write the output\n";
    return 1;
  });
}

}  // namespace sss::cli
