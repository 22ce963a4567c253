// How many viewpoints culling needs: the sample culled with N walk samples
// (besides its probes and views), then looked at from held-out viewpoints
// of the same viewing region (another seed) in 360 ray images finer than
// culling's own: the share of the solid angle where a removed face was the
// first surface (a hole the culled mesh would open there), the faces
// removed, the face rays and the time. One line a case; the cases vary the
// walk samples, the face rays' viewpoints, the ring, and whether solids' back
// faces are spared rays (on the file as read and welded).
//   [PANOPREP_CULL_ROCKS=N] [PANOPREP_CULL_FAR=N] [PANOPREP_CULL_CASES=i,j] build/bin/panoprep_bench_cull [DETAIL] [HELD_OUT] [WIDTH] [CULL_WIDTH]
// (defaults 1, 16, 2048 and culling's own 256: the held-out images are
// finer than culling's, so small faces between its rays count).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <numeric>
#include <vector>

#include <glm/gtc/constants.hpp>

#include "meshprep/clean.h"
#include "meshprep/util/log.h"
#include "meshprep/util/timer.h"
#include "projector/raytrace/cull.h"
#include "projector/raytrace/latlong.h"
#include "projector/raytrace/ray_scene.h"
#include "projector/scene/layout.h"
#include "projector/scene/viewing_region.h"
#include "samples/builder.h"
#include "samples/sample_scene.h"

namespace {

/// A closed UV sphere (nu x nv, normals out) of radius r at c, its height
/// scaled to `half_height` (default r).
meshprep::Mesh uv_sphere(const glm::dvec3& c, double r, int nu, int nv, double half_height = -1) {
  const double hy = half_height > 0 ? half_height : r;
  meshprep::Mesh m;
  m.positions.push_back(c + glm::dvec3(0, hy, 0));
  for (int j = 1; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double th = glm::pi<double>() * j / nv, ph = 2 * glm::pi<double>() * i / nu;
      m.positions.push_back(
          c + glm::dvec3(r * std::sin(th) * std::cos(ph), hy * std::cos(th), r * std::sin(th) * std::sin(ph)));
    }
  m.positions.push_back(c - glm::dvec3(0, hy, 0));
  auto at = [&](int j, int i) { return std::uint32_t(1 + (j - 1) * nu + (i % nu)); };
  for (int i = 0; i < nu; ++i) m.faces.emplace_back(0, at(1, i + 1), at(1, i));
  for (int j = 1; j < nv - 1; ++j)
    for (int i = 0; i < nu; ++i) {
      m.faces.emplace_back(at(j, i), at(j, i + 1), at(j + 1, i + 1));
      m.faces.emplace_back(at(j, i), at(j + 1, i + 1), at(j + 1, i));
    }
  const auto last = std::uint32_t(m.positions.size() - 1);
  for (int i = 0; i < nu; ++i) m.faces.emplace_back(last, at(nv - 1, i), at(nv - 1, i + 1));
  m.face_source.assign(m.face_count(), 0);
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  meshprep::log::set_level(meshprep::log::Level::Quiet);
  samples::SampleOptions so;
  so.detail = argc > 1 ? std::atof(argv[1]) : 1.0;
  const int n_held = argc > 2 ? std::atoi(argv[2]) : 16;
  const int W = argc > 3 ? std::atoi(argv[3]) : 2048, H = W / 2;
  const int cull_width = argc > 4 ? std::atoi(argv[4]) : projector::CullOptions{}.image_width;
  samples::SampleScene scene = samples::build_sample_scene(so);
  meshprep::Mesh& dense = scene.mesh;
  // PANOPREP_CULL_ROCKS=N: N closed rocks (UV spheres of 2,208 faces, 0.3-1
  // m across, sunk to half their radius) strewn over the plaza, the closed
  // props that real sets hold and the sample has few of.
  samples::Rng rng(99);
  if (const char* env = std::getenv("PANOPREP_CULL_ROCKS"))
    for (int k = 0, n = std::atoi(env); k < n; ++k) {
      const double r = rng.uniform(0.15, 0.5);
      dense.append(uv_sphere({rng.uniform(-19, 19), 0.5 * r, rng.uniform(-19, 19)}, r, 48, 24), glm::dmat4(1.0), 0);
    }
  // PANOPREP_CULL_FAR=N: a far forest of N trees (a trunk and two crowns,
  // three closed pieces of 1,296 faces in all, 6-12 m tall) 60 to 600 m from the
  // plaza's centre: the scene around a walk region a small part of it, where
  // most faces are far and small as seen.
  if (const char* env = std::getenv("PANOPREP_CULL_FAR"))
    for (int k = 0, n = std::atoi(env); k < n; ++k) {
      const double a = rng.uniform(0, 2 * glm::pi<double>()), d = std::sqrt(rng.uniform(60.0 * 60, 600.0 * 600));
      const glm::dvec3 base(d * std::cos(a), 0, d * std::sin(a));
      const double h = rng.uniform(6, 12);
      dense.append(uv_sphere(base + glm::dvec3(0, 0.3 * h, 0), 0.3, 8, 16, 0.3 * h), glm::dmat4(1.0), 0);
      dense.append(uv_sphere(base + glm::dvec3(0, 0.65 * h, 0), 0.25 * h, 24, 12), glm::dmat4(1.0), 0);
      dense.append(uv_sphere(base + glm::dvec3(0, 0.9 * h, 0), 0.15 * h, 24, 12), glm::dmat4(1.0), 0);
    }
  dense.face_source.resize(dense.face_count());
  std::iota(dense.face_source.begin(), dense.face_source.end(), 0u);  // culled faces keep their input index
  // Held-out viewpoints: from a seed culling never uses.
  const std::vector<glm::dvec3> eyes = projector::sample_viewing_region(scene.layout, n_held, 0xC0FFEE1234567ull);

  // What the held-out eyes see first, once: each pixel's face and distance.
  const projector::RayScene rays(dense);
  struct First {
    std::uint32_t face;
    float t;
  };
  const std::size_t per_eye = std::size_t(W) * H;
  std::vector<First> first(per_eye * eyes.size());
  std::vector<double> row_weight(H);
  for (int y = 0; y < H; ++y) row_weight[y] = std::cos(glm::pi<double>() / 2 - glm::pi<double>() * (y + 0.5) / H);
  double hit_weight = 0;
  for (std::size_t e = 0; e < eyes.size(); ++e) {
    tbb::parallel_for(0, H, [&](int y) {
      for (int x = 0; x < W; ++x) {
        const projector::Hit h = rays.intersect(eyes[e], projector::latlong_direction(x + 0.5, y + 0.5, W, H));
        first[e * per_eye + std::size_t(y) * W + x] = {h.hit() ? h.face : 0xffffffffu, float(h.t)};
      }
    });
    for (std::size_t i = 0; i < per_eye; ++i)
      if (first[e * per_eye + i].face != 0xffffffffu) hit_weight += row_weight[i / W];
  }
  std::printf("sample at detail %.3g: %zu faces; %zu held-out viewpoints in the viewing region, %d x %d rays each\n",
              so.detail, dense.face_count(), eyes.size(), W, H);

  struct Case {
    int walk_samples, face_test_viewpoints, ring;
    bool near_eyes;
    bool solids = true;   ///< CullOptions::solids_hide_their_backs
    bool welded = false;  ///< culls the welded mesh (meshprep::clean), as decimate --cull does
    bool groups = true;   ///< CullOptions::group_tests
  };
  const Case cases[] = {{0, 1, 0, false},
                        {8, 1, 0, false},
                        {32, 1, 0, false},
                        {128, 1, 0, false},
                        {0, 16, 0, false},
                        {32, 16, 0, false},
                        {128, 16, 0, false},
                        {32, 16, 1, false},
                        {0, 16, 0, true},
                        {8, 16, 0, true},
                        {32, 16, 0, true},
                        {0, 16, 1, true},
                        {8, 16, 1, true},
                        {32, 16, 1, true},
                        {128, 16, 1, true},
                        // Solids' back faces spared from rays, or not: the
                        // unwelded file is open at every seam, the welded one
                        // (what decimate culls) has closed parts.
                        {8, 16, 0, true, false},
                        {8, 16, 0, true, false, true},
                        {8, 16, 0, true, true, true},
                        // Pieces and cells tested whole, or every face alone.
                        {8, 16, 0, true, true, true, false}};
  // PANOPREP_CULL_CASES=a,b,...: only those cases (0-based), for the slow scenes.
  std::vector<int> only;
  if (const char* env = std::getenv("PANOPREP_CULL_CASES"))
    for (const char* p = env; *p;) {
      char* end = nullptr;
      only.push_back(int(std::strtol(p, &end, 10)));
      p = *end ? end + 1 : end;
    }
  for (int ci = 0; ci < int(std::size(cases)); ++ci) {
    if (!only.empty() && std::find(only.begin(), only.end(), ci) == only.end()) continue;
    const Case c = cases[ci];
    projector::CullOptions opt;
    opt.walk_samples = c.walk_samples;
    opt.face_test_viewpoints = c.face_test_viewpoints;
    opt.ring = c.ring;
    opt.near_eyes = c.near_eyes;
    opt.image_width = cull_width;
    opt.solids_hide_their_backs = c.solids;
    opt.group_tests = c.groups;
    meshprep::Mesh m = dense;
    if (c.welded) meshprep::clean(m);
    const meshprep::Timer t0;
    const projector::CullReport r = projector::cull_invisible(m, scene.layout, opt);
    const double seconds = t0.seconds();
    std::vector<char> kept(dense.face_count(), 0);
    for (const std::uint32_t f : m.face_source) kept[f] = 1;
    // A hole: where a removed face was first, the culled mesh shows
    // something farther or nothing (a coincident twin that stayed is none).
    const projector::RayScene culled(m);
    std::atomic<std::size_t> hole_pixels{0}, removed_pixels{0};
    std::vector<double> hole_rows(eyes.size() * H, 0.0);
    tbb::parallel_for(std::size_t(0), eyes.size() * H, [&](std::size_t row) {
      const std::size_t e = row / H;
      const int y = int(row % H);
      for (int x = 0; x < W; ++x) {
        const First f = first[e * per_eye + std::size_t(y) * W + x];
        if (f.face == 0xffffffffu || kept[f.face]) continue;
        ++removed_pixels;
        const projector::Hit h = culled.intersect(eyes[e], projector::latlong_direction(x + 0.5, y + 0.5, W, H));
        if (!h.hit() || h.t > f.t * (1 + 1e-3) + 1e-4) hole_rows[row] += row_weight[y], ++hole_pixels;
      }
    });
    double hole = 0;
    for (const double r : hole_rows) hole += r;
    std::printf(
        "walk samples %3d  face-ray viewpoints %2d  ring %d  near eyes %-3s  solids %-3s  groups %-3s  %-8s  "
        "viewpoints %3zu  removed %8zu faces (%5.2f %%)  %9zu face rays  %8zu group rays  "
        "%6.2f s  holes %.3g of the seen solid angle (%zu pixels; %zu showed a removed face)\n",
        c.walk_samples, c.face_test_viewpoints, c.ring, c.near_eyes ? "on" : "off", c.solids ? "on" : "off",
        c.groups ? "on" : "off", c.welded ? "welded" : "as read", r.viewpoints, r.removed_faces,
        100.0 * double(r.removed_faces) / double(dense.face_count()), r.face_rays, r.group_rays, seconds,
        hole / std::max(hit_weight, 1e-300), hole_pixels.load(), removed_pixels.load());
  }
}
