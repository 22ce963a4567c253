// The bundled sample environment: a plaza generated in code, deterministic,
// with what makes projection and decimation hard. At detail 1 it has about
// 1.3 million triangles: a ground and walls tessellated far beyond what their
// shape needs, an arcade of columns and arches, a balcony with thin railings,
// hanging wires, stairs, a fountain with a finely tessellated statue and a
// freestanding statue 1.4 m from a walk view; every part is its own piece
// (unwelded seams, as real exports are). Vertex colours and materials carry
// the colour. Lower detail gives the same scene as an artist's low-poly
// stand-in.
#pragma once

#include <cstdint>
#include <string>

#include "meshprep/mesh.h"
#include "projector/scene/layout.h"

namespace samples {

struct SampleOptions {
  double detail = 1.0;     ///< tessellation multiplier (1: ~1.3M triangles, 0.02: a hand-made low-poly)
  std::uint64_t seed = 7;  ///< noise and colour variation
  /// write_sample only: the width of the probes' reference 360 images it
  /// bakes from the dense mesh (what `score` and the manifest's score
  /// budgets compare against); 0: none, and the manifest then has only the
  /// face and silhouette budgets, so that it can pass.
  int reference_width = 1024;
};

struct SampleScene {
  meshprep::Mesh mesh;
  projector::Layout layout;  ///< 7 probes at eye height, 3 walk views, a walk volume
};

SampleScene build_sample_scene(const SampleOptions& opt = {});

struct SampleFiles {
  std::string dense, simple, layout, manifest;
  bool generated = false;  ///< false when an up-to-date cached copy was used
};

/// Writes `dir`/plaza_dense.glb, plaza_low.glb (detail 0.02), plaza.json
/// (layout), the art drop (drop.json and its scenes' files: sample_drop.h)
/// and, with a reference width, ref/<probe>.exr (the dense mesh's colour at
/// each probe, which plaza.json names). Reuses files written by the same generator version with the same
/// options unless `force`.
SampleFiles write_sample(const std::string& dir, const SampleOptions& opt = {}, bool force = false);

}  // namespace samples
