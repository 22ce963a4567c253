// The sample's art drop (drop.json): a passing scene and scenes that fail in
// instructive ways, each one way, for `panoprep check` and the demo.
//
//   plaza                the plaza's low-poly stand-in: passes
//   plaza_mobile         the same against a mobile budget of 1000 faces: faces
//   plaza_truncated      its glb cut short: input
//   plaza_probe_in_wall  an extra probe inside a building block: probe_placement
//   hall_corridor        a hall whose corridor, round a corner, no probe
//                        sees: coverage
#pragma once

#include <string>

#include "samples/sample_scene.h"

namespace samples {

/// A hall (12 x 12 m, 3.5 m high, closed) with an L-shaped corridor leaving
/// it through a door and turning a corner; two probes in the hall, walk
/// volumes in the hall and both legs of the corridor. Detail-free: 10 boxes
/// tessellated a metre a side (about 2,800 triangles).
SampleScene build_hall_scene();

/// Writes the drop's own files beside the plaza's in `dir` (plaza_low_truncated.glb,
/// plaza_probe_in_wall.json, hall.glb, hall.json and, with references,
/// ref_wall/ and hall_ref/) and the manifest `files.manifest`. `plaza` is
/// the plaza's layout as written (with its references when it has them).
void write_sample_drop(const std::string& dir, const SampleFiles& files, const SampleScene& dense,
                       const projector::Layout& plaza, const SampleOptions& opt);

}  // namespace samples
