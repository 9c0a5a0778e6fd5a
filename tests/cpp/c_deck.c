/* C11 test of the LMGC90 deck and deposition protocols: the reference deck LMGC90's own
 * pre-processor wrote (tests/data/lmgc90-datbox), run by gk_lmgc90_run and by gk_lmgc90_read
 * + gk_dem_step, reaches the upper plate's height LMGC90 printed for the same 2000 steps
 * (run_golden.out), with LMGC90's 11 grain-plate contact points, under the energy audit; the
 * progress callback sees every step and cancels. Then gk_compression_deposit: the initial
 * state of the compression test, its cell at the paper's stress, grains between the plates,
 * and gk_dem_packing on it; misuse. Usage: c_deck DATA_DIR */
#include "check.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* LMGC90 (run_golden.py: dt 1e-4, θ 0.5, NLGS 1.666e-5): the upper plate's centre from step
 * 500 on; the plate's contact face is its half-thickness (axe3 = 5e-3 m) below. */
static const double LMGC90_TOP_CENTRE = 0.024999940684864146;
static const double PLATE_HALF_THICKNESS = 5e-3;

typedef struct {
  uint64_t seen;
  uint64_t stop_at;
  int wrong_points;
  double max_excess_seen;
} watch;

static int32_t on_step(const gk_lmgc90_sample *s, void *user) {
  watch *w = (watch *)user;
  w->seen++;
  if (s->step != w->seen) w->wrong_points++;
  /* LMGC90 counts 11 PRPLx points (cube-floor 4, cube-plate 4, tetrahedron-floor 3). */
  if (s->step >= 500 && (s->grain_wall_points != 11 || s->grain_grain_points != 0)) w->wrong_points++;
  return w->stop_at != 0 && s->step >= w->stop_at;
}

static const double cube_xyz[24] = {-5, -5, -5, 5, -5, -5, 5, 5, -5, -5, 5, -5,
                                    -5, -5, 5,  5, -5, 5,  5, 5, 5,  -5, 5, 5};
static const uint32_t cube_tri[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                      1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: c_deck DATA_DIR\n");
    return 2;
  }
  char datbox[4096];
  snprintf(datbox, sizeof datbox, "%s/lmgc90-datbox/DATBOX", argv[1]);

  gk_lmgc90_options settings;
  CHECK(gk_lmgc90_options_default(&settings) == GK_OK);
  CHECK(settings.dt == 1e-4 && settings.theta == 0.5 && settings.contact_points == GK_POINTS_GRAINKIT);

  /* The whole run, watched. */
  watch w = {0, 0, 0, 0.0};
  gk_lmgc90_result r;
  gk_dem *ran = NULL;
  CHECK(gk_lmgc90_run(datbox, NULL, &settings, 2000, on_step, &w, &r, &ran) == GK_OK && ran != NULL);
  CHECK(w.seen == 2000 && w.wrong_points == 0);
  CHECK(r.bodies == 4 && r.grains == 2 && r.walls == 2 && r.steps == 2000);
  CHECK(fabs(r.time - 0.2) < 1e-12);
  /* The energy audit: no kinetic energy beyond the work done on the bodies. */
  CHECK(r.energy_excess <= 1e-12 && r.external_work > 0.0);
  CHECK(r.contact_points_per_step > 10.0 && r.seconds >= 0.0);
  double origin[3];
  CHECK(gk_dem_wall_state(ran, 1, &origin, NULL, NULL) == GK_OK);
  double top = origin[2] + PLATE_HALF_THICKNESS;
  /* grainkit's plate rests 1.7e-7 m below LMGC90's (the two solvers' residual overlaps at
   * rest under the plate's weight) after a 15 mm fall; the run is deterministic, so the bound
   * is the measured gap with a margin: 3e-7 m. */
  CHECK(fabs(top - LMGC90_TOP_CENTRE) < 3e-7);
  printf("upper plate centre %.12f m (LMGC90 %.12f), %.1f contact points per step\n", top,
         LMGC90_TOP_CENTRE, r.contact_points_per_step);

  /* The same deck read and stepped by hand reaches the same state. */
  gk_dem *read = NULL;
  CHECK(gk_lmgc90_read(datbox, NULL, NULL, &read) == GK_OK && read != NULL);
  size_t grains = 0, walls = 0;
  CHECK(gk_dem_counts(read, &grains, &walls, NULL) == GK_OK && grains == 2 && walls == 2);
  gk_dem_step_result st;
  CHECK(gk_dem_step(read, 2000, &st) == GK_OK && st.steps == 2000);
  double again[3];
  CHECK(gk_dem_wall_state(read, 1, &again, NULL, NULL) == GK_OK);
  CHECK(again[2] == origin[2]);
  gk_dem_free(read);
  gk_dem_free(ran);

  /* Cancelled at step 5: the run stops there and gives no scene. */
  watch stop = {0, 5, 0, 0.0};
  gk_dem *none = (gk_dem *)&stop;
  CHECK(gk_lmgc90_run(datbox, NULL, NULL, 100, on_step, &stop, &r, &none) == GK_ERR_CANCELLED);
  CHECK(none == NULL && stop.seen == 5 && strstr(gk_last_error(), "step 5") != NULL);

  /* A deck that is not there; a bad setting. */
  CHECK(gk_lmgc90_read("/nonexistent/DATBOX", NULL, NULL, &read) != GK_OK && read == NULL);
  CHECK(gk_lmgc90_run(datbox, NULL, NULL, 1, NULL, NULL, NULL, NULL) == GK_ERR_NULL);
  gk_lmgc90_options bad = settings;
  bad.contact_points = 7;
  CHECK(gk_lmgc90_read(datbox, NULL, &bad, &read) == GK_ERR_INVALID_ARGUMENT && read == NULL);
  bad = settings;
  bad.period[0] = 0.1;
  CHECK(gk_lmgc90_read(datbox, NULL, &bad, &read) == GK_ERR_INVALID_ARGUMENT && read == NULL);
  bad = settings;
  bad.dt = 0.0;
  CHECK(gk_lmgc90_run(datbox, NULL, &bad, 1, NULL, NULL, &r, NULL) == GK_ERR_INVALID_ARGUMENT);

  /* The compression test's initial state: six 10 mm cubes (meshes in mm). */
  gk_mesh *mesh = NULL;
  CHECK(gk_mesh_from_arrays(cube_xyz, 8, cube_tri, 12, &mesh) == GK_OK);
  gk_polyhedron *cube = NULL;
  CHECK(gk_grain_prepare(mesh, NULL, &cube) == GK_OK);
  const gk_polyhedron *six[6] = {cube, cube, cube, cube, cube, cube};
  gk_compression_options o;
  CHECK(gk_compression_options_default(&o) == GK_OK);
  gk_deposition_result d;
  gk_dem *dep = NULL;
  CHECK(gk_compression_deposit(six, 6, &o, &d, &dep) == GK_OK && dep != NULL);
  CHECK(d.grains == 6 && d.settled && d.steps > 0 && d.section > 0.0);
  /* Ouhbi et al. (2017)'s stress: 500 N on 0.3 m x 0.3 m. */
  CHECK(fabs(d.force - 500.0 * d.section * d.section / 0.09) < 1e-9 * d.force);
  /* The cube's volume-equivalent diameter: (6 V / π)^(1/3). */
  CHECK(fabs(d.mean_diameter - cbrt(6e-6 / 3.14159265358979323846)) < 1e-12);
  /* The upper plate's mass M = F T²/2H0 with T = 1.2 s. */
  CHECK(fabs(d.plate_mass - d.force * o.compression_time * o.compression_time / (2.0 * d.height)) <
        1e-9 * d.plate_mass);
  CHECK(d.sphere_solid_fraction > 0.0 && d.sphere_solid_fraction < 0.74);
  CHECK(gk_dem_counts(dep, &grains, &walls, NULL) == GK_OK && grains == 6 && walls == 2);
  double floor_origin[3], plate_origin[3];
  CHECK(gk_dem_wall_state(dep, 0, &floor_origin, NULL, NULL) == GK_OK);
  CHECK(gk_dem_wall_state(dep, 1, &plate_origin, NULL, NULL) == GK_OK);
  CHECK(fabs(plate_origin[2] - floor_origin[2] - d.height) < 1e-12);
  for (size_t i = 0; i < grains; ++i) {
    gk_pose p;
    CHECK(gk_dem_grain_state(dep, i, &p, NULL, NULL) == GK_OK);
    /* Centre at least the cube's half-side above the floor and below the plate. */
    CHECK(p.position[2] > floor_origin[2] + 0.005 - 1e-6 && p.position[2] < plate_origin[2] - 0.005 + 1e-6);
  }
  gk_packing pk;
  CHECK(gk_dem_packing(dep, &pk) == GK_OK);
  /* Six cubes of 1 cm³ in the section times the height between the plates. */
  CHECK(fabs(pk.solid_fraction - 6e-6 / (d.section * d.section * d.height)) < 1e-9);
  CHECK(gk_dem_step(dep, 10, &st) == GK_OK && st.steps == 10);
  gk_dem_free(dep);

  /* Packing statistics need the two plates; deposition needs grains and an out pointer. */
  gk_dem_options params;
  CHECK(gk_dem_options_default(&params) == GK_OK);
  gk_dem *empty = NULL;
  CHECK(gk_dem_new(&params, &empty) == GK_OK);
  CHECK(gk_dem_packing(empty, &pk) == GK_ERR_INVALID_ARGUMENT);
  gk_dem_free(empty);
  CHECK(gk_compression_deposit(six, 0, &o, &d, &dep) == GK_ERR_INVALID_ARGUMENT && dep == NULL);
  CHECK(gk_compression_deposit(six, 6, &o, &d, NULL) == GK_ERR_NULL);

  gk_polyhedron_free(cube);
  gk_mesh_free(mesh);
  return finish("c_deck");
}
