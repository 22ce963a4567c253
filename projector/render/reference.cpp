#include "projector/render/reference.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace projector {

namespace {

glm::vec3 sky_color(const glm::dvec3& d) {
  const float t = static_cast<float>(glm::clamp(d.y * 0.5 + 0.5, 0.0, 1.0));
  return glm::mix(glm::vec3(0.75f, 0.72f, 0.68f), glm::vec3(0.35f, 0.55f, 0.9f), t);
}

std::uint32_t hash(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}
float unit(std::uint32_t h) { return (h >> 8) * (1.0f / 16777216.0f); }

glm::vec4 shade(const RayScene& scene, const MaterialSampler& mats, const glm::dvec3& o, const glm::dvec3& d,
                const ShadeOptions& opt, std::uint32_t seed) {
  const Hit h = scene.intersect(o, d);
  if (!h.hit()) return glm::vec4(sky_color(d), 0.0f);
  glm::dvec3 n(h.normal);
  if (glm::dot(n, d) > 0) n = -n;  // two-sided
  const glm::dvec3 p = o + d * double(h.t);
  // Secondary rays start off the surface along the normal, by an amount that
  // grows with the coordinates' magnitude (float steps grow with distance
  // from the scene's origin).
  const double eps = 1e-4 * (1e-2 * scene.extent() + glm::length(p - scene.origin()) + h.t);
  const glm::dvec3 q = p + n * eps;
  const double ndl = glm::dot(n, opt.sun_direction);
  float sun = 0.0f;
  if (ndl > 0 && !scene.occluded(q, opt.sun_direction, 0.0f, 1e30f)) sun = static_cast<float>(ndl);
  float ao = 1.0f;
  if (opt.ao_rays > 0) {
    const float ao_distance =
        opt.ao_distance >= 0 ? opt.ao_distance : static_cast<float>(kAoDistancePerExtent * scene.extent());
    const glm::dvec3 t =
        glm::normalize(std::abs(n.x) > 0.5 ? glm::cross(n, glm::dvec3(0, 1, 0)) : glm::cross(n, glm::dvec3(1, 0, 0)));
    const glm::dvec3 b = glm::cross(n, t);
    int open = 0;
    for (int i = 0; i < opt.ao_rays; ++i) {
      // Stratified in the first dimension, hashed in the second.
      const float u1 = (i + unit(hash(seed * 2654435761u + 2 * i))) / opt.ao_rays;
      const float u2 = unit(hash(seed * 2246822519u + 2 * i + 1));
      const double r = std::sqrt(u1), phi = 6.283185307179586 * u2;
      const glm::dvec3 dir = r * std::cos(phi) * t + r * std::sin(phi) * b + std::sqrt(1.0 - u1) * n;
      open += !scene.occluded(q, dir, 0.0f, ao_distance);
    }
    ao = float(open) / opt.ao_rays;
  }
  const float sky = opt.sky * static_cast<float>(0.8 + 0.2 * n.y) * (0.25f + 0.75f * ao);
  const glm::vec3 albedo(mats.albedo(h));
  const meshprep::Material* mat = mats.material(h);
  const float rough = mat ? std::clamp(mat->roughness, 0.02f, 1.0f) : 1.0f, metal = mat ? mat->metallic : 0.0f;
  glm::vec3 c = albedo * (1.0f - metal) * (sky + opt.sun * sun);
  if (rough < 0.95f) {
    // View-dependent terms, as offline renders have them: a Blinn-Phong sun
    // highlight and the sky's reflection, with Schlick's Fresnel.
    const float gloss = (1.0f - rough) * (1.0f - rough);
    const float cos_v = static_cast<float>(std::max(-glm::dot(d, n), 0.0));
    const glm::vec3 f0 = glm::mix(glm::vec3(0.04f), albedo, metal);
    const glm::vec3 fresnel = f0 + (glm::vec3(1.0f) - f0) * std::pow(1.0f - cos_v, 5.0f);
    const glm::dvec3 refl = d - 2.0 * glm::dot(d, n) * n;
    glm::vec3 spec = sky_color(refl) * (opt.sky * 1.5f) * (0.25f + 0.75f * ao);
    if (sun > 0) {
      const glm::dvec3 half = glm::normalize(opt.sun_direction - d);
      const float e = 2.0f / std::max(rough * rough * rough * rough, 1e-3f) - 2.0f;
      const float blinn = std::pow(static_cast<float>(std::max(glm::dot(n, half), 0.0)), e) * (e + 8.0f) / 25.13f;
      spec += glm::vec3(opt.sun * blinn * sun);
    }
    c += gloss * fresnel * spec;
  }
  return glm::vec4(c, 1.0f);
}

}  // namespace

Image render_shaded(const RayScene& scene, const MaterialSampler& mats, const Camera& cam, const ShadeOptions& opt) {
  const int W = cam.width, H = cam.image_height(), spp = std::max(1, opt.spp);
  Image im(W, H, 4);
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      glm::vec4 acc(0.0f);
      for (int sy = 0; sy < spp; ++sy)
        for (int sx = 0; sx < spp; ++sx) {
          glm::dvec3 o, d;
          cam.ray(x + (sx + 0.5) / spp, y + (sy + 0.5) / spp, o, d);
          const std::uint32_t seed =
              hash(std::uint32_t(y) * 0x9E3779B1u ^ hash(std::uint32_t(x) * 0x85EBCA77u + sy * spp + sx));
          acc += shade(scene, mats, o, d, opt, seed);
        }
      acc /= float(spp * spp);
      float* px = im.at(x, y);
      for (int c = 0; c < 4; ++c) px[c] = acc[c];
    }
  });
  return im;
}

Camera look_at(const glm::dvec3& eye, const glm::dvec3& target, int width, int height, double vfov_deg) {
  Camera c;
  c.type = Camera::Type::Pinhole;
  c.position = eye;
  c.width = width;
  c.height = height;
  c.vfov_deg = vfov_deg;
  const glm::dvec3 f = glm::normalize(target - eye);
  c.yaw_deg = glm::degrees(std::atan2(f.x, -f.z));
  c.pitch_deg = glm::degrees(std::asin(glm::clamp(f.y, -1.0, 1.0)));
  return c;
}

}  // namespace projector
