// The scene the projection benchmarks share: the sample plaza dense and at
// detail 0.02 (the low-poly stand-in), its layout with two more probes
// (nine), and reference renders of the dense mesh (supersampled 2 x 2, as
// bake-reference renders) at every probe and walk view.
// PANOPREP_BENCH_SCENE=MESH:LAYOUT[:FACES] puts a file scene in its place
// (bench/file_scene.h), its low-poly mesh the file decimated with its
// layout to FACES (default 0.5 %).
#pragma once

#include <vector>

#include "projector/image/image.h"
#include "projector/render/probe_image.h"
#include "projector/render/reference.h"
#include "samples/sample_scene.h"

struct BenchScene {
  samples::SampleScene dense, low;
  projector::Layout layout;                   ///< nine probes, the sample's walk views
  std::vector<projector::Image> probe_truth;  ///< the dense mesh at each probe
  std::vector<projector::ProbeImage> colors;  ///< the same, as probe images
  std::vector<projector::Image> view_refs;    ///< the dense mesh at each walk view
  projector::ShadeOptions shade;              ///< how the references are rendered
  double seconds = 0;                         ///< the setup's
};

/// Builds the scene with reference images `width` wide.
BenchScene build_bench_scene(int width);

/// WS-PSNR of a render against a reference over the pixels the render's mesh covers.
double hit_ws_psnr(const projector::Image& render, const projector::Image& reference);
