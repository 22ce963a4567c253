// Batch bakes over a layout: what `bake-depth` and `bake-reference` do.
// Each writes its files (atomically) and a copy of the layout pointing at
// them, and returns that layout.
#pragma once

#include <string>

#include "meshprep/mesh.h"
#include "projector/render/depth_map.h"
#include "projector/render/reference.h"
#include "projector/scene/layout.h"

namespace projector {

struct BakeDepthOptions {
  DepthKind kind = DepthKind::LatLong;
  int res = 2048;  ///< lat-long width (height res/2), or cube face size
  DepthEncoding encoding = DepthEncoding::F32;
  /// The maps are of the scene the colour images show (e.g. the dense
  /// mesh): the layout's "scene_depth" points at them, "depth" is kept.
  bool scene_depth = false;
};

/// `out_dir`/<probe>.exr (or .png for u16/rgba8) for every probe, and
/// `out_dir`/layout.json with each probe's "depth" (or "scene_depth")
/// pointing at its map.
/// Throws std::invalid_argument naming the probe and the distance when the
/// encoding cannot hold a map (encoding_range_problem()); then nothing is
/// written.
Layout bake_depth_maps(const meshprep::Mesh& mesh, const Layout& layout, const std::string& out_dir,
                       const BakeDepthOptions& opt);

struct BakeReferenceOptions {
  int width = 2048;  ///< 360 image width (height width/2)
  ShadeOptions shade;
  bool views = true;  ///< also `out_dir`/views/view_<i>.exr for each layout view
};

/// `out_dir`/<probe>.exr (linear colour) for every probe (and each view),
/// and `out_dir`/layout.json with each probe's "color" pointing at its image.
Layout bake_references(const meshprep::Mesh& mesh, const Layout& layout, const std::string& out_dir,
                       const BakeReferenceOptions& opt);

/// Where bake_references puts the image of view `i`.
std::string view_image_path(const std::string& out_dir, std::size_t i);

}  // namespace projector
