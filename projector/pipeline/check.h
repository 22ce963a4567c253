// Batch check of an art drop (CONTRACT.md `check`): the manifest, and each
// scene's simplified mesh judged against its budgets. A scene whose files are
// missing or malformed fails with that reason; it never stops the others.
#pragma once

#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "meshprep/util/enum_names.h"

namespace projector {

/// A verdict, from best to worst.
enum class CheckStatus { Pass, Warn, Fail };
inline constexpr meshprep::EnumTable<CheckStatus, 3> kCheckStatusNames{
    {{CheckStatus::Pass, "pass"}, {CheckStatus::Warn, "warn"}, {CheckStatus::Fail, "fail"}}};
inline const char* to_string(CheckStatus s) { return meshprep::enum_name(kCheckStatusNames, s); }
/// The worse of two.
inline CheckStatus worst(CheckStatus a, CheckStatus b) { return a > b ? a : b; }

/// Absent: not checked. A scene's budgets override the drop's one by one.
struct Budgets {
  std::optional<double> max_faces, max_wrong_surface, max_contour_chamfer_deg, min_contour_f, min_ws_psnr_db,
      max_fallback_fraction;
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

/// One budget's verdict: pass, warn (met, but within `warn_margin` of the
/// limit) or fail; code "input" for a scene that could not be read (value
/// and limit 0, the reason in the message).
struct DropCheck {
  std::string code;  ///< faces, wrong_surface, contour_chamfer_deg, contour_f, ws_psnr_db, fallback_fraction, input
  CheckStatus status = CheckStatus::Pass;
  double value = 0, limit = 0;
  std::string message;
};

struct SceneVerdict {
  std::string name;
  CheckStatus status = CheckStatus::Pass;  ///< the worst of its checks
  std::vector<DropCheck> checks;
  double seconds = 0;
};

/// The budgets set ("Budgets[max_faces 5000, min_ws_psnr_db 25]"; none: "Budgets[none]").
std::ostream& operator<<(std::ostream& os, const Budgets& b);
std::ostream& operator<<(std::ostream& os, const DropScene& s);
/// "wrong_surface pass: 0.0004 against 0.02 (message)".
std::ostream& operator<<(std::ostream& os, const DropCheck& c);
/// "SceneVerdict[plaza fail, 3 checks: ...; ..., 1.2 s]".
std::ostream& operator<<(std::ostream& os, const SceneVerdict& v);

struct DropCheckOptions {
  /// A met budget within this fraction of its limit warns (0.1: faces above
  /// 90 % of max_faces, PSNR below 110 % of its minimum).
  double warn_margin = 0.1;
  int silhouette_width = 1024;  ///< as `panoprep silhouette`
};

/// Reads the scene's meshes and layout and judges every budget it has:
/// faces by counting, wrong surface and chamfer by silhouette() from the
/// layout's probes and views, WS-PSNR and fallback by score() with leave one
/// out (which needs the probes' colour images).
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

/// Checks the shard's scenes in manifest order; `on_scene` (may be empty)
/// is called with each verdict as it is made. Progress counts the scenes.
CheckRun run_check(const Manifest& manifest, const CheckShard& shard, const DropCheckOptions& opt = {},
                   const std::function<void(const SceneVerdict&)>& on_scene = {});

}  // namespace projector
