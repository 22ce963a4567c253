// Stanford PLY: ascii, binary_little_endian and binary_big_endian. Reads
// vertex x/y/z, normals nx/ny/nz, texture coordinates (s/t, u/v,
// texture_u/texture_v), colours red/green/blue/alpha (uchar or float) and face
// vertex_indices (or vertex_index) lists; other elements and properties are
// skipped. Polygons are fan-triangulated.
#include <cmath>
#include <cstring>

#include "meshprep/error.h"
#include "meshprep/io/formats.h"
#include "meshprep/io/text_scanner.h"

namespace meshprep::io {

namespace {

enum class Type { I8, U8, I16, U16, I32, U32, F32, F64 };

bool parse_type(std::string_view t, Type& out) {
  static const std::pair<const char*, Type> names[] = {
      {"char", Type::I8},   {"int8", Type::I8},     {"uchar", Type::U8},   {"uint8", Type::U8},
      {"short", Type::I16}, {"int16", Type::I16},   {"ushort", Type::U16}, {"uint16", Type::U16},
      {"int", Type::I32},   {"int32", Type::I32},   {"uint", Type::U32},   {"uint32", Type::U32},
      {"float", Type::F32}, {"float32", Type::F32}, {"double", Type::F64}, {"float64", Type::F64}};
  for (auto& [n, ty] : names)
    if (t == n) {
      out = ty;
      return true;
    }
  return false;
}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::I8:
    case Type::U8:
      return 1;
    case Type::I16:
    case Type::U16:
      return 2;
    case Type::I32:
    case Type::U32:
    case Type::F32:
      return 4;
    case Type::F64:
      return 8;
  }
  return 0;
}

struct Property {
  std::string name;
  Type type = Type::F32;
  bool is_list = false;
  Type count_type = Type::U8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
};

enum class Format { Ascii, Le, Be };

/// Reads values one by one from the body, in any of the three encodings.
class BodyReader {
 public:
  BodyReader(std::string_view body, Format f, const std::string& path)
      : body_(body), fmt_(f), path_(path), text_(body) {
    if (f == Format::Ascii) text_.next_line();
  }

  /// Reads a list's length into `n`: false unless it is a whole number
  /// from 0 to `limit`, and no more items than bytes are left (each takes
  /// at least one). (A float count of 4e95 or NaN reached a cast to an
  /// integer: undefined; found by fuzzing.)
  bool list_length(Type count_type, double limit, std::size_t& n) {
    const double v = read(count_type);
    const double left = double(fmt_ == Format::Ascii ? body_.size() : body_.size() - pos_);
    if (!(v >= 0 && v <= limit && v <= left && v == std::floor(v))) return false;
    n = static_cast<std::size_t>(v);
    return true;
  }

  double read(Type t) {
    if (fmt_ == Format::Ascii) return read_ascii();
    const std::size_t n = type_size(t);
    if (pos_ + n > body_.size()) throw InputError(path_, "file is truncated (binary data ends early)");
    unsigned char b[8];
    std::memcpy(b, body_.data() + pos_, n);
    pos_ += n;
    const bool little = fmt_ == Format::Le;
    if (!little)
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (t) {
      case Type::I8:
        return static_cast<std::int8_t>(b[0]);
      case Type::U8:
        return b[0];
      case Type::I16: {
        std::int16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::U16: {
        std::uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::I32: {
        std::int32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::U32: {
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::F32: {
        float v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::F64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
    }
    return 0;
  }
  std::size_t remaining() const { return fmt_ == Format::Ascii ? body_.size() : body_.size() - pos_; }

 private:
  double read_ascii() {
    for (;;) {
      std::string_view t = text_.token();
      if (!t.empty()) {
        double v;
        if (!parse_double(t, v)) throw InputError(path_, "bad number '" + std::string(t) + "' in data");
        return v;
      }
      if (!text_.next_line()) throw InputError(path_, "file is truncated (data ends early)");
    }
  }
  std::string_view body_;
  Format fmt_;
  const std::string& path_;
  std::size_t pos_ = 0;
  TextScanner text_;
};

}  // namespace

Mesh read_ply(std::string_view bytes, const std::string& path, Diagnostics& diag) {
  if (bytes.substr(0, 3) != "ply") throw InputError(path, "not a PLY file (no 'ply' magic)");
  const std::size_t hend = bytes.find("end_header");
  if (hend == std::string_view::npos) throw InputError(path, "PLY header has no end_header");
  std::size_t body_start = bytes.find('\n', hend);
  body_start = body_start == std::string_view::npos ? bytes.size() : body_start + 1;

  TextScanner h(bytes.substr(0, hend + 10));
  h.next_line();
  Format fmt = Format::Ascii;
  bool have_format = false;
  std::vector<Element> elements;
  auto bad = [&](const std::string& what) {
    throw InputError(path, "header line " + std::to_string(h.line_number()) + ": " + what);
  };
  while (h.next_line()) {
    std::string_view key = h.token();
    if (key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "end_header") break;
    if (key == "format") {
      std::string_view f = h.token();
      if (f == "ascii")
        fmt = Format::Ascii;
      else if (f == "binary_little_endian")
        fmt = Format::Le;
      else if (f == "binary_big_endian")
        fmt = Format::Be;
      else
        bad("unknown format '" + std::string(f) + "'");
      have_format = true;
    } else if (key == "element") {
      Element e;
      e.name = std::string(h.token());
      std::int64_t n;
      if (!parse_int64(h.token(), n) || n < 0) bad("bad element count");
      e.count = static_cast<std::uint64_t>(n);
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) bad("property before any element");
      Property p;
      std::string_view t = h.token();
      if (t == "list") {
        p.is_list = true;
        if (!parse_type(h.token(), p.count_type)) bad("bad list count type");
        if (p.count_type == Type::F32 || p.count_type == Type::F64) bad("list count type must be an integer");
        t = h.token();
      }
      if (!parse_type(t, p.type)) bad("unknown property type '" + std::string(t) + "'");
      p.name = std::string(h.token());
      if (p.name.empty()) bad("property without a name");
      elements.back().props.push_back(std::move(p));
    } else {
      // Some exporters (old Blender) write free text into the header.
      diag.warn(path + ": header line " + std::to_string(h.line_number()) + " ignored: '" + std::string(h.line()) +
                "'");
    }
  }
  if (!have_format) throw InputError(path, "PLY header has no format line");

  BodyReader body(bytes.substr(body_start), fmt, path);
  Mesh mesh;
  bool have_vertices = false;
  std::uint32_t poly_index = 0;
  for (const Element& e : elements) {
    // Every element costs at least one byte per item: refuse counts the file
    // cannot hold before allocating for them.
    if (e.count > body.remaining() && !e.props.empty())
      throw InputError(
          path, "element '" + e.name + "' claims " + std::to_string(e.count) + " items, more than the file holds");
    if (e.name == "vertex") {
      if (have_vertices) throw InputError(path, "two vertex elements");
      have_vertices = true;
      int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1, iu = -1, iv = -1, ir = -1, ig = -1, ib = -1, ia = -1;
      for (int i = 0; i < static_cast<int>(e.props.size()); ++i) {
        const std::string& n = e.props[i].name;
        if (e.props[i].is_list) continue;
        if (n == "x")
          ix = i;
        else if (n == "y")
          iy = i;
        else if (n == "z")
          iz = i;
        else if (n == "nx")
          inx = i;
        else if (n == "ny")
          iny = i;
        else if (n == "nz")
          inz = i;
        else if (n == "s" || n == "u" || n == "texture_u" || n == "texture_s")
          iu = i;
        else if (n == "t" || n == "v" || n == "texture_v" || n == "texture_t")
          iv = i;
        else if (n == "red" || n == "r")
          ir = i;
        else if (n == "green" || n == "g")
          ig = i;
        else if (n == "blue" || n == "b")
          ib = i;
        else if (n == "alpha" || n == "a")
          ia = i;
      }
      if (ix < 0 || iy < 0 || iz < 0) throw InputError(path, "vertex element lacks x, y or z");
      const bool has_n = inx >= 0 && iny >= 0 && inz >= 0, has_uv = iu >= 0 && iv >= 0,
                 has_c = ir >= 0 && ig >= 0 && ib >= 0;
      auto colour_scale = [&](int i) {
        if (i < 0) return 1.0;
        Type t = e.props[i].type;
        return t == Type::U8 ? 1.0 / 255.0 : t == Type::U16 ? 1.0 / 65535.0 : 1.0;
      };
      const double cs[4] = {colour_scale(ir), colour_scale(ig), colour_scale(ib), colour_scale(ia)};
      mesh.positions.resize(e.count);
      if (has_n) mesh.normals.resize(e.count);
      if (has_uv) mesh.uv0.resize(e.count);
      if (has_c) mesh.colors.assign(e.count, glm::vec4(1.0f));
      std::vector<double> vals(e.props.size());
      for (std::uint64_t k = 0; k < e.count; ++k) {
        for (std::size_t i = 0; i < e.props.size(); ++i) {
          const Property& p = e.props[i];
          if (p.is_list) {
            double n = body.read(p.count_type);
            if (n < 0) throw InputError(path, "negative list length in vertex " + std::to_string(k));
            for (std::uint64_t j = 0; j < static_cast<std::uint64_t>(n); ++j) body.read(p.type);
          } else {
            vals[i] = body.read(p.type);
          }
        }
        glm::dvec3 pos(vals[ix], vals[iy], vals[iz]);
        if (!std::isfinite(pos.x) || !std::isfinite(pos.y) || !std::isfinite(pos.z))
          throw InputError(path, "vertex " + std::to_string(k) + " position is not finite");
        mesh.positions[k] = pos;
        if (has_n) mesh.normals[k] = glm::vec3(float(vals[inx]), float(vals[iny]), float(vals[inz]));
        if (has_uv) mesh.uv0[k] = glm::vec2(float(vals[iu]), float(vals[iv]));
        if (has_c)
          mesh.colors[k] = glm::vec4(float(vals[ir] * cs[0]), float(vals[ig] * cs[1]), float(vals[ib] * cs[2]),
                                     ia >= 0 ? float(vals[ia] * cs[3]) : 1.0f);
      }
    } else if (e.name == "face") {
      int iidx = -1;
      for (int i = 0; i < static_cast<int>(e.props.size()); ++i)
        if (e.props[i].is_list && (e.props[i].name == "vertex_indices" || e.props[i].name == "vertex_index")) iidx = i;
      if (iidx < 0) throw InputError(path, "face element has no vertex_indices list");
      mesh.faces.reserve(e.count);
      mesh.face_source.reserve(e.count);
      std::vector<std::uint32_t> poly;
      for (std::uint64_t k = 0; k < e.count; ++k) {
        for (std::size_t i = 0; i < e.props.size(); ++i) {
          const Property& p = e.props[i];
          if (!p.is_list) {
            body.read(p.type);
            continue;
          }
          std::size_t cnt = 0;
          if (!body.list_length(p.count_type, 1e6, cnt))
            throw InputError(path, "face " + std::to_string(k) + " has a bad vertex count");
          if (static_cast<int>(i) != iidx) {
            for (std::size_t j = 0; j < cnt; ++j) body.read(p.type);
            continue;
          }
          if (cnt < 3)
            throw InputError(path, "face " + std::to_string(k) + " has " + std::to_string(cnt) + " vertices");
          poly.resize(cnt);
          for (std::size_t j = 0; j < cnt; ++j) {
            double vi = body.read(p.type);
            if (!(vi >= 0) || vi >= 4294967295.0 || vi != std::floor(vi))
              throw InputError(path, "face " + std::to_string(k) + " has a bad vertex index");
            poly[j] = static_cast<std::uint32_t>(vi);
          }
          for (std::size_t j = 1; j + 1 < cnt; ++j) {
            mesh.faces.emplace_back(poly[0], poly[j], poly[j + 1]);
            mesh.face_source.push_back(poly_index);
          }
        }
        ++poly_index;
      }
    } else {
      for (std::uint64_t k = 0; k < e.count; ++k)
        for (const Property& p : e.props) {
          if (p.is_list) {
            std::size_t n = 0;
            if (!body.list_length(p.count_type, 4294967295.0, n))
              throw InputError(path, "bad list length in element '" + e.name + "'");
            for (std::size_t j = 0; j < n; ++j) body.read(p.type);
          } else {
            body.read(p.type);
          }
        }
      if (e.name == "edge") diag.warn(path + ": skipped " + std::to_string(e.count) + " edge element(s)");
    }
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.faces[f][k] >= mesh.positions.size())
        throw InputError(path, "face " + std::to_string(mesh.face_source[f]) + " refers to vertex " +
                                   std::to_string(mesh.faces[f][k]) + " of " + std::to_string(mesh.positions.size()));
  return mesh;
}

namespace {
template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}
}  // namespace

std::string write_ply(const Mesh& mesh) {
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the PLY writer assumes a little-endian host");
  // Float positions unless some coordinate needs double to be kept exactly.
  bool need_double = false;
  for (const auto& p : mesh.positions)
    for (int k = 0; k < 3 && !need_double; ++k) need_double = static_cast<double>(static_cast<float>(p[k])) != p[k];
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by panoprep\n";
  out += "element vertex " + std::to_string(mesh.vertex_count()) + "\n";
  const char* pt = need_double ? "double" : "float";
  out += std::string("property ") + pt + " x\nproperty " + pt + " y\nproperty " + pt + " z\n";
  if (mesh.has_normals()) out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (mesh.has_uv0()) out += "property float s\nproperty float t\n";
  if (mesh.has_colors()) out += "property float red\nproperty float green\nproperty float blue\nproperty float alpha\n";
  out +=
      "element face " + std::to_string(mesh.face_count()) + "\nproperty list uchar uint vertex_indices\nend_header\n";
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (need_double)
        put(out, mesh.positions[i][k]);
      else
        put(out, static_cast<float>(mesh.positions[i][k]));
    }
    if (mesh.has_normals())
      for (int k = 0; k < 3; ++k) put(out, mesh.normals[i][k]);
    if (mesh.has_uv0())
      for (int k = 0; k < 2; ++k) put(out, mesh.uv0[i][k]);
    if (mesh.has_colors())
      for (int k = 0; k < 4; ++k) put(out, mesh.colors[i][k]);
  }
  for (const auto& f : mesh.faces) {
    put(out, std::uint8_t(3));
    for (int k = 0; k < 3; ++k) put(out, f[k]);
  }
  return out;
}

}  // namespace meshprep::io
