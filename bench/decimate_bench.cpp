// Decimation on the sample plaza, side by side with meshoptimizer's
// simplifiers and OpenMesh's quadric decimater at the same face count, scored by the silhouette metrics from
// the walk views and sampled walk positions (between probes), not only from
// the probes. One line a case. CGAL's Lindstrom-Turk runs too unless
// PANOPREP_NO_CGAL is set (it is the slow one). PANOPREP_CONTOUR_WEIGHT
// overrides DecimateOptions::contour_weight and PANOPREP_MIN_VIEW_DISTANCE
// min_view_distance, PANOPREP_REGULARISATION placement_regularisation (for sweeps); PANOPREP_FRACTIONS=0.002,0.02 picks
// the targets; PANOPREP_ONLY_LAYOUT=1 runs panoprep with the layout alone; PANOPREP_SAVE_DIR=D writes each result to
// D/<method>_<percent>.glb (and the dense mesh and layout) for `panoprep silhouette --images`; PANOPREP_SCORE_WIDTH
// sets the renders' width (1024: 0.35 deg a pixel, coarse for the 2 % budgets' sub-pixel contour shifts);
// PANOPREP_SHUFFLES=K adds K rows of panoprep (layout), and of CGAL, on copies of the input with vertices and faces
// in another order: decimations as good as the first but not the same, whose spread is the scores' own noise
// (panoprep's rows are decimated in that order, not put in spatial order first, and take 3-4x the time for it).
// PANOPREP_EYE_SPACING and PANOPREP_THIN_SIZE override contour_eye_spacing and thin_piece_size.
// The "(layout, cull)" rows are `decimate --cull`'s: the faces no viewer sees (found once, its seconds in each row)
// weigh almost nothing and what stands for them only is dropped; PANOPREP_NO_CULL leaves them out.
// PANOPREP_BENCH_SCENE=MESH:LAYOUT (bench/file_scene.h) benches that file and layout instead of the sample (e.g.
// bench/real_art.py's garden); PANOPREP_SHELLS=union,both adds "(layout, cull, shells ...)" rows: decimate --shells
// (made, judged at the row's budget and culled in each row, their seconds in it).
//   build/bin/panoprep_bench_decimate [DETAIL=1] [WALK_SAMPLES=8]
#include <meshoptimizer.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bench/cgal_peer.h"
#include "bench/file_scene.h"
#include "bench/openmesh_peer.h"
#include "meshprep/algo/random.h"
#include "meshprep/decimate/spatial_order.h"
#include "meshprep/io/mesh_io.h"
#include "meshprep/util/log.h"
#include "meshprep/util/memory.h"
#include "meshprep/util/timer.h"
#include "projector/evaluate/silhouette.h"
#include "projector/pipeline/prepare.h"
#include "projector/scene/layout.h"
#include "samples/sample_scene.h"

namespace {

meshprep::Mesh with_indices(const meshprep::Mesh& welded, const std::vector<unsigned>& idx) {
  meshprep::Mesh m;
  m.positions = welded.positions;
  for (std::size_t i = 0; i + 2 < idx.size(); i += 3) {
    m.faces.emplace_back(idx[i], idx[i + 1], idx[i + 2]);
    m.face_source.push_back(static_cast<std::uint32_t>(m.face_source.size()));
  }
  return m;
}

/// `m` with its vertices and faces in a seeded random order (the same
/// surface: each face keeps its corners' positions and its source id).
meshprep::Mesh shuffled(const meshprep::Mesh& m, std::uint64_t seed) {
  meshprep::Xorshift64 rng(meshprep::seed_state(seed, 1));
  auto next = [&] { return rng.next(); };
  auto permutation = [&](std::size_t n) {
    std::vector<std::uint32_t> p(n);
    for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint32_t>(i);
    for (std::size_t i = n; i > 1; --i) std::swap(p[i - 1], p[next() % i]);
    return p;
  };
  const std::vector<std::uint32_t> vp = permutation(m.vertex_count());  // old vertex v becomes vp[v]
  meshprep::SpatialOrder order;
  order.old_vertex.resize(vp.size());
  for (std::size_t v = 0; v < vp.size(); ++v) order.old_vertex[vp[v]] = static_cast<std::uint32_t>(v);
  order.old_face = permutation(m.face_count());
  meshprep::Mesh o;
  o.positions = m.positions;
  o.faces = m.faces;
  o.face_source = m.face_source;
  meshprep::apply_order(o, order);
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  meshprep::use_large_pages(argv);                        // as panoprep runs (every method here gets the same)
  std::setvbuf(stdout, nullptr, _IOLBF, 0);               // a line as each case ends, even into a file
  meshprep::log::set_level(meshprep::log::Level::Quiet);  // the rows only: no progress of each call
  samples::SampleOptions so;
  so.detail = argc > 1 ? std::atof(argv[1]) : 1.0;
  const int walk = argc > 2 ? std::atoi(argv[2]) : 8;
  samples::SampleScene scene;
  if (const std::optional<FileSceneSpec> file = file_scene_spec()) {
    scene = read_file_scene(*file);
  } else {
    scene = samples::build_sample_scene(so);
  }
  // PANOPREP_SHELLS=union,both: Preparers with shells, one a mode.
  std::vector<std::pair<std::string, std::unique_ptr<projector::Preparer>>> shelled;
  if (const char* modes = std::getenv("PANOPREP_SHELLS"))
    for (std::string rest = modes; !rest.empty();) {
      const std::string mode = rest.substr(0, rest.find(','));
      rest = rest.find(',') == std::string::npos ? "" : rest.substr(rest.find(',') + 1);
      projector::PrepareSetup setup;
      setup.shells = meshprep::shell_options_for(mode);
      auto p = std::make_unique<projector::Preparer>(scene.mesh, &scene.layout, setup);
      shelled.emplace_back(mode, std::move(p));
    }
  // Every method gets the same welded input; panoprep's culling is found once.
  projector::Preparer preparer(scene.mesh, &scene.layout);
  const meshprep::Mesh& welded = preparer.cleaned();
  const std::size_t nf = welded.face_count();
  std::vector<float> pos(welded.vertex_count() * 3);
  for (std::size_t i = 0; i < welded.vertex_count(); ++i)
    for (int k = 0; k < 3; ++k) pos[3 * i + k] = static_cast<float>(welded.positions[i][k]);
  std::vector<unsigned> idx;
  for (const auto& f : welded.faces) idx.insert(idx.end(), {f.x, f.y, f.z});
  std::printf("input: %zu faces (welded), %zu vertices; silhouette from %zu views + %d walk samples\n", nf,
              welded.vertex_count(), scene.layout.views.size(), walk);

  // Score from the viewpoints between probes only.
  projector::Layout views_only = scene.layout;
  views_only.probes.clear();
  projector::SilhouetteOptions sopt;
  sopt.width = 1024;
  if (const char* w = std::getenv("PANOPREP_SCORE_WIDTH")) sopt.width = std::atoi(w);
  sopt.walk_samples = walk;
  const char* save_dir = std::getenv("PANOPREP_SAVE_DIR");
  if (save_dir) {
    meshprep::write_mesh(scene.mesh, std::string(save_dir) + "/dense.glb");
    projector::write_layout(std::string(save_dir) + "/layout.json", scene.layout);
  }
  double percent = 0;
  auto score = [&](const char* name, const meshprep::Mesh& m, double seconds) {
    if (save_dir) {
      std::string file = std::string(save_dir) + "/";
      for (const char* c = name; *c; ++c) file += std::isalnum(static_cast<unsigned char>(*c)) ? *c : '_';
      meshprep::write_mesh(m, file + "_" + std::to_string(percent) + ".glb");
    }
    const projector::SilhouetteReport r = projector::silhouette(scene.mesh, m, views_only, sopt);
    std::printf("%-34s faces %7zu  %7.3f s  peak %6.0f MB  coverage %.6f  wrong-surface %.6f  chamfer %.5f deg\n", name,
                m.face_count(), seconds, meshprep::peak_memory_mb(), r.mean.coverage_error, r.mean.wrong_surface,
                r.mean.contour_chamfer_deg);
  };
  std::vector<double> fractions = {0.02, 0.01, 0.002};
  if (const char* f = std::getenv("PANOPREP_FRACTIONS")) {  // e.g. "0.002,0.02"
    fractions.clear();
    for (const char* p = f; *p;) {
      char* end = nullptr;
      fractions.push_back(std::strtod(p, &end));
      p = *end ? end + 1 : end;
    }
  }
  const int shuffles = std::getenv("PANOPREP_SHUFFLES") ? std::atoi(std::getenv("PANOPREP_SHUFFLES")) : 0;
  const bool cull = !std::getenv("PANOPREP_NO_CULL");
  // Rows of panoprep: the decimation's seconds (and culling's, found once, in each row that uses it).
  auto run = [](projector::Preparer& p, const projector::PrepareOptions& o) {
    projector::Prepared r = p.run(o);
    return std::make_pair(std::move(r.mesh), r.seconds.shells + r.seconds.decimate + r.seconds.cull);
  };
  if (cull) {
    const projector::CullReport& cr = (preparer.hidden(), preparer.cull_report());
    std::printf("culling: %zu of %zu faces hidden, %zu viewpoints, %.3f s\n", cr.removed_faces, cr.input_faces,
                cr.viewpoints, cr.seconds);
  }
  projector::PrepareSetup as_is;
  as_is.clean = false;  // already welded
  projector::Preparer no_layout(welded, nullptr, as_is);
  for (const double fraction : fractions) {
    const std::size_t target = static_cast<std::size_t>(fraction * nf);
    std::printf("--- target %.3g %% = %zu faces\n", 100 * fraction, target);
    percent = 100 * fraction;
    {
      projector::PrepareOptions o;
      o.faces = target;
      o.cull = false;  // plain; culled below
      meshprep::DecimateOptions& d = o.decimate;
      if (const char* w = std::getenv("PANOPREP_CONTOUR_WEIGHT")) d.contour_weight = std::atof(w);
      if (const char* w = std::getenv("PANOPREP_MIN_VIEW_DISTANCE")) d.min_view_distance = std::atof(w);
      if (const char* w = std::getenv("PANOPREP_REGULARISATION")) d.placement_regularisation = std::atof(w);
      if (const char* w = std::getenv("PANOPREP_EYE_SPACING")) d.contour_eye_spacing = std::atof(w);
      if (const char* w = std::getenv("PANOPREP_THIN_SIZE")) d.thin_piece_size = std::atof(w);
      const auto [m, seconds] = run(preparer, o);
      score("panoprep decimate (layout)", m, seconds);
      if (cull) {
        projector::PrepareOptions oc = o;
        oc.cull = true;
        const auto [mc, seconds_c] = run(preparer, oc);
        score("panoprep decimate (layout, cull)", mc, seconds_c);
        for (auto& [mode, sp] : shelled) {
          const auto [ms, seconds_sh] = run(*sp, oc);
          score(("panoprep decimate (layout, cull, shells " + mode + ")").c_str(), ms, seconds_sh);
        }
      }
      for (int k = 1; k <= shuffles; ++k) {
        projector::Preparer in_order(shuffled(welded, std::uint64_t(k)), &scene.layout, as_is);
        projector::PrepareOptions os = o;
        os.decimate.sort_above_spanning = 1.0;  // left shuffled: sorted, every shuffle would be nearly the same
        const auto [sm, seconds_s] = run(in_order, os);
        const std::string name = "panoprep (layout, shuffle " + std::to_string(k) + ")";
        score(name.c_str(), sm, seconds_s);
      }
    }
    if (std::getenv("PANOPREP_ONLY_LAYOUT")) continue;
    {
      projector::PrepareOptions o;
      o.faces = target;
      if (const char* w = std::getenv("PANOPREP_CONTOUR_WEIGHT")) o.decimate.contour_weight = std::atof(w);
      const auto [m, seconds] = run(no_layout, o);
      score("panoprep decimate (no layout)", m, seconds);
    }
    {
      std::vector<unsigned> out(idx.size());
      float err = 0;
      const meshprep::Timer t;
      // target_error 1: as far as the face count asks (relative to the extent).
      const std::size_t n = meshopt_simplify(out.data(), idx.data(), idx.size(), pos.data(), welded.vertex_count(), 12,
                                             target * 3, 1.0f, 0, &err);
      const double s = t.seconds();
      out.resize(n);
      score("meshopt_simplify", with_indices(welded, out), s);
    }
    {
      std::vector<unsigned> out(idx.size());
      const meshprep::Timer t;
      const std::size_t n = meshopt_simplifySloppy(out.data(), idx.data(), idx.size(), pos.data(),
                                                   welded.vertex_count(), 12, target * 3, 1.0f, nullptr);
      const double s = t.seconds();
      out.resize(n);
      score("meshopt_simplifySloppy", with_indices(welded, out), s);
    }
    {
      const bench::PeerResult r = bench::openmesh_quadric(welded, target);
      score("OpenMesh quadric", r.mesh, r.seconds);
      std::printf("  (OpenMesh: %s)\n", r.note.c_str());
    }
    if (!std::getenv("PANOPREP_NO_CGAL")) {
      const bench::PeerResult r = bench::cgal_lindstrom_turk(welded, target);
      score("CGAL Lindstrom-Turk", r.mesh, r.seconds);
      std::printf("  (CGAL: %s)\n", r.note.c_str());
      for (int k = 1; k <= shuffles; ++k) {
        const bench::PeerResult rs = bench::cgal_lindstrom_turk(shuffled(welded, std::uint64_t(k)), target);
        score(("CGAL Lindstrom-Turk (shuffle " + std::to_string(k) + ")").c_str(), rs.mesh, rs.seconds);
      }
    }
  }
  return 0;
}
