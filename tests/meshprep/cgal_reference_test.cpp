// Face counts of CGAL's own data meshes (Debian's libcgal-dev ships them in
// data.tar.gz), against CGAL's polygon-soup reader as an independent
// reference: it keeps every polygon, as panoprep must. Skips when absent.
// CGAL is heavy to compile: it lives in this one translation unit.
#include <gtest/gtest.h>

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Simple_cartesian.h>

#include <cstdlib>
#include <filesystem>

#include "meshprep/io/mesh_io.h"
#include "tests/test_util.h"

namespace fs = std::filesystem;

TEST(CgalDataMeshes, FaceCountsMatchCgalsPolygonSoupReader) {
  const std::string tarball = "/usr/share/doc/libcgal-dev/data.tar.gz";
  if (!fs::exists(tarball)) GTEST_SKIP() << "libcgal-dev's data.tar.gz is not installed";
  testutil::ScratchDir dir;
  const std::string cmd = "tar -xzf " + tarball + " -C '" + dir.dir().string() +
                          "' --wildcards 'data/meshes/*.off' 'data/meshes/*.ply' 'data/meshes/*.stl' 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  using Point = CGAL::Simple_cartesian<double>::Point_3;
  int compared = 0, both_refused = 0;
  for (const auto& e : fs::directory_iterator(dir.dir() / "data/meshes")) {
    const std::string p = e.path().string();
    if (fs::file_size(p) > (4u << 20)) continue;  // keep the test quick
    std::vector<Point> points;
    std::vector<std::vector<std::size_t>> polygons;
    const bool cgal_ok = CGAL::IO::read_polygon_soup(p, points, polygons) && !polygons.empty();
    std::size_t expected = 0;
    bool bad_index = false;
    for (const auto& poly : polygons) {
      expected += poly.size() >= 3 ? poly.size() - 2 : 0;
      for (auto i : poly) bad_index = bad_index || i >= points.size();
    }
    try {
      const meshprep::Mesh m = meshprep::read_mesh(p);
      EXPECT_TRUE(cgal_ok) << p << ": panoprep read " << m.face_count() << " faces, CGAL refused it";
      if (cgal_ok) {
        EXPECT_EQ(m.face_count(), expected) << p;
        // CGAL welds STL's per-facet vertices; panoprep keeps them (clean welds).
        if (e.path().extension() != ".stl") {
          EXPECT_EQ(m.vertex_count(), points.size()) << p;
        }
        ++compared;
      }
    } catch (const meshprep::InputError& err) {
      // Refusing is right only for what CGAL refuses too, or for what is
      // broken in a way CGAL does not check (indices, non-finite numbers).
      bool non_finite = false;
      for (const auto& q : points) non_finite = non_finite || !std::isfinite(q.x() + q.y() + q.z());
      EXPECT_TRUE(!cgal_ok || bad_index || non_finite) << p << ": panoprep refused a file CGAL reads: " << err.what();
      ++both_refused;
    }
  }
  std::printf("compared %d CGAL meshes, %d refused by both\n", compared, both_refused);
  EXPECT_GT(compared, 50);
}
