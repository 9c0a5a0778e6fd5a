// grainkit meshes to and from OpenMesh's TriMesh_ArrayKernelT, and OpenMesh's quadric
// decimation, for the OpenMesh cross-check and the decimation benchmark's OpenMesh helper.
#pragma once

#include <grainkit.hpp>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <cstdint>
#include <vector>

using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;

inline OMesh to_openmesh(const grainkit::Mesh& m) {
  OMesh om;
  auto v = m.vertices();
  auto f = m.faces();
  std::vector<OMesh::VertexHandle> vh;
  vh.reserve(v.size() / 3);
  for (std::size_t i = 0; i < v.size(); i += 3) vh.push_back(om.add_vertex(OMesh::Point(v[i], v[i + 1], v[i + 2])));
  for (std::size_t i = 0; i < f.size(); i += 3) om.add_face(vh[f[i]], vh[f[i + 1]], vh[f[i + 2]]);
  return om;
}

inline grainkit::Mesh from_openmesh(const OMesh& om) {
  std::vector<double> xyz;
  for (auto v : om.vertices()) {
    auto p = om.point(v);
    xyz.insert(xyz.end(), {p[0], p[1], p[2]});
  }
  std::vector<std::uint32_t> tri;
  for (auto f : om.faces())
    for (auto v : om.fv_range(f)) tri.push_back(static_cast<std::uint32_t>(v.idx()));
  return grainkit::Mesh(xyz, tri);
}

// OpenMesh 9's DecimaterT + ModQuadricT (priority module, no error bound) down to `faces`.
inline OMesh openmesh_decimate(const grainkit::Mesh& m, std::size_t faces) {
  OMesh om = to_openmesh(m);
  OpenMesh::Decimater::DecimaterT<OMesh> dec(om);
  OpenMesh::Decimater::ModQuadricT<OMesh>::Handle hq;
  dec.add(hq);
  dec.module(hq).unset_max_err();
  dec.initialize();
  dec.decimate_to_faces(0, faces);
  om.garbage_collection();
  return om;
}
