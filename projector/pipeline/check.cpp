#include "projector/pipeline/check.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include <tbb/parallel_pipeline.h>

#include "meshprep/error.h"
#include "meshprep/io/mesh_io.h"
#include "meshprep/util/log.h"
#include "meshprep/util/memory.h"
#include "meshprep/util/progress.h"
#include "meshprep/util/timer.h"
#include "projector/pipeline/evaluate.h"
#include "projector/raytrace/ray_scene.h"
#include "projector/render/renderer.h"
#include "projector/scene/json_input.h"
#include "projector/scene/layout.h"

namespace projector {

namespace {
/// Calls f(key, field) for every budget, in the manifest's order (reading
/// and printing walk the same list).
template <class B, class F>
void for_each_budget(B& b, F f) {
  f("max_faces", b.max_faces);
  f("max_wrong_surface", b.max_wrong_surface);
  f("max_contour_chamfer_deg", b.max_contour_chamfer_deg);
  f("min_contour_f", b.min_contour_f);
  f("min_ws_psnr_db", b.min_ws_psnr_db);
  f("max_fallback_fraction", b.max_fallback_fraction);
  f("max_uncovered_fraction", b.max_uncovered_fraction);
}
}  // namespace

std::ostream& operator<<(std::ostream& os, const Budgets& b) {
  os << "Budgets[";
  bool any = false;
  for_each_budget(b, [&](const char* name, const std::optional<double>& v) {
    if (!v) return;
    os << (any ? ", " : "") << name << " " << *v;
    any = true;
  });
  return os << (any ? "" : "none") << "]";
}

std::ostream& operator<<(std::ostream& os, const DropScene& s) {
  return os << "DropScene[" << s.name << ": dense " << s.dense << ", simple " << s.simple << ", layout " << s.layout
            << ", " << s.budgets << "]";
}

std::ostream& operator<<(std::ostream& os, const DropCheck& c) {
  os << c.code << " " << to_string(c.status) << ": " << c.value << " against " << c.limit;
  if (!c.message.empty()) os << " (" << c.message << ")";
  return os;
}

std::ostream& operator<<(std::ostream& os, const SceneVerdict& v) {
  os << "SceneVerdict[" << v.name << " " << to_string(v.status) << ", " << v.checks.size() << " checks";
  for (std::size_t i = 0; i < v.checks.size(); ++i) os << (i ? "; " : ": ") << v.checks[i];
  return os << ", " << v.seconds << " s]";
}

namespace {

using nlohmann::json;

void read_budgets(const JsonInput& in, const json& j, const std::string& where, Budgets& b) {
  std::vector<const char*> keys;  // the budgets' own names, from the one walk over them
  for_each_budget(b, [&](const char* key, const std::optional<double>&) { keys.push_back(key); });
  in.only_keys(j, where, keys);
  for_each_budget(b, [&](const char* key, std::optional<double>& out) {
    if (!j.contains(key)) return;
    const double v = in.number(j[key], where + "." + key);
    if (v < 0) in.fail(where + "." + key, "must not be negative");
    out = v;
  });
}

/// What a budget measures, and what to do when it is not met.
struct BudgetText {
  const char* code;
  const char* what;
  const char* todo;
};
constexpr BudgetText kBudgetTexts[] = {
    {"faces", "faces", "decimate further (panoprep decimate --faces at the limit)"},
    {"wrong_surface", "wrong surface against the dense mesh",
     "keep faces where the outline errs (panoprep silhouette --pieces names the pieces)"},
    {"contour_chamfer_deg", "contour chamfer against the dense mesh",
     "keep faces where the outline errs (panoprep silhouette --pieces names the pieces)"},
    {"contour_f", "contour F-score against the dense mesh",
     "keep faces where the outline errs (panoprep silhouette --pieces names the pieces)"},
    {"ws_psnr_db", "WS-PSNR against the probes' images (leave one out)",
     "see where the projection errs (panoprep score --images) and fix the silhouette or the probes there"},
    {"fallback_fraction", "fallback fraction (leave one out)",
     "add probes where no other sees, or author fallback colours (panoprep author-fallback)"},
};

/// A budget's verdict: `upper` limits are maxima.
DropCheck judge(const std::string& code, double value, double limit, bool upper, double margin) {
  const BudgetText* t = &kBudgetTexts[0];
  for (const BudgetText& b : kBudgetTexts)
    if (code == b.code) t = &b;
  DropCheck c{code, CheckStatus::Pass, value, limit, ""};
  const bool met = upper ? value <= limit : value >= limit;
  const bool close = upper ? value > limit * (1 - margin) : value < limit * (1 + margin);
  c.status = !met ? CheckStatus::Fail : close ? CheckStatus::Warn : CheckStatus::Pass;
  c.message = std::string(t->what) +
              (met ? (close ? " is within " + std::to_string(int(margin * 100 + 0.5)) + " % of" : " meets")
                   : (upper ? " is above" : " is below")) +
              " the budget" + (met && !close ? "" : std::string(": ") + t->todo);
  return c;
}

/// The checks every scene gets (scene_checks.h), and the coverage picture.
void add_scene_checks(const SceneChecker& checker, const Budgets& b, const DropCheckOptions& opt,
                      std::vector<DropCheck>& checks, std::vector<CheckPicture>& pictures) {
  checks.push_back(checker.probe_images());
  checks.push_back(checker.probe_placement());
  CoverageResult cov = checker.coverage(b.max_uncovered_fraction.value_or(opt.max_uncovered_fraction));
  checks.push_back(cov.check);
  if (!cov.picture.empty())
    pictures.push_back({"coverage", "coverage from the worst viewpoint: red where no probe sees, else by how many do",
                        std::move(cov.picture)});
}

/// The readers' warnings as one check: code input, status warn, value
/// their number (limit 0), the first five in the message.
DropCheck reader_warnings(const meshprep::Diagnostics& diag) {
  DropCheck c{"input", CheckStatus::Warn, double(diag.warnings.size()), 0, ""};
  for (std::size_t i = 0; i < diag.warnings.size() && i < 5; ++i) c.message += (i ? "; " : "") + diag.warnings[i];
  if (diag.warnings.size() > 5) c.message += "; and " + std::to_string(diag.warnings.size() - 5) + " more";
  c.message += ": the meshes load, but fix the files (the glTF-Validator names the same fields)";
  return c;
}

/// Where the report's pictures look from: the layout's first view, else
/// its first probe.
std::optional<glm::dvec3> picture_viewpoint(const Layout& layout) {
  if (!layout.views.empty()) return layout.views.front();
  if (!layout.probes.empty()) return layout.probes.front().position;
  return std::nullopt;
}

/// The report's pictures from one viewpoint: the silhouette difference of
/// simple against dense and, where the probes have colour images, the
/// simplified mesh as projected and its probe-index view. `dense_scene` is
/// the dense mesh's (the scene checks' renderer holds one).
void add_pictures(const RayScene& dense_scene, const meshprep::Mesh& simple, const Layout& layout,
                  const DropCheckOptions& opt, SceneVerdict& v) {
  const std::optional<glm::dvec3> at = picture_viewpoint(layout);
  if (!at || opt.picture_width <= 0) return;
  const RayScene simple_scene(simple);
  Image diff;
  compare_depth_views(render_depth_view(dense_scene, *at, opt.picture_width),
                      render_depth_view(simple_scene, *at, opt.picture_width), SilhouetteOptions{}, &diff);
  v.pictures.push_back({"silhouette",
                        "silhouette against the dense mesh (red: only dense, blue: only simple, "
                        "yellow: wrong surface)",
                        std::move(diff)});
  if (std::none_of(layout.probes.begin(), layout.probes.end(), [](const Probe& p) { return !p.color.empty(); })) return;
  RendererOptions ro;
  ro.bake_res = opt.picture_width * 2;
  const MultiProbeRenderer renderer(simple, layout, ro);
  Camera cam;
  cam.position = *at;
  cam.width = opt.picture_width;
  RenderOptions shaded, index;
  index.mode = ViewMode::ProbeIndex;
  v.pictures.push_back({"shaded", "projected from the probes", rgb_only(renderer.render(cam, shaded).image)});
  v.pictures.push_back({"probe_index", "probe-index view: the colour of the probe chosen per pixel",
                        rgb_only(renderer.render(cam, index).image)});
}

}  // namespace

Manifest read_manifest(const std::string& path) {
  const json j = read_json_file(path);
  const JsonInput in(path);
  in.only_keys(j, "manifest", {"version", "budgets", "scenes"});
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<long long>() != 1)
    in.fail("version", "must be 1");
  Budgets drop;
  if (j.contains("budgets")) read_budgets(in, j["budgets"], "budgets", drop);
  if (!j.contains("scenes") || !j["scenes"].is_array() || j["scenes"].empty())
    in.fail("scenes", "missing, not an array, or empty");
  Manifest m;
  m.path = path;
  std::set<std::string> names;
  for (std::size_t i = 0; i < j["scenes"].size(); ++i) {
    const json& sj = j["scenes"][i];
    const std::string where = "scenes[" + std::to_string(i) + "]";
    in.only_keys(sj, where, {"name", "dense", "simple", "layout", "budgets"});
    for (const char* key : {"name", "dense", "simple", "layout"})
      if (!sj.contains(key)) in.fail(where, std::string("has no ") + key);
    DropScene s;
    s.name = in.string(sj["name"], where + ".name");
    if (s.name.empty()) in.fail(where + ".name", "is empty");
    if (!names.insert(s.name).second) in.fail(where + ".name", "a second scene named '" + s.name + "'");
    s.dense = in.resolve(in.string(sj["dense"], where + ".dense"));
    s.simple = in.resolve(in.string(sj["simple"], where + ".simple"));
    s.layout = in.resolve(in.string(sj["layout"], where + ".layout"));
    s.budgets = drop;
    if (sj.contains("budgets")) read_budgets(in, sj["budgets"], where + ".budgets", s.budgets);
    m.scenes.push_back(std::move(s));
  }
  return m;
}

SceneVerdict check_scene(const DropScene& scene, const DropCheckOptions& opt) {
  const meshprep::Timer t0;
  SceneVerdict v;
  v.name = scene.name;
  const Budgets& b = scene.budgets;
  std::vector<DropCheck> always;  // after the budgets, whatever happens to them
  try {
    const Layout layout = read_layout(scene.layout);
    meshprep::Diagnostics diag;  // readers' warnings: a warn check of code input
    const meshprep::Mesh simple = meshprep::read_mesh(scene.simple, &diag);
    auto add = [&](const char* code, const std::optional<double>& budget, double value, bool upper) {
      if (budget) v.checks.push_back(judge(code, value, *budget, upper, opt.warn_margin));
    };
    add("faces", b.max_faces, double(simple.face_count()), true);
    const meshprep::Mesh dense = meshprep::read_mesh(scene.dense, &diag);
    if (!diag.warnings.empty()) always.push_back(reader_warnings(diag));
    const SceneChecker checker(dense, layout, opt.scene_checks);  // its ray scene serves the pictures too
    add_scene_checks(checker, b, opt, always, v.pictures);
    add_pictures(checker.renderer().scene(), simple, layout, opt, v);
    if (opt.advise) v.advice = advice_json(advise(simple, &dense, layout, opt.advice));
    EvaluateOptions eo;
    eo.silhouette = b.max_wrong_surface || b.max_contour_chamfer_deg || b.min_contour_f;
    eo.silhouette_options.width = opt.silhouette_width;
    eo.score = b.min_ws_psnr_db || b.max_fallback_fraction;
    const Evaluation e = evaluate(simple, eo.silhouette ? &dense : nullptr, scene.layout, layout, eo);
    if (e.silhouette) {
      const ViewpointSilhouette& m = e.silhouette->mean;
      add("wrong_surface", b.max_wrong_surface, m.wrong_surface, true);
      add("contour_chamfer_deg", b.max_contour_chamfer_deg, m.contour_chamfer_deg, true);
      add("contour_f", b.min_contour_f, m.contour_f, false);
    }
    if (e.score) {
      const ProbeScore& m = e.score->mean;
      add("ws_psnr_db", b.min_ws_psnr_db, m.ws_psnr_db, false);
      add("fallback_fraction", b.max_fallback_fraction, m.fallback_fraction, true);
    }
  } catch (const meshprep::InputError& e) {
    always.push_back({"input", CheckStatus::Fail, 0, 0, e.what()});
  }
  v.checks.insert(v.checks.end(), always.begin(), always.end());
  v.status = CheckStatus::Pass;
  for (const DropCheck& c : v.checks) v.status = worst(v.status, c.status);
  v.seconds = t0.seconds();
  return v;
}

CheckShard parse_shard(const std::string& text) {
  CheckShard s;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%zu/%zu%c", &s.index, &s.count, &rest) != 2 || s.count == 0 || s.index == 0 ||
      s.index > s.count)
    throw std::invalid_argument("--shard must be I/N with 1 <= I <= N, not '" + text + "'");
  return s;
}

double scene_memory_mb(const DropScene& scene) {
  std::error_code ec;
  double bytes = 0;
  for (const std::string* f : {&scene.dense, &scene.simple}) {
    const auto n = std::filesystem::file_size(*f, ec);
    if (!ec) bytes += double(n);
  }
  return 20.0 * bytes / (1024.0 * 1024.0) + 64.0;
}

int scene_concurrency(const std::vector<DropScene>& scenes, const DropCheckOptions& opt, double available_mb) {
  int k = opt.parallel_scenes > 0 ? opt.parallel_scenes : int(std::max(1u, std::thread::hardware_concurrency()));
  k = std::min<int>(k, int(std::max<std::size_t>(scenes.size(), 1)));
  double largest = 0;
  for (const DropScene& s : scenes) largest = std::max(largest, scene_memory_mb(s));
  if (available_mb > 0 && largest > 0) k = std::min(k, int(available_mb * opt.memory_fraction / largest));
  return std::max(k, 1);
}

CheckRun run_check(const Manifest& manifest, const CheckShard& shard, const DropCheckOptions& opt,
                   const std::function<void(const SceneVerdict&)>& on_scene) {
  CheckRun run;
  run.manifest = manifest.path;
  run.shard = shard;
  std::vector<DropScene> picked;
  for (std::size_t i = shard.index - 1; i < manifest.scenes.size(); i += shard.count)
    picked.push_back(manifest.scenes[i]);
  const int k = scene_concurrency(picked, opt, meshprep::available_memory_mb());
  meshprep::log::debug("check: " + std::to_string(picked.size()) + " scenes, " + std::to_string(k) + " at once");
  // Each scene's renders and scores report through this.
  meshprep::Progress progress("check", picked.size());
  std::size_t next = 0;
  // At most k scenes live (read, checked, not yet handed on): memory stays
  // within k scenes' worth whatever the drop's size.
  tbb::parallel_pipeline(static_cast<std::size_t>(k),
                         tbb::make_filter<void, std::size_t>(tbb::filter_mode::serial_in_order,
                                                             [&](tbb::flow_control& fc) -> std::size_t {
                                                               if (next == picked.size()) fc.stop();
                                                               return next++;
                                                             }) &
                             tbb::make_filter<std::size_t, std::shared_ptr<SceneVerdict>>(
                                 tbb::filter_mode::parallel,
                                 [&](std::size_t i) {
                                   const meshprep::NestedProgress nested;  // the scenes' own progress is this run's
                                   return std::make_shared<SceneVerdict>(check_scene(picked[i], opt));
                                 }) &
                             tbb::make_filter<std::shared_ptr<SceneVerdict>, void>(
                                 tbb::filter_mode::serial_in_order, [&](std::shared_ptr<SceneVerdict> v) {
                                   run.failed |= v->status == CheckStatus::Fail;
                                   run.scenes.push_back(std::move(*v));
                                   progress.advance();
                                   if (on_scene) on_scene(run.scenes.back());
                                 }));
  return run;
}

}  // namespace projector
