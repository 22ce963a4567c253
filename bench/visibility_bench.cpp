// Wrong visibility of depth maps against exact rays, by map resolution,
// encoding and distance from the probe: the measurements behind the
// recommendations of docs/tradeoffs.md. One line a case.
//   build/bin/panoprep_bench_visibility [DETAIL=0.1] [VIEW_WIDTH=512] [MAX_RES=4096]
// The points are the surface of the sample plaza seen from its walk views
// (360 views of VIEW_WIDTH); each probe's visibility of each point by its
// depth map (baked from the same mesh, so that resolution and encoding are
// the only error) is compared with a ray from the probe. A second scene
// adds a skyline 5 km away (a cylinder 3 km high, above every roof): every
// map then reaches 5 km, which rgba8's absolute step pays for near the
// probe.
#include <tbb/parallel_for.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "meshprep/util/log.h"
#include "meshprep/util/timer.h"
#include "projector/raytrace/latlong.h"
#include "projector/raytrace/ray_scene.h"
#include "projector/render/depth_map.h"
#include "samples/sample_scene.h"

using namespace projector;

namespace {

struct Point {
  glm::dvec3 p;
  glm::vec3 n;
};

/// The surface seen from each view: one point a pixel hit.
std::vector<Point> seen_points(const RayScene& scene, const std::vector<glm::dvec3>& views, int width) {
  std::vector<Point> out;
  for (const glm::dvec3& v : views)
    for (int y = 0; y < width / 2; ++y)
      for (int x = 0; x < width; ++x) {
        const glm::dvec3 d = latlong_direction(x + 0.5, y + 0.5, width, width / 2);
        const Hit h = scene.intersect(v, d);
        if (h.hit()) out.push_back({v + d * double(h.t), h.normal});
      }
  return out;
}

/// A skyline: a cylinder of radius r metres about the origin, from the
/// ground to h metres, facing in (64 quads).
meshprep::Mesh skyline(double r, double h) {
  meshprep::Mesh m;
  const int n = 64;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    m.positions.push_back({r * std::cos(a), 0.0, r * std::sin(a)});
    m.positions.push_back({r * std::cos(a), h, r * std::sin(a)});
  }
  for (int i = 0; i < n; ++i) {
    const std::uint32_t a = 2 * i, b = 2 * i + 1, c = 2 * ((i + 1) % n), d = c + 1;
    m.faces.push_back({a, b, c});
    m.faces.push_back({b, d, c});
  }
  m.face_source.resize(m.faces.size());
  for (std::size_t f = 0; f < m.faces.size(); ++f) m.face_source[f] = static_cast<std::uint32_t>(f);
  return m;
}

constexpr std::array<double, 6> kBands = {0, 5, 10, 20, 40, 1e30};

void run_scene(const char* name, const meshprep::Mesh& mesh, const Layout& layout, int view_width, int max_res) {
  const RayScene scene(mesh);
  const std::vector<Point> points = seen_points(scene, layout.views, view_width);
  // Exact visibility of every point from every probe.
  const std::size_t np = layout.probes.size(), n = points.size();
  std::vector<char> truth(np * n);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    for (std::size_t k = 0; k < np; ++k) {
      const glm::dvec3 v = points[i].p - layout.probes[k].position;
      const double d = glm::length(v);
      truth[k * n + i] = !scene.occluded(layout.probes[k].position, v / d, 0.0f, float(d * (1 - 1e-4)));
    }
  });
  std::printf("%s: %zu points seen from %zu views, %zu probes\n", name, n, layout.views.size(), np);
  for (int res = 512; res <= max_res; res *= 2) {
    std::vector<DepthMap> maps;
    const meshprep::Timer tb;
    for (const Probe& p : layout.probes) maps.push_back(bake_depth(scene, p.position, DepthKind::LatLong, res));
    const double bake_s = tb.seconds();
    for (DepthEncoding e : {DepthEncoding::F32, DepthEncoding::F16, DepthEncoding::U16, DepthEncoding::Rgba8}) {
      std::array<std::atomic<std::size_t>, kBands.size() - 1> pairs{}, leaks{}, hidden{};
      for (std::size_t k = 0; k < np; ++k) {
        const DepthMap m = encode_decode(maps[k], e);
        tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
          const glm::dvec3 v = points[i].p - layout.probes[k].position;
          const float d = float(glm::length(v));
          const glm::vec3 dir = glm::vec3(v / double(d));
          const bool vis = depth_visible(m, dir, d, std::abs(glm::dot(points[i].n, dir)));
          std::size_t b = 0;
          while (d >= kBands[b + 1]) ++b;
          ++pairs[b];
          const bool t = truth[k * n + i];
          if (vis && !t) ++leaks[b];
          if (!vis && t) ++hidden[b];
        });
      }
      std::printf("%-10s res %5d %-5s (bake %5.2f s a map)", name, res, to_string(e), bake_s / np);
      for (std::size_t b = 0; b + 1 < kBands.size(); ++b) {
        const double all = double(pairs[b].load());
        char band[32];
        std::snprintf(band, sizeof band, b + 2 < kBands.size() ? "%g-%g m" : "%g+ m", kBands[b], kBands[b + 1]);
        std::printf("  %s wrong %.3f %% (leak %.3f, hidden %.3f)", band,
                    all > 0 ? 100.0 * (leaks[b] + hidden[b]) / all : 0.0, all > 0 ? 100.0 * leaks[b] / all : 0.0,
                    all > 0 ? 100.0 * hidden[b] / all : 0.0);
      }
      std::printf("\n");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  meshprep::log::set_level(meshprep::log::Level::Quiet);
  samples::SampleOptions so;
  so.detail = argc > 1 ? std::atof(argv[1]) : 0.1;
  const int view_width = argc > 2 ? std::atoi(argv[2]) : 512;
  const int max_res = argc > 3 ? std::atoi(argv[3]) : 4096;
  const samples::SampleScene s = samples::build_sample_scene(so);
  run_scene("plaza", s.mesh, s.layout, view_width, max_res);
  meshprep::Mesh far = s.mesh;
  far.append(skyline(5000.0, 3000.0), glm::dmat4(1.0), static_cast<std::uint32_t>(far.face_count()));
  run_scene("plaza+5km", far, s.layout, view_width, max_res);
  return 0;
}
