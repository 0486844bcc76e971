// The commands that render, and the main job: the GL half of the command line.
#include <optional>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/window_main.h"
#include "commands.h"
#include "app/session.h"

namespace sss::cli {

int run_main_job(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  // `sss-explorer --session FILE` (or `window --session FILE`): the window with a session.
  std::optional<Session> session;
  if (!args.empty()) {
    if (args.size() != 2 || args[0] != "--session") {
      err << "sss-explorer: the window takes only --session FILE\n";
      return 2;
    }
    try {
      session = read_session(args[1]);
    } catch (const SessionError& e) {
      err << "sss-explorer: " << e.what() << "\n";
      return 2;
    }
  }
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((display && *display) || (wayland && *wayland)) {
    const int status = run_window(err, session ? &*session : nullptr);
    if (status != 3) return status;
  }
  const std::string path = "sss-explorer-screenshot.png";
  err << "sss-explorer: no display; rendering the explorer headless instead\n";
  if (session)
    return run_screenshot({"--session", args[1], "--width", "1400", "--height", "880", "--out", path}, out, err);
  return run_screenshot({"--material", "Skin1", "--radius", "10", "--width", "1400",
                         "--height", "880", "--out", path},
                        out, err);
}

const std::vector<Command>& rendering_commands() {
  static const std::vector<Command> table = {
      {"render", run_render, &kRenderHelp}, {"screenshot", run_screenshot, &kScreenshotHelp},
      {"export", run_export, &kExportHelp}, {"bench", run_bench, &kBenchHelp},
      {"figure", run_figure, &kFigureHelp}, {"window", run_main_job, nullptr},
  };
  return table;
}

}  // namespace sss::cli
