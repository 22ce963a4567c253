// The preparation pipeline: one sequence (clean -> cull -> decimate) whose
// shared stages run once, with the same results as the stages run by hand.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "meshprep/clean.h"
#include "meshprep/decimate.h"
#include "meshprep/error.h"
#include "meshprep/io/mesh_io.h"
#include "projector/evaluate/silhouette.h"
#include "projector/pipeline/prepare.h"
#include "projector/raytrace/cull.h"
#include "projector/scene/viewing_region.h"
#include "samples/sample_scene.h"
#include "tests/test_util.h"

using namespace projector;

namespace {

/// A sphere before a probe, and far behind it a wall turned away from every
/// viewer: the wall's faces are hidden.
meshprep::Mesh sphere_and_hidden_wall() {
  meshprep::Mesh m = testutil::make_sphere(32, 16, 1.0);
  // A quad 10 m behind the sphere, facing away from the viewer (its back to the probe).
  const std::uint32_t b = static_cast<std::uint32_t>(m.positions.size());
  for (const glm::dvec3 p :
       {glm::dvec3(-2, -2, -10), glm::dvec3(2, -2, -10), glm::dvec3(2, 2, -10), glm::dvec3(-2, 2, -10)})
    m.positions.push_back(p);
  m.faces.push_back({b, b + 2, b + 1});
  m.faces.push_back({b, b + 3, b + 2});
  m.face_source.resize(m.faces.size());
  for (std::size_t i = 0; i < m.faces.size(); ++i) m.face_source[i] = static_cast<std::uint32_t>(i);
  return m;
}

Layout probe_at(const glm::dvec3& p) {
  Layout l = testutil::layout_of({p});
  Volume v;
  v.min = p - glm::dvec3(0.5);
  v.max = p + glm::dvec3(0.5);
  l.walk_volumes.push_back(v);
  return l;
}

bool same_mesh(const meshprep::Mesh& a, const meshprep::Mesh& b) {
  return a.positions == b.positions && a.faces == b.faces && a.face_source == b.face_source;
}

}  // namespace

TEST(Prepare, ARunIsTheStagesRunByHand) {
  const meshprep::Mesh input = sphere_and_hidden_wall();
  const Layout layout = probe_at({0, 0, 5});
  // By hand: clean, find what is hidden, decimate with it.
  meshprep::Mesh by_hand = input;
  meshprep::clean(by_hand);
  const HiddenFaces h = hidden_faces(by_hand, layout, decimation_cull_options());
  ASSERT_FALSE(h.sources.empty()) << "the wall's back should be hidden";
  meshprep::DecimateOptions d;
  d.target_faces = 100;
  d.viewing = to_viewing_region(layout);
  d.hidden_sources = h.sources;
  d.hidden_margin = h.margin;
  d.recheck_hidden = [&](const meshprep::Mesh& live) { return seen_faces(live, layout, decimation_cull_options()); };
  const meshprep::DecimateResult r = meshprep::decimate(by_hand, d);

  PrepareOptions o;
  o.faces = 100;
  o.cull = true;
  const Prepared p = prepare(input, &layout, o);
  EXPECT_TRUE(same_mesh(p.mesh, by_hand));
  EXPECT_EQ(p.decimate.output_faces, r.output_faces);
  EXPECT_EQ(p.decimate.hidden_dropped, r.hidden_dropped);
  EXPECT_GT(p.decimate.hidden_dropped, 0u);
  EXPECT_EQ(p.input_faces, input.face_count());
  ASSERT_TRUE(p.cull.has_value());
  EXPECT_EQ(p.cull->removed_faces, h.sources.size());
  EXPECT_EQ(p.decimate_options.target_faces, 100u);
  EXPECT_GE(p.seconds.total(), p.seconds.decimate);
}

TEST(Prepare, AFaceOfHiddenFacesStretchedOverSeenGroundIsKeptWithinTheBudget) {
  // The sample at detail 0.02 to 1,400 faces with its layout: coplanar
  // collapses (free) stretch a face standing for hidden faces only (under
  // a block) over seen ground; dropped as hidden, it left a hole (0.18 %
  // coverage error, 0.95 deg chamfer). Rechecked before the drop, it is
  // seen, counted and kept, and the output still meets the target.
  samples::SampleOptions so;
  so.detail = 0.02;
  samples::SampleScene scene = samples::build_sample_scene(so);
  const testutil::ScratchDir dir;  // as the command reads it: the file's float positions
  meshprep::write_mesh(scene.mesh, dir.path("dense.glb"));
  scene.mesh = meshprep::read_mesh(dir.path("dense.glb"));
  PrepareOptions o;
  o.faces = 1400;
  const Prepared p = prepare(scene.mesh, &scene.layout, o);
  EXPECT_LE(p.mesh.face_count(), 1400u);
  EXPECT_GT(p.decimate.hidden_reseen, 0u) << meshprep::stop_reason_text(p.decimate);
  EXPECT_NE(meshprep::stop_reason_text(p.decimate).find("seen before the drop and kept"), std::string::npos);
  const projector::SilhouetteReport s = projector::silhouette(scene.mesh, p.mesh, scene.layout, {});
  EXPECT_EQ(s.mean.coverage_error, 0.0) << s.mean.contour_chamfer_deg;
  // Without the recheck, the hole (what the test guards against).
  meshprep::Mesh m = scene.mesh;
  meshprep::clean(m);
  meshprep::DecimateOptions d = p.decimate_options;
  d.recheck_hidden = nullptr;
  meshprep::decimate(m, d);
  EXPECT_GT(projector::silhouette(scene.mesh, m, scene.layout, {}).mean.coverage_error, 1e-4);
}

TEST(Prepare, APreparerCleansAndCullsOnceForManyRuns) {
  const meshprep::Mesh input = sphere_and_hidden_wall();
  const Layout layout = probe_at({0, 0, 5});
  Preparer preparer(input, &layout);
  const HiddenFaces* first = &preparer.hidden();
  PrepareOptions o;
  o.cull = true;
  o.faces = 200;
  const Prepared a = preparer.run(o);
  o.faces = 60;
  const Prepared b = preparer.run(o);
  EXPECT_EQ(&preparer.hidden(), first);  // found once
  // The shared stages count in full in each run.
  EXPECT_EQ(a.seconds.cull, b.seconds.cull);
  EXPECT_EQ(a.seconds.clean, b.seconds.clean);
  EXPECT_GT(a.mesh.face_count(), b.mesh.face_count());
  // Each run is what a fresh one-shot run gives.
  EXPECT_TRUE(same_mesh(b.mesh, prepare(input, &layout, o).mesh));
  // Without culling the wall's faces stay.
  o.cull = false;
  const Prepared c = preparer.run(o);
  EXPECT_FALSE(c.cull.has_value());
  EXPECT_EQ(c.decimate.hidden_dropped, 0u);
}

TEST(Prepare, TargetsComeFromFacesThenRatioThenNone) {
  const meshprep::Mesh input = testutil::make_sphere(24, 12, 1.0);
  PrepareOptions o;
  o.ratio = 0.25;
  Preparer p(input, nullptr);
  EXPECT_EQ(p.run(o).decimate_options.target_faces, input.face_count() / 4);
  o.faces = 50;
  EXPECT_EQ(p.run(o).decimate_options.target_faces, 50u);
  PrepareOptions tiny;
  tiny.ratio = 1e-9;  // at least one face
  EXPECT_EQ(p.run(tiny).decimate_options.target_faces, 1u);
  PrepareOptions limit;
  limit.max_error_deg = 0.5;
  const Prepared l = p.run(limit);
  EXPECT_EQ(l.decimate_options.target_faces, 0u);
  EXPECT_EQ(l.decimate.stop, meshprep::StopReason::ErrorLimit);
  EXPECT_LE(l.decimate.max_error_deg, 0.5);
}

TEST(Prepare, BadRequestsThrowAndATakenPreparerIsSpent) {
  const meshprep::Mesh input = testutil::make_sphere(16, 8, 1.0);
  Preparer p(input, nullptr);
  PrepareOptions cull;
  cull.cull = true;
  EXPECT_THROW(p.run(cull), std::invalid_argument);  // no layout
  PrepareOptions ratio;
  ratio.ratio = 1.5;
  EXPECT_THROW(p.run(ratio), std::invalid_argument);
  PrepareOptions ok;
  ok.faces = 40;
  const Prepared taken = p.take(ok);
  EXPECT_LE(taken.mesh.face_count(), 40u);
  EXPECT_THROW(p.cleaned(), std::logic_error);
  EXPECT_THROW(p.run(ok), std::logic_error);
}

TEST(Prepare, NothingLeftAfterCleaningNamesTheInput) {
  meshprep::Mesh flat;
  flat.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};  // collinear: degenerate
  flat.faces = {{0, 1, 2}};
  flat.face_source = {0};
  Preparer p(flat, nullptr);
  p.set_name("drop/flat.obj");
  testutil::expect_input_error([&] { p.run(PrepareOptions{}); }, "drop/flat.obj", "no faces are left after cleaning");
}

TEST(Prepare, TheFileRunWritesTheMeshAndReportsEveryStage) {
  testutil::ScratchDir dir;
  const Layout layout = probe_at({0, 0, 5});
  meshprep::write_mesh(sphere_and_hidden_wall(), dir.path("in.obj"));
  PrepareOptions o;
  o.faces = 120;
  o.cull = true;
  o.decimate.provenance = true;
  const Prepared p = prepare_file(dir.path("in.obj"), dir.path("out.glb"), &layout, o);
  const meshprep::Mesh back = meshprep::read_mesh(dir.path("out.glb"));
  EXPECT_EQ(back.face_count(), p.mesh.face_count());
  EXPECT_EQ(testutil::count_temporaries(dir.dir()), 0);
  const nlohmann::json j = prepare_report(p);
  EXPECT_EQ(j["output_faces"], p.decimate.output_faces);
  EXPECT_EQ(j["stop_reason"], meshprep::stop_reason_text(p.decimate));
  EXPECT_TRUE(j.contains("cull"));
  for (const char* k : {"read", "clean", "cull", "decimate", "write", "total"})
    EXPECT_TRUE(j["stage_seconds"].contains(k)) << k;
  EXPECT_GT(j["stage_seconds"]["read"].get<double>(), 0.0);
  // Provenance: a list an output face, every input face in at most one.
  const nlohmann::json prov = nlohmann::json::parse(provenance_json(p.decimate));
  ASSERT_EQ(prov["sources"].size(), p.decimate.output_faces);
  std::vector<int> seen(p.input_faces, 0);
  for (const auto& list : prov["sources"]) {
    EXPECT_FALSE(list.empty());
    for (const auto& s : list) ++seen.at(s.get<std::size_t>());
  }
  for (const int n : seen) EXPECT_LE(n, 1);
  // Unreadable input: an InputError, nothing written.
  EXPECT_THROW(prepare_file(dir.path("missing.obj"), dir.path("x.glb"), nullptr, o), meshprep::InputError);
  EXPECT_FALSE(std::filesystem::exists(dir.path("x.glb")));
}

TEST(Prepare, EveryTypePrints) {
  std::ostringstream s;
  PrepareOptions o;
  o.faces = 10;
  o.cull = true;
  s << PrepareSetup{} << " " << o << " " << StageSeconds{};
  EXPECT_NE(s.str().find("PrepareSetup[CleanOptions["), std::string::npos) << s.str();
  EXPECT_NE(s.str().find("PrepareOptions[faces <= 10, culled]"), std::string::npos) << s.str();
  Prepared p;
  std::ostringstream q;
  q << p;
  EXPECT_EQ(q.str().rfind("Prepared[0 -> 0 faces, 0 s: read 0 s", 0), 0u) << q.str();
}
