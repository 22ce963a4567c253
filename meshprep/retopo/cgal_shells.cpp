#include "meshprep/retopo/cgal_shells.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_mesh_to_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>

#include <array>

namespace meshprep::cgal {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

void to_arrays(const Soup& s, std::vector<Point>& points, std::vector<std::array<std::size_t, 3>>& faces) {
  points.clear(), faces.clear();
  for (const glm::dvec3& p : s.positions) points.emplace_back(p.x, p.y, p.z);
  for (const glm::uvec3& f : s.faces) faces.push_back({f.x, f.y, f.z});
}

bool to_surface_mesh(const Soup& s, SurfaceMesh& m) {
  std::vector<Point> points;
  std::vector<std::array<std::size_t, 3>> faces;
  to_arrays(s, points, faces);
  if (!PMP::is_polygon_soup_a_polygon_mesh(faces)) return false;
  PMP::polygon_soup_to_polygon_mesh(points, faces, m);
  return true;
}

Soup from_surface_mesh(const SurfaceMesh& m) {
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  PMP::polygon_mesh_to_polygon_soup(m, points, polygons);
  Soup s;
  for (const Point& p : points) s.positions.emplace_back(p.x(), p.y(), p.z());
  for (const auto& poly : polygons)
    for (std::size_t k = 1; k + 1 < poly.size(); ++k)  // the union and the wrap give triangles; fan otherwise
      s.faces.emplace_back(poly[0], poly[k], poly[k + 1]);
  return s;
}

bool bounds_a_volume(const SurfaceMesh& m) { return CGAL::is_closed(m) && PMP::does_bound_a_volume(m); }

}  // namespace

bool unite(const Soup& a, const Soup& b, Soup& out) {
  SurfaceMesh ma, mb, mu;
  if (!to_surface_mesh(a, ma) || !to_surface_mesh(b, mb)) return false;
  if (!bounds_a_volume(ma) || !bounds_a_volume(mb)) return false;
  // Self-intersections are looked for where the two meet only (CGAL
  // throws on one there): a whole-surface test costs more than the union.
  try {
    const auto np = CGAL::parameters::throw_on_self_intersection(true);
    if (!PMP::corefine_and_compute_union(ma, mb, mu, np, np)) return false;
  } catch (const PMP::Corefinement::Self_intersection_exception&) {
    return false;
  }
  out = from_surface_mesh(mu);
  return true;
}

Soup alpha_wrap(const Soup& in, double alpha, double offset) {
  std::vector<Point> points;
  std::vector<std::array<std::size_t, 3>> faces;
  to_arrays(in, points, faces);
  SurfaceMesh wrap;
  CGAL::alpha_wrap_3(points, faces, alpha, offset, wrap);
  return from_surface_mesh(wrap);
}

}  // namespace meshprep::cgal
