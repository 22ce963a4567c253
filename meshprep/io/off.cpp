// Object File Format (ASCII): OFF, COFF (vertex colours), NOFF (normals),
// STOFF (texture coordinates) and their combinations; '#' comments anywhere.
// Per-face colours are read past. Polygons are fan-triangulated.
#include <cmath>

#include "meshprep/error.h"
#include "meshprep/io/formats.h"
#include "meshprep/io/text_scanner.h"

namespace meshprep::io {

namespace {
/// Tokens of the whole file, comments removed, with their line numbers.
class OffTokens {
 public:
  OffTokens(std::string_view data, const std::string& path) : s_(data), path_(path) {}
  std::string_view next() {
    for (;;) {
      if (!started_ || s_.at_line_end()) {
        if (!s_.next_line()) return {};
        started_ = true;
        continue;
      }
      std::string_view t = s_.token();
      const std::size_t hash = t.find('#');
      if (hash != std::string_view::npos) {
        // A comment runs to the end of the line, even glued to a number.
        while (!s_.token().empty()) {
        }
        if (hash == 0) continue;
        t = t.substr(0, hash);
      }
      return t;
    }
  }
  /// The rest of the current line (per-face colours); skips it.
  void skip_line() {
    while (!s_.at_line_end()) s_.token();
  }
  bool line_has_more() { return !s_.at_line_end() && s_.rest()[0] != '#'; }
  double number(const char* what) {
    std::string_view t = next();
    double v;
    if (t.empty()) throw InputError(path_, std::string("file ends early (expected ") + what + ")");
    if (!parse_double(t, v))
      throw InputError(
          path_, "line " + std::to_string(s_.line_number()) + ": bad number '" + std::string(t) + "' (" + what + ")");
    return v;
  }
  std::size_t line() const { return s_.line_number(); }

 private:
  TextScanner s_;
  const std::string& path_;
  bool started_ = false;
};
}  // namespace

Mesh read_off(std::string_view bytes, const std::string& path, Diagnostics& diag) {
  OffTokens tok(bytes, path);
  std::string_view magic = tok.next();
  bool has_st = false, has_c = false, has_n = false, has_4 = false;
  std::string_view m = magic;
  if (m.size() >= 3 && m.substr(m.size() - 3) == "OFF") {
    m.remove_suffix(3);
    if (m.size() >= 2 && m.substr(0, 2) == "ST") has_st = true, m.remove_prefix(2);
    if (!m.empty() && m[0] == 'C') has_c = true, m.remove_prefix(1);
    if (!m.empty() && m[0] == 'N') has_n = true, m.remove_prefix(1);
    if (!m.empty() && m[0] == '4') has_4 = true, m.remove_prefix(1);
    if (!m.empty()) throw InputError(path, "unsupported OFF variant '" + std::string(magic) + "'");
    if (has_4) throw InputError(path, "4D OFF is not supported");
  } else {
    throw InputError(path, "not an OFF file (no OFF header)");
  }
  if (magic.find("BINARY") != std::string_view::npos) throw InputError(path, "binary OFF is not supported");
  const double nv = tok.number("vertex count"), nf = tok.number("face count");
  tok.number("edge count");
  if (!(nv >= 0) || !(nf >= 0) || nv != std::floor(nv) || nf != std::floor(nf))
    throw InputError(path, "bad vertex or face count");
  // Each vertex needs at least 6 characters and each face 8: refuse counts
  // the file cannot hold before allocating for them.
  if (nv * 6 > static_cast<double>(bytes.size()) || nf * 8 > static_cast<double>(bytes.size()))
    throw InputError(path, "header claims more vertices or faces than the file holds");

  Mesh mesh;
  const std::size_t n_v = static_cast<std::size_t>(nv), n_f = static_cast<std::size_t>(nf);
  mesh.positions.resize(n_v);
  if (has_n) mesh.normals.resize(n_v);
  if (has_c) mesh.colors.resize(n_v);
  if (has_st) mesh.uv0.resize(n_v);
  for (std::size_t i = 0; i < n_v; ++i) {
    glm::dvec3 p;
    for (int k = 0; k < 3; ++k) p[k] = tok.number("vertex coordinate");
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError(path, "line " + std::to_string(tok.line()) + ": vertex position is not finite");
    mesh.positions[i] = p;
    if (has_n)
      for (int k = 0; k < 3; ++k) mesh.normals[i][k] = float(tok.number("normal"));
    if (has_c) {
      // RGB or RGBA: the alpha is there only when the line goes on.
      glm::vec4 c(1.0f);
      for (int k = 0; k < 3; ++k) c[k] = float(tok.number("colour"));
      const bool has_alpha = tok.line_has_more();
      if (has_alpha) c[3] = float(tok.number("colour"));
      // Integer colours are 0..255.
      if (c.r > 1 || c.g > 1 || c.b > 1 || c.a > 1) {
        c = glm::vec4(glm::vec3(c) / 255.0f, has_alpha ? c.a / 255.0f : 1.0f);
      }
      mesh.colors[i] = c;
    }
    if (has_st)
      for (int k = 0; k < 2; ++k) mesh.uv0[i][k] = float(tok.number("texture coordinate"));
  }
  mesh.faces.reserve(n_f);
  mesh.face_source.reserve(n_f);
  std::vector<std::uint32_t> poly;
  for (std::size_t f = 0; f < n_f; ++f) {
    const double n = tok.number("face vertex count");
    const std::size_t line = tok.line();
    if (!(n >= 3) || n > 1e6 || n != std::floor(n))
      throw InputError(path, "line " + std::to_string(line) + ": face with a bad vertex count");
    poly.resize(static_cast<std::size_t>(n));
    for (auto& vi : poly) {
      double x = tok.number("face vertex index");
      if (!(x >= 0) || x >= nv || x != std::floor(x))
        throw InputError(path, "line " + std::to_string(tok.line()) + ": face vertex index " + std::to_string(x) +
                                   " is not a vertex (0.." + std::to_string(n_v) + ")");
      vi = static_cast<std::uint32_t>(x);
    }
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
      mesh.faces.emplace_back(poly[0], poly[k], poly[k + 1]);
      mesh.face_source.push_back(static_cast<std::uint32_t>(f));
    }
    tok.skip_line();  // optional face colour
  }
  return mesh;
}

std::string write_off(const Mesh& mesh) {
  std::string out = mesh.has_colors() ? "COFF\n" : "OFF\n";
  out += std::to_string(mesh.vertex_count()) + " " + std::to_string(mesh.face_count()) + " 0\n";
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    for (int k = 0; k < 3; ++k) {
      append_number(out, mesh.positions[i][k]);
      out += k < 2 ? " " : "";
    }
    if (mesh.has_colors())
      for (int k = 0; k < 4; ++k) {
        out += ' ';
        append_number(out, mesh.colors[i][k]);
      }
    out += '\n';
  }
  for (const auto& f : mesh.faces)
    out += "3 " + std::to_string(f.x) + " " + std::to_string(f.y) + " " + std::to_string(f.z) + "\n";
  return out;
}

}  // namespace meshprep::io
