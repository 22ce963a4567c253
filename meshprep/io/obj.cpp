// Wavefront OBJ (+ MTL): v (with optional "r g b" vertex colours), vt, vn,
// f with any of the v, v/vt, v//vn, v/vt/vn forms and negative indices,
// usemtl/mtllib. Polygons are fan-triangulated; lines and points are skipped
// with a warning.
#include <cmath>
#include <filesystem>
#include <unordered_map>

#include "meshprep/error.h"
#include "meshprep/io/formats.h"
#include "meshprep/io/text_scanner.h"
#include "meshprep/util/file.h"

namespace meshprep::io {

namespace {

struct Corner {
  std::int64_t v, t, n;  // resolved 0-based; -1 = absent
};

std::string at_line(const TextScanner& s) { return "line " + std::to_string(s.line_number()) + ": "; }

void read_mtl(const std::string& mtl_path, Mesh& mesh, std::unordered_map<std::string, std::uint32_t>& by_name,
              Diagnostics& diag) {
  std::string data;
  try {
    data = read_file(mtl_path);
  } catch (const InputError& e) {
    diag.warn(std::string(e.what()) + " (material library; materials keep default colours)");
    return;
  }
  const std::filesystem::path dir = std::filesystem::path(mtl_path).parent_path();
  TextScanner s(data);
  Material* cur = nullptr;
  while (s.next_line()) {
    std::string_view key = s.token();
    if (key.empty() || key[0] == '#') continue;
    if (key == "newmtl") {
      std::string name(s.rest());
      auto it = by_name.find(name);
      if (it == by_name.end()) {
        it = by_name.emplace(name, static_cast<std::uint32_t>(mesh.materials.size())).first;
        mesh.materials.push_back(Material{});
        mesh.materials.back().name = name;
      }
      cur = &mesh.materials[it->second];
    } else if (cur && key == "Kd") {
      double c[3] = {1, 1, 1};
      for (double& x : c)
        if (!parse_double(s.token(), x)) {
          diag.warn(mtl_path + ": " + at_line(s) + "bad Kd ignored");
          break;
        }
      cur->base_color = glm::vec4(float(c[0]), float(c[1]), float(c[2]), cur->base_color.a);
    } else if (cur && (key == "d" || key == "Tr")) {
      double d = 1;
      if (parse_double(s.token(), d) && std::isfinite(d)) cur->base_color.a = float(key == "d" ? d : 1.0 - d);
    } else if (cur && key == "map_Kd") {
      // Options may precede the file name; the name is the last token.
      std::string_view last, t;
      while (!(t = s.token()).empty()) last = t;
      if (!last.empty()) cur->texture_path = (dir / std::string(last)).string();
    }
  }
}

}  // namespace

Mesh read_obj(std::string_view bytes, const std::string& path, Diagnostics& diag) {
  std::vector<glm::dvec3> v;
  std::vector<glm::vec4> vcol;
  std::vector<glm::vec2> vt;
  std::vector<glm::vec3> vn;
  std::vector<Corner> corners;
  std::vector<std::uint32_t> poly_sizes;
  std::vector<std::uint32_t> poly_material;
  std::vector<std::uint32_t> poly_line;  // for messages about forward references
  bool any_color = false, any_tuple = false, any_material = false;
  std::size_t skipped_lines = 0, skipped_points = 0;

  Mesh mesh;
  std::unordered_map<std::string, std::uint32_t> mat_by_name;
  std::uint32_t cur_mat = kNoMaterial;
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();

  TextScanner s(bytes);
  auto bad = [&](const std::string& what) { throw InputError(path, at_line(s) + what); };
  auto resolve = [&](std::string_view t, std::size_t count, const char* what) -> std::int64_t {
    std::int64_t i;
    if (!parse_int64(t, i)) bad(std::string("bad ") + what + " index '" + std::string(t) + "'");
    if (i == 0) bad(std::string(what) + " index 0 (OBJ indices start at 1)");
    if (i < 0) {
      i += static_cast<std::int64_t>(count);
      if (i < 0) bad(std::string("relative ") + what + " index before the first one");
      return i;
    }
    return i - 1;  // forward references are checked once all are read
  };

  while (s.next_line()) {
    std::string_view key = s.token();
    if (key.empty() || key[0] == '#') continue;
    if (key == "v") {
      double c[7];
      int n = 0;
      std::string_view t;
      while (n < 7 && !(t = s.token()).empty()) {
        if (!parse_double(t, c[n])) bad("bad number '" + std::string(t) + "' in vertex");
        ++n;
      }
      if (n < 3) bad("vertex with fewer than 3 coordinates");
      if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2])) bad("vertex position is not finite");
      v.emplace_back(c[0], c[1], c[2]);
      if (n >= 6) {
        any_color = true;
        vcol.resize(v.size() - 1, glm::vec4(1.0f));
        vcol.emplace_back(float(c[3]), float(c[4]), float(c[5]), n == 7 ? float(c[6]) : 1.0f);
      }
    } else if (key == "vt") {
      double c[2] = {0, 0};
      std::string_view t = s.token();
      if (!parse_double(t, c[0])) bad("bad texture coordinate");
      t = s.token();
      if (!t.empty() && !parse_double(t, c[1])) bad("bad texture coordinate");
      vt.emplace_back(float(c[0]), float(c[1]));
    } else if (key == "vn") {
      double c[3];
      for (double& x : c)
        if (!parse_double(s.token(), x)) bad("bad normal");
      vn.emplace_back(float(c[0]), float(c[1]), float(c[2]));
    } else if (key == "f") {
      std::uint32_t n = 0;
      std::string_view t;
      while (!(t = s.token()).empty()) {
        Corner c{-1, -1, -1};
        std::size_t s1 = t.find('/');
        c.v = resolve(t.substr(0, s1), v.size(), "vertex");
        if (s1 != std::string_view::npos) {
          std::string_view r = t.substr(s1 + 1);
          std::size_t s2 = r.find('/');
          std::string_view ts = r.substr(0, s2);
          if (!ts.empty()) c.t = resolve(ts, vt.size(), "texture");
          if (s2 != std::string_view::npos) {
            std::string_view ns = r.substr(s2 + 1);
            if (!ns.empty()) c.n = resolve(ns, vn.size(), "normal");
          }
          any_tuple = any_tuple || c.t >= 0 || c.n >= 0;
        }
        corners.push_back(c);
        ++n;
      }
      if (n < 3) bad("face with " + std::to_string(n) + " vertices (at least 3 needed)");
      poly_sizes.push_back(n);
      poly_material.push_back(cur_mat);
      poly_line.push_back(static_cast<std::uint32_t>(s.line_number()));
    } else if (key == "usemtl") {
      std::string name(s.rest());
      auto it = mat_by_name.find(name);
      if (it == mat_by_name.end()) {
        it = mat_by_name.emplace(name, static_cast<std::uint32_t>(mesh.materials.size())).first;
        mesh.materials.push_back(Material{});
        mesh.materials.back().name = name;
      }
      cur_mat = it->second;
      any_material = true;
    } else if (key == "mtllib") {
      std::string_view t;
      while (!(t = s.token()).empty()) read_mtl((dir / std::string(t)).string(), mesh, mat_by_name, diag);
    } else if (key == "l") {
      ++skipped_lines;
    } else if (key == "p") {
      ++skipped_points;
    }
    // o, g, s and unknown statements carry nothing panoprep uses.
  }
  if (skipped_lines) diag.warn(path + ": skipped " + std::to_string(skipped_lines) + " line element(s)");
  if (skipped_points) diag.warn(path + ": skipped " + std::to_string(skipped_points) + " point element(s)");

  {
    std::size_t c0 = 0;
    for (std::size_t p = 0; p < poly_sizes.size(); ++p) {
      const std::string where = "line " + std::to_string(poly_line[p]) + ": face refers to ";
      for (std::size_t k = c0; k < c0 + poly_sizes[p]; ++k) {
        const Corner& c = corners[k];
        if (c.v >= static_cast<std::int64_t>(v.size()))
          throw InputError(path, where + "vertex " + std::to_string(c.v + 1) + " of " + std::to_string(v.size()));
        if (c.t >= static_cast<std::int64_t>(vt.size()))
          throw InputError(
              path, where + "texture coordinate " + std::to_string(c.t + 1) + " of " + std::to_string(vt.size()));
        if (c.n >= static_cast<std::int64_t>(vn.size()))
          throw InputError(path, where + "normal " + std::to_string(c.n + 1) + " of " + std::to_string(vn.size()));
      }
      c0 += poly_sizes[p];
    }
  }
  if (v.size() > 0xfffffff0u) throw InputError(path, "too many vertices");

  // Corner -> vertex. Without vt/vn the OBJ's vertex list is kept as it is
  // (unreferenced vertices included) so that counts survive a round trip.
  std::vector<std::uint32_t> corner_vertex(corners.size());
  const bool use_uv = any_tuple && !vt.empty();
  const bool use_n = any_tuple && !vn.empty();
  // Aligned files (every corner uses the same index for v, vt and vn, as
  // panoprep and many exporters write them) keep their vertex list as is.
  bool aligned = !any_tuple || ((vt.empty() || vt.size() == v.size()) && (vn.empty() || vn.size() == v.size()));
  for (std::size_t i = 0; i < corners.size() && aligned && any_tuple; ++i)
    aligned = (corners[i].t < 0 || corners[i].t == corners[i].v) && (corners[i].n < 0 || corners[i].n == corners[i].v);
  if (aligned) {
    if (use_uv) mesh.uv0 = std::move(vt);
    if (use_n) mesh.normals = std::move(vn);
    mesh.positions = std::move(v);
    if (any_color) {
      vcol.resize(mesh.positions.size(), glm::vec4(1.0f));
      mesh.colors = std::move(vcol);
    }
    for (std::size_t i = 0; i < corners.size(); ++i) corner_vertex[i] = static_cast<std::uint32_t>(corners[i].v);
  } else {
    if (any_color) vcol.resize(v.size(), glm::vec4(1.0f));
    struct Key {
      std::int64_t v, t, n;
      bool operator==(const Key& o) const { return v == o.v && t == o.t && n == o.n; }
    };
    struct KeyHash {
      std::size_t operator()(const Key& k) const {
        return std::hash<std::int64_t>()(k.v * 73856093 ^ k.t * 19349663 ^ k.n * 83492791);
      }
    };
    std::unordered_map<Key, std::uint32_t, KeyHash> index;
    index.reserve(corners.size());
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const Corner& c = corners[i];
      auto [it, added] = index.emplace(Key{c.v, c.t, c.n}, static_cast<std::uint32_t>(mesh.positions.size()));
      if (added) {
        mesh.positions.push_back(v[c.v]);
        if (use_uv) mesh.uv0.push_back(c.t >= 0 ? vt[c.t] : glm::vec2(0.0f));
        if (use_n) mesh.normals.push_back(c.n >= 0 ? vn[c.n] : glm::vec3(0.0f));
        if (any_color) mesh.colors.push_back(vcol[c.v]);
      }
      corner_vertex[i] = it->second;
    }
  }

  std::size_t ntri = 0;
  for (auto n : poly_sizes) ntri += n - 2;
  mesh.faces.reserve(ntri);
  mesh.face_source.reserve(ntri);
  if (any_material) mesh.face_material.reserve(ntri);
  std::size_t c0 = 0;
  for (std::size_t p = 0; p < poly_sizes.size(); ++p) {
    const std::uint32_t n = poly_sizes[p];
    for (std::uint32_t k = 1; k + 1 < n; ++k) {
      mesh.faces.emplace_back(corner_vertex[c0], corner_vertex[c0 + k], corner_vertex[c0 + k + 1]);
      mesh.face_source.push_back(static_cast<std::uint32_t>(p));
      if (any_material) mesh.face_material.push_back(poly_material[p]);
    }
    c0 += n;
  }
  return mesh;
}

std::string write_obj(const Mesh& mesh, const std::string& mtl_name, std::string* mtl_out) {
  std::string out;
  out.reserve(mesh.vertex_count() * 48 + mesh.face_count() * 32);
  out += "# written by panoprep\n";
  const bool mats = !mesh.materials.empty() && !mtl_name.empty();
  if (mats) out += "mtllib " + mtl_name + "\n";
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    const auto& p = mesh.positions[i];
    out += "v ";
    append_number(out, p.x);
    out += ' ';
    append_number(out, p.y);
    out += ' ';
    append_number(out, p.z);
    if (mesh.has_colors()) {
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        append_number(out, mesh.colors[i][k]);
      }
    }
    out += '\n';
  }
  for (const auto& t : mesh.uv0) {
    out += "vt ";
    append_number(out, t.x);
    out += ' ';
    append_number(out, t.y);
    out += '\n';
  }
  for (const auto& n : mesh.normals) {
    out += "vn ";
    append_number(out, n.x);
    out += ' ';
    append_number(out, n.y);
    out += ' ';
    append_number(out, n.z);
    out += '\n';
  }
  std::uint32_t cur = kNoMaterial - 1;  // forces the first usemtl
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    if (mats && mesh.has_face_materials() && mesh.face_material[f] != cur) {
      cur = mesh.face_material[f];
      if (cur != kNoMaterial)
        out += "usemtl " + (mesh.materials[cur].name.empty() ? "m" + std::to_string(cur) : mesh.materials[cur].name) +
               "\n";
    }
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      const std::string i = std::to_string(mesh.faces[f][k] + 1);
      out += ' ';
      out += i;
      if (mesh.has_uv0() || mesh.has_normals()) {
        out += '/';
        if (mesh.has_uv0()) out += i;
        if (mesh.has_normals()) {
          out += '/';
          out += i;
        }
      }
    }
    out += '\n';
  }
  if (mats && mtl_out) {
    std::string& m = *mtl_out;
    m = "# written by panoprep\n";
    for (std::size_t i = 0; i < mesh.materials.size(); ++i) {
      const Material& mat = mesh.materials[i];
      m += "newmtl " + (mat.name.empty() ? "m" + std::to_string(i) : mat.name) + "\nKd ";
      for (int k = 0; k < 3; ++k) {
        append_number(m, mat.base_color[k]);
        m += k < 2 ? " " : "\n";
      }
      m += "d ";
      append_number(m, mat.base_color.a);
      m += "\n";
      if (!mat.texture_path.empty()) m += "map_Kd " + mat.texture_path + "\n";
    }
  }
  return out;
}

}  // namespace meshprep::io
