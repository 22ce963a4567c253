#include "bench/openmesh_peer.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <string>
#include <vector>

#include "meshprep/util/timer.h"

namespace bench {

namespace {
struct Traits : OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;
}  // namespace

PeerResult openmesh_quadric(const meshprep::Mesh& welded, std::size_t target_faces) {
  PeerResult r;
  TriMesh m;
  std::vector<TriMesh::VertexHandle> v;
  v.reserve(welded.vertex_count());
  for (const auto& p : welded.positions) v.push_back(m.add_vertex(TriMesh::Point(p.x, p.y, p.z)));
  std::size_t refused = 0;
  {
    // OpenMesh prints a line for each face it cannot add (complex edges):
    // counted in the note instead.
    omerr().disable();
    std::vector<TriMesh::VertexHandle> face(3);
    for (const auto& f : welded.faces) {
      face = {v[f.x], v[f.y], v[f.z]};
      refused += !m.add_face(face).is_valid();
    }
    omerr().enable();
  }
  r.note = refused ? std::to_string(refused) + " faces refused by the half-edge structure" : "every face added";
  const meshprep::Timer t;
  OpenMesh::Decimater::DecimaterT<TriMesh> dec(m);
  OpenMesh::Decimater::ModQuadricT<TriMesh>::Handle quadric;
  dec.add(quadric);
  dec.initialize();
  dec.decimate_to_faces(0, target_faces);
  m.garbage_collection();
  r.seconds = t.seconds();
  for (const auto& p : m.vertices()) {
    const auto q = m.point(p);
    r.mesh.positions.emplace_back(q[0], q[1], q[2]);
  }
  for (const auto& f : m.faces()) {
    glm::uvec3 t3;
    int k = 0;
    for (const auto& fv : m.fv_range(f)) t3[k++] = static_cast<unsigned>(fv.idx());
    r.mesh.faces.push_back(t3);
    r.mesh.face_source.push_back(static_cast<std::uint32_t>(r.mesh.face_source.size()));
  }
  return r;
}

}  // namespace bench
