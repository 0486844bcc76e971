#include "command_tables.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "arguments.h"
#include "command_support.h"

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

std::string csv_text(const CommandTable& table) {
  std::string text;
  for (const MetaLine& m : table.meta) text.append("# ").append(m.text).append(1, '\n');
  for (std::size_t k = 0; k < table.columns.size(); ++k)
    text.append(k ? "," : "").append(table.columns[k].name);
  text.append(1, '\n');
  const std::size_t rows = table.rows();
  text.reserve(text.size() + rows * table.columns.size() * 24);  // 24: the longest number
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t k = 0; k < table.columns.size(); ++k) {
      const TableColumn& c = table.columns[k];
      if (k) text.append(1, ',');
      if (c.is_text) text.append(c.texts[i]);
      else if (!(c.nan_empty && std::isnan(c.numbers[i]))) append_csv_number(text, c.numbers[i]);
    }
    text.append(1, '\n');
  }
  return text;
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
    return write_output(command, csv_text(table(args, a, context)), out, err);
  });
}

}  // namespace sss::cli
