// The multiprobe projection renderer: per pixel, a primary ray on the mesh,
// the visibility of the hit point from each probe (depth map or exact ray),
// a score per visible probe, and the colour of the best probe's 360 image
// (or a soft blend of the best k). Where no probe sees the point, fallbacks
// fire in order: the global probe, the vertex colour (alpha = probe index + 1
// over 255 picks that probe; otherwise RGB is a flat colour), the layout's
// fallback colour.
//
// Score (probe_score.h): a log-cost per visible probe, lowest wins, minus
//   ln(influence): the largest weight of the probe's volumes that contain
//   the point (1 without volumes; `outside_volume` when it has some but none
//   contains it), plus `other_surface` where the probe's scene depth map
//   (Probe::scene_depth, the offline render's own depth) says its image
//   shows another surface than the mesh's point.
//   Blending weights fall linearly with the cost above the best, reaching
//   zero at the next-best candidate (the unstructured-lumigraph threshold),
//   and with a candidate's colour disagreeing with the best's where the
//   images are smooth (blend_weights.h).
//
// Build once, render many views: the Embree scene, probe images and depth
// maps are made in the constructor. render() is thread-safe and its output
// does not depend on the thread count.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "meshprep/mesh.h"
#include "meshprep/util/enum_names.h"
#include "projector/image/image.h"
#include "projector/raytrace/camera.h"
#include "projector/raytrace/ray_scene.h"
#include "projector/render/blend_weights.h"
#include "projector/render/depth_map.h"
#include "projector/render/probe_image.h"
#include "projector/render/probe_score.h"
#include "projector/scene/layout.h"

namespace projector {

enum class ViewMode { Shaded, ProbeIndex, VisibleCount, Incidence, Uv, Fallback };
enum class Visibility { Depth, Ray };

/// Which fallback gave a pixel its colour.
enum class Fallback : std::uint8_t { None = 0, GlobalProbe, VertexProbe, VertexColor, FlatColor, Miss };

inline constexpr meshprep::EnumTable<ViewMode, 6> kViewModeNames{{{ViewMode::Shaded, "shaded"},
                                                                  {ViewMode::ProbeIndex, "probe-index"},
                                                                  {ViewMode::VisibleCount, "visible-count"},
                                                                  {ViewMode::Incidence, "incidence"},
                                                                  {ViewMode::Uv, "uv"},
                                                                  {ViewMode::Fallback, "fallback"}}};
inline constexpr meshprep::EnumTable<Visibility, 2> kVisibilityNames{
    {{Visibility::Depth, "depth"}, {Visibility::Ray, "ray"}}};
inline constexpr meshprep::EnumTable<Fallback, 6> kFallbackNames{{{Fallback::None, "none"},
                                                                  {Fallback::GlobalProbe, "global-probe"},
                                                                  {Fallback::VertexProbe, "vertex-probe"},
                                                                  {Fallback::VertexColor, "vertex-color"},
                                                                  {Fallback::FlatColor, "flat-color"},
                                                                  {Fallback::Miss, "miss"}}};
inline const char* to_string(ViewMode m) { return meshprep::enum_name(kViewModeNames, m); }
inline const char* to_string(Visibility v) { return meshprep::enum_name(kVisibilityNames, v); }
inline const char* to_string(Fallback f) { return meshprep::enum_name(kFallbackNames, f); }
inline bool parse_view_mode(const std::string& s, ViewMode& out) {
  return meshprep::enum_parse(kViewModeNames, s, out);
}
inline bool parse_visibility(const std::string& s, Visibility& out) {
  return meshprep::enum_parse(kVisibilityNames, s, out);
}

/// What is fixed when a renderer is built: which probes it loads, how their
/// visibility is tested, and how the depth maps a probe lacks are baked.
struct RendererOptions {
  Visibility visibility = Visibility::Depth;
  DepthBias bias;                            ///< the depth test's tolerance (depth_map.h)
  std::vector<std::string> exclude;          ///< probes never loaded nor used
  DepthKind bake_kind = DepthKind::LatLong;  ///< for depth maps baked in memory
  int bake_res = 2048;                       ///< lat-long width or cube face size
  DepthEncoding bake_encoding = DepthEncoding::F32;
  /// 0: the probes' colour images as read; else each is area-resampled
  /// down to this width (height half), as if rendered at it (image
  /// resolution's share of the score: sweep image-width, advise).
  int color_width = 0;
};

/// What each render may change.
struct RenderOptions {
  ViewMode mode = ViewMode::Shaded;
  int spp = 1;               ///< samples per pixel along each axis (spp x spp, stratified)
  int blend_k = 1;           ///< 1: the best probe; k > 1: a soft blend of the best k (ULR weights)
  BlendAgreement agreement;  ///< a blend's weights by how its candidates agree (blend_weights.h)
  /// With scene depth maps: each chosen probe's lookup moves to where its
  /// scene depth meets the viewer's ray, within +- this fraction of the
  /// hit's distance (reproject.h); 0: off (the lookup at the mesh's point).
  double reproject = 0;
  LookupFilter filter = LookupFilter::Footprint;  ///< lookups in the chosen probes' images (probe_image.h)
  bool nearest_probe = false;  ///< the naive choice: the nearest visible probe, no score (for comparisons)
  ScoreWeights score;
  std::vector<std::string> leave_out;  ///< probes this render ignores (leave-one-out), by name
};

struct RenderResult {
  Image image;                      ///< RGBA linear; alpha = coverage of the mesh
  std::vector<std::int16_t> probe;  ///< per pixel: chosen probe (-1: none)
  std::vector<Fallback> fallback;   ///< per pixel
  std::size_t pixels = 0, hit_pixels = 0;
  double fallback_fraction = 0;           ///< solid-angle weighted, over hit pixels
  double seconds_render = 0;              ///< the pixel loop alone
  std::vector<std::size_t> probe_pixels;  ///< pixels won by each probe
};

/// Every option ("RendererOptions[depth visibility, DepthBias[...], baked latlong 2048 f32]").
std::ostream& operator<<(std::ostream& os, const RendererOptions& o);
/// Every option ("RenderOptions[shaded, 1 x 1 spp, the best probe, footprint lookups, ...]").
std::ostream& operator<<(std::ostream& os, const RenderOptions& o);
/// The counts and fractions, not the per-pixel arrays.
std::ostream& operator<<(std::ostream& os, const RenderResult& r);

class MultiProbeRenderer {
 public:
  /// Loads the probes' colour images and depth maps named in `layout` (and
  /// bakes, from `mesh`, depth maps a probe lacks when visibility is depth).
  /// Throws meshprep::InputError for unreadable images or maps, and
  /// std::invalid_argument (naming the probe) when the bake encoding cannot
  /// hold a map it bakes (encoding_range_problem()). `mesh` must
  /// outlive the renderer.
  MultiProbeRenderer(const meshprep::Mesh& mesh, const Layout& layout, const RendererOptions& opt = {});
  /// With probe images and depth maps given directly (for tests and the
  /// benchmark); maps may be empty when visibility is ray.
  /// `scene_depths` (per probe, may be empty or shorter) stand for the
  /// layout's scene depth maps.
  MultiProbeRenderer(const meshprep::Mesh& mesh, const Layout& layout, std::vector<ProbeImage> colors,
                     std::vector<DepthMap> depths, const RendererOptions& opt = {},
                     std::vector<DepthMap> scene_depths = {});
  ~MultiProbeRenderer();

  /// One image from `cam`, with the constructor's visibility and probes.
  /// Throws std::invalid_argument when `opt.leave_out` names no probe.
  RenderResult render(const Camera& cam, const RenderOptions& opt = {}) const;
  const RendererOptions& options() const { return setup_; }

  const Layout& layout() const { return layout_; }
  const RayScene& scene() const { return *scene_; }
  /// Seconds spent loading and baking in the constructor.
  double seconds_setup() const { return seconds_setup_; }
  /// A distinct, readable colour for probe `i` (probe-index mode, legends).
  static glm::vec3 probe_color(int i);
  static glm::vec3 fallback_color(Fallback f);
  std::size_t probe_memory_bytes() const;

 private:
  struct Sample;
  struct Cand;
  struct Batch;
  struct Choice;
  /// Colour of candidate c for ray i of the batch, with the options' filter.
  glm::vec3 lookup_color(const Batch& b, int i, const Cand& c, const RenderOptions& opt) const;
  /// Traces, scores and shades the batch's rays into its samples.
  void shade_batch(Batch& b, const RenderOptions& opt, const std::vector<char>& active,
                   const std::vector<char>& usable) const;
  /// Visibility, choice of probe, colour and fallbacks for ray i of a scored batch.
  Sample finish(const Batch& b, int i, const RenderOptions& opt, const std::vector<char>& active,
                const std::vector<char>& usable) const;
  /// Each probe's key (cost, then index) for ray i hitting `p`, with its
  /// influence volumes; probes that cannot take part sort last.
  void probe_keys(const Batch& b, int i, const glm::dvec3& p, const RenderOptions& opt, const char* usable,
                  std::uint64_t* keys) const;
  /// The visible probes of lowest cost, in order (as many as the blend needs).
  Choice choose_visible(const Batch& b, int i, const RenderOptions& opt, std::uint64_t* keys) const;
  /// Whether probe c.k sees its point (sets c.uv for lat-long maps).
  bool sees(Cand& c) const;
  /// Whether probe c.k's image shows another surface than its point (by its scene depth map).
  bool shows_other_surface(const Cand& c, const RenderOptions& opt) const;
  /// c with its direction and distance moved to where probe c.k's scene
  /// depth meets ray i (opt.reproject; c itself where it has none or no
  /// crossing is found).
  Cand reprojected(const Batch& b, int i, const Cand& c, const RenderOptions& opt) const;
  /// |color - the same lookup two mip levels coarser|^2, clamped colours
  /// (a candidate's local detail, blend_weights.h).
  float local_detail(const Batch& b, int i, const Cand& c, const glm::vec3& color) const;
  /// The best probe's colour, or the soft blend of the best k.
  glm::vec3 blend(const Batch& b, int i, const Choice& ch, const RenderOptions& opt) const;
  /// No probe sees the point: the global probe, the vertex-alpha probe, the
  /// vertex colour, then the layout's flat colour.
  void fall_back(const Hit& h, const glm::dvec3& p, Sample& s) const;
  /// The debug views' colour in place of the shaded one.
  void debug_view(ViewMode mode, float cos_view, const Choice& ch, Sample& s) const;
  void init();
  /// Per probe: 1 when it takes part in a render with `opt`.
  std::vector<char> active_probes(const RenderOptions& opt) const;

  const meshprep::Mesh& mesh_;
  Layout layout_;
  RendererOptions setup_;
  std::unique_ptr<RayScene> scene_;
  std::vector<ProbeImage> colors_;
  std::vector<DepthMap> depths_;
  std::vector<DepthMap> scene_depths_;  ///< per probe (empty: none)
  bool any_scene_depth_ = false;
  int global_probe_ = -1;
  ProbeSoA probes_;                ///< positions relative to the scene origin
  std::vector<char> has_volumes_;  ///< per probe
  bool any_volumes_ = false;
  std::vector<float> probe_height_;  ///< per probe, its colour image's height in texels (>= 1)
  double seconds_setup_ = 0;
};

}  // namespace projector
