// Quoting text for the command lines and JSON files the program writes.
#pragma once

#include <string>

namespace sss {

// One shell word: as it is when plain, else in single quotes.
std::string shell_quote(const std::string& word);
// A JSON string literal, quotes included.
std::string json_string(const std::string& text);

}  // namespace sss
