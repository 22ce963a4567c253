#include "samples/demo.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "meshprep/decimate.h"
#include "meshprep/io/mesh_io.h"
#include "meshprep/stats.h"
#include "meshprep/util/file.h"
#include "meshprep/util/log.h"
#include "meshprep/util/timer.h"
#include "projector/evaluate/score.h"
#include "projector/evaluate/silhouette.h"
#include "projector/pipeline/bake.h"
#include "projector/pipeline/check.h"
#include "projector/pipeline/fallback_authoring.h"
#include "projector/pipeline/prepare.h"
#include "projector/pipeline/sweep.h"
#include "projector/preview/preview_site.h"
#include "projector/render/reference.h"
#include "projector/render/renderer.h"
#include "projector/report/check_report.h"
#include "projector/report/html_report.h"
#include "projector/scene/layout.h"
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

std::string swatch_legend(const projector::Layout& layout) {
  std::string s;
  for (std::size_t k = 0; k < layout.probes.size(); ++k) {
    const glm::vec3 c = projector::MultiProbeRenderer::probe_color(static_cast<int>(k));
    char rgb[32];
    std::snprintf(rgb, sizeof rgb, "#%02x%02x%02x", int(255 * projector::linear_to_srgb(c.x)),
                  int(255 * projector::linear_to_srgb(c.y)), int(255 * projector::linear_to_srgb(c.z)));
    s += "<span style=\"background:" + std::string(rgb) + ";padding:2px 10px;margin-right:6px\">" +
         projector::html_escape(layout.probes[k].name) + "</span>";
  }
  return s;
}

}  // namespace

DemoResult run_demo(const DemoOptions& opt) {
  const meshprep::Timer t0;
  const fs::path out(opt.out_dir);
  fs::create_directories(out / "images");
  std::vector<std::vector<std::string>> timings;
  auto timed = [&](const std::string& what, auto&& fn) {
    const meshprep::Timer t;
    fn();
    timings.push_back({what, fmt(t.seconds())});
  };

  meshprep::log::info("[1/8] sample scene");
  SampleOptions so;
  so.detail = opt.detail;
  so.reference_width = opt.preview_width;  // the drop's scores need them; the demo's own (with views) below
  SampleFiles files;
  meshprep::Mesh dense, simple;
  projector::Layout layout;
  timed("sample (generate or reuse, load both meshes)", [&] {
    files = write_sample((out / "sample").string(), so, opt.force_regenerate);
    dense = meshprep::read_mesh(files.dense);
    simple = meshprep::read_mesh(files.simple);
    layout = projector::read_layout(files.layout);
  });
  const meshprep::MeshStats ds = meshprep::compute_stats(dense), ss = meshprep::compute_stats(simple);
  meshprep::log::info("  dense: " + std::to_string(ds.faces) +
                      " faces; low-poly stand-in: " + std::to_string(ss.faces) + " faces");

  meshprep::log::info("[2/8] decimation of the dense mesh to 1 % and to the stand-in's face count");
  projector::Preparer preparer(dense, &layout);
  auto decimate_to = [&](std::size_t faces, meshprep::Mesh& m) {
    projector::PrepareOptions o;
    o.faces = faces;
    projector::Prepared p = preparer.run(o);
    m = std::move(p.mesh);
    return p.decimate;
  };
  meshprep::Mesh decimated, matched;
  meshprep::DecimateResult dec, dec_matched;
  timed("clean + decimate: dense to 1 % of its faces", [&] { dec = decimate_to(ds.faces / 100, decimated); });
  // The automatic answer to the hand-made low-poly, at its own budget.
  timed("decimate (cleaned above): dense to the stand-in's " + std::to_string(ss.faces) + " faces",
        [&] { dec_matched = decimate_to(ss.faces, matched); });
  meshprep::write_mesh(decimated, (out / "plaza_decimated.glb").string());
  meshprep::write_mesh(matched, (out / "plaza_matched.glb").string());

  meshprep::log::info("[3/8] reference 360 images of the dense mesh (the offline renders' stand-in)");
  projector::BakeReferenceOptions ref;
  ref.width = opt.preview_width;
  projector::Layout with_color;
  timed("bake-reference: " + std::to_string(layout.probes.size() + layout.views.size()) + " images of " +
            std::to_string(ref.width) + " px",
        [&] { with_color = projector::bake_references(dense, layout, (out / "reference").string(), ref); });

  meshprep::log::info("[4/8] depth maps of the low-poly mesh");
  projector::BakeDepthOptions bd;
  bd.res = 2048;
  projector::Layout with_depth, with_depth_matched;
  timed("bake-depth: " + std::to_string(layout.probes.size()) + " lat-long f32 maps of 2048 px",
        [&] { with_depth = projector::bake_depth_maps(simple, with_color, (out / "depth").string(), bd); });
  timed("bake-depth: the same of panoprep's mesh at the stand-in's count", [&] {
    with_depth_matched = projector::bake_depth_maps(matched, with_color, (out / "depth_matched").string(), bd);
  });

  meshprep::log::info("[5/8] multiprobe renders in every view mode");
  std::vector<std::pair<std::string, std::string>> overview, refs, modes, exact;
  {
    const projector::RayScene scene(dense), scene_low(simple);
    const projector::MaterialSampler mats(dense), mats_low(simple);
    const projector::Camera cam = projector::look_at({17, 9, 17}, {-2, 1.0, -3}, 1200, 675, 55);
    projector::write_image((out / "images/overview.png").string(),
                           projector::rgb_only(projector::render_shaded(scene, mats, cam)));
    projector::write_image((out / "images/overview_low.png").string(),
                           projector::rgb_only(projector::render_shaded(scene_low, mats_low, cam)));
    const projector::RayScene scene_dec(decimated);
    const projector::MaterialSampler mats_dec(decimated);
    projector::write_image((out / "images/overview_decimated.png").string(),
                           projector::rgb_only(projector::render_shaded(scene_dec, mats_dec, cam)));
    overview = {{"images/overview.png", "dense (" + std::to_string(ds.faces) + " faces)"},
                {"images/overview_decimated.png", "panoprep decimate to 1 % (" + std::to_string(dec.output_faces) +
                                                      " faces, " + fmt(dec.seconds, 1) + " s)"},
                {"images/overview_low.png", "low-poly stand-in (" + std::to_string(ss.faces) + " faces)"}};
  }
  for (const auto& p : with_color.probes) {
    const std::string rel = "images/reference_" + p.name + ".png";
    projector::write_image((out / rel).string(), projector::read_image(p.color));
    refs.emplace_back(rel, "reference at probe " + p.name);
  }
  // The fallbacks artists painted by hand: flat colours from the dense mesh
  // for faces no probe sees, the best probe in vertex alpha.
  projector::FallbackAuthoringResult authored, authored_matched;
  timed("author-fallback: vertex colours and alpha probe indices for the low-poly mesh",
        [&] { authored = projector::author_fallbacks(simple, dense, layout); });
  authored_matched = projector::author_fallbacks(matched, dense, layout);
  meshprep::write_mesh(authored.mesh, (out / "plaza_low_fallbacks.glb").string());
  const meshprep::Mesh& low_colored = authored.mesh;
  const projector::RendererOptions setup;
  const projector::RenderOptions ro;
  double render_seconds = 0;
  std::size_t render_pixels = 0;
  timed("render: 6 modes x " + std::to_string(layout.views.size()) + " walk views, low-poly mesh", [&] {
    const projector::MultiProbeRenderer renderer(low_colored, with_depth, setup);
    projector::Camera cam;
    cam.width = opt.preview_width;
    for (std::size_t v = 0; v < layout.views.size(); ++v) {
      cam.position = layout.views[v];
      for (projector::ViewMode m :
           {projector::ViewMode::Shaded, projector::ViewMode::ProbeIndex, projector::ViewMode::VisibleCount,
            projector::ViewMode::Incidence, projector::ViewMode::Uv, projector::ViewMode::Fallback}) {
        projector::RenderOptions r = ro;
        r.mode = m;
        const projector::RenderResult res = renderer.render(cam, r);
        render_seconds += res.seconds_render;
        render_pixels += res.pixels;
        const std::string rel = "images/view" + std::to_string(v) + "_" + projector::to_string(m) + ".png";
        projector::write_image((out / rel).string(), projector::rgb_only(res.image));
        std::string cap = "view " + std::to_string(v) + ": " + projector::to_string(m);
        if (m == projector::ViewMode::Shaded) cap += " (fallback on " + fmt(100 * res.fallback_fraction, 1) + " %)";
        modes.emplace_back(rel, cap);
      }
    }
  });
  // Both low-poly meshes through the probes at every walk view, side by side.
  std::vector<std::pair<std::string, std::string>> side_by_side;
  {
    const projector::MultiProbeRenderer renderer(authored_matched.mesh, with_depth_matched, setup);
    projector::Camera cam;
    cam.width = opt.preview_width;
    for (std::size_t v = 0; v < layout.views.size(); ++v) {
      cam.position = layout.views[v];
      const projector::RenderResult res = renderer.render(cam, ro);
      const std::string rel = "images/view" + std::to_string(v) + "_matched_shaded.png";
      projector::write_image((out / rel).string(), projector::rgb_only(res.image));
      side_by_side.emplace_back(
          "images/view" + std::to_string(v) + "_shaded.png",
          "view " + std::to_string(v) + ": low-poly stand-in (" + std::to_string(ss.faces) + " faces)");
      side_by_side.emplace_back(rel, "view " + std::to_string(v) + ": panoprep decimate (" +
                                         std::to_string(dec_matched.output_faces) + " faces, fallback on " +
                                         fmt(100 * res.fallback_fraction, 1) + " %)");
    }
  }
  timed("render: the dense mesh through the probes at view 0 (exact geometry)", [&] {
    const projector::MultiProbeRenderer renderer(dense, with_color, setup);
    projector::Camera cam;
    cam.width = opt.preview_width;
    cam.position = layout.views[0];
    const std::string rel = "images/view0_dense_shaded.png";
    projector::write_image((out / rel).string(), projector::rgb_only(renderer.render(cam, ro).image));
    exact = {{rel, "view 0, dense mesh through the probes"},
             {"images/view0_shaded.png", "view 0, low-poly stand-in through the probes"}};
    projector::write_image((out / "images/view0_reference.png").string(),
                           projector::read_image(projector::view_image_path((out / "reference").string(), 0)));
    exact.emplace_back("images/view0_reference.png", "view 0, reference render of the dense mesh");
  });

  meshprep::log::info("[6/8] scores: silhouette against the dense mesh, images against the probes");
  projector::SilhouetteReport sil, sil_dec, sil_matched;
  projector::ScoreReport at_probe, loo, at_probe_matched, loo_matched;
  timed("silhouette: the stand-in and both decimations against dense, " +
            std::to_string(layout.probes.size() + layout.views.size()) + " viewpoints",
        [&] {
          projector::SilhouetteOptions so2;
          so2.images_dir = (out / "images/silhouette").string();
          sil = projector::silhouette(dense, simple, layout, so2);
          so2.images_dir = (out / "images/silhouette_decimated").string();
          sil_dec = projector::silhouette(dense, decimated, layout, so2);
          so2.images_dir.clear();
          sil_matched = projector::silhouette(dense, matched, layout, so2);
        });
  timed("score: low-poly at every probe, then leave-one-out", [&] {
    projector::ScoreOptions sc;
    sc.images_dir = (out / "images/score").string();
    at_probe = projector::score(simple, files.layout, with_depth, sc);
    sc.leave_one_out = true;
    sc.images_dir = (out / "images/score_loo").string();
    loo = projector::score(simple, files.layout, with_depth, sc);
  });
  timed("score: the same of panoprep's mesh at the stand-in's count", [&] {
    projector::ScoreOptions sc;
    at_probe_matched = projector::score(matched, files.layout, with_depth_matched, sc);
    sc.leave_one_out = true;
    loo_matched = projector::score(matched, files.layout, with_depth_matched, sc);
  });

  meshprep::log::info("[7/8] sweep, batch check of the sample's art drop, and the browser preview");
  projector::CheckRun check;
  const std::string check_dir = (out / "check").string();
  timed("check: the sample's art drop", [&] {
    check = projector::run_check(projector::read_manifest(files.manifest), {});
    projector::write_check_reports(check, check_dir);
  });

  // The trade measured: depth maps and probe images at two sizes each, and
  // the original technique's 8-bit packing, leave one out.
  const std::vector<projector::SweepParam> sweep_params = {
      {"depth-res", {"512", "2048"}},
      {"depth-encoding", {"f32", "rgba8"}},
      {"image-width", {std::to_string(std::max(16, opt.preview_width / 4)), std::to_string(opt.preview_width)}}};
  std::vector<projector::SweepRow> sweep_rows;
  timed("sweep: depth resolution x encoding x image width, leave one out (8 settings)", [&] {
    const std::string layout_path = (out / "reference/layout.json").string();
    sweep_rows = projector::run_sweep(simple, nullptr, layout_path, with_color, sweep_params);
    meshprep::write_file_atomic((out / "sweep.csv").string(), projector::sweep_csv(sweep_params, sweep_rows));
    meshprep::write_file_atomic((out / "images/sweep.svg").string(), projector::sweep_svg(sweep_rows));
  });

  const std::string preview_dir = (out / "preview").string();
  timed("preview: the WebGL2 site of the low-poly mesh", [&] {
    projector::PreviewOptions po;
    projector::write_preview(files.simple, files.layout, preview_dir, po);
  });

  meshprep::log::info("[8/8] report");
  projector::HtmlReport r("panoprep demo: the sample plaza");
  r.paragraph("Sample " + std::string(files.generated ? "generated now" : "reused from an earlier run") + " in " +
              fs::path(files.dense).parent_path().string() + ". Layout: " + std::to_string(layout.probes.size()) +
              " probes at eye height, " + std::to_string(layout.views.size()) + " walk views.");
  r.heading("Meshes");
  r.table({"mesh", "faces", "vertices", "welded vertices", "components", "welded components", "border edges (welded)",
           "non-manifold edges (welded)", "degenerate faces"},
          {stats_row("dense", ds), stats_row("low-poly stand-in", ss)});
  r.figures(overview, 600);
  r.heading("Reference 360 images (dense mesh, materials, sun, sky and ambient occlusion)");
  r.figures(refs, 420);
  r.heading("The low-poly mesh projected from the probes, at walk views");
  r.raw("<p>Probe colours: " + swatch_legend(layout) +
        "</p><p>visible-count: red = no probe sees it, then dark blue (one) to yellow (all); incidence: "
        "dark blue = head-on to yellow = grazing; uv: the chosen probe's lat-long coordinates; fallback: grey = a "
        "probe, blue = global probe, cyan = vertex-alpha probe, green = vertex colour, magenta = flat colour.</p>");
  r.paragraph("The low-poly mesh carries authored fallbacks (plaza_low_fallbacks.glb): " +
              std::to_string(authored.unseen_faces) + " of " + std::to_string(authored.mesh.face_count()) +
              " faces are seen by no probe and take a flat colour from the dense mesh.");
  r.figures(modes, 420);
  r.heading("Exact geometry against the low-poly stand-in");
  r.figures(exact, 420);
  r.heading("Decimation");
  auto sil_row = [](const std::string& name, std::size_t faces, const projector::SilhouetteReport& s) {
    return std::vector<std::string>{name, std::to_string(faces), fmt(100 * s.mean.coverage_error, 3),
                                    fmt(100 * s.mean.wrong_surface, 3), fmt(s.mean.contour_chamfer_deg, 3)};
  };
  r.table({"mesh", "faces", "coverage error (%)", "wrong surface (%)", "contour chamfer (deg)"},
          {sil_row("panoprep decimate (1 %)", dec.output_faces, sil_dec),
           sil_row("panoprep decimate to the stand-in's count", dec_matched.output_faces, sil_matched),
           sil_row("low-poly stand-in", ss.faces, sil)});
  r.paragraph(
      "Silhouette error against the dense mesh, mean over the probes and walk views. The decimator judged its "
      "error as the angle the surface moves seen from the probes, the views and the walk volume; at 1 % it "
      "stopped with '" +
      meshprep::stop_reason_text(dec) + "', largest collapse error " + fmt(dec.max_error_deg, 3) +
      " deg; at the stand-in's " + "count with '" + meshprep::stop_reason_text(dec_matched) + "', " +
      fmt(dec_matched.max_error_deg, 3) + " deg.");
  r.figures({{"images/silhouette_decimated/view0_diff.png", "decimated, view 0: difference"},
             {"images/silhouette_decimated/view0_contours.png", "decimated, view 0: contours"}},
            420);
  auto score_columns = [](const std::string& first) {
    return std::vector<std::string>{first,
                                    "at-probe WS-PSNR (dB)",
                                    "at-probe SSIM",
                                    "at-probe FLIP",
                                    "leave-one-out WS-PSNR (dB)",
                                    "leave-one-out SSIM",
                                    "leave-one-out FLIP",
                                    "leave-one-out fallback (%)"};
  };
  // At-probe and leave-one-out scores side by side, as one row.
  auto score_row = [](const std::string& name, const projector::ProbeScore& a, const projector::ProbeScore& l) {
    return std::vector<std::string>{name,
                                    fmt(a.ws_psnr_db),
                                    fmt(a.ssim, 4),
                                    fmt(a.flip, 4),
                                    fmt(l.ws_psnr_db),
                                    fmt(l.ssim, 4),
                                    fmt(l.flip, 4),
                                    fmt(100 * l.fallback_fraction, 2)};
  };
  r.table(score_columns("at the stand-in's count"),
          {score_row("panoprep decimate", at_probe_matched.mean, loo_matched.mean),
           score_row("low-poly stand-in", at_probe.mean, loo.mean)});
  r.paragraph(
      "Both meshes projected from the probes (each with depth maps of its own), mean over the probes: what the "
      "headset shows with the automatic mesh against the hand-made stand-in at the same budget. Through the "
      "probes at the walk views:");
  r.figures(side_by_side, 420);
  r.heading("Silhouette of the low-poly mesh against the dense one");
  {
    std::vector<std::vector<std::string>> rows;
    for (const auto& v : sil.viewpoints)
      rows.push_back(
          {v.name, fmt(100 * v.coverage_error, 2), fmt(100 * v.wrong_surface, 2), fmt(v.contour_chamfer_deg, 3)});
    rows.push_back({"mean", fmt(100 * sil.mean.coverage_error, 2), fmt(100 * sil.mean.wrong_surface, 2),
                    fmt(sil.mean.contour_chamfer_deg, 3)});
    r.table({"viewpoint", "coverage error (%)", "wrong surface (%)", "contour chamfer (deg)"}, rows);
    r.paragraph(
        "Difference maps: red = only the dense mesh is there, blue = only the low-poly one, yellow = both but "
        "more than 2 % apart in depth. Contours: green = dense, magenta = low-poly, white = both.");
    std::vector<std::pair<std::string, std::string>> figs;
    for (const char* v : {"view0", "view1"}) {
      figs.emplace_back(std::string("images/silhouette/") + v + "_diff.png", std::string(v) + ": difference");
      figs.emplace_back(std::string("images/silhouette/") + v + "_contours.png", std::string(v) + ": contours");
    }
    r.figures(figs, 420);
  }
  r.heading("Image scores of the low-poly mesh projected from the probes");
  {
    std::vector<std::vector<std::string>> rows;
    for (std::size_t i = 0; i < at_probe.probes.size(); ++i)
      rows.push_back(score_row(at_probe.probes[i].name, at_probe.probes[i], loo.probes[i]));
    rows.push_back(score_row("mean", at_probe.mean, loo.mean));
    r.table(score_columns("probe"), rows);
    r.paragraph(
        "At a probe, the error is the geometry's alone (the silhouettes of the low-poly mesh against the "
        "image); leave-one-out asks how well the other probes predict it. Error heatmaps (|difference|, "
        "0 to 0.25):");
    std::vector<std::pair<std::string, std::string>> figs;
    for (const char* p : {"p0", "p3"}) {
      figs.emplace_back(std::string("images/score/") + p + "_error.png", std::string(p) + ": at-probe error");
      figs.emplace_back(std::string("images/score_loo/") + p + "_error.png", std::string(p) + ": leave-one-out error");
    }
    r.figures(figs, 420);
  }
  r.heading("The speed / accuracy trade");
  {
    std::vector<std::vector<std::string>> rows;
    const std::vector<std::size_t> front = projector::pareto_front(sweep_rows);
    for (std::size_t i = 0; i < sweep_rows.size(); ++i) {
      const projector::SweepRow& w = sweep_rows[i];
      const bool best = std::find(front.begin(), front.end(), i) != front.end();
      rows.push_back({w.values[0], w.values[1], w.values[2], fmt(w.seconds), fmt(w.ws_psnr_db),
                      fmt(100 * w.fallback_fraction, 2), best ? "yes" : ""});
    }
    r.table({"depth-res", "depth-encoding", "image-width", "seconds", "leave-one-out WS-PSNR (dB)", "fallback (%)",
             "Pareto front"},
            rows);
    r.paragraph(
        "panoprep sweep of the low-poly stand-in (sweep.csv): each setting bakes its depth maps in memory and "
        "predicts every probe from the others. Error (WS-MSE) against cost, the Pareto front joined "
        "(docs/tradeoffs.md has the full sweeps and the recommendations drawn from them):");
    r.figures({{"images/sweep.svg", "error against cost, Pareto front"}}, 640);
  }
  r.heading("Batch check of the sample's art drop");
  r.raw(
      "<p>The sample's drop.json: one scene that passes and four that fail one way each. The lead's page: <a "
      "href=\"check/report.html\">check/report.html</a>.</p>");
  {
    std::vector<std::vector<std::string>> rows;
    for (const auto& v : check.scenes) {
      std::string failed;
      for (const auto& c : v.checks)
        if (c.status != projector::CheckStatus::Pass) failed += (failed.empty() ? "" : "; ") + c.message;
      rows.push_back({v.name, projector::to_string(v.status), failed, fmt(v.seconds)});
    }
    r.table({"scene", "verdict", "what to do", "seconds"}, rows);
  }
  r.heading("Browser preview");
  r.raw(
      "<p>The low-poly plaza projected in WebGL2, walkable (docs/preview.md): <a href=\"preview/index.html\">"
      "preview/index.html</a>, served by <code>panoprep preview ... --serve</code> or any static server "
      "(<code>python3 -m http.server -d " +
      projector::html_escape(preview_dir) + "</code>): browsers refuse WebGL textures from file:// pages.</p>");
  r.heading("Timings");
  timings.push_back(
      {"render pixel loop alone: " + std::to_string(render_pixels) + " pixels",
       fmt(render_seconds) + " (" + fmt(render_pixels / std::max(render_seconds, 1e-9) / 1e6, 2) + " Mpx/s)"});
  r.table({"stage", "seconds"}, timings);
  DemoResult res;
  res.report_html = (out / "report.html").string();
  res.check_html = (fs::path(check_dir) / "report.html").string();
  res.preview_html = (fs::path(preview_dir) / "index.html").string();
  meshprep::write_file_atomic(res.report_html, r.str());
  res.seconds = t0.seconds();
  return res;
}

}  // namespace samples
