#include "projector/pipeline/prepare.h"

#include <algorithm>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "meshprep/error.h"
#include "meshprep/io/mesh_io.h"
#include "meshprep/util/file.h"
#include "meshprep/util/log.h"
#include "meshprep/util/memory.h"
#include "meshprep/util/progress.h"
#include "meshprep/util/timer.h"
#include "projector/pipeline/shell_choice.h"
#include "projector/scene/viewing_region.h"

namespace projector {

namespace {

/// -v: what a stage was given or achieved (formatted only then).
template <class T>
void show(const T& x) {
  if (meshprep::log::level() < meshprep::log::Level::Verbose) return;
  std::ostringstream s;
  s << x;
  meshprep::log::debug(s.str());
}

/// The decimator's options for `opt` on `faces` input faces.
meshprep::DecimateOptions decimate_options(const PrepareOptions& opt, std::size_t input_faces, const Layout* layout) {
  meshprep::DecimateOptions d = opt.decimate;
  if (opt.ratio != 0 && !(opt.ratio > 0 && opt.ratio <= 1))
    throw std::invalid_argument("prepare: the ratio must be in (0, 1], not " + std::to_string(opt.ratio));
  d.target_faces = opt.faces > 0   ? opt.faces
                   : opt.ratio > 0 ? std::max<std::size_t>(1, std::size_t(opt.ratio * double(input_faces)))
                                   : 0;
  if (opt.max_error_deg >= 0) d.max_error_deg = opt.max_error_deg;
  if (layout) d.viewing = to_viewing_region(*layout);
  return d;
}

}  // namespace

std::ostream& operator<<(std::ostream& os, const PrepareSetup& s) {
  os << "PrepareSetup[";
  if (s.clean)
    os << s.clean_options;
  else
    os << "not cleaned";
  if (s.shells) os << ", " << *s.shells;
  return os << ", " << s.cull_options << "]";
}

std::ostream& operator<<(std::ostream& os, const PrepareOptions& o) {
  os << "PrepareOptions[";
  if (o.faces > 0)
    os << "faces <= " << o.faces;
  else if (o.ratio > 0)
    os << "ratio " << o.ratio;
  else
    os << "no face target";
  if (o.max_error_deg >= 0) os << ", max error " << o.max_error_deg << " deg";
  return os << (!o.cull ? ", culled with a layout" : *o.cull ? ", culled" : ", not culled") << "]";
}

std::ostream& operator<<(std::ostream& os, const StageSeconds& s) {
  return os << "read " << s.read << " s, clean " << s.clean << " s, shells " << s.shells << " s, cull " << s.cull
            << " s, decimate " << s.decimate << " s, write " << s.write << " s";
}

std::ostream& operator<<(std::ostream& os, const Prepared& p) {
  os << "Prepared[" << p.input_faces << " -> " << p.mesh.face_count() << " faces";
  if (p.cull) os << ", " << p.cull->removed_faces << " hidden";
  return os << ", " << p.seconds.total() << " s: " << p.seconds << "]";
}

Preparer::Preparer(meshprep::Mesh input, const Layout* layout, PrepareSetup setup)
    : mesh_(std::move(input)), input_faces_(mesh_.face_count()), layout_(layout), setup_(std::move(setup)) {}

const meshprep::Mesh& Preparer::cleaned() {
  if (spent_) throw std::logic_error("prepare: the Preparer's mesh was taken");
  if (!cleaned_) {
    meshprep::Timer t;
    if (setup_.clean) {
      clean_report_ = meshprep::clean(mesh_, setup_.clean_options);
      show(clean_report_);
    }
    clean_seconds_ = t.seconds();
    cleaned_ = true;
  }
  if (mesh_.face_count() == 0) throw meshprep::InputError(name_, "no faces are left after cleaning");
  return mesh_;
}

const HiddenFaces& Preparer::hidden() {
  if (hidden_) return *hidden_;
  if (!layout_) throw std::invalid_argument("prepare: culling needs a layout");
  const meshprep::Mesh& m = cleaned();
  show(setup_.cull_options);
  hidden_ = hidden_faces(m, *layout_, setup_.cull_options, &cull_report_);
  show(cull_report_);
  return *hidden_;
}

Prepared Preparer::run(const PrepareOptions& opt) { return run(opt, false); }

Prepared Preparer::take(const PrepareOptions& opt) { return run(opt, true); }

Prepared Preparer::run(const PrepareOptions& opt, bool in_place) {
  if (!setup_.shells) return decimate_run(opt, in_place, nullptr, {});
  cleaned();
  const meshprep::DecimateOptions budget = decimate_options(opt, input_faces_, layout_);
  const meshprep::ShellCandidates candidates =
      meshprep::find_shells(mesh_, budget.viewing, *setup_.shells, budget.target_faces);
  // Judged as seen where there is a budget and a layout to see from; else
  // every shell is kept.
  if (candidates.shells.empty() || budget.target_faces == 0 || !layout_)
    return decimate_run(opt, in_place, &candidates, {});
  Prepared with = decimate_run(opt, false, &candidates, {});
  Prepared without = decimate_run(opt, false, &candidates, std::vector<char>(candidates.shells.size(), 0));
  const ShellChoice choice = choose_shells(mesh_, without.mesh, with.mesh, candidates, *layout_, setup_.shell_choice);
  show(choice);
  // The judging's runs that are not the result count as the shells stage's
  // (the unshelled run's culling in full, as every run that uses it does).
  const bool all = choice.kept == candidates.shells.size(), none = choice.kept == 0;
  const double judging = choice.seconds + (all ? 0.0 : with.seconds.decimate + with.seconds.cull) +
                         (none ? 0.0 : without.seconds.decimate + without.seconds.cull);
  Prepared p = all    ? std::move(with)
               : none ? std::move(without)
                      : decimate_run(opt, in_place, &candidates, choice.keep);
  p.seconds.shells += judging;
  p.shells->seconds = p.seconds.shells;
  if (in_place) {
    mesh_ = meshprep::Mesh();
    spent_ = true;
  }
  return p;
}

Prepared Preparer::decimate_run(const PrepareOptions& opt, bool in_place, const meshprep::ShellCandidates* candidates,
                                const std::vector<char>& keep) {
  Prepared p;
  p.input_faces = input_faces_;
  p.decimate_options = decimate_options(opt, p.input_faces, layout_);
  cleaned();
  p.clean = clean_report_;
  p.seconds.clean = clean_seconds_;
  // Culling uses the cleaned input when no shell goes in: it is taken after.
  auto take_input = [&] {
    p.mesh = in_place ? std::move(mesh_) : mesh_;
    spent_ = spent_ || in_place;
  };
  std::optional<meshprep::ShellResult> shells;
  auto add_shells = [&] {
    shells = meshprep::apply_shells(p.mesh, *candidates, keep);
    show(shells->report);
    p.shells = shells->report;
    p.seconds.shells = shells->report.seconds;
  };
  const bool shelled = candidates && !candidates->shells.empty() &&
                       (keep.empty() || std::find(keep.begin(), keep.end(), 1) != keep.end());
  if (shelled) take_input(), add_shells();
  // What the shells leave is culled again (each run: they follow its budget).
  if (opt.culls(layout_ != nullptr)) {
    CullReport shelled_report;
    const HiddenFaces shelled_hidden =
        shelled ? hidden_faces(p.mesh, *layout_, setup_.cull_options, &shelled_report) : HiddenFaces{};
    const HiddenFaces& h = shelled ? shelled_hidden : hidden();
    p.decimate_options.hidden_sources = h.sources;
    p.decimate_options.hidden_margin = h.margin;
    // Before the faces of hidden faces only go: which of them a viewer sees
    // now (stretched over seen ground by free coplanar collapses).
    const Layout* layout = layout_;
    const CullOptions cull = setup_.cull_options;
    p.decimate_options.recheck_hidden = [layout, cull](const meshprep::Mesh& live) {
      const meshprep::NestedProgress quiet;
      return seen_faces(live, *layout, cull);
    };
    p.cull = shelled ? shelled_report : cull_report_;
    p.seconds.cull = p.cull->seconds;
  }
  if (!shelled) {
    take_input();
    if (candidates) add_shells();
  }
  show(p.decimate_options);
  meshprep::Timer t;
  p.decimate = meshprep::decimate(p.mesh, p.decimate_options);
  p.seconds.decimate = t.seconds();
  if (shelled) meshprep::compose_provenance(*shells, p.mesh, p.decimate);
  show(p.decimate);
  p.peak_memory_mb = meshprep::peak_memory_mb();
  return p;
}

Prepared prepare(meshprep::Mesh mesh, const Layout* layout, const PrepareOptions& opt, const PrepareSetup& setup) {
  Preparer p(std::move(mesh), layout, setup);
  return p.take(opt);
}

Prepared prepare_file(const std::string& in, const std::string& out, const Layout* layout, const PrepareOptions& opt,
                      const PrepareSetup& setup) {
  meshprep::Timer t;
  meshprep::Mesh m = meshprep::read_mesh(in);
  const double read = t.lap();
  Preparer preparer(std::move(m), layout, setup);
  preparer.set_name(in);
  Prepared p = preparer.take(opt);
  p.seconds.read = read;
  t.lap();
  meshprep::write_mesh(p.mesh, out);
  p.seconds.write = t.lap();
  p.peak_memory_mb = meshprep::peak_memory_mb();
  return p;
}

nlohmann::json clean_report_json(const meshprep::CleanReport& c) {
  return {{"input_vertices", c.input_vertices},   {"input_faces", c.input_faces},
          {"welded_vertices", c.welded_vertices}, {"degenerate_faces", c.degenerate_faces},
          {"duplicate_faces", c.duplicate_faces}, {"unreferenced_vertices", c.unreferenced_vertices},
          {"output_vertices", c.output_vertices}, {"output_faces", c.output_faces}};
}

nlohmann::json prepare_report(const Prepared& p) {
  const meshprep::DecimateResult& r = p.decimate;
  nlohmann::json j = {{"input_faces", p.input_faces},
                      {"output_faces", r.output_faces},
                      {"target_faces", p.decimate_options.target_faces},
                      {"max_error_deg", r.max_error_deg},
                      {"collapses", r.collapses},
                      {"pieces_removed", r.pieces_removed},
                      {"passes", r.passes},
                      {"non_manifold_vertices_split", r.vertices_split},
                      {"thin_pieces", r.thin_pieces},
                      {"hidden_dropped", r.hidden_dropped},
                      {"hidden_reseen", r.hidden_reseen},
                      {"spanning_faces", r.spanning_faces},
                      {"sorted_spatially", r.sorted_spatially},
                      {"stop_reason", meshprep::stop_reason_text(r)},
                      {"seconds", r.seconds},
                      {"clean", clean_report_json(p.clean)}};
  const StageSeconds& s = p.seconds;
  j["stage_seconds"] = {{"read", s.read},         {"clean", s.clean}, {"shells", s.shells}, {"cull", s.cull},
                        {"decimate", s.decimate}, {"write", s.write}, {"total", s.total()}};
  if (p.shells) {
    const meshprep::ShellReport& sh = *p.shells;
    j["shells"] = {{"input_faces", sh.input_faces},
                   {"output_faces", sh.output_faces},
                   {"unions", sh.unions},
                   {"pieces_united", sh.pieces_united},
                   {"union_refused", sh.union_refused},
                   {"wraps", sh.wraps},
                   {"pieces_wrapped", sh.pieces_wrapped},
                   {"wraps_not_smaller", sh.wraps_not_smaller},
                   {"wrap_angle_deg", sh.wrap_angle_deg},
                   {"offset_angle_deg", sh.offset_angle_deg},
                   {"shells_not_better", sh.shells_not_better},
                   {"faces_replaced", sh.faces_replaced},
                   {"faces_added", sh.faces_added},
                   {"seconds", sh.seconds}};
  }
  j["peak_memory_mb"] = p.peak_memory_mb;
  if (p.cull) {
    const CullReport& c = *p.cull;
    j["cull"] = {{"viewpoints", c.viewpoints},
                 {"hidden_faces", c.removed_faces},
                 {"found_by_images", c.found_by_images},
                 {"found_by_face_rays", c.found_by_face_rays},
                 {"face_rays", c.face_rays},
                 {"spared_by_solids", c.spared_by_solids},
                 {"kept_by_ring", c.kept_by_ring},
                 {"pieces_hidden", c.pieces_hidden},
                 {"faces_in_hidden_pieces", c.faces_in_hidden_pieces},
                 {"cells", c.cells},
                 {"cell_faces_seen", c.cell_faces_seen},
                 {"cell_faces_hidden", c.cell_faces_hidden},
                 {"group_rays", c.group_rays},
                 {"seconds", c.seconds}};
  }
  return j;
}

std::string provenance_json(const meshprep::DecimateResult& r) {
  std::string out = "{\"output_faces\": " + std::to_string(r.output_faces) + ", \"sources\": [";
  for (std::size_t i = 0; i + 1 < r.sources_start.size(); ++i) {
    out += i ? ",\n[" : "\n[";
    for (std::uint32_t k = r.sources_start[i]; k < r.sources_start[i + 1]; ++k) {
      if (k > r.sources_start[i]) out += ',';
      out += std::to_string(r.sources[k]);
    }
    out += ']';
  }
  return out + "]}\n";
}

}  // namespace projector
