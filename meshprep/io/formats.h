// Internal: one reader and writer per format (each in its own file).
#pragma once

#include <string>
#include <string_view>

#include "meshprep/io/mesh_io.h"

namespace meshprep::io {

Mesh read_gltf(std::string_view bytes, bool binary, const std::string& path, Diagnostics& diag);
Mesh read_obj(std::string_view bytes, const std::string& path, Diagnostics& diag);
Mesh read_ply(std::string_view bytes, const std::string& path, Diagnostics& diag);
Mesh read_off(std::string_view bytes, const std::string& path, Diagnostics& diag);
Mesh read_stl(std::string_view bytes, const std::string& path, Diagnostics& diag);

/// Writers return the file's bytes; write_mesh puts them in place atomically.
std::string write_gltf(const Mesh& mesh, bool binary, const std::string& path, Diagnostics& diag);
/// OBJ: `mtl_name` is the material library file name referenced from the OBJ
/// (empty: none); `mtl_out` receives its contents.
std::string write_obj(const Mesh& mesh, const std::string& mtl_name, std::string* mtl_out);
std::string write_ply(const Mesh& mesh);
std::string write_off(const Mesh& mesh);
std::string write_stl(const Mesh& mesh);

/// Throws InputError when a glTF field panoprep reads has the wrong JSON
/// type (tinygltf skips those silently); a field it ignores with a type
/// other than the glTF 2.0 schema's is a warning in `diag` naming its JSON
/// path ("materials[0].normalTexture.scale must be a number").
void check_gltf_json(std::string_view json_text, const std::string& path, Diagnostics& diag);

/// Shortest text that reads back to exactly `v` (std::to_chars).
void append_number(std::string& out, double v);
void append_number(std::string& out, float v);

/// Throws InputError unless every position is finite.
void require_finite_positions(const Mesh& mesh, const std::string& path);

}  // namespace meshprep::io
