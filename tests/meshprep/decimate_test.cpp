// Cleaning and decimation on meshes with known answers.
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <glm/gtc/matrix_transform.hpp>

#include <array>
#include <cmath>
#include <sstream>

#include "meshprep/clean.h"
#include "meshprep/decimate.h"
#include "meshprep/decimate/spatial_order.h"
#include "meshprep/stats.h"
#include "projector/evaluate/silhouette.h"
#include "projector/scene/layout.h"
#include "projector/scene/viewing_region.h"
#include "samples/sample_scene.h"
#include "tests/test_util.h"

using namespace meshprep;

namespace {

/// A cube whose sides are n x n grids, each side its own vertices (as exports are).
Mesh tessellated_cube(int n) {
  Mesh m;
  auto side = [&](glm::dvec3 o, glm::dvec3 a, glm::dvec3 b) {
    const auto v0 = static_cast<std::uint32_t>(m.positions.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.positions.push_back(o + a * (double(i) / n) + b * (double(j) / n));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::uint32_t p = v0 + j * (n + 1) + i, q = p + 1, r = p + n + 2, s = p + n + 1;
        m.faces.emplace_back(p, q, r);
        m.faces.emplace_back(p, r, s);
        m.face_source.push_back(static_cast<std::uint32_t>(m.face_source.size()));
        m.face_source.push_back(static_cast<std::uint32_t>(m.face_source.size()));
      }
  };
  const glm::dvec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1), O(0.0);
  side(O, Y, X), side(Z, X, Y), side(O, Z, Y), side(X, Y, Z), side(O, X, Z), side(Y, Z, X);
  return m;
}

double signed_volume(const Mesh& m) {
  double v = 0;
  for (const auto& f : m.faces) v += glm::dot(m.positions[f.x], glm::cross(m.positions[f.y], m.positions[f.z])) / 6.0;
  return v;
}

}  // namespace

TEST(Clean, WeldsSeamsAndDropsDegenerateAndDuplicateFaces) {
  Mesh m = tessellated_cube(2);
  m.faces.push_back(m.faces[0]);  // a duplicate
  m.face_source.push_back(999);
  m.faces.emplace_back(0, 0, 1);  // degenerate
  m.face_source.push_back(1000);
  m.positions.emplace_back(5, 5, 5);  // unreferenced
  const CleanReport r = clean(m);
  EXPECT_EQ(r.duplicate_faces, 1u);
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_EQ(r.unreferenced_vertices, 1u);
  EXPECT_EQ(m.vertex_count(), 26u);  // 6 * 9 - seams: a 3x3x3 lattice's surface
  const MeshStats s = compute_stats(m);
  EXPECT_EQ(s.as_indexed.border_edges, 0u);
  EXPECT_EQ(s.as_indexed.components, 1u);
  std::ostringstream topology, options;
  topology << s.as_indexed;
  EXPECT_EQ(topology.str(),
            "TopologyCounts[26 vertices (0 unreferenced), 1 components, 0 border edges, 0 non-manifold edges]");
  options << CleanOptions{};
  EXPECT_EQ(options.str(),
            "CleanOptions[weld within 1e-06 x the diagonal, degenerate faces removed, duplicate faces removed]");
}

TEST(Decimate, ATessellatedCubeGoesToTwelveFacesWithZeroError) {
  Mesh m = tessellated_cube(8);
  clean(m);
  DecimateOptions o;
  o.target_faces = 12;
  const DecimateResult r = decimate(m, o);
  EXPECT_EQ(r.output_faces, 12u) << stop_reason_text(r);
  EXPECT_LT(r.max_error_deg, 1e-4);  // zero, up to rounding
  EXPECT_NEAR(signed_volume(m), 1.0, 1e-9);
  const MeshStats s = compute_stats(m);
  EXPECT_EQ(s.as_indexed.border_edges, 0u);
  EXPECT_EQ(s.as_indexed.non_manifold_edges, 0u);
  for (const auto& p : m.positions)
    for (int k = 0; k < 3; ++k)
      EXPECT_TRUE(p[k] == 0.0 || p[k] == 1.0) << "a corner moved: (" << p.x << ", " << p.y << ", " << p.z << ")";
}

TEST(Decimate, OptionsAndResultPrintWhatTheySay) {
  DecimateOptions o;
  std::ostringstream around;
  around << o;
  for (const char* part : {"DecimateOptions[faces (no target), max error (no limit), viewing (around the mesh), min "
                           "view distance (derived), point viewer area (from the walk volumes)",
                           "contour weight 32", "pieces may be removed"})
    EXPECT_NE(around.str().find(part), std::string::npos) << around.str() << " lacks " << part;
  // A sphere seen from one point, to a face target.
  Mesh m = testutil::make_sphere(24, 12, 1.0);
  o.target_faces = 60;
  o.viewing.points = {{0, 0, 5}};
  const DecimateResult r = decimate(m, o);
  std::ostringstream so, sr, resolved;
  so << o;
  resolved << with_derived_lengths(o, m.bounds());
  // One point has no extent: the lengths follow the mesh's bounds (a
  // diagonal of 2 sqrt(3)).
  EXPECT_NE(resolved.str().find("min view distance 0.086"), std::string::npos) << resolved.str();
  sr << r;
  EXPECT_NE(so.str().find("DecimateOptions[faces <= 60, max error (no limit), viewing ViewingRegion[1 point (0, 0, 5), "
                          "0 boxes], min view distance (derived)"),
            std::string::npos)
      << so.str();
  for (const std::string& part :
       {"DecimateResult[" + std::to_string(r.input_faces) + " -> " + std::to_string(r.output_faces) + " faces, ",
        "\'" + stop_reason_text(r) + "\'", "provenance of " + std::to_string(r.sources.size()) + " faces]"})
    EXPECT_NE(sr.str().find(part), std::string::npos) << sr.str() << " lacks " << part;
  EXPECT_LE(r.output_faces, 60u);
}

TEST(Decimate, ABoxWeldedToTheGroundItStandsOnGoesToTwelvePlusTwoFaces) {
  // The weld joins the box's bottom to the ground grid at the points where
  // they coincide (as exports of a pedestal on paving are): without the
  // split of those vertices every collapse at them broke the link condition.
  Mesh m = testutil::make_grid(10, 10.0);
  Mesh box = tessellated_cube(4);
  for (auto& p : box.positions) p = glm::dvec3(4, 0, 4) + 2.0 * p;
  m.append(box, glm::dmat4(1.0), static_cast<std::uint32_t>(m.face_count()));
  clean(m);
  ASSERT_EQ(count_topology(m.faces, m.vertex_count()).components, 1u) << "the weld joined box and ground";
  DecimateOptions o;
  o.target_faces = 14;
  const DecimateResult r = decimate(m, o);
  EXPECT_EQ(r.vertices_split, 9u);
  EXPECT_EQ(r.output_faces, 14u) << stop_reason_text(r);
  EXPECT_LT(r.max_error_deg, 1e-4);
  for (const auto& p : m.positions)
    for (int k = 0; k < 3; ++k)
      EXPECT_TRUE(p[k] == 0.0 || p[k] == 10.0 || p[k] == 4.0 || p[k] == 6.0 || (k == 1 && p[k] == 2.0))
          << "a corner moved: (" << p.x << ", " << p.y << ", " << p.z << ")";
}

TEST(Decimate, FarFromTheOriginCornersStayExactAndErrorsStayTheSame) {
  // Survey coordinates: 500 km out. Quadrics of absolute positions lose
  // their digits there (|p|^2 ~ 1e11); the result must not.
  const glm::dvec3 offset(5e5, 1e3, -5e5);
  Mesh cube = tessellated_cube(8);
  clean(cube);
  for (auto& p : cube.positions) p += offset;
  DecimateOptions o;
  o.target_faces = 12;
  const DecimateResult rc = decimate(cube, o);
  EXPECT_EQ(rc.output_faces, 12u) << stop_reason_text(rc);
  EXPECT_LT(rc.max_error_deg, 1e-4);
  for (const auto& p : cube.positions)
    for (int k = 0; k < 3; ++k)
      EXPECT_TRUE(p[k] == offset[k] || p[k] == offset[k] + 1.0) << "a corner moved: " << p[k] - offset[k];

  Mesh near = testutil::make_sphere(64, 32, 1.0);
  for (auto& p : near.positions) p *= 1.0 + 0.05 * std::sin(5 * p.x) * std::cos(3 * p.z);
  Mesh far = near;
  for (auto& p : far.positions) p += offset;
  DecimateOptions s;
  s.target_faces = 300;
  const DecimateResult rn = decimate(near, s);
  const DecimateResult rf = decimate(far, s);
  EXPECT_EQ(rf.output_faces, rn.output_faces);
  EXPECT_NEAR(rf.max_error_deg, rn.max_error_deg, 0.01 * rn.max_error_deg);
  for (auto& p : far.positions) p -= offset;  // (a volume about the origin would lose the digits too)
  EXPECT_NEAR(signed_volume(far), signed_volume(near), 1e-3 * signed_volume(near));
}

TEST(Decimate, AMillimetreModelAndAKilometreOneDecimateAlike) {
  // Tiny and huge triangles: every threshold (degenerate, noise, ties) is
  // relative, and errors are angles, so the same scene at 1e-3 and 1e3
  // times the size, seen from viewpoints scaled with it, gives the same
  // result scaled.
  Mesh base = testutil::make_sphere(64, 32, 1.0);
  for (auto& p : base.positions) p *= 1.0 + 0.05 * std::sin(5 * p.x) * std::cos(3 * p.z);
  std::vector<DecimateResult> results;
  std::vector<Mesh> meshes;
  for (const double scale : {1e-3, 1.0, 1e3}) {
    Mesh m = base;
    for (auto& p : m.positions) p *= scale;
    DecimateOptions o;
    o.target_faces = 300;
    o.viewing.points = {glm::dvec3(3, 0.5, 0) * scale, glm::dvec3(-2, 1, 2) * scale};
    o.viewing.boxes = {{glm::dvec3(-4, -1, 3) * scale, glm::dvec3(4, 1, 5) * scale}};
    o.min_view_distance *= scale;
    o.contour_eye_spacing *= scale;
    o.thin_piece_size *= scale;
    results.push_back(decimate(m, o));
    for (auto& p : m.positions) p /= scale;
    meshes.push_back(std::move(m));
  }
  for (std::size_t i : {0u, 2u}) {
    EXPECT_EQ(results[i].output_faces, results[1].output_faces) << "scale " << (i ? 1e3 : 1e-3);
    EXPECT_EQ(results[i].collapses, results[1].collapses);
    EXPECT_NEAR(results[i].max_error_deg, results[1].max_error_deg, 1e-6 * results[1].max_error_deg);
    ASSERT_EQ(meshes[i].vertex_count(), meshes[1].vertex_count());
    double worst = 0;
    for (std::size_t v = 0; v < meshes[1].vertex_count(); ++v)
      worst = std::max(worst, glm::length(meshes[i].positions[v] - meshes[1].positions[v]));
    EXPECT_LT(worst, 1e-9) << "scale " << (i ? 1e3 : 1e-3) << ": unit-sized positions differ by " << worst;
  }
}

TEST(Decimate, ProvenanceListsEveryInputFaceOnceUnderTheOutputFaceThatCoversIt) {
  // Each of the cube's 12 output faces must stand for input faces of its own
  // side (the same plane), and the lists together hold every input face.
  const Mesh input = tessellated_cube(6);
  Mesh m = input;
  DecimateOptions o;
  o.target_faces = 12;
  const DecimateResult r = decimate(m, o);
  ASSERT_EQ(r.output_faces, 12u) << stop_reason_text(r);
  ASSERT_EQ(r.sources_start.size(), 13u);
  std::vector<int> seen(input.face_count(), 0);
  auto unit_normal = [](const Mesh& mesh, std::size_t f) {
    const glm::uvec3 t = mesh.faces[f];
    return glm::normalize(
        glm::cross(mesh.positions[t.y] - mesh.positions[t.x], mesh.positions[t.z] - mesh.positions[t.x]));
  };
  double covered_area = 0;
  for (std::size_t i = 0; i < 12; ++i) {
    const glm::dvec3 n = unit_normal(m, i);
    ASSERT_LT(r.sources_start[i], r.sources_start[i + 1]) << "output face " << i << " lists no source";
    bool has_own_source = false;
    for (std::uint32_t k = r.sources_start[i]; k < r.sources_start[i + 1]; ++k) {
      const std::uint32_t src = r.sources[k];  // face_source ids: the input's face indices here
      ASSERT_LT(src, input.face_count());
      ++seen[src];
      has_own_source = has_own_source || src == m.face_source[i];
      EXPECT_GT(glm::dot(unit_normal(input, src), n), 1 - 1e-9)
          << "output face " << i << " lists face " << src << " of another side";
      const glm::uvec3 t = input.faces[src];
      covered_area += 0.5 * glm::length(glm::cross(input.positions[t.y] - input.positions[t.x],
                                                   input.positions[t.z] - input.positions[t.x]));
    }
    EXPECT_TRUE(has_own_source) << "output face " << i << " does not list its own face_source";
  }
  for (std::size_t f = 0; f < seen.size(); ++f) EXPECT_EQ(seen[f], 1) << "input face " << f;
  EXPECT_NEAR(covered_area, 6.0, 1e-9);
}

TEST(Decimate, WithoutProvenanceTheSameMeshComesOutAndNoListsAreFilled) {
  Mesh with = testutil::make_sphere(24, 12, 1.0), without = with;
  DecimateOptions o;
  o.target_faces = 100;
  const DecimateResult a = decimate(with, o);
  o.provenance = false;
  std::ostringstream so;
  so << o;
  EXPECT_NE(so.str().find(", no provenance]"), std::string::npos) << so.str();
  const DecimateResult b = decimate(without, o);
  EXPECT_EQ(a.sources_start.size(), a.output_faces + 1);
  EXPECT_TRUE(b.sources_start.empty() && b.sources.empty());
  std::ostringstream sb;
  sb << b;
  EXPECT_NE(sb.str().find(", no provenance]"), std::string::npos) << sb.str();
  EXPECT_EQ(with.faces, without.faces);
  EXPECT_EQ(with.positions, without.positions);
  EXPECT_EQ(with.face_source, without.face_source);
}

TEST(Decimate, ProvenanceLeavesOutTheFacesOfRemovedPieces) {
  Mesh m = testutil::make_sphere(24, 12, 1.0);
  const std::size_t big = m.face_count();
  Mesh far = testutil::make_sphere(6, 4, 0.01);  // a tiny piece far away: removed whole first
  for (auto& p : far.positions) p += glm::dvec3(50, 0, 0);
  m.append(far, glm::dmat4(1.0), static_cast<std::uint32_t>(big));
  DecimateOptions o;
  o.target_faces = big / 2;
  o.viewing.points = {{0, 0, 3}};
  const DecimateResult r = decimate(m, o);
  ASSERT_EQ(r.pieces_removed, 1u);
  std::vector<int> seen(big + far.face_count(), 0);
  for (const std::uint32_t src : r.sources) ++seen.at(src);
  for (std::size_t f = 0; f < seen.size(); ++f) EXPECT_EQ(seen[f], f < big ? 1 : 0) << "input face " << f;
}

TEST(Decimate, NeverExceedsTheBudgetAndClosedStaysClosed) {
  for (std::size_t target : {2000u, 500u, 120u, 40u, 12u}) {
    Mesh m = testutil::make_sphere(64, 32, 1.0);
    DecimateOptions o;
    o.target_faces = target;
    const DecimateResult r = decimate(m, o);
    EXPECT_LE(m.face_count(), target) << stop_reason_text(r);
    EXPECT_EQ(r.output_faces, m.face_count());
    const MeshStats s = compute_stats(m);
    EXPECT_EQ(s.as_indexed.border_edges, 0u) << target;
    EXPECT_EQ(s.as_indexed.non_manifold_edges, 0u) << target;
    EXPECT_EQ(s.as_indexed.components, 1u) << target;
    EXPECT_EQ(s.degenerate_faces, 0u) << target;
    EXPECT_GT(signed_volume(m), 0.0) << "inside out at " << target;
  }
}

/// Decimates a copy of `base` on one thread and on two, expects the same
/// result from both (mesh, provenance, report), and returns the second.
static std::pair<Mesh, DecimateResult> decimate_on_one_thread_and_two(const Mesh& base, const DecimateOptions& o) {
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    Mesh m = base;
    const DecimateResult r = decimate(m, o);
    return std::make_pair(m, r);
  };
  const auto [one, r1] = run(1);
  auto two = run(2);
  EXPECT_EQ(one.faces, two.first.faces);
  EXPECT_EQ(one.positions, two.first.positions);
  EXPECT_EQ(r1.sources, two.second.sources);
  EXPECT_EQ(r1.max_error_deg, two.second.max_error_deg);
  EXPECT_EQ(r1.pieces_removed, two.second.pieces_removed);
  EXPECT_EQ(r1.collapses, two.second.collapses);
  return two;
}

TEST(Decimate, ManyBlocksGiveTheSameResultOnOneThreadOrTwoAndStayClosed) {
  // 80k vertices: several blocks of the passes' parallel part, and collapses
  // reaching across blocks. A bumpy radius makes the ranking uneven.
  Mesh base = testutil::make_sphere(400, 200, 1.0);
  for (auto& p : base.positions) p *= 1.0 + 0.02 * std::sin(7 * p.x) * std::cos(5 * p.y + 3 * p.z);
  DecimateOptions o;
  o.target_faces = 3000;
  const auto [two, r2] = decimate_on_one_thread_and_two(base, o);
  EXPECT_LE(two.face_count(), o.target_faces);
  EXPECT_GT(two.face_count(), o.target_faces * 9 / 10);
  const MeshStats s = compute_stats(two);
  EXPECT_EQ(s.as_indexed.border_edges, 0u);
  EXPECT_EQ(s.as_indexed.non_manifold_edges, 0u);
  EXPECT_EQ(s.as_indexed.components, 1u);
  EXPECT_EQ(s.degenerate_faces, 0u);
  EXPECT_GT(signed_volume(two), 0.0);
}

TEST(Decimate, ManyBlocksWithManyPiecesGiveTheSameResultOnOneThreadOrTwo) {
  // A field of 600 pebbles (each its own piece, across all blocks) around a
  // bumpy sphere: piece removals wait for the serial part, collapses inside
  // pebbles run in the blocks, and both count the faces of one piece.
  Mesh base = testutil::make_sphere(160, 80, 1.0);
  for (auto& p : base.positions) p *= 1.0 + 0.03 * std::sin(9 * p.x) * std::cos(4 * p.z);
  for (int i = 0; i < 600; ++i) {
    glm::dmat4 at(1.0);
    const double a = 0.37 * i, r = 3.0 + 0.05 * i;
    at[3] = glm::dvec4(r * std::cos(a), 0.1 * (i % 7), r * std::sin(a), 1.0);
    base.append(testutil::make_sphere(12, 6, 0.05 + 0.0002 * i), at, static_cast<std::uint32_t>(base.face_count()));
  }
  ASSERT_GT(base.vertex_count(), 3u * 16384u);
  DecimateOptions o;
  o.target_faces = 1500;  // below 600 tetrahedra: pebbles must go
  o.viewing.points = {{0.0, 0.5, 0.0}};
  const auto [two, r2] = decimate_on_one_thread_and_two(base, o);
  EXPECT_GT(r2.pieces_removed, 100u) << "far pebbles should go whole";
  EXPECT_LE(two.face_count(), o.target_faces);
  const MeshStats s = compute_stats(two);
  EXPECT_EQ(s.as_indexed.border_edges, 0u);
  EXPECT_EQ(s.as_indexed.non_manifold_edges, 0u);
  EXPECT_EQ(s.degenerate_faces, 0u);
}

TEST(Decimate, TheLastPieceIsNeverRemovedToMeetABudget) {
  // A closed sphere cannot go below a tetrahedron; a budget of 2 faces is
  // met only by deleting everything, which is no answer: the result stays
  // above the budget, closed, and the report says why.
  Mesh m = testutil::make_sphere(16, 8, 1.0);
  DecimateOptions o;
  o.target_faces = 2;
  const DecimateResult r = decimate(m, o);
  EXPECT_GE(m.face_count(), 4u);
  EXPECT_EQ(r.output_faces, m.face_count());
  EXPECT_EQ(r.stop, StopReason::NoValidCollapse);
  EXPECT_TRUE(r.last_piece_kept);
  EXPECT_NE(stop_reason_text(r).find("last piece"), std::string::npos) << stop_reason_text(r);
  EXPECT_EQ(compute_stats(m).as_indexed.border_edges, 0u);
  // With a second, far piece, that one goes and the near one stays.
  Mesh two = testutil::make_sphere(16, 8, 1.0);
  glm::dmat4 far(1.0);
  far[3] = glm::dvec4(80.0, 0.0, 0.0, 1.0);
  two.append(testutil::make_sphere(16, 8, 1.0), far, static_cast<std::uint32_t>(two.face_count()));
  o.viewing.points = {{0.0, 0.0, 3.0}};
  const DecimateResult r2 = decimate(two, o);
  EXPECT_GE(two.face_count(), 4u);
  EXPECT_GE(r2.pieces_removed, 1u) << stop_reason_text(r2);
  for (const auto& p : two.positions) EXPECT_LT(p.x, 40.0) << "the far sphere should be the one removed";
}

TEST(Decimate, PassingTheBudgetByAWholePieceIsReported) {
  // A coarse near sphere and a small far tetrahedron, which no collapse
  // can reduce: removing it costs less than any collapse of the sphere,
  // though it takes 4 faces where the budget asks for 1. The result is
  // below the budget by more than a collapse's two faces, and says so.
  Mesh m = testutil::make_sphere(8, 4, 1.0);
  const std::size_t near_faces = m.face_count();
  Mesh tetra;
  tetra.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tetra.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  tetra.face_source = {0, 1, 2, 3};
  glm::dmat4 far(0.05);
  far[3] = glm::dvec4(60.0, 0.0, 0.0, 1.0);
  m.append(tetra, far, static_cast<std::uint32_t>(m.face_count()));
  DecimateOptions o;
  o.viewing.points = {{0.0, 0.0, 3.0}};
  o.target_faces = near_faces + 4 - 1;
  const DecimateResult r = decimate(m, o);
  EXPECT_LE(r.output_faces, o.target_faces);
  EXPECT_EQ(r.pieces_removed, 1u);
  ASSERT_LT(r.output_faces + 1, o.target_faces) << "the tetrahedron's removal should pass the budget";
  EXPECT_EQ(r.stop, StopReason::TargetReached);
  EXPECT_EQ(r.passed_by, o.target_faces - r.output_faces);
  EXPECT_EQ(stop_reason_text(r), "target faces reached, passed by " + std::to_string(o.target_faces - r.output_faces) +
                                     " faces: removing a whole piece cost less than any collapse left");
  EXPECT_EQ(r.output_faces, near_faces) << "the tetrahedron should be the piece removed";
  // Collapses alone land on the budget, or one face below it.
  Mesh one = testutil::make_sphere(8, 4, 1.0);
  o.target_faces = near_faces - 4;
  const DecimateResult r1 = decimate(one, o);
  EXPECT_GE(r1.output_faces + 1, o.target_faces);
  EXPECT_EQ(r1.stop, StopReason::TargetReached);
  EXPECT_EQ(r1.passed_by, 0u);
  EXPECT_EQ(stop_reason_text(r1), "target faces reached");
}

TEST(Decimate, TheSmallPlazaAtOnePercentKeepsItsWallsAndGround) {
  // The sample at detail 0.03 (the CLI test's demo: about 2,800 faces) to
  // 1 %, 28 faces. A piece that collapses in every pass must still be
  // removable in one: when it waited for the next pass, dearer removals
  // went first, the walls and the ground before the arcade's pieces, and
  // the views saw nothing (coverage error 0.99 with the points' weight).
  samples::SampleOptions so;
  so.detail = 0.03;
  const samples::SampleScene s = samples::build_sample_scene(so);
  Mesh m = s.mesh;
  for (auto& p : m.positions) p = glm::dvec3(glm::vec3(p));  // as the demo's file holds them
  clean(m);
  DecimateOptions o;
  o.viewing = projector::to_viewing_region(s.layout);
  o.target_faces = m.face_count() / 100;
  const DecimateResult r = decimate(m, o);
  EXPECT_LE(r.output_faces, o.target_faces) << stop_reason_text(r);
  EXPECT_LE(r.max_error_deg, 90.0);
  projector::SilhouetteOptions sopt;
  sopt.width = 256;
  const projector::SilhouetteReport sil = projector::silhouette(s.mesh, m, s.layout, sopt);
  EXPECT_LT(sil.mean.coverage_error, 0.05) << "the views should still be covered";
  std::printf("%zu -> %zu faces (%s), coverage error %.5f, wrong surface %.5f, chamfer %.3f deg\n", r.input_faces,
              r.output_faces, stop_reason_text(r).c_str(), sil.mean.coverage_error, sil.mean.wrong_surface,
              sil.mean.contour_chamfer_deg);
}

TEST(Decimate, CollapseErrorsAreAnglesThatNeverPassNinetyDegrees) {
  // A sphere inside a walk volume, seen from 1 cm (min_view_distance) and
  // decimated to a tetrahedron: its faces move by tenths of a metre,
  // tangents far above 1. The error is the angle of their RMS (never above
  // 90 deg, what a removal of the same faces costs at most), not the
  // tangent read as radians.
  Mesh m = testutil::make_sphere(32, 16, 1.0);
  DecimateOptions o;
  o.viewing.boxes = {{glm::dvec3(-1.1), glm::dvec3(1.1)}};
  o.min_view_distance = 0.01;
  o.target_faces = 4;
  const DecimateResult r = decimate(m, o);
  EXPECT_EQ(r.output_faces, 4u) << stop_reason_text(r);
  EXPECT_GT(r.max_error_deg, 60.0) << "the test should reach the regime where tangents pass 1";
  EXPECT_LE(r.max_error_deg, 90.0);
}

TEST(Decimate, ThePointsOfALayoutAreViewersOfTheirOwn) {
  // Two equal bumpy spheres 3 m beyond a 30 x 30 m walk volume, and a view
  // on the volume's side 3 m from one of them: the volume is the nearest
  // place of both, so only the view's own viewers tell them apart (1 /
  // D^4, point_viewer_area). The sphere it looks at keeps more of the budget.
  auto bumpy = [](const glm::dvec3& c) {
    Mesh s = testutil::make_sphere(64, 32, 1.0);
    for (auto& p : s.positions) p = c + p * (1.0 + 0.02 * std::sin(9 * p.x + 4 * p.y));
    return s;
  };
  const glm::dvec3 a(-5.0, 1.5, -19.0), b(5.0, 1.5, -19.0);
  auto faces_near_a = [&](double point_viewer_area, std::size_t* total) {
    Mesh m = bumpy(a);
    const std::size_t first = m.face_count();
    m.append(bumpy(b), glm::dmat4(1.0), static_cast<std::uint32_t>(first));
    DecimateOptions o;
    o.viewing.boxes = {{glm::dvec3(-15, 1.2, -15), glm::dvec3(15, 2, 15)}};
    o.viewing.points = {{-5.0, 1.5, -15.0}};
    o.point_viewer_area = point_viewer_area;
    o.target_faces = 600;
    decimate(m, o);
    std::size_t near_a = 0;
    for (const auto& f : m.faces) near_a += m.positions[f.x].x < 0;
    *total = m.face_count();
    return near_a;
  };
  std::size_t total_default = 0, total_off = 0;
  const std::size_t with_points = faces_near_a(DecimateOptions{}.point_viewer_area, &total_default);
  const std::size_t without = faces_near_a(0.0, &total_off);
  EXPECT_LE(total_default, 600u);
  EXPECT_NEAR(double(without) / double(total_off), 0.5, 0.05) << "as places alone, the two weigh alike";
  EXPECT_GT(double(with_points) / double(total_default), double(without) / double(total_off) + 0.05)
      << "the viewed sphere keeps more faces";
  std::printf("faces of the viewed sphere: %zu of %zu (points as viewers) / %zu of %zu (as places)\n", with_points,
              total_default, without, total_off);
}

TEST(Decimate, ErrorLimitStopsEarlyAndReportsTheAchievedError) {
  Mesh m = testutil::make_sphere(64, 32, 1.0);
  DecimateOptions o;
  o.max_error_deg = 0.5;
  const DecimateResult r = decimate(m, o);
  EXPECT_EQ(r.stop, StopReason::ErrorLimit);
  EXPECT_EQ(stop_reason_text(r), "error limit reached");
  EXPECT_LE(r.max_error_deg, 0.5);
  EXPECT_LT(m.face_count(), 64u * 31u * 2u);
  EXPECT_GT(m.face_count(), 12u);
}

TEST(Decimate, AnErrorLimitOfZeroTakesWhatMovesNothingAndNothingElse) {
  // A tessellated cube, turned off the axes and moved out (its planes'
  // rounding is no longer zero: without the rounding floor these stopped
  // at 24, 14 and 32 faces), beside a sphere: the cube goes to its 12
  // faces, every face of the sphere stays.
  struct Case {
    double angle, offset;
  };
  for (const Case c : {Case{0.3, 1e3}, Case{0.7, 1e3}, Case{1.9, 1e3}, Case{0.7, 1e5}}) {
    SCOPED_TRACE("turned by " + std::to_string(c.angle) + " rad, " + std::to_string(c.offset) + " m out");
    const glm::dmat3 turn =
        glm::dmat3(glm::rotate(glm::dmat4(1.0), c.angle, glm::normalize(glm::dvec3(1.0, 2.0, 3.0))));
    const glm::dvec3 far(c.offset, 20.0, -c.offset / 3);
    Mesh cube = tessellated_cube(8);
    for (auto& p : cube.positions) p = far + turn * p;
    Mesh sphere = testutil::make_sphere(24, 12, 1.0);
    const std::size_t sphere_faces = sphere.face_count();
    for (auto& p : sphere.positions) p += far + glm::dvec3(4.0, 0.0, 0.0);
    Mesh m = cube;
    m.append(sphere, glm::dmat4(1.0), static_cast<std::uint32_t>(cube.face_count()));
    clean(m);
    DecimateOptions o;
    o.max_error_deg = 0;
    std::ostringstream so;
    so << o;
    EXPECT_NE(so.str().find("max error 0 deg"), std::string::npos) << so.str();
    const DecimateResult r = decimate(m, o);
    EXPECT_EQ(r.output_faces, 12 + sphere_faces) << stop_reason_text(r);
    EXPECT_EQ(r.max_error_deg, 0.0);
    EXPECT_EQ(r.stop, StopReason::ErrorLimit);
    // The cube is still closed and whole.
    const MeshStats s = compute_stats(m);
    EXPECT_EQ(s.as_indexed.border_edges, 0u);
    EXPECT_EQ(s.as_indexed.components, 2u);
  }
}

TEST(Decimate, ThinGeometryNearTheViewerSurvivesWhileFarFlatGroundCollapses) {
  // 400 m of flat ground in 80,000 triangles, and a 2 cm railing bar 2 m
  // from the viewer, as a tessellated thin box.
  Mesh ground = testutil::make_grid(200, 400.0);
  for (auto& p : ground.positions) p -= glm::dvec3(200.0, 0.0, 200.0);
  const std::size_t ground_faces = ground.face_count();
  Mesh bar = tessellated_cube(10);
  for (auto& p : bar.positions) p = glm::dvec3(-0.5, 1.0, -2.0) + p * glm::dvec3(1.0, 0.02, 0.02);
  Mesh m = ground;
  m.append(bar, glm::dmat4(1.0), static_cast<std::uint32_t>(ground_faces));
  clean(m);
  DecimateOptions o;
  o.target_faces = m.face_count() / 100;
  o.viewing.points = {{0.0, 1.7, 0.0}};
  decimate(m, o);
  EXPECT_LE(m.face_count(), o.target_faces);
  std::size_t bar_faces = 0;
  Box3 bar_box;
  for (std::size_t f = 0; f < m.face_count(); ++f)
    if (m.face_source[f] >= ground_faces) {
      ++bar_faces;
      for (int k = 0; k < 3; ++k) bar_box.extend(m.positions[m.faces[f][k]]);
    }
  EXPECT_GE(bar_faces, 12u) << "the bar must stay a closed box";
  EXPECT_NEAR(bar_box.min.x, -0.5, 1e-3);
  EXPECT_NEAR(bar_box.max.x, 0.5, 1e-3);
  EXPECT_NEAR(bar_box.max.y - bar_box.min.y, 0.02, 1e-3);
  EXPECT_LE(m.face_count() - bar_faces, ground_faces / 100);
}

TEST(Decimate, RandomisedMeshesNeverCrashOrFlip) {
  testutil::Xorshift rng(12345);
  auto rnd = [&] { return rng.uniform(); };
  for (int trial = 0; trial < 400; ++trial) {
    // A noisy height field plus a soup of random triangles over shared
    // points (non-manifold, degenerate, anything).
    const int n = 8 + trial % 13;
    Mesh m = testutil::make_grid(n, 10.0);
    for (auto& p : m.positions) p.y = 0.3 * rnd();
    const std::size_t field_faces = m.face_count();
    const std::uint32_t base = static_cast<std::uint32_t>(m.vertex_count());
    for (int i = 0; i < 20; ++i) m.positions.push_back({20 + 3 * rnd(), 3 * rnd(), 3 * rnd()});
    for (int i = 0; i < 60; ++i) {
      m.faces.emplace_back(base + std::uint32_t(rnd() * 20), base + std::uint32_t(rnd() * 20),
                           base + std::uint32_t(rnd() * 20));
      m.face_source.push_back(static_cast<std::uint32_t>(m.face_source.size()));
    }
    const Mesh raw = m;
    clean(m);
    if (trial % 2 == 1) sort_spatially(m);  // what decimate() does to a file out of order
    DecimateOptions o;
    o.target_faces = 1 + static_cast<std::size_t>(rnd() * m.face_count());
    if (trial % 3 == 0) o.max_error_deg = 0.01 + rnd();
    if (trial % 4 >= 2) {  // some faces hidden (culling's), their errors judged apart
      for (const std::uint32_t src : m.face_source)
        if (rnd() < 0.3) o.hidden_sources.push_back(src);
      std::sort(o.hidden_sources.begin(), o.hidden_sources.end());
      o.hidden_sources.erase(std::unique(o.hidden_sources.begin(), o.hidden_sources.end()), o.hidden_sources.end());
    }
    DecimateResult r;
    ASSERT_NO_THROW(r = decimate(m, o));
    ASSERT_NO_THROW(m.validate());
    ASSERT_LE(r.max_error_deg, o.max_error_deg) << "trial " << trial;
    // Flipped: facing away from the surface it stands for (the area-weighted
    // normal of its sources in the input). Field faces all face up, so the
    // surface they stand for does too.
    auto area_normal = [](const Mesh& mesh, std::size_t f) {
      const glm::uvec3 t = mesh.faces[f];
      return 0.5 * glm::cross(mesh.positions[t.y] - mesh.positions[t.x], mesh.positions[t.z] - mesh.positions[t.x]);
    };
    for (std::size_t f = 0; f < m.face_count(); ++f) {
      glm::dvec3 stands_for(0.0);
      for (std::uint32_t k = r.sources_start[f]; k < r.sources_start[f + 1]; ++k)
        stands_for += area_normal(raw, r.sources[k]);
      const glm::dvec3 nrm = area_normal(m, f);
      ASSERT_GT(glm::dot(nrm, stands_for), 0.0) << "trial " << trial << ": face " << f << " flipped";
      if (m.face_source[f] < field_faces) {
        ASSERT_GT(stands_for.y, 0.0) << "trial " << trial;
      }
    }
  }
}

TEST(Decimate, SmallFarPiecesVanishWholeBeforeNearOnesAreDistorted) {
  // A near sphere and 30 small far pebbles (closed, so no collapse takes
  // them below 4 faces): at a budget below what the pebbles alone need,
  // pebbles go whole and the near sphere keeps its shape.
  Mesh m = testutil::make_sphere(32, 16, 1.0);
  const std::size_t near_faces = m.face_count();
  for (int i = 0; i < 30; ++i) {
    Mesh p = testutil::make_sphere(8, 4, 0.05);
    glm::dmat4 xf(1.0);
    xf[3] = glm::dvec4(60.0 + i, 0.0, 0.0, 1.0);
    m.append(p, xf, static_cast<std::uint32_t>(m.face_count()));
  }
  DecimateOptions o;
  o.viewing.points = {{0.0, 0.0, 3.0}};
  o.target_faces = 200;
  const DecimateResult r = decimate(m, o);
  EXPECT_LE(m.face_count(), 200u);
  EXPECT_GT(r.pieces_removed, 0u);
  std::size_t near_left = 0;
  for (auto s : m.face_source) near_left += s < near_faces;
  EXPECT_GE(near_left, 150u) << "the near sphere should keep most of the budget";
  const MeshStats st = compute_stats(m);
  EXPECT_EQ(st.as_indexed.border_edges, 0u);
  // Without piece removal every pebble stays (a tetrahedron at least) and
  // the result stops above the target, saying so.
  Mesh kept = testutil::make_sphere(32, 16, 1.0);
  for (int i = 0; i < 30; ++i) {
    glm::dmat4 xf(1.0);
    xf[3] = glm::dvec4(60.0 + i, 0.0, 0.0, 1.0);
    kept.append(testutil::make_sphere(8, 4, 0.05), xf, static_cast<std::uint32_t>(kept.face_count()));
  }
  o.remove_pieces = false;
  const DecimateResult k = decimate(kept, o);
  EXPECT_EQ(k.pieces_removed, 0u);
  EXPECT_EQ(compute_stats(kept).welded.components, 31u);
  EXPECT_GE(kept.face_count(), 31u * 4u);
}

#include "meshprep/solids.h"
#include "projector/raytrace/cull.h"

namespace {

/// One probe, and a walk volume 6 x 0.8 x 6 m in front of z = 2.
projector::Layout probe_and_walk_volume(const glm::dvec3& probe) {
  projector::Layout l;
  projector::Probe p;
  p.name = "p";
  p.position = probe;
  l.probes.push_back(p);
  projector::Volume v;
  v.min = {-3, 1.2, 2};
  v.max = {3, 2.0, 8};
  l.walk_volumes = {v};
  return l;
}

}  // namespace

TEST(Cull, AWallHiddenBehindAnotherFromEveryViewpointIsCulled) {
  // The viewing region is in front (z > 0) of wall A at z = -2; wall B at
  // z = -4 is behind A and smaller, so nobody in the region sees it. A
  // small tile in front of A must stay though image rays may miss it.
  auto wall = [](double z, double half, int n) {
    Mesh w = testutil::make_grid(n, 2 * half);
    for (auto& p : w.positions) p = glm::dvec3(p.x - half, p.z - half + 1.5, z);
    return w;
  };
  Mesh m = wall(-2.0, 30.0, 20);
  const std::size_t a_faces = m.face_count();
  m.append(wall(-4.0, 10.0, 10), glm::dmat4(1.0), static_cast<std::uint32_t>(m.face_count()));
  const std::size_t b_faces = m.face_count() - a_faces;
  m.append(wall(-1.5, 0.004, 1), glm::dmat4(1.0), static_cast<std::uint32_t>(m.face_count()));  // an 8 mm tile
  const projector::Layout l = probe_and_walk_volume({0, 1.7, 5});
  projector::CullOptions o;
  o.ring = 0;
  o.image_width = 256;  // coarse on purpose: the tile falls between image rays
  // The same faces, found and left in place, by their sources.
  projector::CullReport found;
  const projector::HiddenFaces hidden = projector::hidden_faces(m, l, o, &found);
  const projector::CullReport r = projector::cull_invisible(m, l, o);
  EXPECT_EQ(found.removed_faces, r.removed_faces);
  std::vector<std::uint32_t> b_sources;
  for (std::uint32_t s = static_cast<std::uint32_t>(a_faces); s < a_faces + b_faces; ++s) b_sources.push_back(s);
  EXPECT_EQ(hidden.sources, b_sources);
  EXPECT_TRUE(hidden.margin.empty());  // no ring
  EXPECT_EQ(r.removed_faces, b_faces);
  std::size_t a_left = 0, tile_left = 0;
  for (auto s : m.face_source) {
    a_left += s < a_faces;
    tile_left += s >= a_faces + b_faces;
  }
  EXPECT_EQ(a_left, a_faces);
  EXPECT_EQ(tile_left, 2u);
  EXPECT_GT(r.found_by_face_rays, 0u);
  std::ostringstream s;
  s << r;
  const std::string removed =
      std::to_string(r.removed_faces) + " of " + std::to_string(r.input_faces) + " faces removed";
  EXPECT_NE(s.str().find(removed), std::string::npos) << s.str();
}

TEST(Cull, ASolidsBackFacesCostNoRaysAndTheSameFacesAreFound) {
  // A closed sphere 1 m across before a wall, both seen from the walk
  // volume in front: the sphere's back is hidden by its own front, which
  // the solid test knows from each eye without rays; what is found hidden
  // is the same as with rays alone.
  Mesh m = testutil::make_sphere(48, 24, 0.5);
  for (auto& p : m.positions) p += glm::dvec3(0.3, 1.6, -1.0);
  const std::size_t sphere_faces = m.face_count();
  Mesh wall = testutil::make_grid(10, 8.0);
  for (auto& p : wall.positions) p = glm::dvec3(p.x - 4.0, p.z - 2.0, -3.0);
  m.append(wall, glm::dmat4(1.0), static_cast<std::uint32_t>(sphere_faces));
  const projector::Layout l = probe_and_walk_volume({0, 1.7, 5});
  projector::CullOptions with = projector::decimation_cull_options(), without = with;
  without.solids_hide_their_backs = false;
  projector::CullReport rw, ro;
  const projector::HiddenFaces hw = projector::hidden_faces(m, l, with, &rw);
  const projector::HiddenFaces ho = projector::hidden_faces(m, l, without, &ro);
  EXPECT_EQ(hw.sources, ho.sources);
  std::size_t sphere_hidden = 0;
  for (const std::uint32_t s : hw.sources) sphere_hidden += s < sphere_faces;
  EXPECT_GT(sphere_hidden, sphere_faces / 4) << rw;  // its back, seen from z > 2
  EXPECT_LT(sphere_hidden, sphere_faces * 3 / 4) << rw;
  EXPECT_GT(rw.spared_by_solids, sphere_hidden) << rw;
  EXPECT_EQ(ro.spared_by_solids, 0u) << ro;
  EXPECT_LT(rw.face_rays, ro.face_rays) << rw << "\n" << ro;
  std::ostringstream os;
  os << with;
  EXPECT_NE(os.str().find("solids hide their backs"), std::string::npos) << os.str();
}

TEST(Cull, AnInsideOutBoxIsNoSolidSoItsNearSideStays) {
  // A closed box with its normals in (a room, seen from outside): its near
  // side is turned away from the viewers yet is what they see. A test of
  // turning alone would cull it; the solid test checks the orientation.
  Mesh box = testutil::make_cube({-1, 1, -2}, 1.0);
  for (auto& t : box.faces) std::swap(t.y, t.z);
  const projector::Layout l = probe_and_walk_volume({0, 1.7, 5});
  projector::CullOptions o = projector::decimation_cull_options();
  o.image_width = 8;  // the images see next to nothing: every face is left to the face rays, where the test is
  const projector::HiddenFaces h = projector::hidden_faces(box, l, o);
  // The near side (z = -1) is faces whose three corners have z = -1.
  for (std::uint32_t f = 0; f < box.face_count(); ++f) {
    const glm::uvec3 t = box.faces[f];
    const bool near_side = box.positions[t.x].z == -1 && box.positions[t.y].z == -1 && box.positions[t.z].z == -1;
    const bool hidden = std::binary_search(h.sources.begin(), h.sources.end(), box.face_source[f]);
    if (near_side) {
      EXPECT_FALSE(hidden) << "face " << f;
    }
  }
  EXPECT_FALSE(h.sources.empty());  // the far side is behind the near one
  // A solid the viewers stand inside (outward normals, around the whole
  // viewing region): every face is turned away from them and every face is
  // what they see. Only eyes outside a solid's bounds are spared.
  const Mesh around = testutil::make_cube({-10, -1, -10}, 20.0);
  EXPECT_EQ(meshprep::find_solids(around).faces_in_solids, 12u);
  projector::CullReport r;
  EXPECT_TRUE(projector::hidden_faces(around, l, o, &r).sources.empty()) << r;
  EXPECT_GT(r.found_by_face_rays, 0u) << r;
}

TEST(Decimate, HiddenFacesWeighAlmostNothingAndWhatStandsForThemOnlyIsDropped) {
  // Wall A at z = -2 in front, wall B at z = -4 behind it, hidden. A
  // flattens to 2 faces, the target, which counts A's alone; what is left
  // of B (2 faces or more) goes at the end, and no list holds its faces.
  auto wall = [](double z, int n) {
    Mesh w = testutil::make_grid(n, 4.0);
    for (auto& p : w.positions) p = glm::dvec3(p.x - 2.0, p.z, z);
    return w;
  };
  Mesh m = wall(-2.0, 8);
  const std::size_t a_faces = m.face_count();
  m.append(wall(-4.0, 8), glm::dmat4(1.0), static_cast<std::uint32_t>(a_faces));
  clean(m);
  DecimateOptions o;
  o.target_faces = 2;
  o.viewing.points = {{0, 2, 5}};
  for (std::uint32_t s = static_cast<std::uint32_t>(a_faces); s < 2 * a_faces; ++s) o.hidden_sources.push_back(s);
  std::ostringstream so;
  so << o;
  EXPECT_NE(so.str().find(std::to_string(a_faces) + " hidden faces"), std::string::npos) << so.str();
  const DecimateResult r = decimate(m, o);
  EXPECT_GE(r.hidden_dropped, 2u) << stop_reason_text(r);
  EXPECT_EQ(r.output_faces, 2u);
  EXPECT_NE(stop_reason_text(r).find("then " + std::to_string(r.hidden_dropped) +
                                     " faces that stood for hidden faces only dropped"),
            std::string::npos)
      << stop_reason_text(r);
  for (const auto& p : m.positions) EXPECT_EQ(p.z, -2.0);
  std::vector<int> listed(2 * a_faces, 0);
  for (const std::uint32_t s : r.sources) ++listed[s];
  for (std::size_t s = 0; s < listed.size(); ++s) EXPECT_EQ(listed[s], s < a_faces ? 1 : 0) << "source " << s;
}

TEST(Decimate, CollapsesAmongHiddenFacesOnlyAreFreeOfTheErrorLimitAndUnreported) {
  // A flat wall in front (seen) and a sphere behind it (hidden). The
  // sphere's collapses move nothing a viewer sees: under an error limit
  // of 0.01 deg they are taken all the same (before, it kept every face
  // until the drop at the end), and the reported error is the wall's: 0.
  Mesh m = testutil::make_grid(8, 4.0);
  for (auto& p : m.positions) p = glm::dvec3(p.x - 2.0, p.z, -2.0);
  const std::size_t wall_faces = m.face_count();
  Mesh sphere = testutil::make_sphere(24, 12, 1.0);
  for (auto& p : sphere.positions) p += glm::dvec3(0, 2, -4);
  m.append(sphere, glm::dmat4(1.0), static_cast<std::uint32_t>(wall_faces));
  clean(m);
  const std::size_t sphere_faces = m.face_count() - wall_faces;
  DecimateOptions o;
  o.max_error_deg = 0.01;
  o.viewing.points = {{0, 2, 5}};
  for (std::uint32_t s = static_cast<std::uint32_t>(wall_faces); s < wall_faces + sphere_faces; ++s)
    o.hidden_sources.push_back(s);
  Mesh limited = m;
  const DecimateResult r = decimate(limited, o);
  EXPECT_EQ(r.output_faces, 2u) << r;
  EXPECT_EQ(r.max_error_deg, 0.0) << r;
  EXPECT_LT(r.hidden_dropped, sphere_faces / 4) << r;  // what was left of the sphere, collapsed
  // With a target, the sphere collapses too, and the error is still the
  // wall's.
  o.max_error_deg = std::numeric_limits<double>::infinity();
  o.target_faces = 2;
  Mesh targeted = m;
  const DecimateResult t = decimate(targeted, o);
  EXPECT_EQ(t.output_faces, 2u) << t;
  EXPECT_EQ(t.max_error_deg, 0.0) << t;
  // Seen, the sphere's collapses are limited and counted.
  o.hidden_sources.clear();
  o.target_faces = 0;
  o.max_error_deg = 0.01;
  Mesh seen = m;
  const DecimateResult u = decimate(seen, o);
  EXPECT_GT(u.output_faces, sphere_faces / 2) << u;
  EXPECT_GT(u.max_error_deg, 0.0) << u;
  EXPECT_LE(u.max_error_deg, 0.01) << u;
}

namespace {

/// The largest angle, seen from `eye`, by which the unit sphere's surface
/// at the input vertices with z above `z_min` moved in `out` (along the
/// ray from the sphere's centre; 90 deg where the ray meets nothing).
double sphere_displacement_deg(const Mesh& in, const Mesh& out, const glm::dvec3& eye, double z_min) {
  double worst = 0;
  for (const glm::dvec3& p : in.positions) {
    if (p.z <= z_min) continue;
    const glm::dvec3 d = glm::normalize(p);
    double r = -1;
    for (const glm::uvec3& t : out.faces) {  // Moller-Trumbore from the centre
      const glm::dvec3 a = out.positions[t.x], e1 = out.positions[t.y] - a, e2 = out.positions[t.z] - a;
      const glm::dvec3 h = glm::cross(d, e2);
      const double det = glm::dot(e1, h);
      if (std::abs(det) < 1e-14) continue;
      const glm::dvec3 s = -a;
      const double u = glm::dot(s, h) / det;
      const glm::dvec3 q = glm::cross(s, e1);
      const double v = glm::dot(d, q) / det, t_hit = glm::dot(e2, q) / det;
      if (u >= -1e-9 && v >= -1e-9 && u + v <= 1 + 1e-9 && t_hit > 0) r = std::max(r, t_hit);
    }
    const double angle = r < 0 ? 90.0 : std::atan(std::abs(r - 1.0) / glm::length(eye - p)) * 57.29577951308232;
    worst = std::max(worst, angle);
  }
  return worst;
}

}  // namespace

TEST(Decimate, WithHiddenFacesTheLimitHoldsOnTheSeenOnes) {
  // One sphere, its back hidden from the viewer in front: the collapses
  // that reach from the seen front into the hidden back carry both in
  // their quadrics, and the limit is on the seen part. The front moves by
  // no more than when nothing is hidden (within 10 %: a survivor's seen
  // part left out of the merge gave 2.7x, a collapse's other end left out
  // of its error 1.23x), the back goes at the drop, and the error reported
  // is within the limit.
  const Mesh sphere = testutil::make_sphere(64, 32, 1.0);
  Mesh turned = sphere;  // the poles on the z axis, facing the viewer and away
  for (auto& p : turned.positions) p = glm::dvec3(p.x, -p.z, p.y);
  const glm::dvec3 eye(0, 0, 5);
  DecimateOptions o;
  o.max_error_deg = 0.1;
  o.viewing.points = {eye};
  Mesh all_seen = turned;
  const DecimateResult ra = decimate(all_seen, o);
  for (std::uint32_t f = 0; f < turned.face_count(); ++f) {
    const glm::uvec3 t = turned.faces[f];
    if (turned.positions[t.x].z + turned.positions[t.y].z + turned.positions[t.z].z < -0.6)
      o.hidden_sources.push_back(f);
  }
  Mesh part_seen = turned;
  const DecimateResult rh = decimate(part_seen, o);
  EXPECT_LE(rh.max_error_deg, 0.1) << rh;
  EXPECT_GT(rh.hidden_dropped, 0u) << rh;
  EXPECT_LT(rh.output_faces, ra.output_faces) << rh << "\n" << ra;
  const double moved_all = sphere_displacement_deg(turned, all_seen, eye, 0.0);
  const double moved_part = sphere_displacement_deg(turned, part_seen, eye, 0.0);
  EXPECT_GT(moved_all, 0.0);
  EXPECT_LE(moved_part, 1.1 * moved_all) << "all seen: " << ra << "\npart seen: " << rh;
}

TEST(Decimate, TheTargetCountsSeenFacesSoTheOutputReachesItAfterTheHiddenOnesGo) {
  // A sphere 3 m in front of the viewer, seen, and a dense wall behind it,
  // hidden. The target counts the faces that stand for seen ones: the
  // output reaches it after those standing for the wall only are dropped
  // (before, it fell short of it by them).
  Mesh m = testutil::make_sphere(24, 12, 0.5);
  for (auto& p : m.positions) p += glm::dvec3(0, 2, 0);
  const std::size_t seen_faces = m.face_count();
  Mesh wall = testutil::make_grid(16, 4.0);
  for (auto& p : wall.positions) p = glm::dvec3(p.x - 2.0, p.z, -3.0);
  m.append(wall, glm::dmat4(1.0), static_cast<std::uint32_t>(seen_faces));
  clean(m);
  const std::size_t total = m.face_count();
  DecimateOptions o;
  o.target_faces = 60;
  o.viewing.points = {{0, 2, 3}};
  for (std::uint32_t s = static_cast<std::uint32_t>(seen_faces); s < total; ++s) o.hidden_sources.push_back(s);
  const DecimateResult r = decimate(m, o);
  EXPECT_GT(r.hidden_dropped, 0u) << stop_reason_text(r);
  EXPECT_LE(r.output_faces, o.target_faces);
  EXPECT_GE(r.output_faces + 1, o.target_faces) << stop_reason_text(r);  // a collapse removes one or two
  EXPECT_EQ(r.output_faces, m.face_count());
  // Every output face stands for some face of the sphere.
  ASSERT_EQ(r.sources_start.size(), r.output_faces + 1);
  for (std::size_t f = 0; f < r.output_faces; ++f) {
    bool seen = false;
    for (std::uint32_t i = r.sources_start[f]; i < r.sources_start[f + 1]; ++i) seen |= r.sources[i] < seen_faces;
    EXPECT_TRUE(seen) << "output face " << f;
  }
}

TEST(Cull, TheRingIsAMarginOfTheHiddenFacesNotSeenOnes) {
  // A closed box before the walk volume: its back and bottom are hidden,
  // and with a ring of 1 those touching seen faces are the margin. The
  // hidden sources are the same with or without the ring (the ring is
  // hidden too); cutting removes the hidden faces outside the margin.
  Mesh box = testutil::make_cube(glm::dvec3(-1, 0, -4), 2.0);
  for (int k = 0; k < 2; ++k) {  // each side in 4 x 4 quads: rings to count
    Mesh finer;
    for (std::size_t f = 0; f < box.face_count(); ++f) {
      const glm::uvec3 t = box.faces[f];
      const glm::dvec3 a = box.positions[t.x], b = box.positions[t.y], c = box.positions[t.z];
      const glm::dvec3 ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
      for (const auto& tri : {std::array<glm::dvec3, 3>{a, ab, ca}, std::array<glm::dvec3, 3>{ab, b, bc},
                              std::array<glm::dvec3, 3>{ca, bc, c}, std::array<glm::dvec3, 3>{ab, bc, ca}}) {
        const std::uint32_t i = static_cast<std::uint32_t>(finer.positions.size());
        for (const auto& p : tri) finer.positions.push_back(p);
        finer.faces.push_back({i, i + 1, i + 2});
        finer.face_source.push_back(static_cast<std::uint32_t>(finer.face_source.size()));
      }
    }
    box = std::move(finer);
    clean(box);
  }
  const projector::Layout l = probe_and_walk_volume({0, 1.7, 5});
  projector::CullOptions o = projector::decimation_cull_options();
  EXPECT_EQ(o.ring, 0);
  const projector::HiddenFaces none = projector::hidden_faces(box, l, o);
  o.ring = 1;
  projector::CullReport found;
  const projector::HiddenFaces ring = projector::hidden_faces(box, l, o, &found);
  EXPECT_TRUE(none.margin.empty());
  EXPECT_EQ(none.sources, ring.sources);
  ASSERT_FALSE(ring.margin.empty());
  EXPECT_LT(ring.margin.size(), ring.sources.size());  // the back's middle is beyond the ring
  EXPECT_TRUE(std::includes(ring.sources.begin(), ring.sources.end(), ring.margin.begin(), ring.margin.end()));
  EXPECT_EQ(found.kept_by_ring, ring.margin.size());
  EXPECT_GE(ring.sources.size(), box.face_count() / 3);  // the back and the bottom at least
  Mesh cut = box;
  const projector::CullReport r = projector::cull_invisible(cut, l, o);
  EXPECT_EQ(r.removed_faces, ring.sources.size() - ring.margin.size());
  for (const std::uint32_t s : cut.face_source)
    EXPECT_TRUE(!std::binary_search(ring.sources.begin(), ring.sources.end(), s) ||
                std::binary_search(ring.margin.begin(), ring.margin.end(), s))
        << "source " << s << " is hidden outside the margin, yet kept";
}

TEST(Decimate, HiddenFacesInTheMarginCountAndStay) {
  // Wall A seen, wall B behind it hidden and all of it in the margin: B is
  // weighted as hidden but counts toward the target and is not dropped.
  auto wall = [](double z) {
    Mesh w = testutil::make_grid(8, 4.0);
    for (auto& p : w.positions) p = glm::dvec3(p.x - 2.0, p.z, z);
    return w;
  };
  Mesh m = wall(-2.0);
  const std::size_t a_faces = m.face_count();
  m.append(wall(-4.0), glm::dmat4(1.0), static_cast<std::uint32_t>(a_faces));
  clean(m);
  DecimateOptions o;
  o.target_faces = 4;
  o.viewing.points = {{0, 2, 5}};
  for (std::uint32_t s = static_cast<std::uint32_t>(a_faces); s < 2 * a_faces; ++s) o.hidden_sources.push_back(s);
  o.hidden_margin = o.hidden_sources;
  const DecimateResult r = decimate(m, o);
  EXPECT_EQ(r.hidden_dropped, 0u) << stop_reason_text(r);
  EXPECT_EQ(r.output_faces, 4u) << stop_reason_text(r);
  std::size_t b_faces = 0;
  for (const auto& p : m.positions) b_faces += p.z == -4.0;
  EXPECT_GT(b_faces, 0u);  // B's vertices are still there
}

TEST(Decimate, NoHiddenFaceDropLeavesTheMeshEmpty) {
  // A seen box 30 m away and a dense hidden wall: a target of one face
  // would remove the box whole once it is a tetrahedron (no collapse is
  // left in it) and drop the wall's rest, leaving nothing. The box stays.
  // With every face hidden, none is dropped.
  auto quad = [](double x, double z, int n, double size) {
    Mesh q = testutil::make_grid(n, size);
    for (auto& p : q.positions) p = glm::dvec3(x + p.x, p.z, z);
    return q;
  };
  Mesh m = testutil::make_cube(glm::dvec3(-0.1, 0.0, -30.0), 0.2);
  const std::size_t seen_faces = m.face_count();
  m.append(quad(-2.0, -40.0, 12, 4.0), glm::dmat4(1.0), static_cast<std::uint32_t>(seen_faces));
  clean(m);
  const Mesh input = m;
  DecimateOptions o;
  o.target_faces = 1;
  o.viewing.points = {{0, 0.1, 0}};
  for (std::uint32_t s = static_cast<std::uint32_t>(seen_faces); s < input.face_count(); ++s)
    o.hidden_sources.push_back(s);
  const DecimateResult r = decimate(m, o);
  ASSERT_GT(r.output_faces, 0u) << stop_reason_text(r);
  for (const std::uint32_t s : m.face_source) EXPECT_LT(s, seen_faces) << stop_reason_text(r);
  EXPECT_NE(stop_reason_text(r).find("removing the last piece would leave nothing"), std::string::npos)
      << stop_reason_text(r);

  Mesh all = input;
  DecimateOptions every = o;
  every.target_faces = 20;
  every.hidden_sources.clear();
  for (std::uint32_t s = 0; s < input.face_count(); ++s) every.hidden_sources.push_back(s);
  const DecimateResult ra = decimate(all, every);
  EXPECT_EQ(ra.hidden_dropped, 0u);
  EXPECT_LE(ra.output_faces, 20u);
  EXPECT_GE(ra.output_faces, 19u) << stop_reason_text(ra);
  EXPECT_TRUE(ra.all_hidden);
  EXPECT_NE(stop_reason_text(ra).find("no face is seen from the viewing region"), std::string::npos)
      << stop_reason_text(ra);
}

TEST(Cull, AWellsFloorThatOnlyAViewerAboveItSeesIsKept) {
  // A 1 m square well, 1.1 m deep, under the walk volume (whose floor is at
  // 1.2 m): its floor shows only to a viewer nearly above it, never to the
  // probe 4 m away. Sampled viewpoints alone culled it; the walk volume's
  // places nearest each face see it.
  auto quad = [](glm::dvec3 o, glm::dvec3 u, glm::dvec3 v, int n) {
    Mesh q = testutil::make_grid(n, 1.0);
    for (auto& p : q.positions) p = o + p.x * u + p.z * v;
    return q;
  };
  Mesh m = quad({-0.5, 0, 4.5}, {1, 0, 0}, {0, 0, 1}, 4);  // the floor
  const std::size_t floor_faces = m.face_count();
  for (const auto& [o, u] : std::vector<std::pair<glm::dvec3, glm::dvec3>>{{{-0.5, 0, 4.5}, {1, 0, 0}},
                                                                           {{0.5, 0, 4.5}, {0, 0, 1}},
                                                                           {{0.5, 0, 5.5}, {-1, 0, 0}},
                                                                           {{-0.5, 0, 5.5}, {0, 0, -1}}})
    m.append(quad(o, u, {0, 1.1, 0}, 2), glm::dmat4(1.0), static_cast<std::uint32_t>(m.face_count()));
  const Mesh input = m;
  const projector::Layout l = probe_and_walk_volume({0, 1.7, 1});
  projector::CullOptions o;
  o.walk_samples = 0;
  o.ring = 0;
  o.image_width = 512;
  auto floor_left = [&](const Mesh& culled) {
    std::size_t n = 0;
    for (const auto s : culled.face_source) n += s < floor_faces;
    return n;
  };
  Mesh sampled_only = input;
  o.near_eyes = false;
  projector::cull_invisible(sampled_only, l, o);
  EXPECT_LT(floor_left(sampled_only), floor_faces);  // the failure this guards against
  o.near_eyes = true;
  std::ostringstream so;
  so << o;
  EXPECT_NE(so.str().find("nearest places of the walk volumes"), std::string::npos) << so.str();
  projector::cull_invisible(m, l, o);
  EXPECT_EQ(floor_left(m), floor_faces);
}

namespace {

/// An open tube of radius r along +Y from `base`, `around` x `rings` quads.
Mesh open_tube(const glm::dvec3& base, double r, double length, int around, int rings) {
  Mesh m;
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i < around; ++i) {
      const double a = 2 * M_PI * i / around;
      m.positions.push_back(base + glm::dvec3(r * std::cos(a), length * j / rings, r * std::sin(a)));
    }
  auto at = [&](int j, int i) { return static_cast<std::uint32_t>(j * around + (i % around)); };
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < around; ++i) {
      m.faces.emplace_back(at(j, i), at(j + 1, i), at(j + 1, i + 1));
      m.faces.emplace_back(at(j, i), at(j + 1, i + 1), at(j, i + 1));
    }
  m.face_source.resize(m.faces.size());
  for (std::size_t f = 0; f < m.faces.size(); ++f) m.face_source[f] = static_cast<std::uint32_t>(f);
  return m;
}

}  // namespace

TEST(Decimate, ThinPiecesKeepTheirCrossSection) {
  // A 3 cm baluster beside a bumpy 2 m sphere, both 4 m from the walk
  // volume. The sphere's faces are many and its error small; by area alone
  // the tube is cheap to flatten, yet its whole surface is outline. Weighted
  // as thin, it keeps more of its sides, and its width in every direction.
  const double r = 0.015;
  const glm::dvec3 c(0.5, 0.0, -4.0);
  const Mesh tube = open_tube(c, r, 1.0, 24, 16);
  Mesh ball = testutil::make_sphere(96, 48, 1.0);
  for (auto& p : ball.positions) p = glm::dvec3(-2.0, 1.0, -5.0) + p * (1.0 + 0.01 * std::sin(9 * p.x + 4 * p.y));
  auto run = [&](double thin_size, double* min_half_width) {
    Mesh m = tube;
    m.append(ball, glm::dmat4(1.0), static_cast<std::uint32_t>(tube.face_count()));
    DecimateOptions o;
    o.target_faces = 1000;
    o.thin_piece_size = thin_size;
    o.viewing.boxes = {{glm::dvec3(-3, 1.4, -1), glm::dvec3(3, 1.8, 1)}};
    const DecimateResult res = decimate(m, o);
    EXPECT_LE(m.face_count(), o.target_faces);
    EXPECT_EQ(res.thin_pieces, thin_size != 0 ? 1u : 0u);  // derived (negative): 1/70 of the region's 6.3 m
    // The tube's half-width in each horizontal direction, at its middle
    // faces' height range: its outline from a viewer at that bearing.
    std::size_t faces = 0;
    *min_half_width = 1e9;
    for (int deg = 0; deg < 180; ++deg) {
      const glm::dvec3 d(std::cos(deg * M_PI / 180), 0, std::sin(deg * M_PI / 180));
      double lo = 1e9, hi = -1e9;
      for (std::size_t f = 0; f < m.face_count(); ++f) {
        if (m.face_source[f] >= tube.face_count()) continue;
        for (int k = 0; k < 3; ++k) {
          const double s = glm::dot(m.positions[m.faces[f][k]] - c, d);
          lo = std::min(lo, s), hi = std::max(hi, s);
        }
      }
      *min_half_width = std::min(*min_half_width, 0.5 * (hi - lo));
    }
    for (std::size_t f = 0; f < m.face_count(); ++f) faces += m.face_source[f] < tube.face_count();
    return faces;
  };
  double weighted_width = 0, plain_width = 0;
  const std::size_t weighted = run(DecimateOptions{}.thin_piece_size, &weighted_width);
  const std::size_t plain = run(0.0, &plain_width);
  EXPECT_GT(weighted, plain) << "weighted as thin, the tube keeps more faces";
  EXPECT_GT(weighted_width, plain_width);
  EXPECT_GT(weighted_width, 0.94 * r) << "its narrowest outline (an octagon's is 0.92 r)";
  std::printf("tube faces %zu (weighted) / %zu (plain); narrowest half-width %.5f / %.5f of %.5f\n", weighted, plain,
              weighted_width, plain_width, r);
}
