// Verdicts of a batch check: a check's status, value and limit, and a
// scene's checks (pipeline/check.h makes them, report/check_report.h writes
// them).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "meshprep/util/enum_names.h"
#include "projector/image/image.h"

namespace projector {

/// A verdict, from best to worst.
enum class CheckStatus { Pass, Warn, Fail };
inline constexpr meshprep::EnumTable<CheckStatus, 3> kCheckStatusNames{
    {{CheckStatus::Pass, "pass"}, {CheckStatus::Warn, "warn"}, {CheckStatus::Fail, "fail"}}};
inline const char* to_string(CheckStatus s) { return meshprep::enum_name(kCheckStatusNames, s); }
/// The worse of two.
inline CheckStatus worst(CheckStatus a, CheckStatus b) { return a > b ? a : b; }

/// One budget's verdict: pass, warn (met, but within `warn_margin` of the
/// limit) or fail; code "input" for a scene that could not be read (value
/// and limit 0, the reason in the message).
struct DropCheck {
  /// faces, wrong_surface, contour_chamfer_deg, contour_f, ws_psnr_db,
  /// fallback_fraction (budgets); probe_image, probe_placement, coverage
  /// (always); input
  std::string code;
  CheckStatus status = CheckStatus::Pass;
  double value = 0, limit = 0;
  std::string message;
};

/// An image a check made for the report (the coverage picture, renders).
struct CheckPicture {
  std::string name;  ///< file stem: report-dir/images/<scene>_<name>.png
  std::string caption;
  Image image;  ///< linear RGB
};

struct SceneVerdict {
  std::string name;
  CheckStatus status = CheckStatus::Pass;  ///< the worst of its checks
  std::vector<DropCheck> checks;
  std::vector<CheckPicture> pictures;
  nlohmann::json advice;  ///< advice_json() of the scene (pipeline/advise.h); null when it could not be read
  double seconds = 0;
};

/// "wrong_surface pass: 0.0004 against 0.02 (message)".
std::ostream& operator<<(std::ostream& os, const DropCheck& c);
/// "SceneVerdict[plaza fail, 3 checks: ...; ..., 1.2 s]".
std::ostream& operator<<(std::ostream& os, const SceneVerdict& v);

}  // namespace projector
