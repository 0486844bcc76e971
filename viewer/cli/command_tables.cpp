#include "command_tables.h"

#include "monte_carlo.h"
#include "parameter_error.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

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

void write_csv(const CommandTable& table, std::ostream& out) {
  std::string head;
  for (const MetaLine& m : table.meta) head.append("# ").append(m.text).push_back('\n');
  for (std::size_t k = 0; k < table.columns.size(); ++k)
    head.append(k ? "," : "").append(table.columns[k].name);
  head.push_back('\n');
  out << head;
  // The rows in blocks of kBlockRows: formatted on every hardware thread (the shortest form
  // costs ~80 ns a number, most of a long profile's time) while this thread writes the
  // finished ones in order, at most kRing blocks in flight. Each cell takes at most
  // kCsvNumberMax characters or its column's longest word, then ',' or '\n'.
  std::size_t row_max = 0;
  for (const TableColumn& c : table.columns) {
    std::size_t cell = kCsvNumberMax;
    for (const std::string& t : c.texts) cell = std::max(cell, t.size());
    row_max += cell + 1;
  }
  constexpr std::size_t kBlockRows = 512, kRing = 16;
  const std::size_t rows = table.rows(), n_blocks = (rows + kBlockRows - 1) / kBlockRows;
  std::vector<std::unique_ptr<char[]>> ring(std::min(kRing, n_blocks));  // not zeroed
  for (auto& buffer : ring) buffer.reset(new char[kBlockRows * row_max]);
  std::vector<std::size_t> used(ring.size()), formatted(ring.size(), n_blocks);
  auto format = [&](std::size_t block) {
    char* const begin = ring[block % ring.size()].get();
    char* p = begin;
    for (std::size_t i = block * kBlockRows, last = std::min(rows, i + kBlockRows); i < last; ++i) {
      for (const TableColumn& c : table.columns) {
        if (c.is_text) p = std::copy(c.texts[i].begin(), c.texts[i].end(), p);
        else if (!(c.nan_empty && std::isnan(c.numbers[i]))) p = put_csv_number(p, c.numbers[i]);
        *p++ = ',';
      }
      p[-1] = '\n';
    }
    used[block % ring.size()] = static_cast<std::size_t>(p - begin);
  };
  if (n_blocks <= 1) {  // one block: no threads
    if (n_blocks == 1) format(0), out.write(ring[0].get(), static_cast<std::streamsize>(used[0]));
    return;
  }
  std::mutex mutex;
  std::condition_variable changed;
  std::size_t written = 0;  // blocks written so far
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t b; (b = next.fetch_add(1)) < n_blocks;) {
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return b < written + ring.size(); });  // its slot is free
      }
      format(b);
      {
        std::lock_guard<std::mutex> lock(mutex);
        formatted[b % ring.size()] = b;
      }
      changed.notify_all();
    }
  };
  std::vector<std::thread> workers;
  for (unsigned t = 0; t < std::max(1u, std::thread::hardware_concurrency()); ++t)
    workers.emplace_back(work);
  for (std::size_t b = 0; b < n_blocks; ++b) {
    {
      std::unique_lock<std::mutex> lock(mutex);
      changed.wait(lock, [&] { return formatted[b % ring.size()] == b; });
    }
    out.write(ring[b % ring.size()].get(), static_cast<std::streamsize>(used[b % ring.size()]));
    {
      std::lock_guard<std::mutex> lock(mutex);
      written = b + 1;
    }
    changed.notify_all();
  }
  for (std::thread& t : workers) t.join();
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

std::vector<std::string> table_flags(const std::vector<std::string>& options) {
  std::vector<std::string> flags = {"help"};
  auto has = [&](const char* o) { return std::find(options.begin(), options.end(), o) != options.end(); };
  if (has("source")) flags.push_back("single-scattering");
  if (has("distances") && !has("photons")) flags.push_back("against-best");  // profile's
  return flags;
}

int run_table_command(const std::string& command, const char* help,
                      const std::vector<std::string>& options, TableFunction table,
                      const std::vector<std::string>& args, TableContext context,
                      std::ostream& out, std::ostream& err) {
  return guarded(command, err, [&] {
    const Arguments a(args, options, table_flags(options));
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

void add_mc_columns(CommandTable& table, const std::string& suffix,
                    const std::vector<McEstimate>& estimates, bool nan_empty) {
  std::vector<double> values, errors;
  for (const McEstimate& e : estimates) {
    values.push_back(e.value);
    errors.push_back(e.standard_error);
  }
  table.add_numbers("mc" + suffix, std::move(values), nan_empty);
  table.add_numbers("mc_stderr" + suffix, std::move(errors), nan_empty);
}

void add_mc_timing(CommandTable& table, const std::string& ran_on, double seconds,
                   std::uint64_t photons) {
  char text[160];
  std::snprintf(text, sizeof text, "%.4g s, %.4g photons/s", seconds, double(photons) / seconds);
  table.add("timing", ran_on + ": " + text,
            {{"seconds", seconds}, {"photons_per_second", double(photons) / seconds}});
}

}  // namespace sss::cli
