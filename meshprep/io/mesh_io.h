// Reading and writing meshes by file extension: .glb .gltf .obj .ply .off .stl.
//
// Contract: a reader either returns the whole mesh or throws InputError naming
// the file and what is wrong; it never drops a face silently (polygons are
// fan-triangulated and keep their input index in Mesh::face_source; faces that
// are skipped, like glTF points and lines, are reported as warnings). glTF
// scenes come with every node transform applied, instances counted each time.
// Writers write to a temporary name and rename on success.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "meshprep/mesh.h"
#include "meshprep/util/enum_names.h"

namespace meshprep {

/// Non-fatal findings of a reader or writer, for the user to see.
struct Diagnostics {
  std::vector<std::string> warnings;
  void warn(std::string message) { warnings.push_back(std::move(message)); }
};

enum class MeshFormat { Glb, Gltf, Obj, Ply, Off, Stl };
inline constexpr EnumTable<MeshFormat, 6> kMeshFormatNames{{{MeshFormat::Glb, "glb"},
                                                            {MeshFormat::Gltf, "gltf"},
                                                            {MeshFormat::Obj, "obj"},
                                                            {MeshFormat::Ply, "ply"},
                                                            {MeshFormat::Off, "off"},
                                                            {MeshFormat::Stl, "stl"}}};

/// The format chosen by a path's extension (case-insensitive), if known.
std::optional<MeshFormat> mesh_format_from_path(const std::string& path);
const char* to_string(MeshFormat f);

/// The positions panoprep holds: finite, within kMaxCoordinate metres of
/// the origin on every axis (double positions keep 0.1 mm there, and the
/// ray tracer's float offsets about the scene's centre square without
/// overflow), and a scene at least kMinExtent across (its largest
/// side) when it spans anything (its float distances square without underflow).
constexpr double kMaxCoordinate = 1e15;
constexpr double kMinExtent = 1e-6;
/// What is wrong with `mesh`'s positions by the rule above (the first
/// vertex that breaks it), or empty.
std::string position_range_problem(const Mesh& mesh);

/// Reads the mesh at `path`. Throws InputError (missing, unreadable,
/// malformed, unknown extension, empty, positions outside the range above). Warnings go to `diag`, or to the
/// log (stderr) without one.
Mesh read_mesh(const std::string& path, Diagnostics* diag = nullptr);

/// Parses `bytes` as `format`; `path` names the file in messages and anchors
/// relative references (glTF buffers, OBJ material libraries).
Mesh read_mesh_from_memory(std::string_view bytes, MeshFormat format, const std::string& path,
                           Diagnostics* diag = nullptr);

/// Writes `mesh` to `path` in the format of its extension (OBJ also writes a
/// sibling .mtl when the mesh has materials). Throws InputError when the
/// extension is unknown or the file cannot be written.
void write_mesh(const Mesh& mesh, const std::string& path, Diagnostics* diag = nullptr);

}  // namespace meshprep
