#include "samples/sample_scene.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "meshprep/algo/constants.h"
#include "meshprep/io/mesh_io.h"
#include "meshprep/util/file.h"
#include "meshprep/util/log.h"
#include "projector/pipeline/bake.h"
#include "samples/builder.h"
#include "samples/sample_drop.h"

namespace samples {

namespace {

using meshprep::kPi;
/// Bumped whenever the generated scene changes, so caches are rebuilt.
constexpr int kGeneratorVersion = 3;

glm::dvec3 revolve(double r, double y, double theta, const glm::dvec3& c) {
  return c + glm::dvec3(r * std::sin(theta), y, r * std::cos(theta));
}

/// Ground paving: 0.6 m stones with grout lines and per-stone variation.
glm::vec4 paving(const glm::dvec3& p) {
  const double s = 0.6;
  const double fx = p.x / s - std::floor(p.x / s), fz = p.z / s - std::floor(p.z / s);
  const double grout = std::min({fx, 1 - fx, fz, 1 - fz}) < 0.04 ? 0.55 : 1.0;
  const std::uint64_t id = std::uint64_t(std::int64_t(std::floor(p.x / s)) * 73856093) ^
                           std::uint64_t(std::int64_t(std::floor(p.z / s)) * 19349663);
  Rng r(id);
  const float v = float((0.8 + 0.2 * r.uniform()) * grout);
  return glm::vec4(0.75f * v, 0.68f * v, 0.58f * v, 1.0f);
}

void add_ground(Builder& b, double d, std::uint32_t mat) {
  // Four tiles with unwelded seams along x = 0 and z = 0.
  const int n = segs(250, d, 1);
  for (int tx = 0; tx < 2; ++tx)
    for (int tz = 0; tz < 2; ++tz) {
      const double x0 = -20 + 20 * tx, z1 = 20 - 20 * tz;
      b.surface(
          n, n, [=](double u, double v) { return glm::dvec3(x0 + 20 * u, 0.0, z1 - 20 * v); }, mat, paving,
          glm::dvec2(20.0));
    }
}

void add_buildings(Builder& b, double d, std::uint32_t mat) {
  auto facade_color = [](const glm::dvec3& p) {
    // Storeys and window bands so that probe images have structure.
    const double fy = std::fmod(p.y, 3.0);
    const double along = std::fmod(std::abs(p.x + p.z) + 100.0, 2.5);
    const bool window = fy > 1.0 && fy < 2.4 && along > 0.6 && along < 1.9;
    return window ? glm::vec4(0.25f, 0.3f, 0.38f, 1.0f) : glm::vec4(0.92f, 0.86f, 0.74f, 1.0f);
  };
  const int nu = segs(160, d, 1), nv = segs(48, d, 1);
  // Facades facing the plaza are finely tessellated; the rest of each block
  // is a coarse closed box (its back and top are never seen from the plaza).
  struct Block {
    glm::dvec3 lo, hi;
  };
  const Block blocks[4] = {{{-26, 0, -26}, {26, 12, -20}},
                           {{-26, 0, 20}, {26, 12, 26}},
                           {{20, 0, -20}, {26, 12, 20}},
                           {{-26, 0, -20}, {-20, 12, 20}}};
  for (const Block& k : blocks) b.box(k.lo, k.hi, mat, 0.0);
  const double off = 0.02;  // facade skins sit just in front of the blocks
  b.surface(
      nu, nv, [=](double u, double v) { return glm::dvec3(-20 + 40 * u, 12 * v, -20 + off); }, mat, facade_color);
  b.surface(
      nu, nv, [=](double u, double v) { return glm::dvec3(20 - 40 * u, 12 * v, 20 - off); }, mat, facade_color);
  b.surface(
      nu, nv, [=](double u, double v) { return glm::dvec3(20 - off, 12 * v, -20 + 40 * u); }, mat, facade_color);
  b.surface(
      nu, nv, [=](double u, double v) { return glm::dvec3(-20 + off, 12 * v, 20 - 40 * u); }, mat, facade_color);
}

void add_arcade(Builder& b, double d, std::uint32_t stone) {
  const int around = segs(96, d, 6), rings = segs(60, d, 2);
  for (int i = 0; i < 9; ++i) {
    const glm::dvec3 c(-16 + 4.0 * i, 0, -17);
    // Base, shaft with entasis, capital.
    auto radius = [](double v) {
      const double y = 4 * v;
      if (y < 0.3) return 0.42;
      if (y < 0.4) return 0.42 - (y - 0.3) * 0.8;
      if (y > 3.7) return 0.30 + (y - 3.7) * 0.4;
      return 0.30 + 0.02 * std::sin(kPi * (y - 0.4) / 3.3);
    };
    b.surface(
        around, rings, [=](double u, double v) { return revolve(radius(v), 4 * v, 2 * kPi * u, c); }, stone);
  }
  // Semicircular arches between columns: a ring of box section.
  const int arc = segs(64, d, 4), sect = 8;
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 c(-14 + 4.0 * i, 4.0, -17);
    const double r_in = 1.7, r_out = 2.1, half_depth = 0.3;
    auto P = [=](double u, double v) {
      const double th = kPi * u;
      // v walks the rectangle outline of the section.
      const double t = v * 4;
      double r, z;
      if (t < 1)
        r = r_in + (r_out - r_in) * t, z = -half_depth;
      else if (t < 2)
        r = r_out, z = -half_depth + 2 * half_depth * (t - 1);
      else if (t < 3)
        r = r_out - (r_out - r_in) * (t - 2), z = half_depth;
      else
        r = r_in, z = half_depth - 2 * half_depth * (t - 3);
      return c + glm::dvec3(-r * std::cos(th), r * std::sin(th), z);
    };
    b.surface(arc, sect, P, stone);
  }
  b.box({-16.6, 6.1, -17.4}, {16.6, 6.7, -16.6}, stone, 2.0 * d);  // entablature
}

void add_balcony(Builder& b, double d, std::uint32_t stone, std::uint32_t iron) {
  const double x = 18.4, y = 4.0;
  b.box({x, y - 0.2, -4}, {20, y, 4}, stone, 4.0 * d);
  const int around = segs(12, d, 3), rings = segs(16, d, 1);
  const int balusters = segs(40, std::sqrt(d), 6);
  for (int i = 0; i <= balusters; ++i) {
    const double z = -3.9 + 7.8 * i / balusters;
    std::vector<glm::dvec3> path;
    for (int k = 0; k <= rings; ++k) path.push_back({x + 0.08, y + 1.0 * k / rings, z});
    b.tube(path, 0.015, around, iron);
  }
  for (double h : {0.1, 1.0}) {
    std::vector<glm::dvec3> rail;
    for (int k = 0; k <= segs(80, d, 1); ++k) rail.push_back({x + 0.08, y + h, -3.95 + 7.9 * k / segs(80, d, 1)});
    b.tube(rail, 0.025, around, iron);
  }
}

void add_wires(Builder& b, double d, std::uint32_t iron) {
  const int along = segs(600, d, 8), around = segs(8, d, 3);
  for (int w = 0; w < 5; ++w) {
    const double z = -12 + 6.0 * w, y0 = 7.5 + 0.3 * w;
    std::vector<glm::dvec3> path;
    for (int k = 0; k <= along; ++k) {
      const double x = -19.9 + 39.8 * k / along;
      const double sag = 1.2 * (1 - std::cosh(x / 14.0)) / (1 - std::cosh(20 / 14.0));  // catenary, 0 at the ends
      path.push_back({x, y0 - 1.2 + sag, z});
    }
    b.tube(path, 0.012, around, iron);
  }
}

void add_stairs(Builder& b, std::uint32_t stone) {
  // Ten steps up to a landing along the west block.
  for (int s = 0; s < 10; ++s)
    b.box({-19.98 + 0.0, 0, 8 + 0.3 * s}, {-16.0, 0.17 * (s + 1), 8.3 + 0.3 * s}, stone, 0.0);
  b.box({-19.98, 0, 11}, {-16.0, 1.7, 14}, stone, 0.0);
}

/// A standing figure: a body of revolution with a gait-like sway, shoulders
/// and fine surface noise (a stand-in for a scanned statue).
void add_figure(Builder& b, const glm::dvec3& base, double height, int around, int rings, std::uint64_t seed,
                std::uint32_t mat) {
  const WaveNoise noise(seed, 24, 2.0, 40.0);
  auto profile = [](double v) {
    // radius over normalised height: feet, legs, hips, waist, chest, neck, head
    const double k[][2] = {{0.0, 0.16},  {0.05, 0.14}, {0.45, 0.13}, {0.52, 0.17}, {0.6, 0.14}, {0.75, 0.2},
                           {0.82, 0.16}, {0.86, 0.06}, {0.9, 0.09},  {0.96, 0.08}, {1.0, 0.015}};
    // The crown stays open (above eye height): a pole would make degenerate faces.
    for (int i = 0; i < 10; ++i)
      if (v <= k[i + 1][0]) {
        const double t = (v - k[i][0]) / (k[i + 1][0] - k[i][0]);
        const double s = t * t * (3 - 2 * t);
        return k[i][1] + (k[i + 1][1] - k[i][1]) * s;
      }
    return 0.0;
  };
  auto P = [=](double u, double v) {
    const double th = 2 * kPi * u;
    double r = profile(v) * height;
    // Shoulders and legs: widen side to side, flatten front to back.
    const double shoulders = v > 0.7 && v < 0.84 ? 0.5 : 0.0, legs = v < 0.45 ? 0.25 : 0.0;
    r *= 1.0 + (shoulders + legs) * std::abs(std::sin(th)) - 0.15 * std::abs(std::cos(th));
    glm::dvec3 p = revolve(r, height * v, th, base);
    p.x += 0.03 * std::sin(kPi * v * 2);
    if (r > 1e-6) p += (p - glm::dvec3(base.x, p.y, base.z)) / std::max(r, 1e-6) * (0.006 * noise(p * 1.0));
    return p;
  };
  auto bronze = [noise](const glm::dvec3& p) {
    const float n = float(0.5 + 0.5 * noise(p * 0.5));
    return glm::vec4(0.45f + 0.2f * n, 0.32f + 0.12f * n, 0.18f + 0.05f * n, 1.0f);
  };
  b.surface(around, rings, P, mat, bronze);
}

void add_fountain(Builder& b, double d, std::uint32_t stone, std::uint32_t bronze) {
  const glm::dvec3 c(0, 0, 0);
  const int around = segs(256, d, 8), prof = segs(48, d, 4);
  // Basin: a ring wall with a rounded rim, profile walked inside-out.
  auto basin = [=](double u, double v) {
    const double t = v * 4;
    double r, y;
    if (t < 1)
      r = 2.0, y = 0.6 * t;  // inner wall up
    else if (t < 2) {
      const double a = kPi * (t - 1);
      r = 2.125 - 0.125 * std::cos(a);
      y = 0.6 + 0.1 * std::sin(a);
    }  // rim
    else if (t < 3)
      r = 2.25, y = 0.6 - 0.6 * (t - 2);  // outer wall down
    else
      r = 2.25 - 0.25 * (t - 3), y = 0.0;  // foot
    return revolve(r, y, -2 * kPi * u, c);
  };
  b.surface(around, prof, basin, stone);
  b.box({-0.35, 0, -0.35}, {0.35, 1.2, 0.35}, stone, 6.0 * d);  // pedestal
  add_figure(b, c + glm::dvec3(0, 1.2, 0), 1.6, segs(480, d, 8), segs(400, d, 6), 11, bronze);
}

void add_freestanding_statue(Builder& b, double d, std::uint32_t stone, std::uint32_t bronze) {
  const glm::dvec3 c(-6, 0, 6);
  b.box(c + glm::dvec3(-0.4, 0, -0.4), c + glm::dvec3(0.4, 0.5, 0.4), stone, 6.0 * d);
  add_figure(b, c + glm::dvec3(0, 0.5, 0), 1.6, segs(400, d, 8), segs(360, d, 6), 23, bronze);
}

projector::Layout sample_layout() {
  projector::Layout l;
  const glm::dvec3 probes[] = {{0, 1.7, 8},   {8, 1.7, 0},     {-8, 1.7, 0},  {0, 1.7, -9},
                               {11, 1.7, 11}, {-11, 1.7, -11}, {11, 1.7, -11}};
  for (std::size_t i = 0; i < std::size(probes); ++i) {
    projector::Probe p;
    p.name = "p" + std::to_string(i);
    p.position = probes[i];
    l.probes.push_back(p);
  }
  l.global_probe = "p0";
  l.fallback_color = glm::dvec3(0.5, 0.5, 0.5);
  // Walk views between probes; the first stands 1.4 m from the statue.
  l.views = {{-6, 1.6, 7.4}, {4, 1.6, 4}, {-4, 1.6, -12}};
  projector::Volume walk;
  walk.min = {-15, 1.2, -15};
  walk.max = {15, 2.0, 15};
  l.walk_volumes = {walk};
  return l;
}

}  // namespace

SampleScene build_sample_scene(const SampleOptions& opt) {
  const double d = opt.detail;
  Builder b;
  const auto ground = b.material("paving", {1, 1, 1, 1}, 0.0f, 0.75f);
  const auto facade = b.material("facade", {1, 1, 1, 1}, 0.0f, 0.6f);
  const auto stone = b.material("stone", {0.82f, 0.8f, 0.74f, 1}, 0.0f, 0.55f);
  const auto iron = b.material("iron", {0.12f, 0.12f, 0.13f, 1}, 1.0f, 0.4f);
  const auto bronze = b.material("bronze", {1, 1, 1, 1}, 0.9f, 0.3f);
  add_ground(b, d, ground);
  add_buildings(b, d, facade);
  add_arcade(b, d, stone);
  add_balcony(b, d, stone, iron);
  add_wires(b, d, iron);
  add_stairs(b, stone);
  add_fountain(b, d, stone, bronze);
  add_freestanding_statue(b, d, stone, bronze);
  SampleScene s;
  s.mesh = b.take();
  // Parts without their own colours are white: their materials colour them.
  s.mesh.colors.resize(s.mesh.positions.size(), glm::vec4(1.0f));
  s.mesh.validate();
  s.layout = sample_layout();
  return s;
}

SampleFiles write_sample(const std::string& dir, const SampleOptions& opt, bool force) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  SampleFiles f;
  f.dense = (fs::path(dir) / "plaza_dense.glb").string();
  f.simple = (fs::path(dir) / "plaza_low.glb").string();
  f.layout = (fs::path(dir) / "plaza.json").string();
  f.manifest = (fs::path(dir) / "drop.json").string();
  const std::string stamp_path = (fs::path(dir) / ".sample-stamp").string();
  std::ostringstream stamp;
  stamp << "generator " << kGeneratorVersion << " detail " << opt.detail << " seed " << opt.seed << " references "
        << opt.reference_width << "\n";
  std::error_code ec;
  if (!force && fs::exists(stamp_path, ec) && fs::exists(f.dense, ec) && fs::exists(f.simple, ec) &&
      fs::exists(f.layout, ec) && fs::exists(f.manifest, ec) && fs::exists(fs::path(dir) / "hall.glb", ec) &&
      (opt.reference_width == 0 || fs::exists(fs::path(dir) / "ref" / "layout.json", ec))) {
    try {
      if (meshprep::read_file(stamp_path) == stamp.str()) return f;
    } catch (...) {
    }
  }
  meshprep::log::info("generating the sample plaza in " + dir);
  const SampleScene dense = build_sample_scene(opt);
  SampleOptions low = opt;
  low.detail = opt.detail * 0.02;
  const SampleScene simple = build_sample_scene(low);
  meshprep::write_mesh(dense.mesh, f.dense);
  meshprep::write_mesh(simple.mesh, f.simple);
  projector::Layout layout = dense.layout;
  if (opt.reference_width > 0) {
    // The offline renders' stand-in: without colour images at the probes
    // the manifest's score budgets cannot be judged (check fails the scene).
    projector::BakeReferenceOptions ref;
    ref.width = opt.reference_width;
    ref.views = false;  // the budgets score at the probes (leave one out)
    layout = projector::bake_references(dense.mesh, dense.layout, (fs::path(dir) / "ref").string(), ref);
  }
  projector::write_layout(f.layout, layout);  // image paths relative to plaza.json
  write_sample_drop(dir, f, dense, layout, opt);
  meshprep::write_file_atomic(stamp_path, stamp.str());
  f.generated = true;
  return f;
}

}  // namespace samples
