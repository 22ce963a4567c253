// PANOPREP_BENCH_SCENE=MESH:LAYOUT[:FACES] puts a file scene in the sample's
// place in every benchmark that takes one (e.g. bench/real_art.py's garden):
// the decimation bench scores against it, the projection benches also
// decimate it with its layout to FACES for their low-poly mesh.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "samples/sample_scene.h"

struct FileSceneSpec {
  std::string mesh, layout;
  std::size_t faces = 0;  ///< 0: not given (each bench has its default)
};

/// The spec in PANOPREP_BENCH_SCENE, or nothing when it is unset. Throws
/// std::invalid_argument naming the variable when it has no layout or a
/// FACES that is not a positive whole number.
std::optional<FileSceneSpec> file_scene_spec();

/// The spec's mesh and layout. Throws as read_mesh and read_layout do.
samples::SampleScene read_file_scene(const FileSceneSpec& spec);
