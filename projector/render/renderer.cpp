#include "projector/render/renderer.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ostream>

#include "meshprep/algo/constants.h"
#include "meshprep/error.h"
#include "meshprep/util/log.h"
#include "meshprep/util/timer.h"
#include "projector/image/resample.h"
#include "projector/render/fast_math.h"
#include "projector/render/reproject.h"

namespace projector {

namespace {

/// log2 of the side of a sample's footprint seen from a probe, in texels of
/// the probe's image: the pixel's angle x the viewer's distance t /
/// sqrt(cos view) on the surface, x sqrt(cos incidence) / the probe's
/// distance, over a texel's side (pi / H) sqrt(cos latitude); `horiz2` is
/// dx^2 + dz^2 of the probe's unit direction (cos^2 latitude). Inline: the
/// fast path's loop over rays vectorises with it.
inline float footprint_lod(float pixel_angle, float t, float cos_view, float dist, float cos_inc, float horiz2,
                           float probe_height) {
  const float cos2_lat = std::max(horiz2, 1.0f / (probe_height * probe_height));
  const float ratio = pixel_angle * t * std::sqrt(std::max(cos_inc, 0.05f) / cos_view) / dist * (probe_height / kPiF);
  return 1.44269504f * (fast_log(ratio) - 0.25f * fast_log(cos2_lat));
}

glm::vec3 ramp(float t) {
  // A perceptually ordered ramp (dark blue -> teal -> yellow), viridis-like.
  t = std::clamp(t, 0.0f, 1.0f);
  const glm::vec3 a(0.27f, 0.0f, 0.33f), b(0.13f, 0.57f, 0.55f), c(0.99f, 0.91f, 0.14f);
  return t < 0.5f ? glm::mix(a, b, t * 2) : glm::mix(b, c, t * 2 - 1);
}
}  // namespace

std::ostream& operator<<(std::ostream& os, const RendererOptions& o) {
  os << "RendererOptions[" << to_string(o.visibility) << " visibility, " << o.bias;
  if (!o.exclude.empty()) {
    os << ", without";
    for (const std::string& e : o.exclude) os << " " << e;
  }
  os << ", baked " << to_string(o.bake_kind) << " " << o.bake_res << " " << to_string(o.bake_encoding);
  if (o.color_width > 0) os << ", colour images at " << o.color_width << " px";
  return os << "]";
}

std::ostream& operator<<(std::ostream& os, const RenderOptions& o) {
  os << "RenderOptions[" << to_string(o.mode) << ", " << o.spp << " x " << o.spp << " spp, "
     << (o.nearest_probe ? "nearest visible probe"
         : o.blend_k > 1 ? "blend of the best "
                         : "the best probe");
  if (!o.nearest_probe && o.blend_k > 1) {
    os << o.blend_k;
    if (o.agreement.agree > 0)
      os << " (agreement " << o.agreement.agree << ", detail x " << o.agreement.detail << ")";
    else
      os << " (no agreement)";
  }
  os << ", " << to_string(o.filter) << " lookups, score weights (angle " << o.score.angle << ", resolution "
     << o.score.resolution << ", closer " << o.score.closer << ", incidence " << o.score.incidence
     << ", outside volume " << o.score.outside_volume << ", other surface " << o.score.other_surface << " beyond "
     << o.score.other_surface_tolerance << ")";
  if (o.reproject > 0) os << ", lookups reprojected within " << o.reproject << " of the hit";
  if (!o.leave_out.empty()) {
    os << ", leaving out";
    for (const std::string& e : o.leave_out) os << " " << e;
  }
  return os << "]";
}

std::ostream& operator<<(std::ostream& os, const RenderResult& r) {
  os << "RenderResult[" << r.image.width << " x " << r.image.height << ", " << r.hit_pixels << " of " << r.pixels
     << " pixels hit, fallback " << r.fallback_fraction << ", probes' pixels";
  for (const std::size_t n : r.probe_pixels) os << " " << n;
  return os << ", " << r.seconds_render << " s]";
}

glm::vec3 MultiProbeRenderer::probe_color(int i) {
  static const glm::vec3 palette[] = {{0.90f, 0.10f, 0.29f}, {0.24f, 0.71f, 0.29f}, {0.26f, 0.39f, 0.85f},
                                      {1.00f, 0.88f, 0.10f}, {0.96f, 0.51f, 0.19f}, {0.57f, 0.12f, 0.71f},
                                      {0.27f, 0.94f, 0.94f}, {0.94f, 0.20f, 0.90f}, {0.74f, 0.96f, 0.05f},
                                      {0.98f, 0.75f, 0.83f}, {0.00f, 0.50f, 0.50f}, {0.67f, 0.43f, 0.16f}};
  constexpr int n = sizeof palette / sizeof *palette;
  if (i < 0) return glm::vec3(0.2f);
  const glm::vec3 c = palette[i % n];
  return i < n ? c : c * (i / n % 2 ? 0.6f : 1.0f);
}

glm::vec3 MultiProbeRenderer::fallback_color(Fallback f) {
  switch (f) {
    case Fallback::None:
      return {0.55f, 0.55f, 0.55f};
    case Fallback::GlobalProbe:
      return {0.15f, 0.35f, 1.0f};
    case Fallback::VertexProbe:
      return {0.1f, 0.9f, 0.9f};
    case Fallback::VertexColor:
      return {0.15f, 0.85f, 0.2f};
    case Fallback::FlatColor:
      return {1.0f, 0.1f, 0.8f};
    case Fallback::Miss:
      return {0.0f, 0.0f, 0.0f};
  }
  return {0, 0, 0};
}

namespace {
/// `im` resampled down to `width` (height half) when that is set and below its own.
Image color_at_width(Image im, int width, const std::string& path) {
  if (width <= 0 || width >= im.width) return im;
  if (im.width != 2 * im.height) throw meshprep::InputError(path, "a probe image must be twice as wide as high");
  return downsample(im, width, std::max(1, width / 2));
}
}  // namespace

MultiProbeRenderer::MultiProbeRenderer(const meshprep::Mesh& mesh, const Layout& layout, const RendererOptions& opt)
    : mesh_(mesh), layout_(layout), setup_(opt) {
  const meshprep::Timer t0;
  scene_ = std::make_unique<RayScene>(mesh_);
  colors_.resize(layout_.probes.size());
  depths_.resize(layout_.probes.size());
  scene_depths_.resize(layout_.probes.size());
  for (std::size_t i = 0; i < layout_.probes.size(); ++i) {
    const Probe& p = layout_.probes[i];
    if (std::find(opt.exclude.begin(), opt.exclude.end(), p.name) != opt.exclude.end()) continue;
    if (!p.color.empty())
      colors_[i] = ProbeImage(color_at_width(read_image(p.color), opt.color_width, p.color));
    else
      meshprep::log::warn("probe " + p.name + " has no colour image: it cannot colour anything");
    if (!p.scene_depth.empty()) scene_depths_[i] = read_depth_map(p.scene_depth);
    if (opt.visibility == Visibility::Depth) {
      if (!p.depth.empty()) {
        depths_[i] = read_depth_map(p.depth);
      } else {
        meshprep::log::debug("baking a depth map for probe " + p.name);
        const DepthMap baked = bake_depth(*scene_, p.position, opt.bake_kind, opt.bake_res);
        if (const std::string why = encoding_range_problem(baked, opt.bake_encoding); !why.empty())
          throw std::invalid_argument("probe " + p.name + ": " + why);
        depths_[i] = encode_decode(baked, opt.bake_encoding);
      }
    }
  }
  init();
  seconds_setup_ = t0.seconds();
}

MultiProbeRenderer::MultiProbeRenderer(const meshprep::Mesh& mesh, const Layout& layout, std::vector<ProbeImage> colors,
                                       std::vector<DepthMap> depths, const RendererOptions& opt,
                                       std::vector<DepthMap> scene_depths)
    : mesh_(mesh),
      layout_(layout),
      setup_(opt),
      colors_(std::move(colors)),
      depths_(std::move(depths)),
      scene_depths_(std::move(scene_depths)) {
  const meshprep::Timer t0;
  scene_ = std::make_unique<RayScene>(mesh_);
  colors_.resize(layout_.probes.size());
  depths_.resize(layout_.probes.size());
  scene_depths_.resize(layout_.probes.size());
  if (opt.visibility == Visibility::Depth)
    for (std::size_t i = 0; i < layout_.probes.size(); ++i)
      if (depths_[i].distance.empty())
        depths_[i] = encode_decode(bake_depth(*scene_, layout_.probes[i].position, opt.bake_kind, opt.bake_res),
                                   opt.bake_encoding);
  init();
  seconds_setup_ = t0.seconds();
}

MultiProbeRenderer::~MultiProbeRenderer() = default;

void MultiProbeRenderer::init() {
  global_probe_ = layout_.global_probe.empty() ? -1 : layout_.find(layout_.global_probe);
  // Per-pixel work is in float, relative to the scene's origin (kept in
  // double), so far-from-origin scenes lose nothing.
  probes_ = ProbeSoA{};
  has_volumes_.clear();
  any_volumes_ = false;
  probe_height_.clear();
  for (std::size_t k = 0; k < layout_.probes.size(); ++k) {
    const glm::vec3 rel(layout_.probes[k].position - scene_->origin());
    probes_.x.push_back(rel.x), probes_.y.push_back(rel.y), probes_.z.push_back(rel.z);
    probes_.log_weight.push_back(static_cast<float>(std::log(std::max(layout_.probes[k].weight, 1e-6))));
    probes_.exact_angle.push_back(0.5f * kPiF / std::max(colors_[k].height(), 1));
    has_volumes_.push_back(!layout_.probes[k].volumes.empty());
    any_volumes_ = any_volumes_ || has_volumes_.back();
    probe_height_.push_back(float(std::max(colors_[k].height(), 1)));
  }
  any_scene_depth_ =
      std::any_of(scene_depths_.begin(), scene_depths_.end(), [](const DepthMap& d) { return !d.distance.empty(); });
}

std::vector<char> MultiProbeRenderer::active_probes(const RenderOptions& opt) const {
  auto named = [](const std::vector<std::string>& names, const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  for (const std::string& name : opt.leave_out)
    if (layout_.find(name) < 0) throw std::invalid_argument("render: no probe is named '" + name + "' to leave out");
  std::vector<char> active(layout_.probes.size(), 1);
  for (std::size_t k = 0; k < layout_.probes.size(); ++k)
    if (named(setup_.exclude, layout_.probes[k].name) || named(opt.leave_out, layout_.probes[k].name)) active[k] = 0;
  return active;
}

std::size_t MultiProbeRenderer::probe_memory_bytes() const {
  std::size_t b = 0;
  for (const auto& c : colors_) b += c.bytes();
  for (const auto& d : depths_) b += d.distance.size() * sizeof(float);
  for (const auto& d : scene_depths_) b += d.distance.size() * sizeof(float);
  return b;
}

struct MultiProbeRenderer::Sample {
  glm::vec3 color{0.0f};
  float alpha = 0.0f;
  int probe = -1;
  Fallback fallback = Fallback::Miss;
};

/// A probe that may colour a point: its cost and what it sees of the point.
struct MultiProbeRenderer::Cand {
  float cost;
  int k;
  glm::vec3 dir;
  float dist, cos_inc;
  glm::vec2 uv;  ///< lat-long coordinates of dir, once computed
  bool has_uv;
};

// Scratch for a batch of rays: hit points in a structure of arrays, scored
// against every probe in one vectorised pass (probe-major: k * kMax + i).
struct MultiProbeRenderer::Batch {
  static constexpr int kMax = 64;
  int n = 0;
  glm::dvec3 origin[kMax], dir[kMax];
  Hit hit[kMax];
  float qx[kMax], qy[kMax], qz[kMax], nx[kMax], ny[kMax], nz[kMax], vx[kMax], vy[kMax], vz[kMax];
  float log_fp[kMax], cos_view[kMax];
  float pixel_angle[kMax];          ///< side of the sample's footprint, radians
  std::unique_ptr<float[]> scores;  ///< 6 arrays of np x kMax: dist, cos, cost, dx, dy, dz (not zeroed)
  explicit Batch(int np) : scores(new float[6 * std::size_t(np) * kMax]) {}
  Sample out[kMax];
};

void MultiProbeRenderer::shade_batch(Batch& b, const RenderOptions& opt, const std::vector<char>& active,
                                     const std::vector<char>& usable) const {
  const int np = static_cast<int>(layout_.probes.size());
  const std::size_t plane = std::size_t(np) * Batch::kMax;
  scene_->intersect(b.origin, b.dir, std::size_t(b.n), b.hit);  // in packets
  for (int i = 0; i < b.n; ++i) {
    const Hit& h = b.hit[i];
    if (!h.hit()) {
      b.qx[i] = b.qy[i] = b.qz[i] = 0.0f, b.nx[i] = b.ny[i] = b.nz[i] = 0.0f;
      b.vx[i] = b.vy[i] = b.vz[i] = 0.0f, b.log_fp[i] = 0.0f, b.cos_view[i] = 1.0f;
      continue;
    }
    const glm::vec3 vdir(b.dir[i]);
    glm::vec3 n = h.normal;
    if (glm::dot(n, vdir) > 0) n = -n;  // the side the viewer sees
    const float cos_view = std::max(-glm::dot(n, vdir), 0.05f);
    // Relative to the scene's origin (kept in double), so far-from-origin
    // scenes lose nothing in float.
    const glm::vec3 q(b.origin[i] - scene_->origin() + b.dir[i] * double(h.t));
    b.qx[i] = q.x, b.qy[i] = q.y, b.qz[i] = q.z, b.nx[i] = n.x, b.ny[i] = n.y, b.nz[i] = n.z;
    b.vx[i] = vdir.x, b.vy[i] = vdir.y, b.vz[i] = vdir.z;
    b.cos_view[i] = cos_view;
    b.log_fp[i] = fast_log(h.t / cos_view);
  }
  float* sc = b.scores.get();
  score_probes(probes_, PointBatch{b.n, b.qx, b.qy, b.qz, b.nx, b.ny, b.nz, b.vx, b.vy, b.vz, b.log_fp}, opt.score,
               ProbeScores{sc, sc + plane, sc + 2 * plane, sc + 3 * plane, sc + 4 * plane, sc + 5 * plane},
               Batch::kMax);
  const bool fast = opt.mode == ViewMode::Shaded && opt.blend_k <= 1 && !opt.nearest_probe &&
                    setup_.visibility == Visibility::Depth && !any_volumes_ &&
                    !(any_scene_depth_ && (opt.score.other_surface != 0 || opt.reproject > 0));
  if (!fast) {
    for (int i = 0; i < b.n; ++i) b.out[i] = finish(b, i, opt, active, usable);
    return;
  }
  // The common case without the general machinery: each ray's lowest-cost
  // probe (probe-major, over the rays in vector lanes; ties keep the lower
  // index, as finish() does), one depth test and one lookup. Rays it does
  // not settle (a miss, no candidate, the best occluded, a cube map) go to
  // finish(), which gives the same answer for the others.
  float best_cost[Batch::kMax];
  int best_k[Batch::kMax];
  for (int i = 0; i < b.n; ++i) best_cost[i] = std::numeric_limits<float>::infinity(), best_k[i] = -1;
  for (int k = 0; k < np; ++k) {
    if (!usable[k]) continue;
    const float* dist = sc + std::size_t(k) * Batch::kMax;
    const float* cosi = dist + plane;
    const float* cost = dist + 2 * plane;
    for (int i = 0; i < b.n; ++i) {
      const bool better = cosi[i] > 0.0f && dist[i] > 1e-6f && cost[i] < best_cost[i];
      best_cost[i] = better ? cost[i] : best_cost[i];
      best_k[i] = better ? k : best_k[i];
    }
  }
  // The winners' directions, then their lat-long coordinates and footprints
  // in one loop that vectorises.
  float dx[Batch::kMax], dy[Batch::kMax], dz[Batch::kMax], dd[Batch::kMax], dc[Batch::kMax], ph[Batch::kMax];
  for (int i = 0; i < b.n; ++i) {
    const int k = best_k[i];
    const std::size_t o = std::size_t(std::max(k, 0)) * Batch::kMax + i;
    const bool ok = k >= 0 && b.hit[i].hit();
    dd[i] = ok ? sc[o] : 1.0f, dc[i] = ok ? sc[plane + o] : 1.0f;
    dx[i] = ok ? sc[3 * plane + o] : 0.0f, dy[i] = ok ? sc[4 * plane + o] : 1.0f, dz[i] = ok ? sc[5 * plane + o] : 0.0f;
    ph[i] = probe_height_[std::max(k, 0)];
  }
  float u[Batch::kMax], v[Batch::kMax], lod[Batch::kMax];
  for (int i = 0; i < b.n; ++i) {
    const float horiz2 = dx[i] * dx[i] + dz[i] * dz[i];
    const float lon = fast_atan2(dx[i], -dz[i]), lat = fast_atan2(dy[i], std::sqrt(horiz2));
    const float uu = (lon + kPiF) * (0.5f / kPiF);
    u[i] = uu >= 1.0f ? uu - 1.0f : uu;
    v[i] = (0.5f * kPiF - lat) * (1.0f / kPiF);
    lod[i] = footprint_lod(b.pixel_angle[i], b.hit[i].t, b.cos_view[i], dd[i], dc[i], horiz2, ph[i]);
  }
  for (int i = 0; i < b.n; ++i) {
    const int k = best_k[i];
    if (!b.hit[i].hit() || k < 0 || depths_[k].kind != DepthKind::LatLong) {
      b.out[i] = finish(b, i, opt, active, usable);
      continue;
    }
    const glm::vec2 uv(u[i], v[i]);
    if (!depth_visible_uv(depths_[k], uv, dd[i], dc[i], setup_.bias)) {
      b.out[i] = finish(b, i, opt, active, usable);
      continue;
    }
    Sample& s = b.out[i];
    s.alpha = 1.0f;
    s.probe = k;
    s.fallback = Fallback::None;
    if (opt.filter == LookupFilter::Footprint) {
      s.color = colors_[k].sample_footprint(uv, lod[i]);
    } else {
      Cand c;
      c.cost = best_cost[i], c.k = k, c.dir = glm::vec3(dx[i], dy[i], dz[i]), c.dist = dd[i], c.cos_inc = dc[i];
      c.uv = uv, c.has_uv = true;
      s.color = lookup_color(b, i, c, opt);
    }
  }
}

glm::vec3 MultiProbeRenderer::lookup_color(const Batch& b, int i, const Cand& c, const RenderOptions& opt) const {
  const ProbeImage& im = colors_[c.k];
  switch (opt.filter) {
    case LookupFilter::Nearest:
      return im.sample_nearest(c.dir);
    case LookupFilter::Bilinear:
      return c.has_uv ? im.sample_uv(c.uv) : im.sample(c.dir);
    case LookupFilter::Footprint:
      break;
  }
  const float lod = footprint_lod(b.pixel_angle[i], b.hit[i].t, b.cos_view[i], c.dist, c.cos_inc,
                                  c.dir.x * c.dir.x + c.dir.z * c.dir.z, float(im.height()));
  return im.sample_footprint(c.has_uv ? c.uv : fast_latlong_uv(c.dir), lod);
}

namespace {

/// Candidate keys order by (cost, probe index) as plain integers: the
/// cost's bits made monotonic, above the index; selections on them are
/// then branch-free.
using Key = std::uint64_t;
constexpr Key kOut = ~Key(0);  ///< a probe that cannot take part: after every candidate

Key make_key(float cost, int k) {
  std::uint32_t b;
  std::memcpy(&b, &cost, 4);
  b = (b & 0x80000000u) ? ~b : (b | 0x80000000u);
  return (std::uint64_t(b) << 32) | std::uint32_t(k);
}

float key_cost(Key key) {
  std::uint32_t b = std::uint32_t(key >> 32);
  b = (b & 0x80000000u) ? (b & 0x7FFFFFFFu) : ~b;
  float c;
  std::memcpy(&c, &b, 4);
  return c;
}

/// Per-probe keys of one ray; layouts beyond kStack probes spill to the heap.
class KeyScratch {
 public:
  explicit KeyScratch(int np) {
    if (np > kStack) {
      spill().resize(np);
      keys_ = spill().data();
    }
  }
  Key* data() { return keys_; }

 private:
  static constexpr int kStack = 64;
  static std::vector<Key>& spill() {
    thread_local std::vector<Key> v;
    return v;
  }
  Key stack_[kStack];
  Key* keys_ = stack_;
};

}  // namespace

/// The probes of one ray in order of cost, and which of them see the point.
struct MultiProbeRenderer::Choice {
  static constexpr int kMaxBest = 8;
  Cand best[kMaxBest];  ///< the visible probes of lowest cost (finite), best first
  int nbest = 0;
  int visible = 0;  ///< probes that see the point (all of them in visible-count mode)
};

void MultiProbeRenderer::probe_keys(const Batch& b, int i, const glm::dvec3& p, const RenderOptions& opt,
                                    const char* usable, Key* keys) const {
  const int np = static_cast<int>(layout_.probes.size());
  const std::size_t plane = std::size_t(np) * Batch::kMax;
  constexpr int S = Batch::kMax;
  const float* dist_a = b.scores.get() + i;  // probe k at [k * kMax]
  const float *cos_a = dist_a + plane, *cost_a = cos_a + plane;
  for (int k = 0; k < np; ++k) {
    // A probe takes part when usable, not at the point, and not seeing its back.
    const bool part = usable[k] && dist_a[k * S] > 1e-6f && cos_a[k * S] > 0.0f;
    float cost = opt.nearest_probe ? dist_a[k * S] : cost_a[k * S];
    if (has_volumes_[k] && part && !opt.nearest_probe && cost > -1e29f) {
      double influence = 0.0;
      for (const Volume& vol : layout_.probes[k].volumes)
        if (vol.contains(p)) influence = std::max(influence, vol.weight);
      if (influence <= 0.0) influence = opt.score.outside_volume;
      cost -= static_cast<float>(std::log(std::max(influence, 1e-6)));
    }
    if (colors_[k].empty()) cost = std::numeric_limits<float>::infinity();  // counted, never chosen
    keys[k] = part ? make_key(cost, k) : kOut;
  }
}

MultiProbeRenderer::Choice MultiProbeRenderer::choose_visible(const Batch& b, int i, const RenderOptions& opt,
                                                              Key* keys) const {
  const int np = static_cast<int>(layout_.probes.size());
  const std::size_t plane = std::size_t(np) * Batch::kMax;
  constexpr int S = Batch::kMax;
  const float* dist_a = b.scores.get() + i;
  const float *cos_a = dist_a + plane, *dx_a = cos_a + 2 * plane, *dy_a = dx_a + plane, *dz_a = dy_a + plane;
  // A probe's image that shows another surface costs more once it is found
  // visible, which may reorder the candidates: then the search goes on while
  // a candidate's own cost is below the worst one kept (costs only grow).
  const bool reorder = any_scene_depth_ && opt.score.other_surface != 0 && !opt.nearest_probe;
  const bool count_all = opt.mode == ViewMode::VisibleCount;
  const int want = opt.blend_k > 1 ? std::min(opt.blend_k + 1, Choice::kMaxBest) : 1;  // + 1: the ULR threshold
  Choice ch;
  // By selection (usually the first or second is visible, so a full sort
  // would be wasted); ties keep the lower index.
  for (int ci = 0; ci < np; ++ci) {
    if (ch.nbest >= want && !count_all && !reorder) break;
    int m = ci;
    for (int j = ci + 1; j < np; ++j) m = keys[j] < keys[m] ? j : m;
    if (keys[m] == kOut) break;  // no candidate left
    if (reorder && !count_all && ch.nbest >= want && key_cost(keys[m]) >= ch.best[want - 1].cost) break;
    std::swap(keys[ci], keys[m]);
    const int k = static_cast<int>(keys[ci] & 0xFFFFFFFFu);
    Cand c;
    c.cost = key_cost(keys[ci]);
    c.k = k;
    c.dir = glm::vec3(dx_a[k * S], dy_a[k * S], dz_a[k * S]);
    c.dist = dist_a[k * S];
    c.cos_inc = cos_a[k * S];
    c.has_uv = false;
    if (!sees(c)) continue;
    ++ch.visible;
    if (!reorder) {
      if (ch.nbest < want && std::isfinite(c.cost)) ch.best[ch.nbest++] = c;
      continue;
    }
    if (shows_other_surface(c, opt)) c.cost += static_cast<float>(opt.score.other_surface);
    if (!std::isfinite(c.cost)) continue;
    // Insertion in order of cost (ties: the earlier, i.e. the lower key), at most `want`.
    int at = ch.nbest;
    while (at > 0 && ch.best[at - 1].cost > c.cost) --at;
    if (at >= want) continue;
    for (int j = std::min(ch.nbest, want - 1); j > at; --j) ch.best[j] = ch.best[j - 1];
    ch.best[at] = c;
    ch.nbest = std::min(ch.nbest + 1, want);
  }
  return ch;
}

MultiProbeRenderer::Cand MultiProbeRenderer::reprojected(const Batch& b, int i, const Cand& c,
                                                         const RenderOptions& opt) const {
  if (opt.reproject <= 0 || scene_depths_[c.k].distance.empty()) return c;
  ReprojectOptions ro;
  ro.range = opt.reproject;
  const glm::dvec3 probe = layout_.probes[c.k].position;
  const std::optional<glm::dvec3> q =
      reproject_on_ray(scene_depths_[c.k], probe, b.origin[i], b.dir[i], double(b.hit[i].t), ro);
  if (!q) return c;
  Cand moved = c;
  const glm::dvec3 v = *q - probe;
  moved.dist = static_cast<float>(glm::length(v));
  moved.dir = glm::vec3(v / glm::length(v));
  moved.has_uv = false;
  return moved;
}

bool MultiProbeRenderer::shows_other_surface(const Cand& c, const RenderOptions& opt) const {
  const DepthMap& sd = scene_depths_[c.k];
  if (sd.distance.empty()) return false;
  const float ratio = sd.lookup(c.dir) / c.dist;  // +inf: the image shows no surface there
  const float tol = static_cast<float>(opt.score.other_surface_tolerance);
  return !(ratio >= 1.0f - tol && ratio <= 1.0f + tol);
}

bool MultiProbeRenderer::sees(Cand& c) const {
  if (setup_.visibility == Visibility::Depth) {
    const DepthMap& dm = depths_[c.k];
    if (dm.kind != DepthKind::LatLong) return depth_visible(dm, c.dir, c.dist, c.cos_inc, setup_.bias);
    c.uv = fast_latlong_uv(c.dir);
    c.has_uv = true;
    return depth_visible_uv(dm, c.uv, c.dist, c.cos_inc, setup_.bias);
  }
  const float eps = 1e-4f * c.dist + 1e-6f * static_cast<float>(scene_->extent());
  return !scene_->occluded(layout_.probes[c.k].position, glm::dvec3(c.dir), 0.0f, c.dist - eps);
}

float MultiProbeRenderer::local_detail(const Batch& b, int i, const Cand& c, const glm::vec3& color) const {
  const ProbeImage& im = colors_[c.k];
  const float lod = footprint_lod(b.pixel_angle[i], b.hit[i].t, b.cos_view[i], c.dist, c.cos_inc,
                                  c.dir.x * c.dir.x + c.dir.z * c.dir.z, float(im.height()));
  const glm::vec3 coarse = im.sample_uv_lod(c.has_uv ? c.uv : fast_latlong_uv(c.dir), std::max(lod, 0.0f) + 2.0f);
  const glm::vec3 d = glm::clamp(color, 0.0f, 1.0f) - glm::clamp(coarse, 0.0f, 1.0f);
  return glm::dot(d, d);
}

glm::vec3 MultiProbeRenderer::blend(const Batch& b, int i, const Choice& ch, const RenderOptions& opt) const {
  const int k = std::min(opt.blend_k, ch.nbest);
  if (k <= 1) return lookup_color(b, i, reprojected(b, i, ch.best[0], opt), opt);
  const bool agreement = opt.agreement.agree > 0;
  BlendCandidate cands[Choice::kMaxBest];
  for (int j = 0; j < k; ++j) {
    const Cand c = reprojected(b, i, ch.best[j], opt);
    cands[j].cost = c.cost;
    cands[j].color = lookup_color(b, i, c, opt);
    if (agreement && opt.agreement.detail > 0) cands[j].detail = local_detail(b, i, c, cands[j].color);
  }
  const float threshold = ch.nbest > k ? ch.best[k].cost : ch.best[k - 1].cost + 1.0f;
  return blend_colors(cands, k, threshold, opt.agreement);
}

void MultiProbeRenderer::fall_back(const Hit& h, const glm::dvec3& p, Sample& s) const {
  if (global_probe_ >= 0 && !colors_[global_probe_].empty()) {
    s.fallback = Fallback::GlobalProbe;
    s.probe = global_probe_;
    s.color = colors_[global_probe_].sample(glm::normalize(glm::vec3(p - layout_.probes[global_probe_].position)));
  } else if (mesh_.has_colors()) {
    // Vertex alpha = probe index + 1 over 255 names a probe; otherwise RGB is a flat colour.
    const glm::uvec3 f = mesh_.faces[h.face];
    const glm::vec4 vc = (1.0f - h.u - h.v) * mesh_.colors[f.x] + h.u * mesh_.colors[f.y] + h.v * mesh_.colors[f.z];
    const int idx = static_cast<int>(std::lround(vc.a * 255.0f)) - 1;
    if (idx >= 0 && idx < 254 && static_cast<std::size_t>(idx) < colors_.size() && !colors_[idx].empty()) {
      s.fallback = Fallback::VertexProbe;
      s.probe = idx;
      s.color = colors_[idx].sample(glm::normalize(glm::vec3(p - layout_.probes[idx].position)));
    } else {
      s.fallback = Fallback::VertexColor;
      s.color = glm::vec3(vc);
    }
  } else {
    s.fallback = Fallback::FlatColor;
    s.color = layout_.fallback_color ? glm::vec3(*layout_.fallback_color) : glm::vec3(0.0f);
  }
}

void MultiProbeRenderer::debug_view(ViewMode mode, float cos_view, const Choice& ch, Sample& s) const {
  // Shading by the view angle keeps shapes readable.
  const float shade = 0.45f + 0.55f * cos_view;
  switch (mode) {
    case ViewMode::Shaded:
      break;
    case ViewMode::ProbeIndex:
      s.color = (s.fallback == Fallback::None ? probe_color(s.probe) : glm::vec3(0.15f)) * shade;
      break;
    case ViewMode::VisibleCount:
      s.color =
          (ch.visible == 0 ? glm::vec3(0.9f, 0.1f, 0.1f)
                           : ramp(float(ch.visible - 1) / float(std::max<std::size_t>(layout_.probes.size() - 1, 1)))) *
          shade;
      break;
    case ViewMode::Incidence:
      s.color = ch.nbest ? ramp(std::acos(std::clamp(ch.best[0].cos_inc, 0.0f, 1.0f)) / (0.5f * kPiF)) * shade
                         : glm::vec3(0.15f) * shade;
      break;
    case ViewMode::Uv:
      if (ch.nbest) {
        const Cand& c = ch.best[0];
        const glm::vec2 uv = c.has_uv ? c.uv : colors_[c.k].uv(c.dir);
        s.color = glm::vec3(uv.x, uv.y, 0.0f);
      } else {
        s.color = glm::vec3(0.0f, 0.0f, 0.3f);
      }
      break;
    case ViewMode::Fallback:
      s.color = fallback_color(s.fallback) * shade;
      break;
  }
}

MultiProbeRenderer::Sample MultiProbeRenderer::finish(const Batch& b, int i, const RenderOptions& opt,
                                                      const std::vector<char>& active,
                                                      const std::vector<char>& usable) const {
  Sample s;
  const Hit& h = b.hit[i];
  if (!h.hit()) {
    // The environment (sky) along the ray, from the global probe, or black.
    if (opt.mode == ViewMode::Shaded && global_probe_ >= 0 && !colors_[global_probe_].empty())
      s.color = colors_[global_probe_].sample(glm::vec3(b.dir[i]));
    return s;
  }
  s.alpha = 1.0f;
  const glm::dvec3 p = b.origin[i] + b.dir[i] * double(h.t);
  // Every probe was scored (cheap, in shade_batch); visibility (the
  // expensive part) is tested in order of cost, stopping once enough are
  // found (all of them when counting).
  KeyScratch keys(static_cast<int>(layout_.probes.size()));
  probe_keys(b, i, p, opt, opt.mode == ViewMode::VisibleCount ? active.data() : usable.data(), keys.data());
  const Choice ch = choose_visible(b, i, opt, keys.data());
  if (ch.nbest > 0) {
    s.probe = ch.best[0].k;
    s.fallback = Fallback::None;
    s.color = blend(b, i, ch, opt);
  } else {
    fall_back(h, p, s);
  }
  debug_view(opt.mode, b.cos_view[i], ch, s);
  return s;
}

RenderResult MultiProbeRenderer::render(const Camera& cam, const RenderOptions& opt) const {
  const int W = cam.width, H = cam.image_height();
  RenderResult r;
  r.image = Image(W, H, 4);
  r.probe.assign(std::size_t(W) * H, -1);
  r.fallback.assign(std::size_t(W) * H, Fallback::Miss);
  r.pixels = std::size_t(W) * H;
  std::vector<char> active = active_probes(opt);
  // Probes that can colour a point: active, with an image.
  std::vector<char> usable(active);
  for (std::size_t k = 0; k < usable.size(); ++k) usable[k] = active[k] && !colors_[k].empty();
  if (setup_.visibility == Visibility::Depth)
    for (std::size_t k = 0; k < active.size(); ++k)
      if (active[k] && depths_[k].distance.empty())
        throw std::logic_error("probe " + layout_.probes[k].name + " has no depth map");
  const int spp = std::max(1, opt.spp);
  const meshprep::Timer t0;
  const int per_pixel = spp * spp;
  const bool footprint = opt.filter == LookupFilter::Footprint;  // the only user of the pixels' angles
  tbb::parallel_for(tbb::blocked_range<int>(0, H), [&](const tbb::blocked_range<int>& rows) {
    Batch batch(static_cast<int>(layout_.probes.size()));  // ~10 KB on the stack, scores on the heap
    for (int y = rows.begin(); y < rows.end(); ++y) {
      // The row's samples in batches; sample j is pixel j / per_pixel.
      const int total = W * per_pixel;
      glm::vec3 acc(0.0f), background(0.0f);
      float alpha = 0.0f;
      Sample first;
      // (x, sx, sy) of the next sample to trace and to gather, counted up
      // (no divisions in the loop).
      int tx = 0, tsx = 0, tsy = 0, gx = 0, gsx = 0, gsy = 0;
      // The pixel's angular size (equirect: the same along a row).
      const float row_angle =
          cam.type == Camera::Type::Equirect ? float(std::sqrt(cam.pixel_solid_angle(0, y)) / spp) : 0.0f;
      auto next = [spp](int& x, int& sx, int& sy) {
        if (++sx == spp) {
          sx = 0;
          if (++sy == spp) sy = 0, ++x;
        }
      };
      for (int j0 = 0; j0 < total; j0 += Batch::kMax) {
        batch.n = std::min(Batch::kMax, total - j0);
        for (int i = 0; i < batch.n; ++i, next(tx, tsx, tsy))
          cam.ray(tx + (tsx + 0.5) / spp, y + (tsy + 0.5) / spp, batch.origin[i], batch.dir[i]),
              batch.pixel_angle[i] =
                  row_angle > 0 || !footprint ? row_angle : float(std::sqrt(cam.pixel_solid_angle(tx, y)) / spp);
        shade_batch(batch, opt, active, usable);
        for (int i = 0; i < batch.n; ++i, next(gx, gsx, gsy)) {
          const int x = gx, sub = gsy * spp + gsx;
          const Sample& s = batch.out[i];
          // Categorical views keep the sample nearest the centre.
          if (gsx == spp / 2 && gsy == spp / 2) first = s;
          acc += s.color * s.alpha;
          background += s.color * (1.0f - s.alpha);
          alpha += s.alpha;
          if (sub + 1 < per_pixel) continue;
          float* px = r.image.at(x, y);
          // Covered samples give the colour; uncovered ones (sky) only where no
          // sample hit, so that the alpha channel alone carries coverage.
          const glm::vec3 c = alpha > 0 ? acc / alpha : background / float(per_pixel);
          px[0] = c.x;
          px[1] = c.y;
          px[2] = c.z;
          px[3] = alpha / float(per_pixel);
          r.probe[std::size_t(y) * W + x] = static_cast<std::int16_t>(first.probe);
          r.fallback[std::size_t(y) * W + x] = first.fallback;
          acc = background = glm::vec3(0.0f);
          alpha = 0.0f;
        }
      }
    }
  });
  r.seconds_render = t0.seconds();
  double hit_area = 0, fallback_area = 0;
  r.probe_pixels.assign(layout_.probes.size(), 0);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::size_t i = std::size_t(y) * W + x;
      if (r.fallback[i] == Fallback::Miss) continue;
      const double a = cam.pixel_solid_angle(x, y);
      ++r.hit_pixels;
      hit_area += a;
      if (r.fallback[i] != Fallback::None)
        fallback_area += a;
      else
        ++r.probe_pixels[r.probe[i]];
    }
  r.fallback_fraction = hit_area > 0 ? fallback_area / hit_area : 0.0;
  return r;
}

}  // namespace projector
