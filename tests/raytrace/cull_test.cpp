// Culling's group tests: far clutter and closed-in pieces are decided by
// their bounds, with the same faces found as face by face.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <sstream>

#include "projector/raytrace/cull.h"
#include "tests/test_util.h"

namespace {

using meshprep::Mesh;

/// A probe at the centre of a walk volume 10 x 1 x 10 m about the origin.
projector::Layout walk_square() {
  projector::Layout l = testutil::layout_of({{0, 1.7, 0}});
  projector::Volume v;
  v.min = {-5, 1.2, -5};
  v.max = {5, 2.2, 5};
  l.walk_volumes = {v};
  return l;
}

/// A wall of two faces in the plane z = `z`, x in [-hx, hx], y in [y0, y1].
Mesh wall(double z, double hx, double y0, double y1) {
  Mesh w;
  w.positions = {{-hx, y0, z}, {hx, y0, z}, {hx, y1, z}, {-hx, y1, z}};
  w.faces = {{0, 1, 2}, {0, 2, 3}};
  w.face_source = {0, 1};
  return w;
}

/// Appends `part` to `m`, its sources numbered on from m's; returns the
/// first of them.
std::uint32_t add(Mesh& m, const Mesh& part) {
  const auto first = static_cast<std::uint32_t>(m.face_count());
  Mesh p = part;
  for (std::uint32_t f = 0; f < p.face_count(); ++f) p.face_source[f] = f;
  m.append(p, glm::dmat4(1.0), first);
  return first;
}

Mesh sphere_at(const glm::dvec3& c, double r, int nu, int nv) {
  Mesh s = testutil::make_sphere(nu, nv, r);
  for (auto& p : s.positions) p += c;
  return s;
}

std::size_t hidden_in(const projector::HiddenFaces& h, std::uint32_t first, std::size_t count) {
  return std::size_t(std::count_if(h.sources.begin(), h.sources.end(),
                                   [&](std::uint32_t s) { return s >= first && s < first + count; }));
}

/// Culling's hidden faces and report from walk_square(), with the group
/// tests and face by face.
struct BothWays {
  projector::HiddenFaces with;
  projector::CullReport with_report;
  projector::HiddenFaces without;
  projector::CullReport without_report;
};
BothWays cull_both_ways(const Mesh& m) {
  const projector::Layout l = walk_square();
  projector::CullOptions with = projector::decimation_cull_options(), without = with;
  without.group_tests = false;
  BothWays b;
  b.with = projector::hidden_faces(m, l, with, &b.with_report);
  b.without = projector::hidden_faces(m, l, without, &b.without_report);
  return b;
}

TEST(CullGroups, AFarForestOfSmallPiecesCostsNoFaceRays) {
  // 40 trees (closed spheres of 0.1 m, 224 faces, about 0.1 deg across
  // from the walk volume) 200 m behind a wall at z = -60 that hides them
  // from every viewer, and 40 in the open at z = +200. Each tree is one
  // cell: seen whole or hidden whole by its bounds, with no face ray.
  Mesh m;
  const std::uint32_t wall_first = add(m, wall(-60, 40, -10, 30));
  std::vector<std::uint32_t> behind, open;
  std::size_t tree_faces = 0;
  for (int i = 0; i < 40; ++i) {
    const double x = -4.5 + 9.0 * i / 39;
    const Mesh tree = sphere_at({x, 1.5, -200}, 0.1, 16, 8);
    tree_faces = tree.face_count();
    behind.push_back(add(m, tree));
    open.push_back(add(m, sphere_at({x * 4, 1.5, 200}, 0.1, 16, 8)));
  }
  const auto [hw, rw, ho, ro] = cull_both_ways(m);
  EXPECT_EQ(rw.face_rays, 0u) << rw;
  EXPECT_GT(ro.face_rays, 80 * tree_faces) << ro;  // face by face: every tree's faces
  EXPECT_EQ(rw.cells, 80u) << rw;
  EXPECT_EQ(rw.cell_faces_hidden, 40 * tree_faces) << rw;
  EXPECT_EQ(hidden_in(hw, wall_first, 2), 0u);
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(hidden_in(hw, behind[i], tree_faces), tree_faces) << "tree " << i << " behind the wall";
    EXPECT_EQ(hidden_in(hw, open[i], tree_faces), 0u) << "tree " << i << " in the open";
  }
  // Face by face, the trees behind are hidden too, and the open ones lose
  // only their backs (kept whole as cells: they are below a pixel).
  for (int i = 0; i < 40; ++i) EXPECT_EQ(hidden_in(ho, behind[i], tree_faces), tree_faces) << "tree " << i;
  EXPECT_GT(hw.sources.size(), 0u);
  EXPECT_LE(hw.sources.size(), ho.sources.size());
  std::ostringstream os;
  os << rw;
  EXPECT_NE(os.str().find("80 cells"), std::string::npos) << os.str();
}

TEST(CullGroups, APieceClosedInByABuildingIsHiddenByItsBounds) {
  // A closed building (a cube 10 m across, 20 m away) with a statue inside
  // (a sphere of 2 m, 2,208 faces, far above a pixel): the images hit the
  // building's front only; the statue's bounds are hidden from every eye,
  // so it goes whole without a ray to any of its faces.
  Mesh m;
  const std::uint32_t building = add(m, testutil::make_cube({-5, 0, -30}, 10.0));
  const Mesh statue = sphere_at({0, 3, -25}, 2.0, 48, 24);
  const std::uint32_t statue_first = add(m, statue);
  const auto [hw, rw, ho, ro] = cull_both_ways(m);
  EXPECT_EQ(hidden_in(hw, statue_first, statue.face_count()), statue.face_count());
  EXPECT_EQ(hw.sources, ho.sources);
  EXPECT_EQ(rw.pieces_hidden, 1u) << rw;
  EXPECT_EQ(rw.faces_in_hidden_pieces, statue.face_count()) << rw;
  EXPECT_LT(rw.face_rays, 12u * 200) << rw;  // the building's faces at most
  EXPECT_GT(ro.face_rays, statue.face_count()) << ro;
  EXPECT_GT(hidden_in(hw, building, 12), 0u);  // its back and far side
}

TEST(CullGroups, CellsOfAFarFineFacadeHideWhatAWallHidesWithFewRays) {
  // A facade 300 m away, finely tessellated (200 x 200 quads of 10 cm,
  // each under a pixel there), one piece; a wall 20 m before it hides its
  // left half from every viewer. Face by face, each hidden face costs a ray
  // from every eye to each of four points; in cells, a cell's bounds do.
  // The cells along the wall's edge stay whole: what is found hidden is
  // what face rays find, less a margin.
  Mesh m;
  Mesh facade = testutil::make_grid(200, 20.0);
  for (auto& p : facade.positions) p = glm::dvec3(p.x - 10, p.z, -300);
  const std::uint32_t facade_first = add(m, facade);
  add(m, wall(-280, 15, -1, 25));
  for (auto& p : m.positions)
    if (p.z == -280) p.x = std::min(p.x, 0.0) - (p.x < 0 ? 15 : 0);  // x in [-30, 0]
  const auto [hw, rw, ho, ro] = cull_both_ways(m);
  const std::size_t by_faces = hidden_in(ho, facade_first, facade.face_count());
  const std::size_t by_cells = hidden_in(hw, facade_first, facade.face_count());
  EXPECT_GT(by_faces, facade.face_count() * 4 / 10) << ro;  // the left half, less what is near the wall's edge
  EXPECT_LT(by_faces, facade.face_count() / 2) << ro;
  std::vector<std::uint32_t> only_cells;  // hidden by a cell's bounds, reached face by face
  std::set_difference(hw.sources.begin(), hw.sources.end(), ho.sources.begin(), ho.sources.end(),
                      std::back_inserter(only_cells));
  EXPECT_LE(only_cells.size(), by_faces / 100) << rw;
  EXPECT_GT(by_cells, by_faces * 9 / 10) << rw;
  EXPECT_GT(rw.cell_faces_hidden, by_faces / 2) << rw;
  EXPECT_LT(4 * (rw.face_rays + rw.group_rays), ro.face_rays) << rw << "\n" << ro;
}

}  // namespace
