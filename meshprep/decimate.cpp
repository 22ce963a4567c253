#include "meshprep/decimate.h"

#include <chrono>
#include <cstdio>

#include "meshprep/decimate/decimator.h"
#include "meshprep/manifold.h"

namespace meshprep {

DecimateResult decimate(Mesh& mesh, const DecimateOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  // Pieces welded where they only touch would hold the link condition
  // against every collapse at the shared vertices.
  const ManifoldSplit split = split_non_manifold_vertices(mesh);
  decimation::Decimator d(mesh, opt);
  if (d.tracing())
    std::fprintf(stderr, "setup %.1f ms\n",
                 std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  DecimateResult r = d.run();
  r.vertices_split = split.vertices_split;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace meshprep
