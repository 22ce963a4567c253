#include "projector/pipeline/sweep.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "meshprep/util/memory.h"
#include "meshprep/util/progress.h"
#include "meshprep/util/timer.h"
#include "projector/evaluate/score.h"
#include "projector/evaluate/silhouette.h"
#include "projector/pipeline/prepare.h"
#include "projector/render/depth_map.h"

namespace projector {

std::ostream& operator<<(std::ostream& os, const SweepRow& r) {
  os << "SweepRow[";
  for (std::size_t i = 0; i < r.values.size(); ++i) os << (i ? " " : "") << r.values[i];
  os << (r.values.empty() ? "" : ": ") << r.seconds << " s, " << r.peak_mb << " MB, " << r.faces << " faces, WS-PSNR "
     << r.ws_psnr_db << " dB, fallback " << r.fallback_fraction << ", ";
  if (r.wrong_surface < 0)
    os << "no dense mesh";
  else
    os << "wrong surface " << r.wrong_surface << ", chamfer " << r.contour_chamfer_deg << " deg";
  return os << "]";
}

namespace {

struct Setting {
  std::size_t faces = 0;  ///< 0: the mesh as it is
  bool cull = false;      ///< hidden faces weighed almost nothing, and what stands for them only dropped
  int depth_res = 0;      ///< 0: the renderer's default for the kind
  DepthKind kind = DepthKind::LatLong;
  DepthEncoding encoding = DepthEncoding::F32;
  Visibility visibility = Visibility::Depth;
  std::size_t probes = 0;  ///< 0: all
  int spp = 1;
  int image_width = 0;  ///< 0: the probes' colour images as they are
};

long long positive(const std::string& name, const std::string& v, long long min) {
  std::size_t used = 0;
  long long n = 0;
  try {
    n = std::stoll(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || n < min)
    throw std::invalid_argument("--param " + name + ": '" + v + "' is not an integer of at least " +
                                std::to_string(min));
  return n;
}

void apply(const std::string& name, const std::string& v, Setting& s) {
  if (name == "faces")
    s.faces = std::size_t(positive(name, v, 1));
  else if (name == "depth-res")
    s.depth_res = int(positive(name, v, 16));
  else if (name == "depth-kind")
    s.kind = meshprep::enum_parse_or_throw(kDepthKindNames, v, "--param " + name);
  else if (name == "depth-encoding")
    s.encoding = meshprep::enum_parse_or_throw(kDepthEncodingNames, v, "--param " + name);
  else if (name == "visibility")
    s.visibility = meshprep::enum_parse_or_throw(kVisibilityNames, v, "--param " + name);
  else if (name == "probes")
    s.probes = std::size_t(positive(name, v, 2));
  else if (name == "spp")
    s.spp = int(positive(name, v, 1));
  else if (name == "image-width")
    s.image_width = int(positive(name, v, 8));
  else if (name == "cull") {
    if (v != "off" && v != "on") throw std::invalid_argument("--param cull: '" + v + "' (off | on)");
    s.cull = v == "on";
  } else
    throw std::invalid_argument(
        "--param: unknown parameter '" + name +
        "' (faces, cull, depth-res, depth-kind, depth-encoding, visibility, probes, spp, image-width)");
}

}  // namespace

void validate_sweep(const std::vector<SweepParam>& params) {
  std::set<std::string> names;
  for (const SweepParam& p : params) {
    if (!names.insert(p.name).second) throw std::invalid_argument("--param " + p.name + " is given twice");
    if (p.values.empty()) throw std::invalid_argument("--param " + p.name + " has no values");
    for (const std::string& v : p.values) {
      Setting s;
      apply(p.name, v, s);
    }
  }
  // Lat-long maps (the default kind) are twice as wide as high.
  bool latlong = true;
  for (const SweepParam& p : params)
    if (p.name == "depth-kind") latlong = std::find(p.values.begin(), p.values.end(), "latlong") != p.values.end();
  for (const SweepParam& p : params)
    if (p.name == "depth-res" && latlong)
      for (const std::string& v : p.values)
        if (std::stoll(v) % 2)
          throw std::invalid_argument("--param depth-res: a lat-long map's width must be even, not " + v);
}

std::vector<SweepRow> run_sweep(const meshprep::Mesh& mesh, const meshprep::Mesh* dense, const std::string& layout_path,
                                const Layout& layout, const std::vector<SweepParam>& params) {
  validate_sweep(params);
  std::vector<SweepRow> rows;
  std::vector<std::size_t> at(params.size(), 0);
  std::size_t settings = 1;
  for (const SweepParam& p : params) settings *= p.values.size();
  meshprep::Progress progress("sweep", settings);
  struct Decimated {
    meshprep::Mesh mesh;
    double seconds = 0;
  };
  std::map<std::pair<std::size_t, bool>, Decimated> decimated;
  std::map<std::tuple<std::size_t, bool, std::size_t>, ViewpointSilhouette> silhouettes;
  // Decimation and culling work on the welded mesh, as `decimate` does;
  // welded and culled once, their time counted in each decimation.
  Preparer preparer(mesh, &layout);
  while (true) {
    SweepRow row;
    Setting s;
    for (std::size_t i = 0; i < params.size(); ++i) {
      row.values.push_back(params[i].values[at[i]]);
      apply(params[i].name, row.values.back(), s);
    }
    // Settings that share a face count and culling share their decimation
    // (its time counted in each), and with the same probes their silhouette.
    auto dec = decimated.find({s.faces, s.cull});
    if (dec == decimated.end()) {
      const bool reduce = s.faces > 0 && s.faces < mesh.face_count();
      Decimated d;
      if (reduce || s.cull) {
        PrepareOptions o;
        o.faces = reduce ? s.faces : preparer.cleaned().face_count();  // culling alone: no collapse, the drop
        o.cull = s.cull;
        Prepared p = preparer.run(o);
        d = Decimated{std::move(p.mesh), p.seconds.total()};
      } else {
        d = Decimated{mesh, 0.0};
      }
      dec = decimated.emplace(std::make_pair(s.faces, s.cull), std::move(d)).first;
    }
    const meshprep::Mesh& m = dec->second.mesh;
    const meshprep::Timer t0;
    Layout l = layout;
    if (s.probes > 0 && s.probes < l.probes.size()) l.probes.resize(s.probes);
    if (l.find(l.global_probe) < 0) l.global_probe.clear();
    for (Probe& p : l.probes) p.depth.clear();  // baked in memory at this setting
    ScoreOptions so;
    so.leave_one_out = true;
    so.renderer.visibility = s.visibility;
    so.render.spp = s.spp;
    so.renderer.bake_kind = s.kind;
    so.renderer.bake_encoding = s.encoding;
    so.renderer.bake_res = s.depth_res > 0 ? s.depth_res : default_depth_res(s.kind);
    so.renderer.color_width = s.image_width;
    so.image_metrics = false;  // a row holds WS-PSNR and the fallback
    const ScoreReport r = score(m, layout_path, l, so);
    row.seconds = dec->second.seconds + t0.seconds();
    row.peak_mb = meshprep::peak_memory_mb();
    row.faces = m.face_count();
    row.ws_psnr_db = r.mean.ws_psnr_db;
    row.fallback_fraction = r.mean.fallback_fraction;
    if (dense) {
      auto sil = silhouettes.find({s.faces, s.cull, s.probes});
      if (sil == silhouettes.end()) {
        const SilhouetteReport sr = silhouette(*dense, m, l, SilhouetteOptions{});
        sil = silhouettes.emplace(std::make_tuple(s.faces, s.cull, s.probes), sr.mean).first;
      }
      row.wrong_surface = sil->second.wrong_surface;
      row.contour_chamfer_deg = sil->second.contour_chamfer_deg;
    }
    rows.push_back(std::move(row));
    progress.advance();
    std::size_t i = params.size();
    while (i > 0 && ++at[i - 1] == params[i - 1].values.size()) at[--i] = 0;
    if (i == 0) break;
  }
  return rows;
}

std::string sweep_csv(const std::vector<SweepParam>& params, const std::vector<SweepRow>& rows) {
  std::ostringstream c;
  for (const SweepParam& p : params) c << p.name << ",";
  c << "seconds,peak_mb,faces,ws_psnr_db,wrong_surface,contour_chamfer_deg,fallback_fraction\n";
  auto num = [](double v) {
    std::ostringstream s;
    s.precision(9);
    s << v;
    return s.str();
  };
  for (const SweepRow& r : rows) {
    for (const std::string& v : r.values) c << v << ",";
    c << num(r.seconds) << "," << num(r.peak_mb) << "," << r.faces << "," << num(r.ws_psnr_db) << ","
      << (r.wrong_surface < 0 ? "" : num(r.wrong_surface)) << ","
      << (r.contour_chamfer_deg < 0 ? "" : num(r.contour_chamfer_deg)) << "," << num(r.fallback_fraction) << "\n";
  }
  return c.str();
}

namespace {
double mse_of(const SweepRow& r) { return std::pow(10.0, -r.ws_psnr_db / 10.0); }
}  // namespace

std::vector<std::size_t> pareto_front(const std::vector<SweepRow>& rows) {
  std::vector<std::size_t> order(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return rows[a].seconds != rows[b].seconds ? rows[a].seconds < rows[b].seconds : mse_of(rows[a]) < mse_of(rows[b]);
  });
  std::vector<std::size_t> front;
  double best = std::numeric_limits<double>::infinity();
  for (const std::size_t i : order)
    if (mse_of(rows[i]) < best) best = mse_of(rows[i]), front.push_back(i);
  return front;
}

std::string sweep_svg(const std::vector<SweepRow>& rows) {
  const double W = 640, H = 420, L = 70, R = 20, T = 20, B = 50;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const SweepRow& r : rows) {
    const double y = std::log10(std::max(mse_of(r), 1e-30));
    x0 = std::min(x0, r.seconds), x1 = std::max(x1, r.seconds), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  if (!(x1 > x0)) x0 -= 0.5, x1 += 0.5;
  if (!(y1 > y0)) y0 -= 0.5, y1 += 0.5;
  auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto py = [&](const SweepRow& r) {
    return T + (y1 - std::log10(std::max(mse_of(r), 1e-30))) / (y1 - y0) * (H - T - B);
  };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<line x1=\"" << L << "\" y1=\"" << H - B << "\" x2=\"" << W - R << "\" y2=\"" << H - B
    << "\" stroke=\"black\"/>\n"
    << "<line x1=\"" << L << "\" y1=\"" << T << "\" x2=\"" << L << "\" y2=\"" << H - B << "\" stroke=\"black\"/>\n"
    << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">cost: seconds (" << x0
    << " .. " << x1 << ")</text>\n"
    << "<text x=\"16\" y=\"" << (T + H - B) / 2 << "\" transform=\"rotate(-90 16 " << (T + H - B) / 2
    << ")\" text-anchor=\"middle\">error: WS-MSE, log10 (" << y0 << " .. " << y1 << ")</text>\n";
  const std::vector<std::size_t> front = pareto_front(rows);
  s << "<polyline fill=\"none\" stroke=\"#c33\" stroke-width=\"2\" points=\"";
  for (const std::size_t i : front) s << px(rows[i].seconds) << "," << py(rows[i]) << " ";
  s << "\"/>\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const bool on = std::find(front.begin(), front.end(), i) != front.end();
    s << "<circle cx=\"" << px(rows[i].seconds) << "\" cy=\"" << py(rows[i]) << "\" r=\"5\" fill=\""
      << (on ? "#c33" : "white") << "\" stroke=\"#c33\"><title>";
    for (const std::string& v : rows[i].values) s << v << " ";
    s << "</title></circle>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace projector
