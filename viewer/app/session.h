// Sessions (issue #24): everything that defines the explorer's view as JSON: the medium
// (material or coefficients per channel), η, g, the radius, the exact side's model, the
// right half and the overlays, the light, the environment, the shape, exposure and tone map,
// the backend, and the camera. The window saves and loads them (Ctrl+S, Ctrl+O), the
// commands take --session FILE (explicit options overriding it), and export's JSON is one.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "explorer_params.h"
#include "gl/sphere_camera.h"

namespace sss {

// A session that cannot be read: the message names the file and the field.
class SessionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Session {
  ui::ExplorerParams params;
  gl::SphereCamera camera;
  bool has_camera = false;
  // A/B snapshots (name, the view they were taken of): the window recomputes their curves.
  std::vector<std::pair<std::string, ui::ExplorerParams>> snapshots;
};

// The JSON text of a session; `extra` (already-formatted `"key": value` lines, each ending
// without a comma) is added after the fields, for export's command and files.
std::string session_json(const ui::ExplorerParams& params, const gl::SphereCamera* camera,
                         const std::string& extra = "");

// Throws SessionError for a file that cannot be read, bad JSON, an unknown field (export's
// command, files, note and units are known and ignored), or a value out of its range.
Session parse_session(const std::string& text, const std::string& where);
Session read_session(const std::string& path);

}  // namespace sss
