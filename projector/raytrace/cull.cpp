#include "projector/raytrace/cull.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <ostream>

#include "meshprep/algo/random.h"
#include "meshprep/solids.h"
#include "meshprep/util/progress.h"
#include "meshprep/util/timer.h"
#include "projector/raytrace/cull_internal.h"
#include "projector/raytrace/latlong.h"
#include "projector/scene/viewing_region.h"

namespace projector {

std::ostream& operator<<(std::ostream& os, const CullOptions& o) {
  os << "CullOptions[" << o.walk_samples << " walk samples, images " << o.image_width << " wide, "
     << o.face_test_viewpoints << " viewpoints a face test";
  if (o.near_eyes) {
    os << " and the nearest places of the walk volumes (";
    if (o.near_eye_spacing < 0)
      os << "derived spacing and steps)";
    else
      os << o.near_eye_spacing << " m apart, steps of " << o.normal_eye_step << " m)";
  }
  if (o.solids_hide_their_backs) os << ", solids hide their backs";
  if (o.group_tests)
    os << ", pieces and cells of " << o.cell_angle_deg << " deg (" << o.min_cell_faces << " faces) tested whole";
  return os << ", ring " << o.ring << ", seed " << o.seed << "]";
}

std::ostream& operator<<(std::ostream& os, const CullReport& r) {
  return os << "CullReport[" << r.removed_faces << " of " << r.input_faces << " faces removed, " << r.viewpoints
            << " viewpoints; seen in the images " << r.found_by_images << ", by face rays " << r.found_by_face_rays
            << " (" << r.face_rays << " rays, " << r.spared_by_solids << " eyes spared by solids), kept by the ring "
            << r.kept_by_ring << "; " << r.pieces_hidden << " pieces hidden by their bounds ("
            << r.faces_in_hidden_pieces << " faces), " << r.cells << " cells (" << r.cell_faces_seen << " faces seen, "
            << r.cell_faces_hidden << " hidden; " << r.group_rays << " rays); " << r.seconds << " s]";
}

namespace cull_detail {

CullContext::CullContext(const meshprep::Mesh& m, const Layout& layout, const CullOptions& o)
    : mesh(m),
      opt(o),
      scene(m),
      solids(o.solids_hide_their_backs ? meshprep::find_solids(m) : meshprep::Solids{}),
      region(layout.viewing_region()),
      viewing(to_viewing_region(layout)) {
  for (const auto& p : layout.probes) viewpoints.push_back(p.position);
  for (const auto& v : layout.views) viewpoints.push_back(v);
  for (const glm::dvec3& p : sample_viewing_region(layout, o.walk_samples, meshprep::seed_state(o.seed, 3)))
    viewpoints.push_back(p);
  extent = viewing.extent();
  near_spacing = o.near_eye_spacing >= 0 ? o.near_eye_spacing : kNearEyeSpacingPerExtent * extent;
  normal_step = o.normal_eye_step >= 0 ? o.normal_eye_step : kNormalEyeStepPerExtent * extent;
}

void CullContext::nearest_eyes(const meshprep::Box3& target, std::vector<std::pair<double, int>>& order,
                               std::vector<glm::dvec3>& eyes) const {
  const glm::dvec3 ctr = target.center();
  order.clear();
  for (std::size_t i = 0; i < viewpoints.size(); ++i) order.emplace_back(glm::length(viewpoints[i] - ctr), int(i));
  const std::size_t k = std::min<std::size_t>(order.size(), std::max(1, opt.face_test_viewpoints));
  std::partial_sort(order.begin(), order.begin() + k, order.end());
  for (std::size_t i = 0; i < k; ++i) eyes.push_back(viewpoints[order[i].second]);
  // Each walk volume's places nearest the target see what only a viewer
  // close by sees (a basin's floor behind its rim, looking down over it).
  // No sampled viewpoint need stand there.
  if (!opt.near_eyes) return;
  for (const Volume& v : region) {
    glm::dvec3 q;
    for (int a = 0; a < 3; ++a) {
      const double lo = std::max(v.min[a], target.min[a]), hi = std::min(v.max[a], target.max[a]);
      q[a] = lo <= hi ? std::clamp(ctr[a], lo, hi) : std::clamp(ctr[a], v.min[a], v.max[a]);
    }
    for (const double top : {0.0, 1.0}) {
      glm::dvec3 p = q;
      if (top > 0) p.y = v.max.y;
      for (const glm::dvec2 o :
           {glm::dvec2(0, 0), glm::dvec2(1, 0), glm::dvec2(-1, 0), glm::dvec2(0, 1), glm::dvec2(0, -1)})
        eyes.push_back(glm::clamp(p + near_spacing * glm::dvec3(o.x, 0.0, o.y), v.min, v.max));
    }
  }
}

}  // namespace cull_detail

namespace {

using cull_detail::CullContext;
using cull_detail::kHidden;
using cull_detail::kSeen;
using cull_detail::kUndecided;

/// Pass 1: ray images from every viewpoint mark the faces they hit.
void mark_image_hits(const CullContext& ctx, std::vector<std::atomic<char>>& state, CullReport& rep,
                     meshprep::Progress& progress) {
  const int W = ctx.opt.image_width, H = W / 2;
  for (const glm::dvec3& vp : ctx.viewpoints) {
    tbb::parallel_for(0, H, [&](int y) {
      ctx.scene.intersect_row(
          vp, W, [&](int x) { return latlong_direction(x + 0.5, y + 0.5, W, H); },
          [&](int, const Hit& h) {
            if (h.hit()) state[h.face].store(kSeen, std::memory_order_relaxed);
          });
    });
    progress.advance();
  }
  for (auto& x : state) rep.found_by_images += x.load() == kSeen;
}

/// Pass 2: direct rays to each face still undecided.
void test_faces(const CullContext& ctx, std::vector<std::atomic<char>>& state, CullReport& rep) {
  const meshprep::Mesh& m = ctx.mesh;
  const meshprep::Solids& solids = ctx.solids;
  const CullOptions& opt = ctx.opt;
  std::atomic<std::size_t> by_rays{0}, n_rays{0}, n_spared{0};
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, m.face_count(), 1024), [&](const tbb::blocked_range<std::size_t>& range) {
        std::vector<std::pair<double, int>> order;  // reused by the range's faces
        std::vector<glm::dvec3> eyes;
        std::size_t found = 0, rays = 0, spared = 0;
        for (std::size_t f = range.begin(); f != range.end(); ++f) {
          if (state[f].load(std::memory_order_relaxed) != kUndecided) continue;
          const glm::uvec3 t = m.faces[f];
          const glm::dvec3 a = m.positions[t.x], b = m.positions[t.y], c = m.positions[t.z];
          const glm::dvec3 ctr = (a + b + c) / 3.0;
          const glm::dvec3 pts[4] = {ctr, a + 0.1 * (ctr - a), b + 0.1 * (ctr - b), c + 0.1 * (ctr - c)};
          eyes.clear();
          ctx.nearest_eyes(meshprep::Box3{ctr, ctr}, order, eyes);
          // And the places it faces (along its normal, either side), which see
          // a column's flank that the places in front of it see edge-on.
          const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
          if (opt.near_eyes && std::isfinite(n.x))
            for (const Volume& v : ctx.region)
              for (const double d : {-10.0, -3.0, -1.0, 1.0, 3.0, 10.0})
                eyes.push_back(glm::clamp(ctr + d * ctx.normal_step * n, v.min, v.max));
          // A solid's face turned away from an eye outside its bounds is
          // behind the solid's front from there.
          if (!solids.face_solid.empty() && solids.face_solid[f] != meshprep::Solids::kNotSolid && std::isfinite(n.x)) {
            const std::uint32_t s = solids.face_solid[f];
            const std::size_t before = eyes.size();
            eyes.erase(std::remove_if(eyes.begin(), eyes.end(),
                                      [&](const glm::dvec3& e) {
                                        return solids.outside(s, e) &&
                                               glm::dot(n, e - ctr) < -1e-6 * glm::length(e - ctr);
                                      }),
                       eyes.end());
            spared += before - eyes.size();
          }
          // The centroid from every eye before the corners: most faces are
          // reached by it (the answer does not depend on the order).
          auto reached = [&] {
            for (const glm::dvec3& p : pts)
              for (const glm::dvec3& vp : eyes) {
                const glm::dvec3 d = p - vp;
                const double dist = glm::length(d);
                if (!(dist > 0)) continue;
                ++rays;
                // Nothing may lie before the face (any hit ends the test: an
                // occlusion ray, not a first-hit one).
                if (!ctx.scene.occluded(vp, d / dist, 0.0f, static_cast<float>(dist * (1.0 - 2e-5)))) return true;
              }
            return false;
          };
          if (reached()) {
            state[f].store(kSeen, std::memory_order_relaxed);
            ++found;
          }
        }
        by_rays += found, n_rays += rays, n_spared += spared;
      });
  rep.found_by_face_rays = by_rays.load();
  rep.face_rays = n_rays.load(), rep.spared_by_solids = n_spared.load();
}

/// keep[f]: 1 seen, 2 in the ring around what is seen, 0 hidden.
CullReport find_invisible(const meshprep::Mesh& m, const Layout& layout, const CullOptions& opt,
                          std::vector<char>& keep) {
  const meshprep::Timer t0;
  CullReport rep;
  rep.input_faces = m.face_count();
  const CullContext ctx(m, layout, opt);
  rep.viewpoints = ctx.viewpoints.size();
  const std::size_t nf = m.face_count();
  std::vector<std::atomic<char>> state(nf);
  for (auto& x : state) x.store(kUndecided, std::memory_order_relaxed);
  meshprep::Progress progress("culling", ctx.viewpoints.size() + 1);  // the face rays as one more
  mark_image_hits(ctx, state, rep, progress);
  if (opt.group_tests) cull_detail::decide_groups(ctx, state, rep);
  test_faces(ctx, state, rep);
  progress.finish();
  // Keep a ring around what is seen (by shared vertices).
  keep.assign(nf, 0);
  for (std::size_t f = 0; f < nf; ++f) keep[f] = state[f].load() == kSeen;
  for (int r = 0; r < opt.ring; ++r) {
    std::vector<char> vert(m.vertex_count(), 0);
    for (std::size_t f = 0; f < nf; ++f)
      if (keep[f])
        for (int k = 0; k < 3; ++k) vert[m.faces[f][k]] = 1;
    for (std::size_t f = 0; f < nf; ++f)
      if (!keep[f] && (vert[m.faces[f].x] || vert[m.faces[f].y] || vert[m.faces[f].z])) {
        keep[f] = 2;
        ++rep.kept_by_ring;
      }
  }
  for (std::size_t f = 0; f < nf; ++f) rep.removed_faces += !keep[f];
  rep.seconds = t0.seconds();
  return rep;
}

}  // namespace

CullReport cull_invisible(meshprep::Mesh& m, const Layout& layout, const CullOptions& opt) {
  const meshprep::Timer t0;
  std::vector<char> keep;
  CullReport rep = find_invisible(m, layout, opt, keep);
  meshprep::Mesh out;
  out.positions = m.positions;
  out.normals = m.normals;
  out.uv0 = m.uv0;
  out.colors = m.colors;
  out.materials = m.materials;
  for (std::size_t f = 0; f < m.face_count(); ++f) {
    if (!keep[f]) continue;
    out.faces.push_back(m.faces[f]);
    out.face_source.push_back(m.face_source[f]);
    if (m.has_face_materials()) out.face_material.push_back(m.face_material[f]);
  }
  m = std::move(out);  // unreferenced vertices go in the next clean or decimate
  rep.seconds = t0.seconds();
  return rep;
}

std::vector<char> seen_faces(const meshprep::Mesh& m, const Layout& layout, const CullOptions& opt) {
  std::vector<char> keep;
  find_invisible(m, layout, opt, keep);
  for (char& k : keep) k = k != 0;
  return keep;
}

HiddenFaces hidden_faces(const meshprep::Mesh& m, const Layout& layout, const CullOptions& opt, CullReport* report) {
  std::vector<char> keep;
  const CullReport rep = find_invisible(m, layout, opt, keep);
  if (report) *report = rep;
  // A source is hidden when none of its triangles is seen (a polygon's
  // triangles share one), in the margin when one of them is in the ring.
  std::vector<std::uint32_t> seen, ring;
  HiddenFaces h;
  for (std::size_t f = 0; f < m.face_count(); ++f)
    (keep[f] == 1 ? seen : keep[f] == 2 ? ring : h.sources).push_back(m.face_source[f]);
  auto sorted_unique = [](std::vector<std::uint32_t>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };
  sorted_unique(seen);
  auto is_seen = [&](std::uint32_t s) { return std::binary_search(seen.begin(), seen.end(), s); };
  for (auto* list : {&h.sources, &ring}) {
    sorted_unique(*list);
    list->erase(std::remove_if(list->begin(), list->end(), is_seen), list->end());
  }
  h.margin = ring;
  h.sources.insert(h.sources.end(), ring.begin(), ring.end());
  sorted_unique(h.sources);
  return h;
}

}  // namespace projector
