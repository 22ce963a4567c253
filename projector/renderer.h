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
//   contains it).
//   Blending weights fall linearly with the cost above the best, reaching
//   zero at the next-best candidate (the unstructured-lumigraph threshold).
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
#include "projector/camera.h"
#include "projector/depth_map.h"
#include "projector/image.h"
#include "projector/layout.h"
#include "projector/probe_image.h"
#include "projector/probe_score.h"
#include "projector/ray_scene.h"

namespace projector {

enum class ViewMode { Shaded, ProbeIndex, VisibleCount, Incidence, Uv, Fallback };
enum class Visibility { Depth, Ray };

/// Which fallback gave a pixel its colour.
enum class Fallback : std::uint8_t { None = 0, GlobalProbe, VertexProbe, VertexColor, FlatColor, Miss };

const char* to_string(ViewMode m);
const char* to_string(Fallback f);
bool parse_view_mode(const std::string& s, ViewMode& out);

struct RenderOptions {
  ViewMode mode = ViewMode::Shaded;
  Visibility visibility = Visibility::Depth;
  int spp = 1;      ///< samples per pixel along each axis (spp x spp, stratified)
  int blend_k = 1;  ///< 1: the best probe; k > 1: a soft blend of the best k (ULR weights)
  LookupFilter filter = LookupFilter::Footprint;  ///< lookups in the chosen probes' images (probe_image.h)
  bool nearest_probe = false;  ///< the naive choice: the nearest visible probe, no score (for comparisons)
  ScoreWeights score;
  DepthBias bias;
  std::vector<std::string> exclude;          ///< probes left out (leave-one-out)
  DepthKind bake_kind = DepthKind::LatLong;  ///< for depth maps baked in memory
  int bake_res = 2048;
  DepthEncoding bake_encoding = DepthEncoding::F32;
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

/// Every option ("RenderOptions[shaded, depth visibility, 1 x 1 spp, ...]").
std::ostream& operator<<(std::ostream& os, const RenderOptions& o);
/// The counts and fractions, not the per-pixel arrays.
std::ostream& operator<<(std::ostream& os, const RenderResult& r);

class MultiProbeRenderer {
 public:
  /// Loads the probes' colour images and depth maps named in `layout` (and
  /// bakes, from `mesh`, depth maps a probe lacks when visibility is depth).
  /// Throws meshprep::InputError for unreadable images or maps.
  MultiProbeRenderer(const meshprep::Mesh& mesh, const Layout& layout, const RenderOptions& opt);
  /// With probe images and depth maps given directly (for tests and the
  /// benchmark); maps may be empty when visibility is ray.
  MultiProbeRenderer(const meshprep::Mesh& mesh, const Layout& layout, std::vector<ProbeImage> colors,
                     std::vector<DepthMap> depths, const RenderOptions& opt);
  ~MultiProbeRenderer();

  RenderResult render(const Camera& cam) const;
  RenderResult render(const Camera& cam, const RenderOptions& opt) const;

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
  /// Colour of candidate c for ray i of the batch, with the options' filter.
  glm::vec3 lookup_color(const Batch& b, int i, const Cand& c, const RenderOptions& opt) const;
  /// Traces, scores and shades the batch's rays into its samples.
  void shade_batch(Batch& b, const RenderOptions& opt, const std::vector<char>& active,
                   const std::vector<char>& usable) const;
  /// Visibility, choice of probe, colour and fallbacks for ray i of a scored batch.
  Sample finish(const Batch& b, int i, const RenderOptions& opt, const std::vector<char>& active,
                const std::vector<char>& usable) const;
  void init(const RenderOptions& opt);

  const meshprep::Mesh& mesh_;
  Layout layout_;
  std::unique_ptr<RayScene> scene_;
  std::vector<ProbeImage> colors_;
  std::vector<DepthMap> depths_;
  int global_probe_ = -1;
  ProbeSoA probes_;                ///< positions relative to the scene origin
  std::vector<char> has_volumes_;  ///< per probe
  bool any_volumes_ = false;
  std::vector<float> probe_height_;  ///< per probe, its colour image's height in texels (>= 1)
  double seconds_setup_ = 0;
};

}  // namespace projector
