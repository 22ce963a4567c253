#include "meshprep/decimate.h"

#include <chrono>
#include <cstdio>

#include "meshprep/decimate/decimator.h"
#include "meshprep/spatial_order.h"

namespace meshprep {

DecimateResult decimate(Mesh& mesh, const DecimateOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const double spanning = spanning_faces(mesh, decimation::kOwnBlock);
  const bool sort = spanning > opt.sort_above_spanning;
  if (sort) sort_spatially(mesh);
  decimation::Decimator d(mesh, opt);
  if (d.tracing())
    std::fprintf(stderr, "setup %.1f ms\n",
                 std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  DecimateResult r = d.run();
  r.vertices_split = d.split().vertices_split;
  r.thin_pieces = d.thin_pieces();
  r.spanning_faces = spanning;
  r.sorted_spatially = sort;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace meshprep
