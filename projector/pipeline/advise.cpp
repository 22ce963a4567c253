#include "projector/pipeline/advise.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>

#include "meshprep/algo/constants.h"
#include "meshprep/stats.h"
#include "meshprep/util/timer.h"
#include "projector/evaluate/score.h"
#include "projector/evaluate/silhouette.h"
#include "projector/image/image.h"
#include "projector/pipeline/prepare.h"
#include "projector/render/renderer.h"
#include "projector/report/json_number.h"
#include "projector/scene/viewing_region.h"

namespace projector {

std::ostream& operator<<(std::ostream& os, const AdviseOptions& o) {
  return os << "AdviseOptions[features from " << o.feature_view_width << " px views, " << o.texels_per_feature
            << " texels a feature, depth error below " << o.max_relative_depth_error << ", redundant below "
            << o.redundant_below << ", " << o.candidates << " candidate places, " << o.coverage << "]";
}

std::ostream& operator<<(std::ostream& os, const Advice& a) {
  os << "Advice[" << a.probes.size() << " probes";
  for (const ProbeAdvice& p : a.probes)
    os << "; " << p.name << ": " << p.depth_res << " " << to_string(p.depth_encoding) << ", feature "
       << p.smallest_feature_m << " m at " << p.feature_distance_m << " m, unique " << p.unique_coverage;
  os << "; redundant " << a.redundant_probes.size() << ", " << a.suggested_probes.size() << " suggested, uncovered "
     << a.uncovered << ", images " << a.image.sufficient_width << " of " << a.image.width << " px suffice"
     << (a.image.still_improving ? " (still improving)" : "") << ", " << a.seconds << " s]";
  return os;
}

namespace {

/// Each piece's thickness as the decimator measures it: area / (pi x its
/// bounds' diagonal), 2r for a tube.
std::vector<double> piece_thickness(const meshprep::Mesh& m, std::vector<std::uint32_t>& piece_of) {
  std::size_t n = 0;
  piece_of = meshprep::face_pieces(m.faces, m.vertex_count(), meshprep::exact_position_weld(m.positions), &n);
  std::vector<double> area(n, 0.0);
  std::vector<meshprep::Box3> box(n);
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const glm::uvec3 t = m.faces[f];
    const glm::dvec3 a = m.positions[t.x], b = m.positions[t.y], c = m.positions[t.z];
    area[piece_of[f]] += 0.5 * glm::length(glm::cross(b - a, c - a));
    for (const glm::dvec3& p : {a, b, c}) box[piece_of[f]].extend(p);
  }
  std::vector<double> thickness(n);
  for (std::size_t i = 0; i < n; ++i) thickness[i] = area[i] / (meshprep::kPi * std::max(box[i].diagonal(), 1e-12));
  return thickness;
}

/// The cheapest encoding (two bytes before four) whose relative error over
/// [near, far] stays below `max_error`.
DepthEncoding choose_encoding(double near, double far, double max_error) {
  DepthMap m;
  const DepthRange range = encoding_range(static_cast<float>(near), static_cast<float>(far));  // as encode_decode
  m.near = range.near, m.far = range.far;
  m.encoding = DepthEncoding::U16;
  const double u16 = encoding_relative_error(m, m.near);
  m.encoding = DepthEncoding::F16;
  const double f16 = far <= kF16Max ? encoding_relative_error(m, m.near) : std::numeric_limits<double>::infinity();
  const double best = std::min(u16, f16);
  if (best > max_error) return DepthEncoding::F32;
  return u16 <= f16 ? DepthEncoding::U16 : DepthEncoding::F16;
}

/// Per probe: the thinnest piece it sees for its distance, and its depth range.
void probe_features(const meshprep::Mesh& m, const RayScene& scene, const Layout& layout, const AdviseOptions& opt,
                    std::vector<ProbeAdvice>& out) {
  std::vector<std::uint32_t> piece_of;
  const std::vector<double> thickness = piece_thickness(m, piece_of);
  for (const Probe& p : layout.probes) {
    ProbeAdvice a;
    a.name = p.name;
    const DepthView v = render_depth_view(scene, p.position, opt.feature_view_width);
    std::vector<float> nearest(thickness.size(), std::numeric_limits<float>::infinity());
    double near = std::numeric_limits<double>::infinity(), far = 0;
    for (std::size_t i = 0; i < v.dist.size(); ++i) {
      if (!v.hit(i)) continue;
      nearest[piece_of[v.face[i]]] = std::min(nearest[piece_of[v.face[i]]], v.dist[i]);
      near = std::min(near, double(v.dist[i]));
      far = std::max(far, double(v.dist[i]));
    }
    double angle = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < thickness.size(); ++k)
      if (std::isfinite(nearest[k]) && thickness[k] / nearest[k] < angle) {
        angle = thickness[k] / nearest[k];
        a.smallest_feature_m = thickness[k];
        a.feature_distance_m = nearest[k];
      }
    // texels_per_feature texels of 2 pi / W radians across the feature's angle.
    const double w = std::isfinite(angle) && angle > 0 ? opt.texels_per_feature * 2 * meshprep::kPi / angle : 0.0;
    a.depth_res = std::clamp(int(std::ceil(w / 256.0)) * 256, opt.min_depth_res, opt.max_depth_res);
    a.near_m = std::isfinite(near) ? near : 0.0;
    a.far_m = far;
    a.depth_encoding = choose_encoding(a.near_m, a.far_m, opt.max_relative_depth_error);
    out.push_back(a);
  }
}

/// The mean uncovered fraction over the viewpoints, without `left_out`.
double uncovered(const MultiProbeRenderer& r, const std::vector<glm::dvec3>& points, int width,
                 const std::vector<std::string>& left_out) {
  RenderOptions ro;
  ro.mode = ViewMode::ProbeIndex;
  ro.leave_out = left_out;
  double sum = 0;
  for (const glm::dvec3& p : points) {
    Camera cam;
    cam.position = p;
    cam.width = width;
    sum += r.render(cam, ro).fallback_fraction;
  }
  return points.empty() ? 0.0 : sum / double(points.size());
}

/// Unique coverage per probe (left out as `removed` are), then the probes
/// that add nothing, removed one at a time, least unique first.
void unique_coverage(const MultiProbeRenderer& r, const std::vector<glm::dvec3>& points, const Layout& layout,
                     const AdviseOptions& opt, Advice& a) {
  const int w = opt.coverage.coverage_width;
  std::vector<std::string> removed;
  for (std::size_t round = 0; round + 1 < layout.probes.size(); ++round) {
    const double base = uncovered(r, points, w, removed);
    int least = -1;
    double least_gain = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < layout.probes.size(); ++k) {
      const std::string& name = layout.probes[k].name;
      if (std::find(removed.begin(), removed.end(), name) != removed.end()) continue;
      std::vector<std::string> without = removed;
      without.push_back(name);
      const double gain = std::max(0.0, uncovered(r, points, w, without) - base);
      if (round == 0) a.probes[k].unique_coverage = gain;
      if (gain < least_gain) least_gain = gain, least = int(k);
    }
    if (round == 0) a.uncovered = base;
    if (least < 0 || least_gain >= opt.redundant_below) break;
    removed.push_back(layout.probes[std::size_t(least)].name);
  }
  a.redundant_probes = removed;
}

/// A surface point no probe sees, with its share of the mean fraction.
struct Uncovered {
  glm::dvec3 p, n;  ///< n faces the viewpoint it was seen from
  double weight;
};

std::vector<Uncovered> uncovered_points(const MultiProbeRenderer& r, const std::vector<glm::dvec3>& points,
                                        const AdviseOptions& opt) {
  std::vector<Uncovered> out;
  RenderOptions ro;
  ro.mode = ViewMode::ProbeIndex;
  const int stride = std::max(1, opt.uncovered_stride);
  for (const glm::dvec3& v : points) {
    Camera cam;
    cam.position = v;
    cam.width = opt.coverage.coverage_width;
    const RenderResult res = r.render(cam, ro);
    const int W = res.image.width, H = res.image.height;
    double hit_area = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        if (res.fallback[std::size_t(y) * W + x] != Fallback::Miss) hit_area += cam.pixel_solid_angle(x, y);
    if (hit_area <= 0) continue;
    for (int y = stride / 2; y < H; y += stride)
      for (int x = stride / 2; x < W; x += stride) {
        const Fallback f = res.fallback[std::size_t(y) * W + x];
        if (f == Fallback::None || f == Fallback::Miss) continue;
        glm::dvec3 o, d;
        cam.ray(x + 0.5, y + 0.5, o, d);
        const Hit h = r.scene().intersect(o, d);
        if (!h.hit()) continue;
        glm::dvec3 n(h.normal);
        if (glm::dot(n, d) > 0) n = -n;
        out.push_back(
            {o + d * double(h.t), n, cam.pixel_solid_angle(x, y) * stride * stride / hit_area / double(points.size())});
      }
  }
  return out;
}

/// Greedy: the candidate place that sees the most of what no probe sees,
/// then the next for what is left.
void suggest(const MultiProbeRenderer& r, const SceneChecker& checker, const std::vector<glm::dvec3>& points,
             const Layout& layout, const AdviseOptions& opt, Advice& a) {
  std::vector<Uncovered> left = uncovered_points(r, points, opt);
  std::vector<glm::dvec3> candidates;
  for (const glm::dvec3& c : sample_viewing_region(layout, opt.candidates, opt.coverage.seed ^ 0x5bd1e995ull))
    if (!checker.inside(c)) candidates.push_back(c);
  auto sees = [&](const glm::dvec3& c, const Uncovered& u) {
    const glm::dvec3 to = c - u.p;
    const double d = glm::length(to);
    if (d <= 0 || glm::dot(u.n, to) <= 0) return false;
    return !r.scene().occluded(u.p, to / d, 1e-4f * float(d + 1e-2 * r.scene().extent()), float(d) * (1.0f - 1e-5f));
  };
  for (int s = 0; s < opt.suggestions && !left.empty(); ++s) {
    int best = -1;
    double best_gain = 0;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      double g = 0;
      for (const Uncovered& u : left)
        if (sees(candidates[c], u)) g += u.weight;
      if (g > best_gain) best_gain = g, best = int(c);
    }
    if (best < 0 || best_gain < opt.min_gain) break;
    const glm::dvec3 at = candidates[std::size_t(best)];
    a.suggested_probes.push_back({at, best_gain});
    left.erase(std::remove_if(left.begin(), left.end(), [&](const Uncovered& u) { return sees(at, u); }), left.end());
  }
}

/// Leave-one-out scores of `mesh` with the probes' images at their width
/// and narrower, and the narrowest that suffices.
ImageAdvice image_advice(const meshprep::Mesh& mesh, const Layout& layout, const AdviseOptions& opt) {
  ImageAdvice a;
  int first = -1;
  for (std::size_t k = 0; k < layout.probes.size() && first < 0; ++k)
    if (!layout.probes[k].color.empty()) first = int(k);
  if (opt.image_widths <= 0 || first < 0 || layout.probes.size() < 2) return a;
  a.width = read_image(layout.probes[std::size_t(first)].color).width;
  Layout l = layout;
  for (Probe& p : l.probes) p.depth.clear();  // baked at one resolution for every width
  for (int w = a.width, n = 0; n < opt.image_widths && w >= opt.min_image_width; w /= 2, ++n) {
    ScoreOptions so;
    so.leave_one_out = true;
    so.renderer.bake_res = opt.image_depth_res;
    so.renderer.color_width = w == a.width ? 0 : w;
    so.image_metrics = false;
    a.steps.push_back({w, score(mesh, layout.probes[std::size_t(first)].color, l, so).mean.ws_psnr_db});
    if (w % 2) break;
  }
  // A narrower width suffices when the error it adds (WS-MSE, colour in
  // [0, 1]) is within the tolerance of the full width's, or below one 8-bit
  // step RMS: nothing a display shows.
  auto mse = [](double db) { return std::pow(10.0, -db / 10.0); };
  auto suffices = [&](const ImageAdvice::Step& narrow, const ImageAdvice::Step& wide) {
    const double added = mse(narrow.ws_psnr_db) - mse(wide.ws_psnr_db);
    return added <= (std::pow(10.0, opt.image_tolerance_db / 10.0) - 1.0) * mse(wide.ws_psnr_db) ||
           added <= 1.0 / (255.0 * 255.0);
  };
  a.sufficient_width = a.width;
  for (const ImageAdvice::Step& s : a.steps) {
    if (!suffices(s, a.steps.front())) break;
    a.sufficient_width = s.width;
  }
  a.still_improving = a.steps.size() > 1 && !suffices(a.steps[1], a.steps[0]);
  return a;
}

}  // namespace

Advice advise(const meshprep::Mesh& mesh, const meshprep::Mesh* dense, const Layout& layout, const AdviseOptions& opt) {
  const meshprep::Timer t0;
  const meshprep::Mesh& judged = dense ? *dense : mesh;
  Advice a;
  const SceneChecker checker(judged, layout, opt.coverage);
  probe_features(judged, checker.renderer().scene(), layout, opt, a.probes);
  const std::vector<glm::dvec3> points = checker.viewpoints();
  unique_coverage(checker.renderer(), points, layout, opt, a);
  suggest(checker.renderer(), checker, points, layout, opt, a);
  Preparer preparer(judged, &layout);
  for (double e : opt.errors_deg) {
    PrepareOptions o;
    o.max_error_deg = e;
    a.faces_for_error.push_back({e, preparer.run(o).decimate.output_faces});
  }
  a.image = image_advice(mesh, layout, opt);
  a.seconds = t0.seconds();
  return a;
}

nlohmann::json advice_json(const Advice& a) {
  nlohmann::json probes = nlohmann::json::array(), suggested = nlohmann::json::array(), faces = nlohmann::json::array();
  for (const ProbeAdvice& p : a.probes)
    probes.push_back({{"name", p.name},
                      {"depth_res", p.depth_res},
                      {"depth_encoding", to_string(p.depth_encoding)},
                      {"smallest_feature_m", p.smallest_feature_m},
                      {"feature_distance_m", p.feature_distance_m},
                      {"near_m", p.near_m},
                      {"far_m", p.far_m},
                      {"unique_coverage", p.unique_coverage}});
  for (const SuggestedProbe& s : a.suggested_probes)
    suggested.push_back({{"position", {s.position.x, s.position.y, s.position.z}}, {"coverage_gain", s.coverage_gain}});
  for (const Advice::FacesForError& f : a.faces_for_error)
    faces.push_back({{"max_error_deg", f.max_error_deg}, {"faces", f.faces}});
  nlohmann::json steps = nlohmann::json::array();
  for (const ImageAdvice::Step& s : a.image.steps)
    steps.push_back({{"width", s.width}, {"ws_psnr_db", json_number(s.ws_psnr_db)}});
  return {{"probes", probes},
          {"redundant_probes", a.redundant_probes},
          {"suggested_probes", suggested},
          {"uncovered", a.uncovered},
          {"faces_for_error", faces},
          {"image",
           {{"width", a.image.width},
            {"sufficient_width", a.image.sufficient_width},
            {"still_improving", a.image.still_improving},
            {"steps", steps}}},
          {"seconds", a.seconds}};
}

}  // namespace projector
