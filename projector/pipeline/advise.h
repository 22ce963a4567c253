// Settings derived per scene and per probe (CONTRACT.md `advise`): model
// only what a scene requires. For each probe, the depth-map resolution at
// which the thinnest piece it sees spans two texels and the encoding that
// keeps the depth error below a stated fraction; the surface each probe
// alone covers (and so which probes add nothing); places where a new probe
// would cover the most of what no probe sees; and the faces decimation
// needs for a range of silhouette errors; and the probe-image width beyond
// which the leave-one-out score stops improving.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "meshprep/mesh.h"
#include "projector/pipeline/scene_checks.h"
#include "projector/render/depth_map.h"
#include "projector/scene/layout.h"

namespace projector {

struct AdviseOptions {
  int feature_view_width = 1024;  ///< each probe's 360 view for finding what it sees
  /// A piece's feature width is the middle of its bounding box's three
  /// extents (a rod's or a wire's diameter; a wall's height); it must span
  /// this many depth texels.
  double texels_per_feature = 2.0;
  int min_depth_res = 512, max_depth_res = 16384;  ///< lat-long widths advised, multiples of 256
  /// The encoding's relative depth error must stay below this (1 mm at 1 m).
  double max_relative_depth_error = 1e-3;
  /// A probe is redundant when it alone sees less than this fraction of the
  /// surface seen from the viewing region (removed one at a time, least first).
  double redundant_below = 0.002;
  int candidates = 48;       ///< places tried for a new probe (the viewing region's samples)
  int suggestions = 3;       ///< at most this many suggested, best first
  double min_gain = 0.005;   ///< a suggestion must cover at least this fraction more
  int uncovered_stride = 2;  ///< every n-th uncovered pixel (each axis) stands for its neighbours
  std::vector<double> errors_deg = {0.05, 0.1, 0.25, 0.5, 1.0};  ///< faces_for_error's targets
  /// The probes' colour images are scored leave-one-out at their width W
  /// and resampled to W/2, W/4, ... (this many widths in all, none below
  /// min_image_width; 0: no image advice). A width suffices when the
  /// error it adds to W's (WS-MSE) is within image_tolerance_db of it, or
  /// below one 8-bit step RMS (1/255).
  int image_widths = 4;
  int min_image_width = 64;
  double image_tolerance_db = 0.1;
  int image_depth_res = 1024;  ///< depth maps baked for those renders (lat-long width)
  /// Viewpoints as check's coverage, rendered 256 wide (a probe's share is
  /// a difference of coverages: one render per probe and viewpoint).
  SceneCheckOptions coverage = [] {
    SceneCheckOptions o;
    o.coverage_width = 256;
    return o;
  }();
};

std::ostream& operator<<(std::ostream& os, const AdviseOptions& o);

struct ProbeAdvice {
  std::string name;
  int depth_res = 0;  ///< lat-long width
  DepthEncoding depth_encoding = DepthEncoding::F32;
  double smallest_feature_m = 0;  ///< the width of the thinnest piece for its distance (0: none seen)
  double feature_distance_m = 0;  ///< how far that piece is
  double near_m = 0, far_m = 0;   ///< the probe's depth range
  double unique_coverage = 0;     ///< the fraction of the surface only this probe sees
};

struct SuggestedProbe {
  glm::dvec3 position{0.0};
  double coverage_gain = 0;  ///< the fraction of the surface a probe there adds
};

/// The image resolution the leave-one-out score asks for.
struct ImageAdvice {
  int width = 0;             ///< the probes' images' own width (0: none, or not measured)
  int sufficient_width = 0;  ///< the narrowest width that suffices (AdviseOptions), each wider one sufficing too
  /// width / 2 does not suffice: images wider than the probes' may still
  /// improve the projection.
  bool still_improving = false;
  struct Step {
    int width = 0;
    double ws_psnr_db = 0;  ///< leave-one-out, mean over the probes
  };
  std::vector<Step> steps;  ///< widest first
};

struct Advice {
  std::vector<ProbeAdvice> probes;
  std::vector<std::string> redundant_probes;  ///< removable together, least unique first
  std::vector<SuggestedProbe> suggested_probes;
  double uncovered = 0;  ///< the fraction no probe sees now (check's coverage value)
  struct FacesForError {
    double max_error_deg = 0;
    std::size_t faces = 0;
  };
  std::vector<FacesForError> faces_for_error;
  ImageAdvice image;
  double seconds = 0;
};

std::ostream& operator<<(std::ostream& os, const Advice& a);

/// Advice for `mesh` (what is projected) under `layout`; features and
/// coverage are judged on `dense` when given (else `mesh`), and
/// faces_for_error decimates `dense` when given (else `mesh`); the image
/// advice projects `mesh` (it needs the probes' colour images: without any
/// it is left empty). Throws meshprep::InputError for unreadable images.
Advice advise(const meshprep::Mesh& mesh, const meshprep::Mesh* dense, const Layout& layout,
              const AdviseOptions& opt = {});

/// {"probes": [{"name", "depth_res", "depth_encoding", "smallest_feature_m",
/// "feature_distance_m", "near_m", "far_m", "unique_coverage"}],
/// "redundant_probes", "suggested_probes": [{"position", "coverage_gain"}],
/// "uncovered", "faces_for_error": [{"max_error_deg", "faces"}], "image":
/// {"width", "sufficient_width", "still_improving", "steps": [{"width",
/// "ws_psnr_db"}]}}.
nlohmann::json advice_json(const Advice& a);

}  // namespace projector
