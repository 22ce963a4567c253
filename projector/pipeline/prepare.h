// The preparation pipeline: read -> clean (weld) -> cull -> decimate ->
// write, each stage timed. `panoprep decimate`, the sweep, the demo and the
// benchmarks all prepare meshes through this one sequence.
//
//   Preparer p(mesh, &layout);          // the stages' shared settings
//   PrepareOptions o;  o.faces = 2000;  // culled: the Preparer has a layout
//   Prepared a = p.run(o);              // cleaned and culled once,
//   o.faces = 500;  Prepared b = p.run(o);  // reused here
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "meshprep/clean.h"
#include "meshprep/decimate.h"
#include "meshprep/mesh.h"
#include "meshprep/retopo/shells.h"
#include "projector/pipeline/shell_choice.h"
#include "projector/raytrace/cull.h"
#include "projector/scene/layout.h"

namespace projector {

/// What a Preparer's runs share: how the input is cleaned and culled (each
/// done once, on first use).
struct PrepareSetup {
  bool clean = true;  ///< weld and drop degenerate and duplicate faces first (exports are unwelded at seams)
  meshprep::CleanOptions clean_options;
  /// Retopology shells after cleaning (meshprep/retopo/shells.h), their
  /// wrap lengths from the layout's viewing region and angle from the
  /// run's budget, made each run (culling then runs on what they leave).
  /// With a face target and a layout, a shell is kept where it is better
  /// as seen (projector/pipeline/shell_choice.h: the run decimated with and
  /// without the shells, scored; a third decimation when only some are
  /// kept, all in the shells stage's seconds); otherwise every shell is
  /// kept. Unset: none.
  std::optional<meshprep::ShellOptions> shells;
  ShellChoiceOptions shell_choice;
  CullOptions cull_options = decimation_cull_options();
};

/// One run's choices. The target is `faces`, else `ratio` x the input's
/// faces (at least 1), else none (then `max_error_deg` alone stops it, or
/// every valid collapse is made).
struct PrepareOptions {
  std::size_t faces = 0;      ///< at most this many faces (0: none)
  double ratio = 0;           ///< of the input's faces as given, in (0, 1] (0: none)
  double max_error_deg = -1;  ///< no collapse above this angle (negative: no limit)
  /// The faces no viewer sees weigh almost nothing, and what stands for them
  /// only is dropped at the end (CullOptions in the setup). Unset: whenever
  /// the Preparer has a layout; true without one is std::invalid_argument.
  std::optional<bool> cull;
  /// Whether a run with a layout or none culls.
  bool culls(bool has_layout) const { return cull.value_or(has_layout); }
  /// Everything else the decimator takes (weights, provenance: with
  /// shells, in the input's sources). Its target,
  /// limit, viewing region and hidden faces are set from the above and the
  /// layout.
  meshprep::DecimateOptions decimate;
};

/// Wall seconds of each stage. A Preparer's shared stages (clean, cull)
/// count in full in every run that uses them.
struct StageSeconds {
  double read = 0, clean = 0, shells = 0, cull = 0, decimate = 0, write = 0;
  double total() const { return read + clean + shells + cull + decimate + write; }
};

struct Prepared {
  meshprep::Mesh mesh;
  std::size_t input_faces = 0;                  ///< as given, before cleaning
  meshprep::CleanReport clean;                  ///< empty (zeros) when the setup does not clean
  std::optional<meshprep::ShellReport> shells;  ///< when the setup makes shells
  std::optional<CullReport> cull;               ///< when the run culled
  meshprep::DecimateOptions decimate_options;   ///< as run: target, limit, viewing region, hidden faces
  meshprep::DecimateResult decimate;
  StageSeconds seconds;
  double peak_memory_mb = 0;  ///< of the process, after the run
};

std::ostream& operator<<(std::ostream& os, const PrepareSetup& s);
std::ostream& operator<<(std::ostream& os, const PrepareOptions& o);
std::ostream& operator<<(std::ostream& os, const StageSeconds& s);
/// "Prepared[1440000 -> 2880 faces, 48421 hidden, 1.2 s: read ... s, ...]".
std::ostream& operator<<(std::ostream& os, const Prepared& p);

/// Prepares many runs of one input: cleaning and culling are done once.
class Preparer {
 public:
  /// `layout` (may be null: no viewing region, decimation judges from
  /// around the mesh's bounds, and culling is not possible) must outlive
  /// the Preparer.
  Preparer(meshprep::Mesh input, const Layout* layout, PrepareSetup setup = {});

  /// The input as cleaned, in place (as given when the setup does not
  /// clean). Throws meshprep::InputError(`name`) when no face is left.
  const meshprep::Mesh& cleaned();
  /// The cleaned input's faces no viewer sees. Throws std::invalid_argument
  /// without a layout.
  const HiddenFaces& hidden();

  /// Decimates a copy of the cleaned input as `opt` asks. Throws
  /// std::invalid_argument for a ratio outside (0, 1] or culling without a
  /// layout.
  Prepared run(const PrepareOptions& opt);
  /// As run(), decimating the cleaned input itself (no copy): the Preparer
  /// is spent (a later call throws std::logic_error).
  Prepared take(const PrepareOptions& opt);

  /// Faces of the input as given.
  std::size_t input_faces() const { return input_faces_; }
  /// What culling found, once hidden() has run (zeros before).
  const CullReport& cull_report() const { return cull_report_; }
  /// Names the input in errors (a file name; default "input").
  void set_name(std::string name) { name_ = std::move(name); }

 private:
  Prepared run(const PrepareOptions& opt, bool in_place);
  /// One decimation of the cleaned input; with `candidates`, of it with
  /// the shells flagged in `keep` (empty: all) in.
  Prepared decimate_run(const PrepareOptions& opt, bool in_place, const meshprep::ShellCandidates* candidates,
                        const std::vector<char>& keep);

  meshprep::Mesh mesh_;  ///< the input, cleaned in place on first use
  std::size_t input_faces_ = 0;
  bool cleaned_ = false, spent_ = false;
  const Layout* layout_;
  PrepareSetup setup_;
  std::string name_ = "input";
  meshprep::CleanReport clean_report_;
  double clean_seconds_ = 0;
  std::optional<HiddenFaces> hidden_;
  CullReport cull_report_;  ///< its seconds are the cull stage's
};

/// One run on `mesh`.
Prepared prepare(meshprep::Mesh mesh, const Layout* layout, const PrepareOptions& opt, const PrepareSetup& setup = {});

/// `panoprep decimate`: reads `in`, prepares it, writes `out` (atomically).
/// Throws meshprep::InputError for an unreadable input or one with no face
/// left after cleaning.
Prepared prepare_file(const std::string& in, const std::string& out, const Layout* layout, const PrepareOptions& opt,
                      const PrepareSetup& setup = {});

/// The report of `decimate --report` (CONTRACT.md).
nlohmann::json prepare_report(const Prepared& p);
/// The clean block of a report (`clean --report`, `decimate --report`).
nlohmann::json clean_report_json(const meshprep::CleanReport& c);
/// `decimate --provenance`: {"output_faces": N, "sources": [[...], ...]}.
std::string provenance_json(const meshprep::DecimateResult& r);

}  // namespace projector
