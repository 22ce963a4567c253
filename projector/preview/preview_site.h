// The browser preview (docs/preview.md): a static site that runs the
// multiprobe projection in WebGL2 (shaders in projector/preview/site/, built
// into the program), walkable, with a capture mode for tests.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>

#include "projector/render/blend_weights.h"
#include "projector/render/depth_map.h"
#include "projector/render/probe_score.h"

namespace projector {

struct PreviewOptions {
  std::string dense;  ///< a dense mesh to toggle to (empty: none)
  /// Depth maps a probe lacks are baked from the mesh as `panoprep render`
  /// bakes them (RendererOptions' defaults): lat-long f32 of this width.
  int depth_res = 2048;
  DepthBias bias;            ///< the depth test's tolerance, as the renderer's
  ScoreWeights score;        ///< the probe score's weights, as the renderer's
  BlendAgreement agreement;  ///< a blend's weights by agreement (blend=K), as the renderer's
};

/// What write_preview wrote.
struct PreviewSite {
  std::string index;  ///< DIR/index.html
  std::size_t probes = 0;
  int color_width = 0, color_height = 0;
  std::string depth_kind;  ///< latlong | cubemap
  int depth_width = 0, depth_height = 0;
  /// GPU texture memory: colour (RGBA8 sRGB with mipmaps) and depth (R32F),
  /// for all probes.
  std::size_t color_bytes = 0, depth_bytes = 0;
};

std::ostream& operator<<(std::ostream& os, const PreviewSite& s);

/// Writes the site into `dir` (created): index.html, preview.js, shaders/,
/// mesh.glb (and dense.glb), probes/<i>.png (8-bit sRGB), depth/<i>.f32
/// (float32 little-endian, the values the probe's encoding gives back, +inf
/// for no surface) and site.json. Throws meshprep::InputError for unreadable
/// inputs, a probe without a colour image, probes whose images or depth
/// maps differ in size, kind or encoding (the site holds them in texture
/// arrays), or a scene far beyond float range; then nothing is written
/// (the site is staged beside `dir` and moved in whole; other files in
/// `dir` stay).
PreviewSite write_preview(const std::string& mesh, const std::string& layout, const std::string& dir,
                          const PreviewOptions& opt = {});

/// Serves `dir` over HTTP on 127.0.0.1:`port` (GET and HEAD of files
/// inside it, nothing above it) until the process ends; `on_ready` gets the
/// URL once listening. Throws std::runtime_error when the port cannot be
/// bound.
void serve_directory(const std::string& dir, int port, void (*on_ready)(const std::string& url));

}  // namespace projector
