// The command lines behind the explorer's view (issue #24): `profile` per channel at the
// curves' own distances, `lit` at the lit table's angles (under the distant light), and
// `render` for the sphere, each with every option the view depends on.
#pragma once

#include <string>
#include <vector>

#include "app/explorer_compute.h"

namespace sss {

struct ViewCommand {
  std::string what;     // "profile, red channel", "render"
  std::string command;  // shell-quoted, starting "sss-explorer "
};

// `render`'s options for the view's sphere (no size or path): the command panel's, and what
// `render --session` reads a session as.
std::vector<std::string> render_arguments(const ui::ExplorerParams& params);

std::vector<ViewCommand> view_commands(const ui::ExplorerParams& params, const ComputeResult* shown);

}  // namespace sss
