#include "bench/cgal_peer.h"
#include "meshprep/util/timer.h"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <array>
#include <vector>

namespace bench {

namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace SMS = CGAL::Surface_mesh_simplification;
namespace PMP = CGAL::Polygon_mesh_processing;

// Stops at the target in faces. CGAL's Count_stop_predicate counts edges,
// and 1.5 x the target in edges stops below it in faces wherever the mesh
// has open borders or many pieces (2-7 % below on the sample and the 5M
// scene): the peer was then compared with fewer faces than panoprep had.
struct FaceCountStop {
  std::size_t target;
  template <typename F, typename Profile>
  bool operator()(const F&, const Profile& profile, std::size_t, std::size_t) const {
    return profile.surface_mesh().number_of_faces() <= target;
  }
};
}  // namespace

PeerResult cgal_lindstrom_turk(const meshprep::Mesh& welded, std::size_t target_faces) {
  PeerResult r;
  std::vector<Point> points;
  points.reserve(welded.vertex_count());
  for (const auto& p : welded.positions) points.emplace_back(p.x, p.y, p.z);
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(welded.face_count());
  for (const auto& f : welded.faces) faces.push_back({f.x, f.y, f.z});
  // Edge collapse needs an oriented 2-manifold: orienting the soup splits
  // non-manifold vertices (it reports whether it had to).
  const bool clean = PMP::orient_polygon_soup(points, faces);
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, faces, sm);
  r.note = clean ? "oriented as given" : "orient_polygon_soup split non-manifold vertices";
  if (!CGAL::is_triangle_mesh(sm)) {
    r.note = "not a triangle mesh after conversion";
    return r;
  }
  const meshprep::Timer t0;
  const FaceCountStop stop{target_faces};
  SMS::edge_collapse(sm, stop,
                     CGAL::parameters::get_cost(SMS::LindstromTurk_cost<SurfaceMesh>())
                         .get_placement(SMS::LindstromTurk_placement<SurfaceMesh>()));
  r.seconds = t0.seconds();
  sm.collect_garbage();
  for (auto v : sm.vertices()) {
    const Point& p = sm.point(v);
    r.mesh.positions.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces()) {
    std::array<std::uint32_t, 3> ids{};
    int i = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
      if (i < 3) ids[i++] = static_cast<std::uint32_t>(v.idx());
    r.mesh.faces.emplace_back(ids[0], ids[1], ids[2]);
    r.mesh.face_source.push_back(static_cast<std::uint32_t>(r.mesh.face_source.size()));
  }
  return r;
}

}  // namespace bench
