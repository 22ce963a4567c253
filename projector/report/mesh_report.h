// The report of `panoprep info --json` (CONTRACT.md): a mesh's counts,
// bounds, attributes and topology as indexed and welded.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshprep/stats.h"

namespace projector {

/// {"file", "vertices", "faces", "bounds", "materials", ..., "welded": {...}, "warnings"}.
nlohmann::json mesh_info_json(const meshprep::MeshStats& s, const std::string& file,
                              const std::vector<std::string>& warnings);

}  // namespace projector
