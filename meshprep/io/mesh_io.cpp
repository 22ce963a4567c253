#include "meshprep/io/mesh_io.h"

#include "meshprep/util/log.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "meshprep/error.h"
#include "meshprep/io/formats.h"
#include "meshprep/util/file.h"

namespace meshprep {

std::optional<MeshFormat> mesh_format_from_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".glb") return MeshFormat::Glb;
  if (ext == ".gltf") return MeshFormat::Gltf;
  if (ext == ".obj") return MeshFormat::Obj;
  if (ext == ".ply") return MeshFormat::Ply;
  if (ext == ".off") return MeshFormat::Off;
  if (ext == ".stl") return MeshFormat::Stl;
  return std::nullopt;
}

const char* to_string(MeshFormat f) { return enum_name(kMeshFormatNames, f); }

namespace {
MeshFormat require_format(const std::string& path) {
  auto f = mesh_format_from_path(path);
  if (!f) throw InputError(path, "unknown mesh extension (use .glb, .gltf, .obj, .ply, .off or .stl)");
  return *f;
}
}  // namespace

Mesh read_mesh_from_memory(std::string_view bytes, MeshFormat format, const std::string& path, Diagnostics* diag) {
  Diagnostics local;
  Diagnostics& d = diag ? *diag : local;
  Mesh mesh;
  switch (format) {
    case MeshFormat::Glb:
      mesh = io::read_gltf(bytes, true, path, d);
      break;
    case MeshFormat::Gltf:
      mesh = io::read_gltf(bytes, false, path, d);
      break;
    case MeshFormat::Obj:
      mesh = io::read_obj(bytes, path, d);
      break;
    case MeshFormat::Ply:
      mesh = io::read_ply(bytes, path, d);
      break;
    case MeshFormat::Off:
      mesh = io::read_off(bytes, path, d);
      break;
    case MeshFormat::Stl:
      mesh = io::read_stl(bytes, path, d);
      break;
  }
  if (mesh.face_count() == 0) {
    std::string why;
    for (const auto& w : d.warnings)
      if (w.find("skipped") != std::string::npos) why = " (" + w.substr(w.find("skipped")) + ")";
    throw InputError(path, "the mesh has no faces" + why);
  }
  io::require_finite_positions(mesh, path);
  mesh.validate();  // readers check everything; a failure here is a panoprep bug
  if (!diag)
    for (const std::string& w : local.warnings) log::warn(w);  // no caller to collect them: the user sees them
  return mesh;
}

std::string position_range_problem(const Mesh& mesh) {
  std::ostringstream s;
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    const glm::dvec3& p = mesh.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      s << "vertex " << i << " position is not finite";
      return s.str();
    }
    const double m = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    if (m > kMaxCoordinate) {
      s << "vertex " << i << " is at " << Xyz{p} << ", beyond " << kMaxCoordinate
        << " m from the origin (a scene in other units? panoprep convert --scale)";
      return s.str();
    }
  }
  const glm::dvec3 size = mesh.bounds().size();  // its largest side: a diagonal's squares underflow
  const double extent = std::max({size.x, size.y, size.z});
  if (extent > 0 && extent < kMinExtent) {
    s << "the mesh spans " << extent << " m, less than " << kMinExtent
      << " m: too small to ray-trace in float (a scene in other units? panoprep convert --scale)";
    return s.str();
  }
  return {};
}

Mesh read_mesh(const std::string& path, Diagnostics* diag) {
  const MeshFormat f = require_format(path);
  const std::string bytes = read_file(path);
  return read_mesh_from_memory(bytes, f, path, diag);
}

void write_mesh(const Mesh& mesh, const std::string& path, Diagnostics* diag) {
  Diagnostics local;
  Diagnostics& d = diag ? *diag : local;
  const MeshFormat f = require_format(path);
  mesh.validate();
  switch (f) {
    case MeshFormat::Glb:
      write_file_atomic(path, io::write_gltf(mesh, true, path, d));
      break;
    case MeshFormat::Gltf:
      write_file_atomic(path, io::write_gltf(mesh, false, path, d));
      break;
    case MeshFormat::Obj: {
      const std::filesystem::path p(path);
      const std::string mtl_name = mesh.materials.empty() ? "" : p.stem().string() + ".mtl";
      std::string mtl;
      std::string obj = io::write_obj(mesh, mtl_name, &mtl);
      if (mtl_name.empty())
        write_file_atomic(path, obj);
      else
        write_files_atomic({{(p.parent_path() / mtl_name).string(), mtl}, {path, obj}});
      break;
    }
    case MeshFormat::Ply:
      write_file_atomic(path, io::write_ply(mesh));
      break;
    case MeshFormat::Off:
      write_file_atomic(path, io::write_off(mesh));
      break;
    case MeshFormat::Stl:
      write_file_atomic(path, io::write_stl(mesh));
      break;
  }
}

namespace io {

void append_number(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}
void append_number(std::string& out, float v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void require_finite_positions(const Mesh& mesh, const std::string& path) {
  const std::string problem = position_range_problem(mesh);
  if (!problem.empty()) throw InputError(path, problem);
}

}  // namespace io
}  // namespace meshprep
