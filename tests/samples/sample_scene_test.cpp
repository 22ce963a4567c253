// The bundled sample: deterministic, the size the brief asks, and its files.
#include <gtest/gtest.h>

#include <filesystem>

#include "meshprep/io/mesh_io.h"
#include "meshprep/stats.h"
#include "projector/scene/layout.h"
#include "samples/sample_scene.h"
#include "tests/test_util.h"

using namespace samples;

TEST(SampleScene, FullDetailHasOneToTwoMillionTriangles) {
  const SampleScene s = build_sample_scene();
  EXPECT_GE(s.mesh.face_count(), 1000000u);
  EXPECT_LE(s.mesh.face_count(), 2000000u);
  EXPECT_EQ(s.mesh.colors.size(), s.mesh.vertex_count());
  EXPECT_GE(s.layout.probes.size(), 5u);
  EXPECT_LE(s.layout.probes.size(), 9u);
  for (const auto& p : s.layout.probes) EXPECT_NEAR(p.position.y, 1.7, 0.2) << p;
}

TEST(SampleScene, IsDeterministicAndDetailScales) {
  SampleOptions o;
  o.detail = 0.1;
  const SampleScene a = build_sample_scene(o), b = build_sample_scene(o);
  ASSERT_EQ(a.mesh.face_count(), b.mesh.face_count());
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
  o.detail = 0.02;
  EXPECT_LT(build_sample_scene(o).mesh.face_count(), a.mesh.face_count() / 4);
}

TEST(SampleScene, HasManyPiecesAndUnweldedSeams) {
  SampleOptions o;
  o.detail = 0.1;
  const auto st = meshprep::compute_stats(build_sample_scene(o).mesh);
  EXPECT_GT(st.as_indexed.components, 100u);
  // Welding joins pieces along their seams: fewer vertices and borders.
  EXPECT_LT(st.welded.vertices, st.vertices);
  EXPECT_LT(st.welded.border_edges, st.as_indexed.border_edges);
  EXPECT_EQ(st.degenerate_faces, 0u);
}

TEST(SampleScene, WritesMeshesLayoutAndManifestAndCaches) {
  testutil::ScratchDir dir;
  SampleOptions o;
  o.detail = 0.05;
  o.reference_width = 32;
  const SampleFiles f = write_sample(dir.path("s"), o);
  EXPECT_TRUE(f.generated);
  EXPECT_GT(meshprep::read_mesh(f.dense).face_count(), meshprep::read_mesh(f.simple).face_count());
  const projector::Layout l = projector::read_layout(f.layout);
  EXPECT_EQ(l.probes.size(), build_sample_scene(o).layout.probes.size());
  EXPECT_NE(testutil::read_text(f.manifest).find("\"plaza_low.glb\""), std::string::npos);
  // Every probe has its reference image, so the manifest's score budgets
  // can be judged.
  for (const projector::Probe& p : l.probes) {
    ASSERT_FALSE(p.color.empty()) << p.name;
    EXPECT_TRUE(std::filesystem::exists(p.color)) << p.color;
  }
  EXPECT_NE(testutil::read_text(f.manifest).find("\"min_ws_psnr_db\""), std::string::npos);
  EXPECT_FALSE(write_sample(dir.path("s"), o).generated);  // cached
  std::filesystem::remove_all(dir.path("s/ref"));
  EXPECT_TRUE(write_sample(dir.path("s"), o).generated) << "the images are part of the sample";
  o.seed = 8;
  EXPECT_TRUE(write_sample(dir.path("s"), o).generated);  // options changed
}

TEST(SampleScene, WithoutReferencesTheManifestHasNoScoreBudgets) {
  testutil::ScratchDir dir;
  SampleOptions o;
  o.detail = 0.02;
  o.reference_width = 0;
  const SampleFiles f = write_sample(dir.path("s"), o);
  for (const projector::Probe& p : projector::read_layout(f.layout).probes) EXPECT_TRUE(p.color.empty()) << p.name;
  const std::string manifest = testutil::read_text(f.manifest);
  EXPECT_EQ(manifest.find("min_ws_psnr_db"), std::string::npos);
  EXPECT_EQ(manifest.find("max_fallback_fraction"), std::string::npos);
  EXPECT_NE(manifest.find("max_wrong_surface"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.path("s/ref")));
}
