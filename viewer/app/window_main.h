// The interactive window. Returns 3 when no window can be opened (no display).
#pragma once

#include <ostream>

namespace sss {
struct Session;
// `session`, when given, is applied to the window before its first frame.
int run_window(std::ostream& err, const Session* session = nullptr);
}
