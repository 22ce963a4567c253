#include "samples/builder.h"

namespace samples {

WaveNoise::WaveNoise(std::uint64_t seed, int waves, double min_freq, double max_freq) {
  Rng r(seed);
  for (int i = 0; i < waves; ++i) {
    glm::dvec3 d(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1));
    if (glm::length(d) < 1e-3) d = glm::dvec3(1, 0, 0);
    const double f = min_freq * std::pow(max_freq / min_freq, r.uniform());
    waves_.push_back({glm::normalize(d) * f * 6.283185307179586, r.uniform(0, 6.283185307179586), 1.0 / std::sqrt(f)});
  }
  double total = 0;
  for (auto& w : waves_) total += w.amp;
  for (auto& w : waves_) w.amp /= total > 0 ? total * 0.5 : 1.0;
}

double WaveNoise::operator()(const glm::dvec3& p) const {
  double s = 0;
  for (const auto& w : waves_) s += w.amp * std::sin(glm::dot(w.k, p) + w.phase);
  return s;
}

std::uint32_t Builder::material(const std::string& name, const glm::vec4& base_color, float metallic, float roughness) {
  meshprep::Material m;
  m.name = name;
  m.base_color = base_color;
  m.metallic = metallic;
  m.roughness = roughness;
  mesh_.materials.push_back(m);
  return static_cast<std::uint32_t>(mesh_.materials.size() - 1);
}

void Builder::surface(int nu, int nv, const SurfaceFn& P, std::uint32_t material, const ColorFn& color,
                      glm::dvec2 uv_scale) {
  auto& m = mesh_;
  const auto v0 = static_cast<std::uint32_t>(m.positions.size());
  // Once any part has colours, every vertex has one (white where none given).
  if (color && !colored_) {
    m.colors.assign(m.positions.size(), glm::vec4(1.0f));
    colored_ = true;
  }
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const double u = double(i) / nu, v = double(j) / nv;
      const glm::dvec3 p = P(u, v);
      m.positions.push_back(p);
      m.uv0.emplace_back(float(u * uv_scale.x), float(v * uv_scale.y));
      if (colored_) m.colors.push_back(color ? color(p) : glm::vec4(1.0f));
    }
  const std::uint32_t row = nu + 1;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const std::uint32_t a = v0 + j * row + i, b = a + 1, c = a + row + 1, d = a + row;
      m.faces.emplace_back(a, b, c);
      m.faces.emplace_back(a, c, d);
      m.face_material.push_back(material);
      m.face_material.push_back(material);
      m.face_source.push_back(next_source_);
      m.face_source.push_back(next_source_);
      ++next_source_;  // a quad is one polygon of the "export"
    }
}

void Builder::box(const glm::dvec3& lo, const glm::dvec3& hi, std::uint32_t material, double per_metre,
                  const ColorFn& color) {
  const glm::dvec3 s = hi - lo;
  auto n = [&](double len) { return std::max(1, static_cast<int>(std::lround(len * per_metre))); };
  auto side = [&](glm::dvec3 o, glm::dvec3 a, glm::dvec3 b) {
    surface(
        n(glm::length(a)), n(glm::length(b)), [=](double u, double v) { return o + u * a + v * b; }, material, color);
  };
  const glm::dvec3 X(s.x, 0, 0), Y(0, s.y, 0), Z(0, 0, s.z);
  side(lo, Y, X);      // -Z face: Y x X = -Z
  side(lo + Z, X, Y);  // +Z
  side(lo, Z, Y);      // -X: Z x Y = -X
  side(lo + X, Y, Z);  // +X
  side(lo, X, Z);      // -Y: X x Z = -Y
  side(lo + Y, Z, X);  // +Y
}

void Builder::tube(const std::vector<glm::dvec3>& path, double radius, int segments, std::uint32_t material,
                   const ColorFn& color) {
  const int n = static_cast<int>(path.size());
  if (n < 2) return;
  // Parallel-transport frames avoid twists along curved paths.
  std::vector<glm::dvec3> T(n), N(n), B(n);
  for (int i = 0; i < n; ++i) T[i] = glm::normalize(path[std::min(i + 1, n - 1)] - path[std::max(i - 1, 0)]);
  glm::dvec3 ref = std::abs(T[0].y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  N[0] = glm::normalize(glm::cross(ref, T[0]));
  for (int i = 1; i < n; ++i) {
    glm::dvec3 nn = N[i - 1] - T[i] * glm::dot(N[i - 1], T[i]);
    N[i] = glm::normalize(nn);
  }
  for (int i = 0; i < n; ++i) B[i] = glm::cross(T[i], N[i]);
  auto at = [&](double u, double v) {
    const double fi = v * (n - 1);
    const int i = std::min(static_cast<int>(fi), n - 2);
    const double t = fi - i;
    const double th = -6.283185307179586 * u;  // this direction makes dP/du x dP/dv point outward
    auto pt = [&](int k) { return path[k] + radius * (std::cos(th) * N[k] + std::sin(th) * B[k]); };
    return pt(i) * (1 - t) + pt(i + 1) * t;
  };
  surface(segments, n - 1, at, material, color);
}

}  // namespace samples
