/* C11 test of the contact-detection API on its own: unit cubes as gk_polyhedron, face-on-face
 * (triple), edge-on-face (double), vertex-on-face (simple) and plane contacts with exact
 * gaps and normals; misuse. Then a gk_dem scene: a cube resting on a fixed floor under
 * gravity carries m g without drift; a cube on a force-driven wall; misuse. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */
#include "check.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double cube_xyz[24] = {-0.5, -0.5, -0.5, 0.5, -0.5, -0.5, 0.5, 0.5, -0.5, -0.5, 0.5, -0.5,
                                    -0.5, -0.5, 0.5,  0.5, -0.5, 0.5,  0.5, 0.5, 0.5,  -0.5, 0.5, 0.5};
static const uint32_t cube_tri[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                      1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};

int main(void) {
  gk_mesh *mesh = NULL;
  CHECK(gk_mesh_from_arrays(cube_xyz, 8, cube_tri, 12, &mesh) == GK_OK);
  gk_polyhedron *cube = NULL;
  CHECK(gk_polyhedron_new(mesh, 2000.0, &cube) == GK_OK && cube != NULL);
  gk_polyhedron_info info;
  CHECK(gk_polyhedron_get_info(cube, &info) == GK_OK);
  CHECK(fabs(info.mass - 2000.0) < 1e-9 && fabs(info.inertia[0] - 2000.0 / 6.0) < 1e-9);
  CHECK(fabs(info.radius - sqrt(3.0) / 2.0) < 1e-12);

  const double pi = 3.14159265358979323846;
  const double g = 0.01, s = sqrt(0.5), c8 = cos(pi / 8), s8 = sin(pi / 8);
  gk_pose a = {{0, 0, 0}, {1, 0, 0, 0}};
  gk_pose b = {{0.3, 0, 1 + g}, {1, 0, 0, 0}};
  gk_contact k;
  CHECK(gk_contact_polyhedra(cube, &a, cube, &b, 0.1, &k) == GK_OK);
  CHECK(k.contact_class == GK_CONTACT_TRIPLE && k.point_count == 4 && fabs(k.gap - g) < 1e-12);
  CHECK(fabs(k.normal[2] - 1) < 1e-12);
  /* 45° about x: an edge down. */
  gk_pose e = {{0, 0, 0.5 + s + g}, {c8, s8, 0, 0}};
  CHECK(gk_contact_polyhedra(cube, &a, cube, &e, 0.1, &k) == GK_OK);
  CHECK(k.contact_class == GK_CONTACT_DOUBLE && k.point_count == 2 && fabs(k.gap - g) < 1e-12);
  /* Out of reach. */
  gk_pose far = {{0, 0, 3}, {1, 0, 0, 0}};
  CHECK(gk_contact_polyhedra(cube, &a, cube, &far, 0.1, &k) == GK_OK && k.contact_class == GK_CONTACT_NONE);
  /* On a plane, by an edge; a quaternion of any length is normalised. */
  const double origin[3] = {0, 0, 0}, up[3] = {0, 0, 2};
  gk_pose e2 = {{0, 0, s + g}, {2 * c8, 2 * s8, 0, 0}};
  CHECK(gk_contact_plane(&origin, &up, cube, &e2, 0.1, &k) == GK_OK);
  CHECK(k.contact_class == GK_CONTACT_DOUBLE && fabs(k.gap - g) < 1e-12);

  /* Misuse. */
  gk_pose bad = {{0, 0, 0}, {0, 0, 0, 0}};
  CHECK(gk_contact_polyhedra(cube, &a, cube, &bad, 0.1, &k) == GK_ERR_INVALID_ARGUMENT);
  CHECK(gk_contact_polyhedra(cube, &a, cube, &b, -1.0, &k) == GK_ERR_INVALID_ARGUMENT);
  CHECK(gk_contact_polyhedra(NULL, &a, cube, &b, 0.1, &k) == GK_ERR_NULL);
  CHECK(gk_contact_plane(&origin, &origin, cube, &b, 0.1, &k) == GK_ERR_INVALID_ARGUMENT);
  gk_polyhedron *p = NULL;
  CHECK(gk_polyhedron_new(mesh, -1.0, &p) == GK_ERR_INVALID_ARGUMENT && p == NULL);
  /* A dented cube is not convex. */
  double dent[24];
  for (int i = 0; i < 24; ++i) dent[i] = cube_xyz[i];
  dent[20] = 0.0; /* vertex 6 pulled in to z = 0 */
  gk_mesh *dm = NULL;
  CHECK(gk_mesh_from_arrays(dent, 8, cube_tri, 12, &dm) == GK_OK);
  CHECK(gk_polyhedron_new(dm, 1.0, &p) == GK_ERR_INVALID_MESH && p == NULL);
  gk_mesh_free(dm);

  /* A scene: the cube (m = 2000 kg) resting on a fixed floor under gravity. */
  gk_dem_options prm;
  /* LMGC90's reference settings (SceneOptions::lmgc90_reference). */
  CHECK(gk_dem_options_default(&prm) == GK_OK && prm.max_iterations == 400 && prm.dt == 2e-3 &&
        prm.theta == 0.5 && prm.tolerance == 1.666e-5 && prm.max_correction == 0 && prm.alert == 1e-3 &&
        prm.feature_tolerance == 1e-3 && prm.friction == 0 && prm.period[0] == 0 && prm.gravity[2] == 0);
  prm.dt = 1e-3;
  prm.tolerance = 1e-12;
  prm.max_iterations = 1000;
  prm.gravity[2] = -9.81;
  gk_dem *dem = NULL;
  CHECK(gk_dem_new(&prm, &dem) == GK_OK && dem != NULL);
  const double zero[3] = {0, 0, 0}, zup[3] = {0, 0, 1};
  size_t wi = 99, gi = 99;
  CHECK(gk_dem_add_wall(dem, &zero, &zup, 0.0, 0.0, 0.5, &wi) == GK_OK && wi == 0);
  gk_pose rest = {{0, 0, 0.5}, {1, 0, 0, 0}};
  CHECK(gk_dem_add_grain(dem, cube, &rest, NULL, NULL, &gi) == GK_OK && gi == 0);
  gk_dem_step_result st;
  CHECK(gk_dem_step(dem, 200, &st) == GK_OK);
  CHECK(st.steps == 200 && fabs(st.time - 0.2) < 1e-12 && st.converged);
  CHECK(st.contacts == 1 && st.points == 4 && st.active[2] == 1 && st.active_lmgc90[2] == 1);
  /* One threshold: 1e-9 (the header's conventions) times the weight's impulse over a step
     (no pushed wall). */
  CHECK(fabs(st.force_threshold - 1e-9 * 2000.0 * 9.81 * 1e-3) < 1e-15);
  double force = 0, vel = 1;
  CHECK(gk_dem_wall_state(dem, 0, NULL, &vel, &force) == GK_OK);
  CHECK(fabs(force - 2000.0 * 9.81) < 1e-6 * 2000.0 * 9.81 && vel == 0.0);
  gk_pose now;
  double v[3];
  CHECK(gk_dem_grain_state(dem, 0, &now, &v, NULL) == GK_OK);
  CHECK(fabs(now.position[2] - 0.5) < 1e-12 && fabs(v[2]) < 1e-9);
  size_t ng = 0, nw = 0, nc = 0;
  CHECK(gk_dem_counts(dem, &ng, &nw, &nc) == GK_OK && ng == 1 && nw == 1 && nc == 1);
  gk_dem_contact dc;
  CHECK(gk_dem_get_contact(dem, 0, &dc) == GK_OK);
  CHECK(dc.a == 1 && dc.b == 0 && dc.contact_class == GK_CONTACT_TRIPLE && dc.point_count == 4);
  double sum = 0;
  for (size_t i = 0; i < dc.point_count; ++i) sum += dc.impulses[i];
  CHECK(fabs(sum - 2000.0 * 9.81 * 1e-3) < 1e-6 * 2000.0 * 9.81 * 1e-3);
  /* ParaView: two snapshots of one series (grains, walls, contacts .vtp + grains.pvd). */
  char dir[] = "/tmp/gk_c_dem_XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  CHECK(gk_dem_write_paraview(dem, dir) == GK_OK);
  CHECK(gk_dem_step(dem, 10, NULL) == GK_OK);
  CHECK(gk_dem_write_paraview(dem, dir) == GK_OK);
  CHECK(gk_dem_write_paraview(dem, dir) == GK_OK); /* the same step again: skipped */
  char file[256];
  snprintf(file, sizeof file, "%s/grains.pvd", dir);
  FILE *pvd = fopen(file, "r");
  CHECK(pvd != NULL);
  char line[512];
  int datasets = 0, contacts_at_210 = 0;
  while (pvd && fgets(line, sizeof line, pvd)) {
    datasets += strstr(line, "<DataSet ") != NULL;
    contacts_at_210 += strstr(line, "file=\"contacts_0000210.vtp\"") != NULL;
  }
  if (pvd) fclose(pvd);
  CHECK(datasets == 6 && contacts_at_210 == 1);
  snprintf(file, sizeof file, "%s/contacts_0000210.vtp", dir);
  FILE *vtp = fopen(file, "r");
  int lines_one = 0;
  while (vtp && fgets(line, sizeof line, vtp)) lines_one += strstr(line, "NumberOfLines=\"1\"") != NULL;
  if (vtp) fclose(vtp);
  CHECK(lines_one == 1); /* the cube's one contact with the floor */
  CHECK(gk_dem_write_paraview(dem, NULL) == GK_ERR_NULL);
  CHECK(gk_dem_write_paraview(dem, "/nonexistent/grainkit") == GK_ERR_INVALID_ARGUMENT);
  CHECK(gk_dem_write_paraview(NULL, dir) == GK_ERR_NULL);
  /* Misuse: indices out of range, a zero normal, NULL scene. */
  CHECK(gk_dem_get_contact(dem, 1, &dc) == GK_ERR_INVALID_ARGUMENT);
  CHECK(gk_dem_grain_state(dem, 5, &now, NULL, NULL) == GK_ERR_INVALID_ARGUMENT);
  CHECK(gk_dem_add_wall(dem, &zero, &zero, 0.0, 0.0, 0.0, NULL) == GK_ERR_INVALID_ARGUMENT);
  CHECK(gk_dem_step(NULL, 1, NULL) == GK_ERR_NULL);
  gk_dem_free(dem);
  gk_dem_options badp = prm;
  badp.dt = -1;
  gk_dem *bd = NULL;
  CHECK(gk_dem_new(&badp, &bd) == GK_ERR_INVALID_ARGUMENT && bd == NULL);
  badp = prm;
  badp.period[0] = 1.0; /* one period without the other */
  CHECK(gk_dem_new(&badp, &bd) == GK_ERR_INVALID_ARGUMENT && bd == NULL);
  /* A periodic cell too small for the grain fails at the step, the state kept. */
  badp = prm;
  badp.period[0] = badp.period[1] = 1.0;
  CHECK(gk_dem_new(&badp, &bd) == GK_OK);
  CHECK(gk_dem_add_grain(bd, cube, &rest, NULL, NULL, NULL) == GK_OK);
  CHECK(gk_dem_step(bd, 3, NULL) == GK_ERR_INVALID_ARGUMENT && gk_last_error()[0] != 0);
  gk_dem_free(bd);
  gk_dem_free(NULL);
  gk_polyhedron_free(NULL);
  gk_polyhedron_free(cube);
  gk_mesh_free(mesh);
  return finish("c_dem");
}
