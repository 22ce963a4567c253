// Where a viewer can be (points and boxes), and the viewpoints contours are
// judged from, arranged for the per-face loops of decimation (these run for
// every face of millions: coordinates in arrays, a box's eyes decided at
// once where they can be).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <utility>
#include <vector>

#include "meshprep/mesh.h"

namespace meshprep {

/// Where a viewer can be: points and boxes.
struct ViewingRegion {
  std::vector<glm::dvec3> points;
  std::vector<std::pair<glm::dvec3, glm::dvec3>> boxes;  ///< min, max
  /// Distance from `p` to the nearest point or box (0 inside a box).
  double distance(const glm::dvec3& p) const;
  /// The same, squared (one square root fewer a call).
  double distance2(const glm::dvec3& p) const;
  /// What decimation weighs a place by, from one pass over the points.
  struct Reach {
    double nearest2;   ///< distance2(p), at least floor2
    double point_sum;  ///< the sum over the points of 1 / max(|p - q|^2, floor2)^2
  };
  Reach reach(const glm::dvec3& p, double floor2) const;
  bool empty() const { return points.empty() && boxes.empty(); }
  /// The viewer's scale that derived lengths follow (decimation, culling,
  /// reference bakes): the diagonal of the bounds of every point and box.
  /// The sample plaza's 30 x 30 m walk volume gives 42.4 m; a scene read in
  /// other units gives the same in those units. 0 for an empty region or a
  /// single point.
  double extent() const;
  /// 26 viewpoints around `b` (corners, edge and face centres of the box
  /// grown to twice its size): "seen from all around".
  static ViewingRegion around(const Box3& b);
};

/// "ViewingRegion[2 points (x, y, z) ..., 1 box Box3[...]]": every point and box.
std::ostream& operator<<(std::ostream& os, const ViewingRegion& r);

/// The viewpoints contours are judged from: the region's points (weight 1
/// each), then each box sampled on a grid of about `spacing` metres (a
/// single layer across a side shorter than that: walk volumes are thin in
/// height; at most 65 a side), the box's eyes sharing a weight of 9.
struct ContourEyes {
  ContourEyes(const ViewingRegion& region, double spacing);
  std::size_t size() const { return x.size(); }
  /// 64-bit words of facing() bits a face needs.
  std::size_t words() const { return (size() + 63) / 64; }
  glm::dvec3 eye(std::size_t i) const { return {x[i], y[i], z[i]}; }
  /// Sets bit i (of words[i / 64], which start zeroed) when eye i is on the
  /// side of the plane through `a` that normal `n` points away from (the
  /// face is turned towards it). Same answer as testing every eye: a box's
  /// eyes are decided at once when the plane misses the box, and a row of
  /// its grid by a bisection when the plane cuts it.
  void facing(const glm::dvec3& n, const glm::dvec3& a, std::uint64_t* words) const;

  std::vector<double> x, y, z;         ///< the eyes, by coordinate
  std::vector<double> weight;          ///< of each eye's contour planes
  std::vector<std::size_t> box_start;  ///< eyes of box b: [box_start[b], box_start[b + 1]); box_start[0]: the points'
  std::vector<std::pair<glm::dvec3, glm::dvec3>> boxes;
  /// Eyes of each box along x, y, z; eye (i, j, k) is box_start[b] + (i n.y + j) n.z + k.
  std::vector<glm::ivec3> grid;
};

}  // namespace meshprep
