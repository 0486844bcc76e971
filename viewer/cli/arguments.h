// A small command-line reader: `--name value` or `--name=value`, every option known in
// advance, numbers parsed strictly, errors that name the option and the bad text.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sss::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Arguments {
 public:
  // value_options take a value; flags do not. Anything else is a UsageError.
  Arguments(const std::vector<std::string>& args, const std::vector<std::string>& value_options,
            const std::vector<std::string>& flags);

  bool has(const std::string& name) const { return values_.count(name) != 0; }
  std::optional<std::string> text(const std::string& name) const;
  std::optional<double> number(const std::string& name) const;  // accepts "inf"
  std::optional<long long> integer(const std::string& name) const;
  std::vector<double> number_list(const std::string& name) const;  // comma separated

 private:
  std::map<std::string, std::string> values_;
};

// Strict parse of one number; `option` names the source in the message.
double parse_number(const std::string& text, const std::string& option);

// The command line as one shell-safe string, for metadata that regenerates the output.
std::string quote_command_line(const std::vector<std::string>& args);

}  // namespace sss::cli
