#include "arguments.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace sss::cli {

Arguments::Arguments(const std::vector<std::string>& args,
                     const std::vector<std::string>& value_options,
                     const std::vector<std::string>& flags) {
  auto known = [](const std::vector<std::string>& list, const std::string& name) {
    return std::find(list.begin(), list.end(), name) != list.end();
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + arg + "'");
    std::string name = arg.substr(2), value;
    const auto eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    if (known(flags, name)) {
      if (inline_value) throw UsageError("--" + name + " takes no value");
    } else if (known(value_options, name)) {
      if (!inline_value) {
        if (i + 1 >= args.size()) throw UsageError("--" + name + " needs a value");
        value = args[++i];
      }
    } else {
      throw UsageError("unknown option --" + name);
    }
    if (values_.count(name)) throw UsageError("--" + name + " given twice");
    values_[name] = value;
  }
}

std::optional<std::string> Arguments::text(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

double parse_number(const std::string& text, const std::string& option) {
  if (text == "inf" || text == "infinity" || text == "∞") return INFINITY;
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  const bool complete = end != begin && *end == '\0';
  // strtod also takes leading blanks, "nan" and hex floats: refuse them.
  if (!complete || std::isnan(value) || text.find_first_of("xX \t\n") != std::string::npos)
    throw UsageError(option + ": '" + text + "' is not a number");
  if (errno == ERANGE && std::isinf(value))
    throw UsageError(option + ": '" + text + "' overflows a double");
  if (errno == ERANGE)  // underflow: 1e-400 would silently become 0 or lose digits
    throw UsageError(option + ": '" + text + "' is too small to represent in double");
  return value + 0.0;  // −0 reads as 0
}

std::optional<double> Arguments::number(const std::string& name) const {
  const auto t = text(name);
  if (!t) return std::nullopt;
  return parse_number(*t, "--" + name);
}

std::optional<long long> Arguments::integer(const std::string& name) const {
  const auto t = text(name);
  if (!t) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(t->c_str(), &end, 10);
  if (t->empty() || *end != '\0' || errno == ERANGE)
    throw UsageError("--" + name + ": '" + *t + "' is not an integer");
  return value;
}

std::vector<double> Arguments::number_list(const std::string& name) const {
  std::vector<double> out;
  const auto t = text(name);
  if (!t) return out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = t->find(',', start);
    out.push_back(parse_number(t->substr(start, comma - start), "--" + name));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string quote_command_line(const std::vector<std::string>& args) {
  std::string out;
  for (const std::string& a : args) {
    if (!out.empty()) out += ' ';
    const bool plain = !a.empty() && a.find_first_not_of(
        "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_=.,+/:") ==
        std::string::npos;
    if (plain) {
      out += a;
    } else {
      out += '\'';
      for (char ch : a) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
      out += '\'';
    }
  }
  return out;
}

}  // namespace sss::cli
