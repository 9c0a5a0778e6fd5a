// grainkit's quadric edge collapse against OpenMesh 9's DecimaterT + ModQuadricT (priority
// module, no error bound; half-edge collapses, so no optimal placement) on dense SH meshes of
// NIST particles (20,480 faces) at 18, 98, 200 and 1000 faces: both exact face counts and
// closed meshes, and grainkit's symmetric Hausdorff error (grainkit's sampler on both, 20,000
// face samples) no worse than OpenMesh's on average nor 1.1 times on any case.
// Usage: openmesh_decimate DATA_DIR
#include <grainkit.hpp>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <cstdio>
#include <string>
#include <vector>

using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;

static OMesh to_openmesh(const grainkit::Mesh& m) {
  OMesh om;
  auto v = m.vertices();
  auto f = m.faces();
  std::vector<OMesh::VertexHandle> vh;
  for (std::size_t i = 0; i < v.size(); i += 3) vh.push_back(om.add_vertex(OMesh::Point(v[i], v[i + 1], v[i + 2])));
  for (std::size_t i = 0; i < f.size(); i += 3) om.add_face(vh[f[i]], vh[f[i + 1]], vh[f[i + 2]]);
  return om;
}

static grainkit::Mesh from_openmesh(const OMesh& om) {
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

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DATA_DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  int failures = 0;
  double sum = 0, worst = 0;
  int n = 0;
  for (const char* id : {"00005", "00049", "00094", "00137"}) {
    gk_sh* sh = nullptr;
    std::string anm = dir + "/nist-anm/IN-coarse-anm-" + id + ".dat";
    grainkit::check(gk_sh_read(anm.c_str(), &sh));
    gk_mesh* dm = nullptr;
    grainkit::check(gk_sh_mesh_dense(sh, 32, &dm));
    gk_sh_free(sh);
    grainkit::Mesh dense(dm);
    for (std::size_t faces : {18, 98, 200, 1000}) {
      OMesh om = to_openmesh(dense);
      OpenMesh::Decimater::DecimaterT<OMesh> dec(om);
      OpenMesh::Decimater::ModQuadricT<OMesh>::Handle hq;
      dec.add(hq);
      dec.module(hq).unset_max_err();
      dec.initialize();
      dec.decimate_to_faces(0, faces);
      om.garbage_collection();
      grainkit::Mesh om_out = from_openmesh(om);
      gk_decimate_result r{};
      grainkit::Mesh gk_out = dense.decimate(faces, nullptr, &r);
      gk_mesh_check_result rep = gk_out.report();
      bool ok = gk_out.face_count() == faces && r.reached && rep.closed && rep.manifold && rep.genus == 0;
      auto hg = gk_out.hausdorff(dense, 20000, 1);
      auto ho = om_out.hausdorff(dense, 20000, 1);
      double eg = hg.symmetric / hg.diagonal, eo = ho.symmetric / ho.diagonal;
      double ratio = eg / eo;
      sum += ratio;
      worst = ratio > worst ? ratio : worst;
      ++n;
      std::printf("%s %5zu faces: grainkit %.5f (%zu faces) OpenMesh %.5f (%zu faces) ratio %.3f%s\n", id, faces, eg,
                  gk_out.face_count(), eo, om_out.face_count(), ratio, ok ? "" : "  FAIL: not an exact closed sphere");
      if (!ok || ratio > 1.1) ++failures;
    }
  }
  std::printf("Hausdorff ratio grainkit/OpenMesh: mean %.3f, max %.3f\n", sum / n, worst);
  if (sum / n > 1.0) ++failures;
  if (failures) {
    std::printf("openmesh_decimate: %d failures\n", failures);
    return 1;
  }
  std::printf("openmesh_decimate: all checks passed\n");
  return 0;
}
