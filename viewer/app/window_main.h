// The interactive window. Returns 3 when no window can be opened (no display).
#pragma once

#include <ostream>

namespace sss {
int run_window(std::ostream& err);
}
