// Materials the user saved by name (issue #24): $XDG_CONFIG_HOME/sss-explorer/materials.json,
// else ~/.config/sss-explorer/materials.json, listed in the window after the [JMLH01] ones.
// A file that does not parse is reported and left untouched: saving is refused until it
// is fixed, so nothing of it is overwritten.
#pragma once

#include <string>
#include <vector>

#include "explorer_params.h"

namespace sss {

struct UserMaterials {
  std::string path;
  std::vector<ui::NamedMedium> materials;
  std::string error;  // non-empty: the file is unreadable (and kept as it is)
};

std::string user_materials_path();  // from the environment, as above
UserMaterials load_user_materials(const std::string& path = user_materials_path());
// Adds or replaces `name` with the params' medium and writes the file (its folder made);
// false with `error` when the file was unreadable, the name is empty or it cannot be written.
bool save_user_material(UserMaterials& all, const std::string& name, const ui::ExplorerParams& params,
                        std::string* error);

}  // namespace sss
