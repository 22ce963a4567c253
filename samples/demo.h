// The demo: the whole pipeline on the bundled sample, with an HTML report.
// Stages join it as panoprep gains them.
#pragma once

#include <string>

namespace samples {

struct DemoOptions {
  std::string out_dir = "demo-out";
  double detail = 1.0;       ///< sample detail (1: ~1.3M triangles)
  int preview_width = 1024;  ///< width of the 360 previews
  bool force_regenerate = false;
};

struct DemoResult {
  std::string report_html;
  std::string check_html;    ///< the batch check of the sample's drop
  std::string preview_html;  ///< the WebGL2 preview of the low-poly mesh
  double seconds = 0;
};

DemoResult run_demo(const DemoOptions& opt);

}  // namespace samples
