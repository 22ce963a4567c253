// The viewing region of a layout: where a viewer can be (CONTRACT.md, "Probe
// layout file"), as decimation takes it and as culling and the silhouette
// metrics sample it.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "meshprep/decimate/viewing_region.h"
#include "projector/scene/layout.h"

namespace projector {

/// Where a viewer can be, for decimation: the probes and views as points,
/// the viewing region (walk volumes, or the probes' grown box) as boxes.
meshprep::ViewingRegion to_viewing_region(const Layout& layout);

/// `n` points drawn uniformly in the viewing region (a volume at random,
/// then a point in it) from `state` (an xorshift64 state, not 0): the walk
/// samples of culling and of the silhouette metrics. Empty when the
/// layout has no viewing region.
std::vector<glm::dvec3> sample_viewing_region(const Layout& layout, int n, std::uint64_t state);

}  // namespace projector
