#include "samples/sample_drop.h"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "meshprep/io/mesh_io.h"
#include "meshprep/util/file.h"
#include "projector/pipeline/bake.h"
#include "samples/builder.h"

namespace samples {

namespace fs = std::filesystem;

SampleScene build_hall_scene() {
  Builder b;
  const auto floor = b.material("floor", {0.55f, 0.5f, 0.45f, 1}, 0.0f, 0.8f);
  const auto wall = b.material("wall", {0.9f, 0.88f, 0.82f, 1}, 0.0f, 0.7f);
  // Bands on the walls so that the probes' images have structure.
  auto banded = [](const glm::dvec3& p) {
    const bool band = std::fmod(p.y + 10.0, 1.0) < 0.15 || std::fmod(std::abs(p.x + p.z) + 100.0, 2.0) < 0.2;
    return band ? glm::vec4(0.35f, 0.4f, 0.5f, 1.0f) : glm::vec4(1.0f);
  };
  const double h = 3.5, t = 0.3;
  b.box({-6.3, -0.2, -6.3}, {10.3, 0, 6.3}, floor, 1.0);  // floor under hall and corridor
  b.box({-6.3, h, -6.3}, {10.3, h + 0.2, 6.3}, wall);     // ceiling
  // The hall: x, z in [-6, 6]; a door in its east wall at z in [-6, -4].
  b.box({-6.3, 0, -6.3}, {-6, h, 6.3}, wall, 1.0, banded);   // west
  b.box({-6.3, 0, 6}, {6.3, h, 6.3}, wall, 1.0, banded);     // north
  b.box({-6.3, 0, -6.3}, {10.3, h, -6}, wall, 1.0, banded);  // south, on along the corridor
  b.box({6, 0, -4}, {6 + t, h, 6.3}, wall, 1.0, banded);     // east, beside the door
  // The corridor: east from the door to x = 10, then north round the corner.
  b.box({6 + t, 0, -4}, {8, h, -4 + t}, wall, 1.0, banded);   // its north side, first leg
  b.box({8 - t, 0, -4 + t}, {8, h, 6.3}, wall, 1.0, banded);  // its west side, second leg
  b.box({10, 0, -6.3}, {10.3, h, 6.3}, wall, 1.0, banded);    // its east side
  b.box({8 - t, 0, 6}, {10.3, h, 6.3}, wall, 1.0, banded);    // its end
  SampleScene s;
  s.mesh = b.take();
  s.mesh.colors.resize(s.mesh.positions.size(), glm::vec4(1.0f));
  s.mesh.validate();
  for (const auto& [name, at] : {std::pair{"h0", glm::dvec3(-3, 1.7, 0)}, std::pair{"h1", glm::dvec3(3, 1.7, 2)}}) {
    projector::Probe p;
    p.name = name;
    p.position = at;
    s.layout.probes.push_back(p);
  }
  s.layout.views = {{0, 1.6, -3}};
  s.layout.walk_volumes = {{{-5.5, 1.2, -5.5}, {5.5, 2.0, 5.5}, 1.0},
                           {{6.2, 1.2, -5.8}, {9.8, 2.0, -4.2}, 1.0},
                           {{8.2, 1.2, -4.0}, {9.8, 2.0, 5.8}, 1.0}};
  return s;
}

namespace {

/// The plaza's layout with an extra probe p7 inside the north building
/// block (its reference baked into ref_wall/ when the plaza has them).
projector::Layout probe_in_wall(const std::string& dir, const SampleScene& dense, const projector::Layout& plaza,
                                const SampleOptions& opt) {
  projector::Layout l = plaza;
  projector::Probe p;
  p.name = "p7";
  p.position = {11, 1.7, 23};
  if (opt.reference_width > 0) {
    projector::Layout one;
    one.probes = {p};
    projector::BakeReferenceOptions ref;
    ref.width = opt.reference_width;
    ref.views = false;
    p = projector::bake_references(dense.mesh, one, (fs::path(dir) / "ref_wall").string(), ref).probes.front();
  }
  l.probes.push_back(p);
  return l;
}

}  // namespace

void write_sample_drop(const std::string& dir, const SampleFiles& files, const SampleScene& dense,
                       const projector::Layout& plaza, const SampleOptions& opt) {
  const fs::path d(dir);
  // A transfer cut short: half the stand-in's bytes.
  const std::string low = meshprep::read_file(files.simple);
  meshprep::write_file_atomic((d / "plaza_low_truncated.glb").string(), low.substr(0, low.size() / 2));
  projector::write_layout((d / "plaza_probe_in_wall.json").string(), probe_in_wall(dir, dense, plaza, opt));
  const SampleScene hall = build_hall_scene();
  meshprep::write_mesh(hall.mesh, (d / "hall.glb").string());
  projector::Layout hall_layout = hall.layout;
  if (opt.reference_width > 0) {
    projector::BakeReferenceOptions ref;
    ref.width = opt.reference_width;
    ref.views = false;
    hall_layout = projector::bake_references(hall.mesh, hall.layout, (d / "hall_ref").string(), ref);
  }
  projector::write_layout((d / "hall.json").string(), hall_layout);

  nlohmann::json plaza_budgets = {{"max_faces", 5000}};
  if (opt.reference_width > 0) {
    // Leave-one-out WS-PSNR is bounded by projection itself here: the dense
    // mesh scores 24.7 dB against its own references at detail 1 (parallax
    // and shading between probes).
    plaza_budgets["min_ws_psnr_db"] = 22.0;
    plaza_budgets["max_fallback_fraction"] = 0.02;
  }
  nlohmann::json mobile = plaza_budgets;
  mobile["max_faces"] = 1000;
  auto scene = [](const char* name, const char* simple, const char* layout, const char* dense,
                  const nlohmann::json& budgets) {
    nlohmann::json s = {{"name", name}, {"dense", dense}, {"simple", simple}, {"layout", layout}};
    if (!budgets.empty()) s["budgets"] = budgets;
    return s;
  };
  const nlohmann::json manifest = {
      {"version", 1},
      {"budgets", {{"max_faces", 20000}, {"max_wrong_surface", 0.02}, {"max_contour_chamfer_deg", 0.3}}},
      {"scenes",
       {scene("plaza", "plaza_low.glb", "plaza.json", "plaza_dense.glb", plaza_budgets),
        scene("plaza_mobile", "plaza_low.glb", "plaza.json", "plaza_dense.glb", mobile),
        scene("plaza_truncated", "plaza_low_truncated.glb", "plaza.json", "plaza_dense.glb", {}),
        scene("plaza_probe_in_wall", "plaza_low.glb", "plaza_probe_in_wall.json", "plaza_dense.glb", {}),
        scene("hall_corridor", "hall.glb", "hall.json", "hall.glb", {})}}};
  meshprep::write_file_atomic(files.manifest, manifest.dump(2) + "\n");
}

}  // namespace samples
