// Batch check of an art drop (CONTRACT.md `check`): the manifest, and each
// scene's simplified mesh judged against its budgets. A scene whose files are
// missing or malformed fails with that reason; it never stops the others.
#pragma once

#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "projector/pipeline/advise.h"
#include "projector/pipeline/scene_checks.h"
#include "projector/pipeline/verdict.h"

namespace projector {

/// Absent: not checked. A scene's budgets override the drop's one by one.
struct Budgets {
  std::optional<double> max_faces, max_wrong_surface, max_contour_chamfer_deg, min_contour_f, min_ws_psnr_db,
      max_fallback_fraction;
  /// The coverage check's limit (it runs without one, at
  /// DropCheckOptions::max_uncovered_fraction).
  std::optional<double> max_uncovered_fraction;
};

struct DropScene {
  std::string name, dense, simple, layout;  ///< paths resolved against the manifest's folder
  Budgets budgets;                          ///< the drop's with the scene's overrides
};

struct Manifest {
  std::string path;
  std::vector<DropScene> scenes;
};

/// InputError (naming the manifest and the field) for anything malformed:
/// not JSON, version not 1, unknown keys, wrong types, negative budgets,
/// no scenes, two scenes of one name.
Manifest read_manifest(const std::string& path);

/// The budgets set ("Budgets[max_faces 5000, min_ws_psnr_db 25]"; none: "Budgets[none]").
std::ostream& operator<<(std::ostream& os, const Budgets& b);
std::ostream& operator<<(std::ostream& os, const DropScene& s);

struct DropCheckOptions {
  /// A met budget within this fraction of its limit warns (0.1: faces above
  /// 90 % of max_faces, PSNR below 110 % of its minimum).
  double warn_margin = 0.1;
  int silhouette_width = 1024;  ///< as `panoprep silhouette`
  /// The coverage limit of scenes without a max_uncovered_fraction budget.
  double max_uncovered_fraction = 0.02;
  SceneCheckOptions scene_checks;
  /// Equirect width of the report's pictures (silhouette difference, the
  /// projection, probe index); 0: none.
  int picture_width = 512;
  /// Each scene's advice (advise.h), in report.json and report.html; false: none.
  bool advise = true;
  /// Lighter than `advise`'s defaults: 8 viewpoints at 128 px, 24 places,
  /// two errors, two image widths (the images' and half) with depth maps of 512.
  AdviseOptions advice = [] {
    AdviseOptions o;
    o.errors_deg = {0.1, 0.5};
    o.candidates = 24;
    o.coverage.coverage_viewpoints = 8;
    o.coverage.coverage_width = 128;
    o.image_widths = 2;
    o.image_depth_res = 512;
    return o;
  }();
  /// Scenes checked at once; 0: as many as scene_concurrency() allows.
  int parallel_scenes = 0;
  /// The share of the memory available when the run starts that the scenes
  /// in flight may take together (scene_memory_mb() each).
  double memory_fraction = 0.5;
};

/// What checking `scene` takes at its peak, MB, estimated from its files'
/// sizes: the meshes as read and their ray scenes, about
/// 20 x the bytes of the dense and simple files, plus 64 MB.
double scene_memory_mb(const DropScene& scene);

/// Scenes a run may check at once: at most `opt.parallel_scenes` when set,
/// else the hardware threads; never more than `scenes`, and never more than
/// the largest scene's estimate fits in `available_mb` x memory_fraction
/// (at least 1).
int scene_concurrency(const std::vector<DropScene>& scenes, const DropCheckOptions& opt, double available_mb);

/// Reads the scene's meshes and layout and judges every budget it has:
/// faces by counting, wrong surface and chamfer by silhouette() from the
/// layout's probes and views, WS-PSNR and fallback by score() with leave one
/// out (which needs the probes' colour images); then the checks every scene
/// gets (scene_checks.h): probe_image, probe_placement, coverage.
SceneVerdict check_scene(const DropScene& scene, const DropCheckOptions& opt);

/// Scenes index, index + count, ... of a manifest (1-based): a CI shard.
struct CheckShard {
  std::size_t index = 1, count = 1;
};
/// "I/N" with 1 <= I <= N; throws std::invalid_argument otherwise.
CheckShard parse_shard(const std::string& text);

struct CheckRun {
  std::string manifest;  ///< the manifest's path as given
  CheckShard shard;
  std::vector<SceneVerdict> scenes;
  bool failed = false;  ///< a scene failed
};

/// Checks the shard's scenes, scene_concurrency() of them at once (TBB;
/// each scene's own work is parallel too); the verdicts and the calls of
/// `on_scene` (may be empty) come in manifest order, from the calling
/// thread's side of the pipeline, one at a time. Progress counts the scenes.
CheckRun run_check(const Manifest& manifest, const CheckShard& shard, const DropCheckOptions& opt = {},
                   const std::function<void(const SceneVerdict&)>& on_scene = {});

}  // namespace projector
