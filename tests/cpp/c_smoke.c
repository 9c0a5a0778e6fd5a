/* Plain C11 smoke test of the grainkit C API: read, report, mass properties, two-call
 * arrays, write, hull, the meshing chain of Ouhbi et al. (2017). Usage: c_smoke DATA_DIR */
#include "check.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: c_smoke DATA_DIR\n");
    return 2;
  }
  char path[4096];
  snprintf(path, sizeof path, "%s/trimesh_box.stl", argv[1]);

  CHECK(gk_abi_version() == GK_ABI_VERSION);
  CHECK(strlen(gk_version()) > 0);

  gk_mesh *box = NULL;
  CHECK(gk_mesh_read(path, &box) == GK_OK);
  CHECK(box != NULL);

  size_t nv = 0, nf = 0;
  CHECK(gk_mesh_vertex_count(box, &nv) == GK_OK && nv == 8);
  CHECK(gk_mesh_face_count(box, &nf) == GK_OK && nf == 12);
  /* Loop subdivision: 16 times the faces after two rounds, still closed and oriented. */
  gk_mesh *sub = NULL;
  size_t sf = 0;
  gk_mesh_check_result srep;
  CHECK(gk_mesh_subdivide_loop(box, 2, &sub) == GK_OK && sub != NULL);
  CHECK(gk_mesh_face_count(sub, &sf) == GK_OK && sf == 16 * nf);
  CHECK(gk_mesh_check(sub, &srep) == GK_OK && srep.closed && srep.oriented);
  /* Hausdorff: the box to itself is 0; the subdivided (shrunk, rounded) box is inside it. */
  gk_hausdorff_result h;
  CHECK(gk_hausdorff(box, box, 0, 0, &h) == GK_OK && h.symmetric == 0 && h.a_to_b.samples == 8);
  CHECK(gk_hausdorff(box, sub, 100, 7, &h) == GK_OK && h.symmetric > 0 && h.a_to_b.samples == 108);
  CHECK(h.symmetric == (h.a_to_b.max > h.b_to_a.max ? h.a_to_b.max : h.b_to_a.max));
  CHECK(h.a_to_b.mean <= h.a_to_b.rms);
  /* A threshold above every edge of the box splits nothing (its corners still move). */
  gk_mesh *same = NULL;
  CHECK(gk_mesh_subdivide_loop_threshold(box, 1, 1e6, &same) == GK_OK);
  CHECK(gk_mesh_face_count(same, &sf) == GK_OK && sf == nf);
  gk_mesh_free(same);
  /* Decimation: the subdivided box (8 x 12 x 16 faces) back to 12 faces, still closed. */
  gk_decimate_options dopt;
  CHECK(gk_decimate_options_default(&dopt) == GK_OK);
  CHECK(dopt.quality_threshold == 0.3 && dopt.optimal_placement && !dopt.preserve_topology);
  dopt.target_faces = 12;
  gk_mesh *dec = NULL;
  gk_decimate_result dres;
  CHECK(gk_mesh_decimate(sub, &dopt, NULL, 0, &dec, &dres) == GK_OK && dec != NULL);
  size_t df = 0;
  CHECK(gk_mesh_face_count(dec, &df) == GK_OK && df == 12 && dres.faces == 12 && dres.reached);
  CHECK(dres.topology_checked && dres.hausdorff <= dres.hausdorff_before_fit);
  gk_mesh_check_result drep;
  CHECK(gk_mesh_check(dec, &drep) == GK_OK && drep.closed && drep.oriented && drep.genus == 0);
  gk_mesh_free(dec);
  /* The default chooses the order per input; the quality preset is MeshLab's greedy order
     with the same fit. */
  gk_decimate_options qopt;
  CHECK(gk_decimate_options_default(&dopt) == GK_OK && dopt.order == GK_COLLAPSE_AUTO);
  CHECK(gk_decimate_options_quality(&qopt) == GK_OK && qopt.order == GK_COLLAPSE_GREEDY &&
        qopt.fit_iterations == dopt.fit_iterations);
  qopt.target_faces = 12;
  CHECK(gk_mesh_decimate(sub, &qopt, NULL, 0, &dec, &dres) == GK_OK && dec != NULL);
  CHECK(gk_mesh_face_count(dec, &df) == GK_OK && df == 12 && dres.reached && dres.topology_checked);
  gk_mesh_free(dec);
  /* The fast preset: collapses in passes, no fit; the same box, still closed, genus 0. */
  CHECK(gk_decimate_options_fast(&dopt) == GK_OK && dopt.order == GK_COLLAPSE_PASSES && dopt.fit_iterations == 0);
  dopt.target_faces = 12;
  CHECK(gk_mesh_decimate(sub, &dopt, NULL, 0, &dec, &dres) == GK_OK && dec != NULL);
  CHECK(gk_mesh_face_count(dec, &df) == GK_OK && df == 12 && dres.reached && dres.topology_checked);
  CHECK(isnan(dres.hausdorff));
  CHECK(gk_mesh_check(dec, &drep) == GK_OK && drep.closed && drep.oriented && drep.genus == 0);
  gk_mesh_free(dec);
  dopt.order = 7;
  dec = (gk_mesh *)&dopt;
  CHECK(gk_mesh_decimate(sub, &dopt, NULL, 0, &dec, &dres) == GK_ERR_INVALID_ARGUMENT && dec == NULL);
  gk_mesh_free(sub);

  gk_mesh_check_result r;
  CHECK(gk_mesh_check(box, &r) == GK_OK);
  CHECK(r.closed && r.manifold && r.oriented && r.genus == 0 && r.components == 1);
  CHECK(r.euler_characteristic == 2);

  gk_mass_properties mp;
  CHECK(gk_mesh_mass_properties(box, &mp) == GK_OK);
  CHECK(fabs(mp.volume - 3.0) < 1e-12);                 /* 3 x 2 x 0.5 */
  CHECK(fabs(mp.area - 17.0) < 1e-12);
  CHECK(fabs(mp.inertia[0] - 3.0 * (4.0 + 0.25) / 12.0) < 1e-12);
  CHECK(fabs(mp.principal_moments[0] - 3.0 * (4.0 + 0.25) / 12.0) < 1e-12);
  CHECK(fabs(fabs(mp.principal_axes[0]) - 1.0) < 1e-12); /* axis 0 along x, the longest */

  /* Two-call pattern. */
  size_t count = 0;
  CHECK(gk_mesh_get_vertices(box, NULL, 0, &count) == GK_OK && count == 24);
  double *xyz = malloc(count * sizeof *xyz);
  CHECK(gk_mesh_get_vertices(box, xyz, count, &count) == GK_OK);
  CHECK(gk_mesh_get_faces(box, NULL, 0, &count) == GK_OK && count == 36);
  uint32_t *tri = malloc(count * sizeof *tri);
  CHECK(gk_mesh_get_faces(box, tri, count, &count) == GK_OK);

  /* Rebuild from the arrays, write and read back. */
  gk_mesh *copy = NULL;
  CHECK(gk_mesh_from_arrays(xyz, 8, tri, 12, &copy) == GK_OK);
  const char *out = "c_smoke_out.ply";
  CHECK(gk_mesh_write(copy, out, 0) == GK_OK);
  gk_mesh *back = NULL;
  CHECK(gk_mesh_read(out, &back) == GK_OK);
  gk_mass_properties mp2;
  CHECK(gk_mesh_mass_properties(back, &mp2) == GK_OK && mp2.volume == mp.volume);
  remove(out);

  /* Hull of a cloud: the box corners plus an interior point. */
  double pts[27];
  memcpy(pts, xyz, 24 * sizeof(double));
  pts[24] = 0.1; pts[25] = 0.1; pts[26] = 0.1;
  gk_cloud *cloud = NULL;
  CHECK(gk_cloud_from_arrays(pts, 9, &cloud) == GK_OK);
  gk_mesh *hull = NULL;
  CHECK(gk_cloud_convex_hull(cloud, &hull) == GK_OK);
  CHECK(gk_mesh_vertex_count(hull, &nv) == GK_OK && nv == 8);
  CHECK(gk_mesh_mass_properties(hull, &mp2) == GK_OK && fabs(mp2.volume - 3.0) < 1e-12);

  gk_repair_options opts;
  CHECK(gk_repair_options_default(&opts) == GK_OK && opts.orient && opts.weld_tolerance > 0);
  gk_repair_result s;
  CHECK(gk_mesh_repair(back, &opts, &s) == GK_OK && s.welded_vertices == 0);

  /* The meshing chain on 600 points of an ellipsoid (semi-axes 3, 2, 1.5). */
  enum { NP = 600 };
  static double ell[3 * NP];
  const double golden = 3.14159265358979323846 * (3.0 - sqrt(5.0));
  for (int i = 0; i < NP; ++i) {
    double z = 1.0 - 2.0 * (i + 0.5) / NP, r = sqrt(1.0 - z * z);
    ell[3 * i] = 3.0 * r * cos(golden * i);
    ell[3 * i + 1] = 2.0 * r * sin(golden * i);
    ell[3 * i + 2] = 1.5 * z;
  }
  gk_cloud *grain = NULL;
  CHECK(gk_cloud_from_arrays(ell, NP, &grain) == GK_OK);
  const size_t targets[2] = {200, 100};
  gk_mesh *alpha = NULL, *loop = NULL, *stage[2] = {NULL, NULL}, *dem = NULL;
  gk_meshing_chain_result cr;
  CHECK(gk_meshing_chain(grain, targets, 2, &alpha, &loop, stage, &dem, &cr) == GK_OK);
  CHECK(cr.reached == 2 && cr.alpha > 0.0 && cr.hausdorff > 0.0 && cr.hausdorff < 0.02);
  size_t faces = 0;
  CHECK(gk_mesh_face_count(stage[0], &faces) == GK_OK && faces == 200);
  CHECK(gk_mesh_face_count(stage[1], &faces) == GK_OK && faces == 100);
  /* The grain α-shape passes through every point (a sphere's triangulation of NP vertices:
   * 2 NP − 4 faces), inside the ellipsoid: 1.02 % below its volume 4π·3·2·1.5/3 (1.5 % allowed). */
  CHECK(gk_mesh_face_count(alpha, &faces) == GK_OK && faces == 2 * NP - 4);
  CHECK(gk_mesh_mass_properties(alpha, &mp2) == GK_OK && mp2.volume < 4.0 * 3.14159265358979323846 * 3.0 &&
        mp2.volume > 0.985 * 4.0 * 3.14159265358979323846 * 3.0);
  gk_mass_properties mp_dem;
  CHECK(gk_mesh_mass_properties(dem, &mp_dem) == GK_OK && mp_dem.volume > 0.9 * mp2.volume && mp_dem.volume < mp2.volume);
  gk_mesh_free(alpha);
  gk_mesh_free(loop);
  gk_mesh_free(stage[0]);
  gk_mesh_free(stage[1]);
  gk_mesh_free(dem);
  /* Only the hull wanted; a bad target: nothing made. */
  CHECK(gk_meshing_chain(grain, targets + 1, 1, NULL, NULL, NULL, &dem, NULL) == GK_OK && dem != NULL);
  gk_mesh_free(dem);
  const size_t three = 3;
  CHECK(gk_meshing_chain(grain, &three, 1, &alpha, NULL, stage, &dem, NULL) == GK_ERR_INVALID_ARGUMENT);
  CHECK(alpha == NULL && dem == NULL && stage[0] == NULL);
  gk_cloud_free(grain);

  free(xyz);
  free(tri);
  gk_mesh_free(box);
  gk_mesh_free(copy);
  gk_mesh_free(back);
  gk_mesh_free(hull);
  gk_cloud_free(cloud);
  return finish("c_smoke");
}
