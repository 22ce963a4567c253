// Surface colour of a mesh from its materials: base colour factor x base
// colour texture (through UV0, repeat wrap, bilinear) x vertex colour.
// Textures are decoded once, at construction.
#pragma once

#include <vector>

#include "meshprep/mesh.h"
#include "projector/image/image.h"
#include "projector/raytrace/ray_scene.h"

namespace projector {

class MaterialSampler {
 public:
  /// Decodes every material's texture (a texture that cannot be read is a
  /// warning: the factor alone colours that material).
  explicit MaterialSampler(const meshprep::Mesh& mesh);
  /// Linear RGBA at a hit of `mesh` (the mesh given to the constructor).
  glm::vec4 albedo(const Hit& h) const;
  /// The material of the hit face, or nullptr.
  const meshprep::Material* material(const Hit& h) const {
    if (!mesh_.has_face_materials() || mesh_.face_material[h.face] == meshprep::kNoMaterial) return nullptr;
    return &mesh_.materials[mesh_.face_material[h.face]];
  }
  std::size_t textures_decoded() const;

 private:
  const meshprep::Mesh& mesh_;
  std::vector<Image> textures_;  ///< per material; empty when none
};

}  // namespace projector
