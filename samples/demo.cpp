#include "samples/demo.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "meshprep/io/mesh_io.h"
#include "meshprep/stats.h"
#include "meshprep/util/file.h"
#include "meshprep/util/log.h"
#include "projector/layout.h"
#include "projector/preview.h"
#include "samples/html_report.h"
#include "samples/sample_scene.h"

namespace samples {

namespace fs = std::filesystem;

namespace {

std::string fmt(double v, int digits = 2) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::vector<std::string> stats_row(const std::string& name, const meshprep::MeshStats& s) {
  return {name,
          std::to_string(s.faces),
          std::to_string(s.vertices),
          std::to_string(s.welded.vertices),
          std::to_string(s.as_indexed.components),
          std::to_string(s.welded.components),
          std::to_string(s.welded.border_edges),
          std::to_string(s.welded.non_manifold_edges),
          std::to_string(s.degenerate_faces)};
}

}  // namespace

DemoResult run_demo(const DemoOptions& opt) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  auto seconds_since = [](clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); };
  const fs::path out(opt.out_dir);
  fs::create_directories(out / "images");

  meshprep::log::info("[1/3] sample scene");
  SampleOptions so;
  so.detail = opt.detail;
  const SampleFiles files = write_sample((out / "sample").string(), so, opt.force_regenerate);
  const auto t_load = clock::now();
  const meshprep::Mesh dense = meshprep::read_mesh(files.dense);
  const meshprep::Mesh simple = meshprep::read_mesh(files.simple);
  const double load_s = seconds_since(t_load);
  const projector::Layout layout = projector::read_layout(files.layout);
  const meshprep::MeshStats ds = meshprep::compute_stats(dense), ss = meshprep::compute_stats(simple);
  meshprep::log::info("  dense: " + std::to_string(ds.faces) + " faces, low-poly stand-in: " +
                      std::to_string(ss.faces) + " faces (loaded in " + fmt(load_s) + " s)");

  meshprep::log::info("[2/3] previews (Embree)");
  const auto t_bvh = clock::now();
  const projector::RayScene scene(dense);
  const projector::RayScene scene_low(simple);
  const double bvh_s = seconds_since(t_bvh);
  std::vector<std::pair<std::string, std::string>> overview, probes, views;
  {
    projector::PinholeCamera cam;
    cam.position = {17, 9, 17};
    cam.target = {-2, 1.0, -3};
    cam.vfov_deg = 55;
    cam.width = 1200;
    cam.height = 675;
    projector::write_image((out / "images/overview.png").string(),
                           projector::rgb_only(projector::render_preview_pinhole(scene, cam)));
    projector::write_image((out / "images/overview_low.png").string(),
                           projector::rgb_only(projector::render_preview_pinhole(scene_low, cam)));
    overview = {{"images/overview.png", "dense (" + std::to_string(ds.faces) + " faces)"},
                {"images/overview_low.png", "low-poly stand-in (" + std::to_string(ss.faces) + " faces)"}};
  }
  const auto t_pre = clock::now();
  for (const auto& p : layout.probes) {
    const std::string rel = "images/probe_" + p.name + ".png";
    projector::write_image((out / rel).string(), projector::rgb_only(projector::render_preview_latlong(
                                                     scene, p.position, opt.preview_width)));
    probes.emplace_back(rel, "probe " + p.name);
  }
  for (std::size_t i = 0; i < layout.views.size(); ++i) {
    const std::string rel = "images/view_" + std::to_string(i) + ".png";
    projector::write_image((out / rel).string(), projector::rgb_only(projector::render_preview_latlong(
                                                     scene, layout.views[i], opt.preview_width)));
    views.emplace_back(rel, "walk view " + std::to_string(i));
  }
  const double preview_s = seconds_since(t_pre);

  meshprep::log::info("[3/3] report");
  HtmlReport r("panoprep demo: the sample plaza");
  r.paragraph("Generated " + std::string(files.generated ? "now" : "earlier (cached)") + " in " +
              fs::path(files.dense).parent_path().string() + ". Layout: " + std::to_string(layout.probes.size()) +
              " probes at eye height, " + std::to_string(layout.views.size()) + " walk views.");
  r.heading("Meshes");
  r.table({"mesh", "faces", "vertices", "welded vertices", "components", "welded components", "border edges (welded)",
           "non-manifold edges (welded)", "degenerate faces"},
          {stats_row("dense", ds), stats_row("low-poly stand-in", ss)});
  r.figures(overview, 600);
  r.heading("Probes (360 previews of the dense mesh)");
  r.figures(probes, 440);
  r.heading("Walk views");
  r.figures(views, 440);
  r.heading("Timings");
  r.table({"stage", "seconds"}, {{"load both meshes", fmt(load_s)},
                                 {"Embree BVH of both", fmt(bvh_s)},
                                 {"360 previews (" + std::to_string(probes.size() + views.size()) + " x " +
                                      std::to_string(opt.preview_width) + " px)",
                                  fmt(preview_s)}});
  DemoResult res;
  res.report_html = (out / "report.html").string();
  meshprep::write_file_atomic(res.report_html, r.str());
  res.seconds = seconds_since(t0);
  return res;
}

}  // namespace samples
