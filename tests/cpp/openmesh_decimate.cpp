// grainkit's quadric edge collapse against OpenMesh 9's DecimaterT + ModQuadricT (priority
// module, no error bound; half-edge collapses, so no optimal placement) on dense SH meshes of
// NIST particles (20,480 faces) at 18, 98, 200 and 1000 faces: both exact face counts and
// closed meshes, and grainkit's symmetric Hausdorff error (grainkit's sampler on both, 20,000
// face samples) no worse than OpenMesh's on average nor 1.1 times on any case.
// Usage: openmesh_decimate DATA_DIR
#include "openmesh_convert.hpp"

#include <cstdio>
#include <string>
#include <vector>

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
      grainkit::Mesh om_out = from_openmesh(openmesh_decimate(dense, faces));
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
