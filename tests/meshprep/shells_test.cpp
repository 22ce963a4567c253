// Retopology shells: unions of touching closed pieces and alpha wraps of
// clutter, closed and outward, with the outline kept and provenance whole.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include <glm/gtc/constants.hpp>

#include "meshprep/clean.h"
#include "meshprep/decimate.h"
#include "meshprep/retopo/shells.h"
#include "meshprep/solids.h"
#include "meshprep/stats.h"
#include "projector/raytrace/ray_scene.h"
#include "tests/test_util.h"

namespace {

using meshprep::Mesh;

/// Cubes of `size` at the given corners, each its own piece; face sources
/// are the face indices.
Mesh cubes(std::initializer_list<glm::dvec3> corners, double size = 1.0) {
  Mesh m;
  for (const glm::dvec3& c : corners) m.append(testutil::make_cube(c, size), glm::dmat4(1.0), 0);
  for (std::uint32_t f = 0; f < m.face_count(); ++f) m.face_source[f] = f;
  return m;
}

double signed_volume(const Mesh& m) {
  double v = 0;
  for (const auto& t : m.faces) v += glm::dot(m.positions[t.x], glm::cross(m.positions[t.y], m.positions[t.z])) / 6.0;
  return v;
}

std::size_t pieces(const Mesh& m) {
  std::size_t n = 0;
  meshprep::face_pieces(m.faces, m.vertex_count(), {}, &n);
  return n;
}

/// Whether `m` is closed and outward: every face in a solid.
bool closed_outward(const Mesh& m) { return meshprep::find_solids(m).faces_in_solids == m.face_count(); }

/// First-hit distances of rays from `eyes` over a grid of directions
/// (infinite on a miss): the outline and the surface seen.
std::vector<float> seen_from(const Mesh& m, const std::vector<glm::dvec3>& eyes) {
  const projector::RayScene scene(m);
  std::vector<float> t;
  for (const glm::dvec3& e : eyes)
    for (int i = 0; i < 64; ++i)
      for (int j = 0; j < 32; ++j) {
        const double th = glm::pi<double>() * (j + 0.5) / 32, ph = 2 * glm::pi<double>() * (i + 0.5) / 64;
        t.push_back(
            scene.intersect(e, glm::dvec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph))).t);
      }
  return t;
}

meshprep::ViewingRegion points(std::initializer_list<glm::dvec3> ps) {
  meshprep::ViewingRegion r;
  r.points = ps;
  return r;
}

TEST(Shells, TouchingBoxesBecomeOneClosedShellWithFewerFacesAndTheSameOutline) {
  // An L of three unit cubes meeting face to face: 36 faces in three
  // pieces, which edge collapse cannot take below 36 without moving the
  // outline. Their union is one closed piece; decimated losslessly it is an
  // L-shaped prism of 20 faces.
  const Mesh in = cubes({{0, 0, 0}, {1, 0, 0}, {0, 0, 1}});
  Mesh m = in;
  const meshprep::ViewingRegion view = points({{4, 3, 5}, {-3, 2, -4}});
  const meshprep::ShellResult s = meshprep::make_shells(m, view);
  EXPECT_EQ(s.report.unions, 1u) << s.report;
  EXPECT_EQ(s.report.pieces_united, 3u) << s.report;
  EXPECT_EQ(s.report.faces_replaced, 36u) << s.report;
  EXPECT_EQ(pieces(m), 1u);
  EXPECT_TRUE(closed_outward(m));
  EXPECT_NEAR(signed_volume(m), 3.0, 1e-9);
  meshprep::clean(m);
  meshprep::DecimateOptions o;
  o.max_error_deg = 0;  // lossless: only coplanar faces merge
  o.viewing = view;
  meshprep::DecimateResult r = meshprep::decimate(m, o);
  EXPECT_EQ(r.output_faces, 20u) << meshprep::stop_reason_text(r);
  EXPECT_TRUE(closed_outward(m));
  const std::vector<glm::dvec3> eyes = {{4, 3, 5}, {-3, 2, -4}, {0.5, 5, 0.5}, {3, -2, 3}};
  const std::vector<float> before = seen_from(in, eyes), after = seen_from(m, eyes);
  ASSERT_EQ(before.size(), after.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    ASSERT_EQ(std::isinf(before[i]), std::isinf(after[i])) << "ray " << i;
    if (!std::isinf(before[i])) {
      EXPECT_NEAR(before[i], after[i], 1e-5) << "ray " << i;
    }
  }
  // Provenance: every output face stands for input faces, every input face
  // is listed.
  meshprep::compose_provenance(s, m, r);
  ASSERT_EQ(r.sources_start.size(), m.face_count() + 1);
  std::vector<int> listed(in.face_count(), 0);
  for (std::size_t i = 0; i < m.face_count(); ++i) {
    EXPECT_LT(r.sources_start[i], r.sources_start[i + 1]) << "output face " << i << " stands for nothing";
    for (std::uint32_t k = r.sources_start[i]; k < r.sources_start[i + 1]; ++k) ++listed[r.sources[k]];
  }
  for (std::size_t f = 0; f < in.face_count(); ++f) EXPECT_GE(listed[f], 1) << "input face " << f;
}

TEST(Shells, OverlappingBoxesLoseWhatIsInsideEachOther) {
  // Two unit cubes overlapping in 0.5 x 0.75 x 0.75, and one apart: the
  // union of the two holds 2 - 0.28125; the third stays as it was.
  Mesh m = cubes({{0, 0, 0}, {0.5, 0.25, 0.25}, {5, 0, 0}});
  const meshprep::ShellResult s = meshprep::make_shells(m, points({{0, 0, 10}}));
  EXPECT_EQ(s.report.unions, 1u) << s.report;
  EXPECT_EQ(s.report.faces_replaced, 24u) << s.report;
  EXPECT_NEAR(signed_volume(m), 2 - 0.28125 + 1.0, 1e-9);
  EXPECT_EQ(pieces(m), 2u);
  EXPECT_TRUE(closed_outward(m));
  for (const auto& t : m.faces)
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 p = m.positions[t[k]];
      const bool inside_both = p.x > 0.5 && p.x < 1 && p.y > 0.25 && p.y < 1 && p.z > 0.25 && p.z < 1;
      EXPECT_FALSE(inside_both) << p.x << " " << p.y << " " << p.z;
    }
  // The third cube's faces keep their sources; the shell's are new.
  for (std::size_t f = 0; f < m.face_count(); ++f)
    EXPECT_TRUE(m.face_source[f] >= 24 && (m.face_source[f] < 36 || m.face_source[f] >= s.first_new_source));
}

TEST(Shells, ModesAreNamedAsTheCommandNamesThem) {
  EXPECT_FALSE(meshprep::shell_options_for("off").has_value());
  for (const auto& [mode, unions, wraps] :
       {std::tuple<const char*, bool, bool>{"union", true, false}, {"wrap", false, true}, {"both", true, true}}) {
    const auto o = meshprep::shell_options_for(mode);
    ASSERT_TRUE(o.has_value()) << mode;
    EXPECT_EQ(o->unions, unions) << mode;
    EXPECT_EQ(o->wraps, wraps) << mode;
  }
  EXPECT_THROW(meshprep::shell_options_for("all"), std::invalid_argument);
}

TEST(Shells, BoxesMeetingAlongAnEdgeOnlyAreLeftAsTheyWere) {
  // Their union would be non-manifold along the shared edge: CGAL refuses
  // it, and the two pieces stay.
  Mesh m = cubes({{0, 0, 0}, {1, 1, 0}});
  const Mesh before = m;
  const meshprep::ShellResult s = meshprep::make_shells(m, points({{0, 0, 10}}));
  EXPECT_EQ(s.report.unions, 0u) << s.report;
  EXPECT_EQ(s.report.union_refused, 1u) << s.report;
  EXPECT_EQ(m.faces, before.faces);
  EXPECT_EQ(m.face_source, before.face_source);
  std::ostringstream os;
  os << s.report;
  EXPECT_NE(os.str().find("1 refused"), std::string::npos) << os.str();
}

/// 64 pebbles (spheres of radius 2 cm, 224 faces each) in a 4 x 4 x 4 heap,
/// 6 cm apart centre to centre, welded.
Mesh pebbles() {
  Mesh m;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        Mesh s = testutil::make_sphere(16, 8, 0.02);
        for (auto& p : s.positions) p += glm::dvec3(0.06 * i, 0.06 * j, 0.06 * k);
        m.append(s, glm::dmat4(1.0), m.face_count());
      }
  meshprep::clean(m);
  return m;
}

TEST(Shells, TheWrapsAngleFollowsTheBudget) {
  // The angle a face subtends when the budget's faces tile the sphere.
  EXPECT_NEAR(meshprep::budget_angle_deg(2000), 4.5416, 1e-4);
  EXPECT_NEAR(meshprep::budget_angle_deg(41253), 1.0, 1e-5);
  // The pebbles 3 m away: without a target the alpha is 0.5 deg (2.6 cm,
  // the gaps between pebbles); at 200 faces 14.4 deg, a coarser wrap with
  // fewer faces; an angle given is used as given. Every wrap is closed,
  // outward and outside the pebbles.
  const Mesh heap = pebbles();
  const meshprep::ViewingRegion eye = points({{0.09, 0.09, 3}});
  meshprep::ShellOptions o;
  o.unions = false, o.wraps = true;
  const meshprep::ShellCandidates fine = meshprep::find_shells(heap, eye, o);
  const meshprep::ShellCandidates coarse = meshprep::find_shells(heap, eye, o, 200);
  o.wrap_angle_deg = 2.0;
  const meshprep::ShellCandidates given = meshprep::find_shells(heap, eye, o, 200);
  EXPECT_EQ(fine.report.wrap_angle_deg, 0.5);
  EXPECT_EQ(coarse.report.wrap_angle_deg, meshprep::budget_angle_deg(200));
  EXPECT_EQ(given.report.wrap_angle_deg, 2.0);
  // The offset follows the angle (a tenth of it, at least 0.02 deg).
  EXPECT_DOUBLE_EQ(fine.report.offset_angle_deg, 0.05);
  EXPECT_DOUBLE_EQ(coarse.report.offset_angle_deg, meshprep::budget_angle_deg(200) / 10);
  EXPECT_DOUBLE_EQ(given.report.offset_angle_deg, 2.0 / 10);
  for (const auto* c : {&fine, &coarse, &given}) {
    ASSERT_EQ(c->shells.size(), 1u) << c->report;
    Mesh m = heap;
    const meshprep::ShellResult r = meshprep::apply_shells(m, *c);
    EXPECT_EQ(pieces(m), 1u) << r.report;
    EXPECT_TRUE(closed_outward(m)) << r.report;
    const meshprep::Box3 b = heap.bounds(), w = m.bounds();
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(w.min[k] <= b.min[k] && w.max[k] >= b.max[k]) << r.report;
  }
  EXPECT_LT(coarse.shells[0].surface.faces.size(), given.shells[0].surface.faces.size());
  EXPECT_LT(given.shells[0].surface.faces.size(), fine.shells[0].surface.faces.size());
}

TEST(Shells, ClutterIsWrappedInOneClosedShellWithFewerFaces) {
  // 64 pebbles (spheres of 2 cm, 224 faces each) in a 4 x 4 x 4 heap 3 cm
  // apart, 30 m from the viewer: separate pieces edge collapse keeps apart.
  // Their wrap (alpha 0.5 deg there, 26 cm) is one closed outward piece
  // with fewer faces, outside the pebbles by about the offset and within
  // alpha of them.
  Mesh m = pebbles();
  const Mesh before = m;
  meshprep::ShellOptions o;
  o.unions = false, o.wraps = true;
  const meshprep::ShellResult s = meshprep::make_shells(m, points({{0, 0, 30}}), o);
  EXPECT_EQ(s.report.wraps, 1u) << s.report;
  EXPECT_EQ(s.report.pieces_wrapped, 64u) << s.report;
  EXPECT_LT(m.face_count(), before.face_count()) << s.report;
  EXPECT_EQ(pieces(m), 1u);
  EXPECT_TRUE(closed_outward(m));
  EXPECT_GT(signed_volume(m), 0);
  const meshprep::Box3 b = before.bounds(), w = m.bounds();
  const double alpha = 30 * std::tan(glm::radians(0.5));
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(w.min[k], b.min[k]);  // outside the input
    EXPECT_GE(w.max[k], b.max[k]);
    EXPECT_LT(b.min[k] - w.min[k], alpha);
    EXPECT_LT(w.max[k] - b.max[k], alpha);
  }
  // Every input face is listed by one new face.
  std::vector<int> listed(before.face_count(), 0);
  for (const std::uint32_t src : s.sources) ++listed[src];
  for (std::size_t f = 0; f < before.face_count(); ++f) EXPECT_EQ(listed[f], 1) << "input face " << f;
}

}  // namespace
