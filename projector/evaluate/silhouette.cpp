#include "projector/evaluate/silhouette.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "meshprep/algo/constants.h"
#include "meshprep/algo/random.h"
#include "meshprep/stats.h"
#include "meshprep/util/progress.h"
#include "meshprep/util/timer.h"
#include "projector/raytrace/latlong.h"
#include "projector/scene/viewing_region.h"

namespace projector {

DepthView render_depth_view(const RayScene& scene, const glm::dvec3& at, int width) {
  DepthView v;
  v.width = width;
  v.height = width / 2;
  v.dist.assign(std::size_t(v.width) * v.height, std::numeric_limits<float>::infinity());
  v.normal.assign(v.dist.size(), glm::vec3(0.0f));
  v.face.assign(v.dist.size(), 0xffffffffu);
  tbb::parallel_for(0, v.height, [&](int y) {
    scene.intersect_row(
        at, v.width, [&](int x) { return latlong_direction(x + 0.5, y + 0.5, v.width, v.height); },
        [&](int x, const Hit& h) {
          if (!h.hit()) return;
          const std::size_t i = std::size_t(y) * v.width + x;
          v.dist[i] = h.t, v.normal[i] = h.normal, v.face[i] = h.face;
        });
  });
  return v;
}

std::vector<char> contour_pixels(const DepthView& v, double threshold) {
  const int W = v.width, H = v.height;
  std::vector<char> c(v.dist.size(), 0);
  // Hit points relative to the viewpoint, for the tangent-plane test.
  auto point = [&](int x, int y) {
    return glm::vec3(latlong_direction(x + 0.5, y + 0.5, W, H)) * v.dist[std::size_t(y) * W + x];
  };
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      const std::size_t i = std::size_t(y) * W + x;
      if (!v.hit(i)) continue;
      const float d = v.dist[i];
      const glm::vec3 p = point(x, y);
      const int nx[4] = {(x + 1) % W, (x + W - 1) % W, x, x};
      const int ny[4] = {y, y, std::max(y - 1, 0), std::min(y + 1, H - 1)};
      for (int k = 0; k < 4 && !c[i]; ++k) {
        if (nx[k] == x && ny[k] == y) continue;
        const std::size_t j = std::size_t(ny[k]) * W + nx[k];
        if (!v.hit(j)) {
          c[i] = 1;
          continue;
        }
        const float dn = v.dist[j];
        if (dn - d <= threshold * d) continue;
        const float off_plane = std::abs(glm::dot(point(nx[k], ny[k]) - p, v.normal[i]));
        if (off_plane > threshold * d) c[i] = 1;
      }
    }
  });
  return c;
}

namespace {

/// Nearest-neighbour queries on unit vectors through a uniform 3D grid.
class SphereIndex {
 public:
  SphereIndex(std::vector<glm::vec3> pts, float cell) : pts_(std::move(pts)), cell_(cell) {
    for (std::size_t i = 0; i < pts_.size(); ++i) grid_[key(cell_of(pts_[i]))].push_back(static_cast<int>(i));
  }
  /// Chord distance to the nearest point (inf when empty). Exact: shells
  /// of cells around `q` while that is cheaper than looking at every
  /// point, then every point (shells alone cost the cube of the distance in
  /// cells, which far misses make large).
  float nearest(const glm::vec3& q) const {
    if (pts_.empty()) return std::numeric_limits<float>::infinity();
    const glm::ivec3 c = cell_of(q);
    float best = std::numeric_limits<float>::infinity();
    std::size_t looked = 0;
    for (int r = 0;; ++r) {
      // Shell r: the cells at Chebyshev distance r.
      for (int dx = -r; dx <= r; ++dx)
        for (int dy = -r; dy <= r; ++dy)
          for (int dz = -r; dz <= r; ++dz) {
            if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != r) continue;
            ++looked;
            auto it = grid_.find(key(c + glm::ivec3(dx, dy, dz)));
            if (it == grid_.end()) continue;
            for (int i : it->second) best = std::min(best, glm::length(pts_[i] - q));
          }
      // Anything unseen is at least r cells away.
      if (best <= r * cell_ || r * cell_ > 2.0f) return best;
      if (looked > pts_.size()) {
        for (const glm::vec3& p : pts_) best = std::min(best, glm::length(p - q));
        return best;
      }
    }
  }

 private:
  glm::ivec3 cell_of(const glm::vec3& p) const { return glm::ivec3(glm::floor((p + 1.0f) / cell_)); }
  static std::int64_t key(const glm::ivec3& c) {
    return (std::int64_t(c.x + 1024) << 40) | (std::int64_t(c.y + 1024) << 20) | std::int64_t(c.z + 1024);
  }
  std::vector<glm::vec3> pts_;
  float cell_;
  std::unordered_map<std::int64_t, std::vector<int>> grid_;
};

/// The set pixels of a mask: their indices and directions.
struct MaskPixels {
  std::vector<std::size_t> index;
  std::vector<glm::vec3> dir;
};

MaskPixels pixels_of(const std::vector<char>& m, int W, int H) {
  MaskPixels out;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (m[std::size_t(y) * W + x]) {
        out.index.push_back(std::size_t(y) * W + x);
        out.dir.emplace_back(latlong_direction(x + 0.5, y + 0.5, W, H));
      }
  return out;
}

/// Angle, degrees, from each of `from` to the nearest of `to`.
std::vector<double> nearest_deg(const std::vector<glm::vec3>& from, const SphereIndex& to) {
  std::vector<double> d(from.size());
  tbb::parallel_for(std::size_t(0), from.size(), [&](std::size_t i) {
    const float chord = std::min(to.nearest(from[i]), 2.0f);
    d[i] = 2.0 * std::asin(chord / 2.0) * 180.0 / meshprep::kPi;
  });
  return d;
}

double mean_of(const std::vector<double>& d) {
  double s = 0;
  for (double v : d) s += v;  // summed in order: deterministic
  return d.empty() ? 0.0 : s / d.size();
}

/// Each contour pixel's angle to the nearest pixel of the other set.
struct ContourDistances {
  MaskPixels dense, simple;
  std::vector<double> from_dense, from_simple;  ///< degrees; empty when either set is
};

ContourDistances contour_distances(const std::vector<char>& a, const std::vector<char>& b, int W, int H) {
  ContourDistances d{pixels_of(a, W, H), pixels_of(b, W, H), {}, {}};
  if (d.dense.dir.empty() || d.simple.dir.empty()) return d;
  const float cell = static_cast<float>(4.0 * meshprep::kPi / H);  // about four pixels
  const SphereIndex ia(d.dense.dir, cell), ib(d.simple.dir, cell);
  d.from_dense = nearest_deg(d.dense.dir, ib);
  d.from_simple = nearest_deg(d.simple.dir, ia);
  return d;
}

/// The chamfer, and with `shares` set each contour pixel's share of it
/// (added to its z).
double chamfer_of(const ContourDistances& d, PixelShares* shares) {
  const MaskPixels &pa = d.dense, &pb = d.simple;
  if (pa.dir.empty() && pb.dir.empty()) return 0.0;
  if (pa.dir.empty() || pb.dir.empty()) {
    const MaskPixels& p = pa.dir.empty() ? pb : pa;
    if (shares)
      for (const std::size_t i : p.index) (*shares)[i].z += 180.0 / p.index.size();
    return 180.0;
  }
  const std::vector<double>&da = d.from_dense, &db = d.from_simple;
  if (shares) {
    for (std::size_t k = 0; k < da.size(); ++k) (*shares)[pa.index[k]].z += 0.5 * da[k] / da.size();
    for (std::size_t k = 0; k < db.size(); ++k) (*shares)[pb.index[k]].z += 0.5 * db[k] / db.size();
  }
  return 0.5 * (mean_of(da) + mean_of(db));
}

ContourScores scores_of(const ContourDistances& d, double tau_deg, double cap_deg) {
  ContourScores s;
  const bool none_a = d.dense.dir.empty(), none_b = d.simple.dir.empty();
  if (none_a && none_b) return s;
  if (none_a || none_b) {
    s.recall = none_a ? 1.0 : 0.0;
    s.precision = none_b ? 1.0 : 0.0;
    s.f = 0.0;
    s.chamfer_trunc_deg = cap_deg;
    return s;
  }
  auto within = [tau_deg](const std::vector<double>& v) {
    std::size_t n = 0;
    for (const double x : v) n += x <= tau_deg;
    return double(n) / double(v.size());
  };
  auto capped_mean = [cap_deg](const std::vector<double>& v) {
    double sum = 0;
    for (const double x : v) sum += std::min(x, cap_deg);  // in order: deterministic
    return sum / double(v.size());
  };
  s.recall = within(d.from_dense);
  s.precision = within(d.from_simple);
  s.f = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0.0;
  s.chamfer_trunc_deg = 0.5 * (capped_mean(d.from_dense) + capped_mean(d.from_simple));
  return s;
}

}  // namespace

double contour_chamfer_deg(const std::vector<char>& a, const std::vector<char>& b, int W, int H) {
  return chamfer_of(contour_distances(a, b, W, H), nullptr);
}

ContourScores contour_scores(const std::vector<char>& dense, const std::vector<char>& simple, int W, int H,
                             double tau_deg, double cap_deg) {
  return scores_of(contour_distances(dense, simple, W, H), tau_deg, cap_deg);
}

ViewpointSilhouette compare_depth_views(const DepthView& dense, const DepthView& simple, const SilhouetteOptions& opt,
                                        Image* diff, Image* contours, PixelShares* shares) {
  const int W = dense.width, H = dense.height;
  if (shares) shares->assign(dense.dist.size(), glm::dvec3(0.0));
  double uni = 0, one = 0, wrong = 0;
  for (int y = 0; y < H; ++y) {
    const double w = latlong_pixel_solid_angle(y, W, H);
    for (int x = 0; x < W; ++x) {
      const std::size_t i = std::size_t(y) * W + x;
      const bool a = dense.hit(i), b = simple.hit(i);
      if (!a && !b) continue;
      uni += w;
      if (a != b) {
        one += w;
        if (shares) (*shares)[i].x = w;
      } else if (std::abs(simple.dist[i] - dense.dist[i]) > opt.depth_tolerance * dense.dist[i]) {
        wrong += w;
        if (shares) (*shares)[i].y = w;
      }
    }
  }
  ViewpointSilhouette r;
  r.coverage_error = uni > 0 ? one / uni : 0.0;
  r.wrong_surface = uni > 0 ? wrong / uni : 0.0;
  if (shares && uni > 0)  // each pixel's solid angle as a share of the union's
    for (glm::dvec3& v : *shares) v.x /= uni, v.y /= uni;
  const std::vector<char> ca = contour_pixels(dense, opt.contour_threshold),
                          cb = contour_pixels(simple, opt.contour_threshold);
  const ContourDistances cd = contour_distances(ca, cb, W, H);
  r.contour_chamfer_deg = chamfer_of(cd, shares);
  const ContourScores cs = scores_of(cd, opt.contour_tolerance_deg, opt.chamfer_cap_deg);
  r.contour_f = cs.f, r.contour_precision = cs.precision, r.contour_recall = cs.recall;
  r.contour_chamfer_trunc_deg = cs.chamfer_trunc_deg;
  if (diff) {
    *diff = Image(W, H, 3);
    for (std::size_t i = 0; i < dense.dist.size(); ++i) {
      const bool a = dense.hit(i), b = simple.hit(i);
      glm::vec3 c(0.0f);
      if (a && !b)
        c = {0.9f, 0.1f, 0.1f};
      else if (b && !a)
        c = {0.1f, 0.3f, 1.0f};
      else if (a && std::abs(simple.dist[i] - dense.dist[i]) > opt.depth_tolerance * dense.dist[i])
        c = {1.0f, 0.85f, 0.0f};
      else if (a)
        c = glm::vec3(0.25f + 0.3f * std::abs(dense.normal[i].y));
      diff->pixels[3 * i] = c.x, diff->pixels[3 * i + 1] = c.y, diff->pixels[3 * i + 2] = c.z;
    }
  }
  if (contours) {
    *contours = Image(W, H, 3, 0.08f);
    for (std::size_t i = 0; i < ca.size(); ++i) {
      glm::vec3 c = dense.hit(i) ? glm::vec3(0.2f) : glm::vec3(0.08f);
      if (ca[i] && cb[i])
        c = glm::vec3(1.0f);
      else if (ca[i])
        c = {0.1f, 0.9f, 0.2f};
      else if (cb[i])
        c = {1.0f, 0.1f, 0.9f};
      contours->pixels[3 * i] = c.x, contours->pixels[3 * i + 1] = c.y, contours->pixels[3 * i + 2] = c.z;
    }
  }
  return r;
}

namespace {

/// The dense face that erring pixel i is charged to. Where the simplified
/// mesh stands nearer than the dense one (grown, or moved in front), the
/// object that moved is the dense face nearby at the simplified mesh's
/// depth (within `kNear` pixels and 5 % of that depth), not what the dense
/// render shows behind it; elsewhere it is the dense face at the pixel, or
/// at the first of its 8 neighbours that shows one. kNoFace: none.
constexpr std::uint32_t kNoFace = 0xffffffffu;
constexpr int kNear = 4;

std::uint32_t charged_face(const DepthView& dense, const DepthView& simple, int x, int y) {
  const int W = dense.width, H = dense.height;
  const std::size_t i = std::size_t(y) * W + x;
  auto at = [&](int dx, int dy) -> std::size_t {
    const int ny = y + dy;
    return ny < 0 || ny >= H ? ~std::size_t(0) : std::size_t(ny) * W + (x + dx + W) % W;
  };
  if (simple.hit(i) && !(dense.hit(i) && dense.dist[i] <= simple.dist[i] * 1.05f)) {
    std::uint32_t best = kNoFace;
    float best_d = 0.05f * simple.dist[i];
    for (int dy = -kNear; dy <= kNear; ++dy)
      for (int dx = -kNear; dx <= kNear; ++dx) {
        const std::size_t j = at(dx, dy);
        if (j == ~std::size_t(0) || !dense.hit(j)) continue;
        const float d = std::abs(dense.dist[j] - simple.dist[i]);
        if (d < best_d) best_d = d, best = dense.face[j];
      }
    if (best != kNoFace) return best;
  }
  for (int k = 4; k < 13; ++k) {  // the pixel first, then its 8 neighbours
    const std::size_t j = at(k % 9 % 3 - 1, k % 9 / 3 - 1);
    if (j != ~std::size_t(0) && dense.face[j] != kNoFace) return dense.face[j];
  }
  return kNoFace;
}

/// Adds `scale` x each pixel's shares to the piece of its charged_face(),
/// or to `unattributed`.
void charge_to_pieces(const DepthView& dense, const DepthView& simple, const PixelShares& shares,
                      const std::vector<std::uint32_t>& piece_of, double scale, std::vector<glm::dvec3>& piece_share,
                      glm::dvec3& unattributed) {
  const int W = dense.width, H = dense.height;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::size_t i = std::size_t(y) * W + x;
      if (shares[i] == glm::dvec3(0.0)) continue;
      const std::uint32_t face = charged_face(dense, simple, x, y);
      (face == kNoFace ? unattributed : piece_share[piece_of[face]]) += scale * shares[i];
    }
}

/// The pieces whose share is not zero, with their faces and bounds, largest
/// chamfer share first.
std::vector<PieceSilhouette> pieces_with_a_share(const meshprep::Mesh& dense,
                                                 const std::vector<std::uint32_t>& piece_of,
                                                 const std::vector<glm::dvec3>& share) {
  std::vector<PieceSilhouette> all(share.size()), out;
  for (std::uint32_t p = 0; p < all.size(); ++p) all[p].piece = p;
  for (std::size_t f = 0; f < dense.face_count(); ++f) {
    PieceSilhouette& p = all[piece_of[f]];
    ++p.faces;
    for (int k = 0; k < 3; ++k) p.bounds.extend(dense.positions[dense.faces[f][k]]);
  }
  for (std::uint32_t p = 0; p < all.size(); ++p) {
    if (share[p] == glm::dvec3(0.0)) continue;
    all[p].coverage_error = share[p].x, all[p].wrong_surface = share[p].y, all[p].contour_chamfer_deg = share[p].z;
    out.push_back(all[p]);
  }
  std::sort(out.begin(), out.end(), [](const PieceSilhouette& a, const PieceSilhouette& b) {
    return std::tie(b.contour_chamfer_deg, b.coverage_error, b.wrong_surface, a.piece) <
           std::tie(a.contour_chamfer_deg, a.coverage_error, a.wrong_surface, b.piece);
  });
  return out;
}

}  // namespace

std::ostream& operator<<(std::ostream& os, const ViewpointSilhouette& v) {
  return os << v.name << " " << meshprep::Xyz{v.position} << ": coverage " << v.coverage_error << ", wrong surface "
            << v.wrong_surface << ", chamfer " << v.contour_chamfer_deg << " deg, contour F " << v.contour_f << " (P "
            << v.contour_precision << ", R " << v.contour_recall << "), truncated chamfer "
            << v.contour_chamfer_trunc_deg << " deg";
}

std::ostream& operator<<(std::ostream& os, const SilhouetteOptions& o) {
  os << "SilhouetteOptions[" << o.width << " wide, depth tolerance " << o.depth_tolerance << ", contour threshold "
     << o.contour_threshold << ", contour F within " << o.contour_tolerance_deg << " deg, chamfer capped at "
     << o.chamfer_cap_deg << " deg, " << o.walk_samples << " walk samples, seed " << o.seed;
  if (!o.images_dir.empty()) os << ", images in " << o.images_dir;
  return os << (o.by_piece ? ", by piece" : "") << "]";
}

std::ostream& operator<<(std::ostream& os, const PieceSilhouette& p) {
  return os << "piece " << p.piece << " (" << p.faces << " faces, " << p.bounds << "): coverage " << p.coverage_error
            << ", wrong surface " << p.wrong_surface << ", chamfer " << p.contour_chamfer_deg << " deg";
}

std::ostream& operator<<(std::ostream& os, const SilhouetteReport& r) {
  return os << "SilhouetteReport[" << r.viewpoints.size() << " viewpoints, mean coverage " << r.mean.coverage_error
            << ", wrong surface " << r.mean.wrong_surface << ", chamfer " << r.mean.contour_chamfer_deg << " deg, "
            << r.pieces.size() << " pieces with a share, " << r.seconds << " s]";
}

std::vector<SilhouetteReport> silhouettes(const meshprep::Mesh& dense, const std::vector<const meshprep::Mesh*>& simple,
                                          const Layout& layout, const SilhouetteOptions& opt) {
  const meshprep::Timer t0;
  const RayScene sd(dense);
  std::vector<ViewpointSilhouette> vps;
  for (const Probe& p : layout.probes) vps.push_back({p.name, p.position});
  for (std::size_t i = 0; i < layout.views.size(); ++i) vps.push_back({"view" + std::to_string(i), layout.views[i]});
  const std::vector<glm::dvec3> walk =
      sample_viewing_region(layout, opt.walk_samples, meshprep::seed_state(opt.seed, 7));
  for (std::size_t i = 0; i < walk.size(); ++i) vps.push_back({"walk" + std::to_string(i), walk[i]});
  const bool images = !opt.images_dir.empty();
  if (images && simple.size() != 1)
    throw std::invalid_argument("silhouettes: images are written for one simplified mesh only");
  if (images) std::filesystem::create_directories(opt.images_dir);
  // Pieces of the dense mesh as `info` counts them (exactly coincident
  // positions welded), and each one's share of the means.
  std::size_t n_pieces = 0;
  const std::vector<std::uint32_t> piece_of =
      opt.by_piece ? meshprep::face_pieces(dense.faces, dense.vertex_count(),
                                           meshprep::exact_position_weld(dense.positions), &n_pieces)
                   : std::vector<std::uint32_t>{};
  struct Simple {
    std::unique_ptr<RayScene> scene;
    SilhouetteReport rep;
    std::vector<glm::dvec3> piece_share;
    glm::dvec3 unattributed{0.0};
  };
  std::vector<Simple> out(simple.size());
  for (std::size_t k = 0; k < simple.size(); ++k) {
    out[k].scene = std::make_unique<RayScene>(*simple[k]);
    out[k].piece_share.assign(n_pieces, glm::dvec3(0.0));
  }
  PixelShares shares;
  meshprep::Progress progress("silhouette", vps.size());
  for (auto& vp : vps) {
    const DepthView a = render_depth_view(sd, vp.position, opt.width);
    for (Simple& s : out) {
      const DepthView b = render_depth_view(*s.scene, vp.position, opt.width);
      Image diff, cont;
      ViewpointSilhouette r = compare_depth_views(a, b, opt, images ? &diff : nullptr, images ? &cont : nullptr,
                                                  opt.by_piece ? &shares : nullptr);
      if (opt.by_piece) charge_to_pieces(a, b, shares, piece_of, 1.0 / vps.size(), s.piece_share, s.unattributed);
      r.name = vp.name;
      r.position = vp.position;
      if (images) {
        write_image((std::filesystem::path(opt.images_dir) / (vp.name + "_diff.png")).string(), diff);
        write_image((std::filesystem::path(opt.images_dir) / (vp.name + "_contours.png")).string(), cont);
      }
      s.rep.viewpoints.push_back(r);
    }
    progress.advance();
  }
  progress.finish();
  std::vector<SilhouetteReport> reps;
  for (Simple& s : out) {
    SilhouetteReport& rep = s.rep;
    rep.mean.name = "mean";
    for (const auto& r : rep.viewpoints) {
      rep.mean.coverage_error += r.coverage_error / rep.viewpoints.size();
      rep.mean.wrong_surface += r.wrong_surface / rep.viewpoints.size();
      rep.mean.contour_chamfer_deg += r.contour_chamfer_deg / rep.viewpoints.size();
      rep.mean.contour_f += r.contour_f / rep.viewpoints.size();
      rep.mean.contour_precision += r.contour_precision / rep.viewpoints.size();
      rep.mean.contour_recall += r.contour_recall / rep.viewpoints.size();
      rep.mean.contour_chamfer_trunc_deg += r.contour_chamfer_trunc_deg / rep.viewpoints.size();
    }
    if (opt.by_piece) {
      rep.pieces = pieces_with_a_share(dense, piece_of, s.piece_share);
      rep.unattributed.name = "unattributed";
      rep.unattributed.coverage_error = s.unattributed.x, rep.unattributed.wrong_surface = s.unattributed.y,
      rep.unattributed.contour_chamfer_deg = s.unattributed.z;
    }
    rep.seconds = t0.seconds();
    reps.push_back(std::move(rep));
  }
  return reps;
}

SilhouetteReport silhouette(const meshprep::Mesh& dense, const meshprep::Mesh& simple, const Layout& layout,
                            const SilhouetteOptions& opt) {
  return std::move(silhouettes(dense, {&simple}, layout, opt).front());
}

}  // namespace projector
