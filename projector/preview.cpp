#include "projector/preview.h"

#include <tbb/parallel_for.h>

#include <cmath>

#include "projector/latlong.h"

namespace projector {

namespace {

glm::vec3 sky(const glm::dvec3& d) {
  const float t = static_cast<float>(glm::clamp(d.y * 0.5 + 0.5, 0.0, 1.0));
  return glm::mix(glm::vec3(0.75f, 0.72f, 0.68f), glm::vec3(0.35f, 0.55f, 0.9f), t);
}

/// Albedo at a hit: material base colour times interpolated vertex colour.
glm::vec3 albedo(const meshprep::Mesh& m, const Hit& h) {
  glm::vec3 c(0.8f);
  if (m.has_face_materials() && m.face_material[h.face] != meshprep::kNoMaterial)
    c = glm::vec3(m.materials[m.face_material[h.face]].base_color);
  if (m.has_colors()) {
    const glm::uvec3 f = m.faces[h.face];
    const glm::vec4 vc = (1.0f - h.u - h.v) * m.colors[f.x] + h.u * m.colors[f.y] + h.v * m.colors[f.z];
    c *= glm::vec3(vc);
  }
  return c;
}

glm::vec4 shade(const RayScene& scene, const glm::dvec3& o, const glm::dvec3& d, const PreviewOptions& opt) {
  const Hit h = scene.intersect(o, d);
  if (!h.hit()) return glm::vec4(sky(d), 0.0f);
  glm::dvec3 n(h.normal);
  if (glm::dot(n, d) > 0) n = -n;  // two-sided
  const glm::dvec3 p = o + d * double(h.t);
  // Offset the shadow ray along the normal, scaled to the coordinates'
  // magnitude (float ulps grow with distance from the scene origin).
  const double scale = 1e-4 * (1.0 + glm::length(p - scene.origin()) + h.t);
  const double ndl = glm::dot(n, opt.sun_direction);
  float sun = 0.0f;
  if (ndl > 0 && !scene.occluded(p + n * scale, opt.sun_direction, 0.0f, 1e30f)) sun = static_cast<float>(ndl);
  const float sky_light = static_cast<float>(0.35 + 0.15 * n.y);
  const glm::vec3 c = albedo(scene.mesh(), h) * (sky_light + 0.9f * sun);
  return glm::vec4(c, 1.0f);
}

template <class RayFn>
Image render(int w, int h, int spp, RayFn ray) {
  Image im(w, h, 4);
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      glm::vec4 acc(0.0f);
      for (int sy = 0; sy < spp; ++sy)
        for (int sx = 0; sx < spp; ++sx) acc += ray(x + (sx + 0.5) / spp, y + (sy + 0.5) / spp);
      acc /= float(spp * spp);
      float* px = im.at(x, y);
      for (int c = 0; c < 4; ++c) px[c] = acc[c];
    }
  });
  return im;
}

}  // namespace

Image render_preview_latlong(const RayScene& scene, const glm::dvec3& at, int width, const PreviewOptions& opt) {
  const int w = width, h = width / 2;
  return render(w, h, opt.spp,
                [&](double x, double y) { return shade(scene, at, latlong_direction(x, y, w, h), opt); });
}

Image render_preview_pinhole(const RayScene& scene, const PinholeCamera& cam, const PreviewOptions& opt) {
  const glm::dvec3 fwd = glm::normalize(cam.target - cam.position);
  const glm::dvec3 right = glm::normalize(glm::cross(fwd, cam.up));
  const glm::dvec3 up = glm::cross(right, fwd);
  const double th = std::tan(glm::radians(cam.vfov_deg) * 0.5);
  const double aspect = double(cam.width) / cam.height;
  return render(cam.width, cam.height, opt.spp, [&](double x, double y) {
    const double sx = (2.0 * x / cam.width - 1.0) * th * aspect, sy = (1.0 - 2.0 * y / cam.height) * th;
    return shade(scene, cam.position, glm::normalize(fwd + sx * right + sy * up), opt);
  });
}

}  // namespace projector
