// The result: the live faces compacted into the output mesh, and each
// output face's provenance (the input faces it stands for).

#include <algorithm>
#include <string>

#include "meshprep/algo/group_by.h"
#include "meshprep/decimate/decimator.h"
#include "meshprep/util/check.h"

namespace meshprep::decimation {

void Decimator::check_faces() const {
#ifndef NDEBUG
  for (const std::uint32_t f : live_) {
    const glm::uvec3 t = m_.faces[f];
    PANOPREP_CHECK(t.x != t.y && t.y != t.z && t.x != t.z);
    PANOPREP_CHECK(vert_alive_[t.x] && vert_alive_[t.y] && vert_alive_[t.z]);
  }
#endif
}

std::uint32_t Decimator::chain_end(std::uint32_t f) {
  std::uint32_t g = f;
  while (merged_into_[g] != kNone && merged_into_[g] != kRemoved) g = merged_into_[g];
  for (std::uint32_t h = f; merged_into_[h] != kNone && merged_into_[h] != kRemoved && merged_into_[h] != g;) {
    const std::uint32_t next = merged_into_[h];  // path compression: later walks are short
    merged_into_[h] = g;
    h = next;
  }
  return g;
}

std::size_t Decimator::drop_hidden() {
  if (opt_.hidden_sources.empty()) return 0;
  const std::size_t before = live_.size();
  live_.erase(std::remove_if(live_.begin(), live_.end(),
                             [&](std::uint32_t f) {
                               if (seen_[f]) return false;
                               merged_into_[f] = kRemoved;  // as a removed piece's: in no provenance list
                               return true;
                             }),
              live_.end());
  PANOPREP_DCHECK(live_.size() == counted_);
  return before - live_.size();
}

void Decimator::compact(DecimateResult& r) {
  r.all_hidden = all_hidden_;
  r.hidden_dropped = drop_hidden();
  std::vector<std::uint32_t> remap(m_.vertex_count(), kNone);
  Mesh out;
  out.materials = std::move(m_.materials);
  for (const std::uint32_t f : live_) {
    glm::uvec3 t = m_.faces[f];
    for (int k = 0; k < 3; ++k) {
      std::uint32_t& r = remap[t[k]];
      if (r == kNone) {
        r = static_cast<std::uint32_t>(out.positions.size());
        out.positions.push_back(m_.positions[t[k]]);
        if (m_.has_normals()) out.normals.push_back(m_.normals[t[k]]);
        if (m_.has_uv0()) out.uv0.push_back(m_.uv0[t[k]]);
        if (m_.has_colors()) out.colors.push_back(m_.colors[t[k]]);
      }
      t[k] = r;
    }
    out.faces.push_back(t);
    out.face_source.push_back(m_.face_source[f]);
    if (m_.has_face_materials()) out.face_material.push_back(m_.face_material[f]);
  }
  if (opt_.provenance) provenance(r);
  m_ = std::move(out);
  PANOPREP_DCHECK_MESH(m_);
}

void Decimator::provenance(DecimateResult& r) {
  const std::size_t nf = merged_into_.size();
  std::vector<std::uint32_t> out_index(nf, kNone);
  for (std::size_t i = 0; i < live_.size(); ++i) out_index[live_[i]] = std::uint32_t(i);
  std::vector<std::uint32_t> root(nf);
  for (std::uint32_t f = 0; f < nf; ++f) {
    const std::uint32_t g = chain_end(f);
    root[f] = merged_into_[g] == kRemoved ? kNone : out_index[g];
  }
  Groups by_output = group_by(nf, live_.size(), [&](std::size_t f) { return root[f]; });
  for (std::uint32_t& f : by_output.items) f = m_.face_source[f];
  r.sources_start = std::move(by_output.start);
  r.sources = std::move(by_output.items);
}

}  // namespace meshprep::decimation
