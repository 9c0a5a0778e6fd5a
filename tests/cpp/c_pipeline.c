/* C11 test of gk_pipeline_run, the whole chain as one library call, on closed grain meshes
 * (tests/data/frozen_grains): every part it hands out agrees with the library's separate
 * calls on the same data (k is the fewest modes with ε(k) ≤ 5 % of the model it returns; its
 * KS table is gk_population_ks of its own scanned-at-k and generated meshes), the compression
 * passes the energy audit and ends with both plates carrying the force, the deck of its
 * initial state holds every grain and both plates, and the stages are seen in order. A
 * callback cancels the run; bad options are refused. Usage: c_pipeline MESH... */
#include "check.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  int events;
  int out_of_order;
  uint32_t last_stage;
  uint64_t dem_steps;
  uint32_t cancel_at; /* a GK_PIPELINE_STAGE_ value, or 99: never */
} watch;

static int32_t on_event(const gk_pipeline_event *e, void *user) {
  watch *w = (watch *)user;
  if (w->events > 0 && e->stage < w->last_stage) w->out_of_order++;
  w->events++;
  w->last_stage = e->stage;
  if (e->step > 0) w->dem_steps = e->step;
  return e->stage == w->cancel_at;
}

/* Occurrences of `needle` in a text file. */
static int count_in_file(const char *file, const char *needle) {
  FILE *f = fopen(file, "r");
  if (!f) return -1;
  char line[4096];
  int n = 0;
  while (fgets(line, sizeof line, f)) {
    if (strstr(line, needle)) n++;
  }
  fclose(f);
  return n;
}

int main(int argc, char **argv) {
  if (argc < 4) {
    fprintf(stderr, "usage: c_pipeline MESH MESH MESH...\n");
    return 2;
  }
  size_t n = (size_t)(argc - 1);
  gk_mesh **meshes = calloc(n, sizeof *meshes);
  for (size_t i = 0; i < n; i++) CHECK(gk_mesh_read(argv[i + 1], &meshes[i]) == GK_OK);

  gk_pipeline_options o;
  CHECK(gk_pipeline_options_default(&o) == GK_OK);
  CHECK(o.directions == 800 && o.error_level == 0.05 && o.dem_grains == 40 && o.generated == 0);
  CHECK(o.compare_generators != 0 && o.compression.max_time == 3.0);
  o.directions = 400;
  /* 16 grains: fewer make a sparse layer in the smallest periodic cell, which rearranges
   * under the plate past the time limit. */
  o.generated = 16;
  o.dem_grains = 16;
  o.compare_generators = 0;
  o.compression.progress_every = 50;

  watch w = {0, 0, 0, 0, 99};
  gk_pipeline *p = NULL;
  CHECK(gk_pipeline_run(NULL, 0, (const gk_mesh *const *)meshes, n, &o, on_event, &w, &p) == GK_OK);
  CHECK(p != NULL);
  /* Six stages started (the generators' comparison was not asked for), in order, then DEM
   * steps. */
  CHECK(w.out_of_order == 0 && w.last_stage == GK_PIPELINE_STAGE_DEM && w.dem_steps > 0);

  gk_pipeline_result r;
  CHECK(gk_pipeline_info(p, &r) == GK_OK);
  printf("pipeline: %zu grains, k = %zu (ε %.4f), %zu generated, %zu DEM grains: ρ %.3f, z1 %.2f, "
         "%s at t = %.3f s, %zu warnings\n",
         r.grains, r.modes, r.epsilon_k, r.generated, r.dem_grains, r.compression.last.solid_fraction,
         r.compression.last.z[0], r.compression.equilibrium ? "equilibrium" : "time limit",
         r.compression.time, r.warnings);
  CHECK(r.inputs == n && r.skipped == 0 && r.grains == n && r.directions == 400);
  CHECK(r.generated == 16 && r.dem_grains + r.unmeshed == 16 && r.dem_grains >= 2);
  CHECK(r.compression.grains == r.dem_grains);

  /* k is the fewest modes with ε(k) ≤ 5 % of the model handed out. */
  gk_pod_model *model = NULL;
  CHECK(gk_pipeline_model(p, &model) == GK_OK);
  size_t grains = 0, directions = 0;
  double delta1 = 0.0, eps_k = 1.0, eps_before = 0.0;
  CHECK(gk_pod_info(model, &grains, &directions, NULL, &delta1) == GK_OK);
  CHECK(grains == n && directions == 400 && delta1 == r.delta1);
  CHECK(gk_pod_epsilon(model, r.modes, &eps_k) == GK_OK && eps_k == r.epsilon_k && eps_k <= 0.05);
  CHECK(r.modes == 1 || (gk_pod_epsilon(model, r.modes - 1, &eps_before) == GK_OK && eps_before > 0.05));

  /* Its KS table is gk_population_ks of its own meshes. */
  size_t n_k = 0, n_gen = 0;
  CHECK(gk_pipeline_mesh_count(p, GK_PIPELINE_SCANNED_K, &n_k) == GK_OK && n_k == n);
  CHECK(gk_pipeline_mesh_count(p, GK_PIPELINE_GENERATED, &n_gen) == GK_OK && n_gen == 16);
  gk_mesh **a = calloc(n_k, sizeof *a), **b = calloc(n_gen, sizeof *b);
  for (size_t i = 0; i < n_k; i++) CHECK(gk_pipeline_mesh(p, GK_PIPELINE_SCANNED_K, i, &a[i]) == GK_OK);
  for (size_t i = 0; i < n_gen; i++) CHECK(gk_pipeline_mesh(p, GK_PIPELINE_GENERATED, i, &b[i]) == GK_OK);
  gk_ks_row mine[GK_KS_ROWS_MAX], again[GK_KS_ROWS_MAX];
  size_t rows = 0, rows_again = 0;
  CHECK(gk_pipeline_ks(p, 0, NULL, 0, &rows) == GK_OK && rows == GK_KS_ROWS_MAX);
  CHECK(gk_pipeline_ks(p, 0, mine, GK_KS_ROWS_MAX, &rows) == GK_OK);
  CHECK(gk_population_ks((const gk_mesh *const *)a, n_k, (const gk_mesh *const *)b, n_gen, NULL, again,
                         GK_KS_ROWS_MAX, &rows_again) == GK_OK);
  CHECK(rows_again == rows);
  for (size_t i = 0; i < rows && i < rows_again; i++) {
    CHECK(strcmp(mine[i].descriptor, again[i].descriptor) == 0);
    CHECK(mine[i].statistic == again[i].statistic && mine[i].pvalue == again[i].pvalue);
  }
  for (size_t i = 0; i < n_k; i++) gk_mesh_free(a[i]);
  for (size_t i = 0; i < n_gen; i++) gk_mesh_free(b[i]);
  free(a);
  free(b);
  /* Past the end: an error and NULL. */
  gk_mesh *none = (gk_mesh *)&o;
  CHECK(gk_pipeline_mesh(p, GK_PIPELINE_GENERATED, n_gen, &none) == GK_ERR_INVALID_ARGUMENT && none == NULL);
  CHECK(gk_pipeline_mesh(p, 42, 0, &none) == GK_ERR_INVALID_ARGUMENT && none == NULL);

  /* The compression: the energy audit holds; at equilibrium both plates carry the force. */
  const gk_compression_result *c = &r.compression;
  CHECK(c->energy_excess <= 1e-9 * c->energy_budget);
  CHECK(c->equilibrium);
  CHECK(fabs(c->wall_forces[0] - c->force) <= 0.02 * c->force);
  CHECK(fabs(c->wall_forces[1] - c->force) <= 0.02 * c->force);
  CHECK(c->last.solid_fraction > 0.3 && c->last.solid_fraction < 0.74);

  /* The scenes: the grains, then the two plates. */
  gk_dem *initial = NULL, *final_scene = NULL;
  CHECK(gk_pipeline_scene(p, 1, &initial) == GK_OK && initial != NULL);
  CHECK(gk_pipeline_scene(p, 0, &final_scene) == GK_OK && final_scene != NULL);
  gk_dem_free(initial);
  gk_dem_free(final_scene);

  /* The deck of the initial state: every grain and both plates in BODIES.DAT. */
  char datbox[] = "c_pipeline_deck/DATBOX";
  CHECK(gk_pipeline_export_lmgc90(p, datbox) == GK_OK);
  CHECK(count_in_file("c_pipeline_deck/DATBOX/BODIES.DAT", "$bdyty") == (int)r.dem_grains + 2);

  /* The warnings, two-call. */
  for (size_t i = 0; i < r.warnings; i++) {
    size_t len = 0;
    CHECK(gk_pipeline_warning(p, i, NULL, 0, &len) == GK_OK && len > 1);
    char *text = malloc(len);
    CHECK(gk_pipeline_warning(p, i, text, len, &len) == GK_OK && strlen(text) + 1 == len);
    printf("  warning: %s\n", text);
    free(text);
  }
  size_t len = 0;
  CHECK(gk_pipeline_warning(p, r.warnings, NULL, 0, &len) == GK_ERR_INVALID_ARGUMENT);
  gk_pod_model_free(model);
  gk_pipeline_free(p);

  /* A callback that cancels as the meshing stage starts: the run stops, nothing is made. */
  watch stop = {0, 0, 0, 0, GK_PIPELINE_STAGE_MESHING};
  gk_pipeline *q = (gk_pipeline *)&o;
  CHECK(gk_pipeline_run(NULL, 0, (const gk_mesh *const *)meshes, n, &o, on_event, &stop, &q) ==
        GK_ERR_CANCELLED);
  CHECK(q == NULL && stop.last_stage == GK_PIPELINE_STAGE_MESHING && stop.dem_steps == 0);

  /* Bad options and arguments: refused, named, nothing made. */
  gk_pipeline_options bad = o;
  bad.compression.section = 0.05;
  CHECK(gk_pipeline_run(NULL, 0, (const gk_mesh *const *)meshes, n, &bad, NULL, NULL, &q) ==
        GK_ERR_INVALID_ARGUMENT);
  CHECK(q == NULL && strstr(gk_last_error(), "section") != NULL);
  bad = o;
  bad.error_level = 1.5;
  CHECK(gk_pipeline_run(NULL, 0, (const gk_mesh *const *)meshes, n, &bad, NULL, NULL, &q) ==
        GK_ERR_INVALID_ARGUMENT);
  CHECK(strstr(gk_last_error(), "error_level") != NULL);
  CHECK(gk_pipeline_run(NULL, 0, (const gk_mesh *const *)meshes, 2, &o, NULL, NULL, &q) ==
        GK_ERR_INVALID_ARGUMENT);
  CHECK(strstr(gk_last_error(), "at least 3") != NULL);
  CHECK(gk_pipeline_run(NULL, 3, NULL, 0, &o, NULL, NULL, &q) == GK_ERR_NULL);
  CHECK(gk_pipeline_info(NULL, &r) == GK_ERR_NULL);
  gk_pipeline_free(NULL);

  for (size_t i = 0; i < n; i++) gk_mesh_free(meshes[i]);
  free(meshes);
  return finish("c_pipeline");
}
