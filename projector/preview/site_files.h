// The preview site's own files (projector/preview/site/), built into the
// program by CMake so that `panoprep preview` needs nothing beside it.
#pragma once

#include <string_view>
#include <vector>

namespace projector {

struct SiteFile {
  const char* path;       ///< relative to the site's folder
  std::string_view text;  ///< the file's bytes
};

/// index.html, preview.js and shaders/*.glsl, as in the source tree.
const std::vector<SiteFile>& site_files();

}  // namespace projector
