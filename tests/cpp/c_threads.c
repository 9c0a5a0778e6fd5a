/* Concurrency: 8 threads run the main entry points at once, each on its own handles (hull,
 * mass, descriptors, decimation, subdivision, Hausdorff, polyhedron contact, POD fit,
 * sampler), and read-only calls on shared handles (a mesh and a sampler). Every result must
 * be bit-identical to the same work done on one thread first. ctest also runs it under
 * valgrind's helgrind-free memcheck; see docs/reliability.md for the data-race tools.
 * Usage: c_threads */
#include <grainkit.h>

#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#define THREADS 8
#define POINTS 400
#define DIRS 60
#define GRAINS 12

typedef struct {
  double values[64];
  double radii[3 * DIRS];
  size_t n;
  int ok;
} result;

static gk_mesh *shared_mesh;
static gk_sampler *shared_sampler;

static uint64_t next(uint64_t *s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return *s >> 11;
}

static double unit(uint64_t *s) { return (double)next(s) / 9007199254740992.0; }

static void push(result *r, double v) {
  if (r->n < 64) r->values[r->n++] = v;
}

/* The work of thread t; every status must be GK_OK. */
static void work(int t, result *r) {
  memset(r, 0, sizeof *r);
  r->ok = 1;
  uint64_t s = 1000 + (uint64_t)t;
  double xyz[3 * POINTS];
  for (int i = 0; i < POINTS; i++) {
    double u = 2 * unit(&s) - 1, phi = 6.283185307179586 * unit(&s), q = sqrt(1 - u * u);
    xyz[3 * i] = (10 + t) * q * cos(phi);
    xyz[3 * i + 1] = 8 * q * sin(phi);
    xyz[3 * i + 2] = 5 * u;
  }
  gk_cloud *c = NULL;
  gk_mesh *hull = NULL, *dec = NULL, *sub = NULL;
  gk_polyhedron *p = NULL;
  gk_pod_model *pod = NULL;
  gk_sampler *smp = NULL;
#define OK(x)                                                              \
  do {                                                                     \
    if ((x) != GK_OK && r->ok) {                                           \
      fprintf(stderr, "thread %d line %d: %s\n", t, __LINE__, gk_last_error()); \
      r->ok = 0;                                                           \
    }                                                                      \
  } while (0)
  OK(gk_cloud_from_arrays(xyz, POINTS, &c));
  OK(gk_cloud_convex_hull(c, &hull));
  gk_mass_properties mp;
  OK(gk_mesh_mass_properties(hull, &mp));
  push(r, mp.volume);
  push(r, mp.principal_moments[0]);
  gk_descriptors d;
  OK(gk_mesh_descriptors(hull, NULL, &d));
  push(r, d.sphericity);
  push(r, d.flatness);
  push(r, (double)d.large_faces);
  gk_decimate_result dr;
  gk_decimate_options dopt;
  OK(gk_decimate_options_default(&dopt));
  dopt.target_faces = 40;
  OK(gk_mesh_decimate(hull, &dopt, NULL, 0, &dec, &dr));
  push(r, (double)dr.faces);
  OK(gk_mesh_subdivide_loop(dec ? dec : hull, 1, &sub));
  gk_hausdorff_result hr;
  OK(gk_hausdorff(dec ? dec : hull, hull, 200, 7, &hr));
  push(r, hr.symmetric);
  OK(gk_mesh_mass_properties(sub ? sub : hull, &mp));
  push(r, mp.volume);
  OK(gk_polyhedron_new(hull, 2700, &p));
  gk_pose a = {{0, 0, 0}, {1, 0, 0, 0}}, b = {{2 * (10 + t) + 0.1, 0.3, 0}, {1, 0, 0, 0}};
  gk_contact k;
  OK(gk_contact_polyhedra(p, &a, p, &b, 1.0, &k));
  push(r, k.gap);
  push(r, (double)k.point_count);
  /* A POD of GRAINS ellipsoids and a sampler. */
  double dirs[3 * DIRS], w[DIRS], radii[GRAINS * DIRS];
  OK(gk_sphere_directions(DIRS, dirs, w));
  for (int g = 0; g < GRAINS; g++) {
    double ax = 10 * (0.8 + 0.4 * unit(&s)), ay = 8 * (0.8 + 0.4 * unit(&s)), az = 5 * (0.8 + 0.4 * unit(&s));
    for (int j = 0; j < DIRS; j++) {
      const double *x = &dirs[3 * j];
      radii[g * DIRS + j] = 1 / sqrt(x[0] * x[0] / (ax * ax) + x[1] * x[1] / (ay * ay) + x[2] * x[2] / (az * az));
    }
  }
  OK(gk_pod_fit(radii, GRAINS, dirs, w, DIRS, &pod));
  double eps = 0;
  OK(gk_pod_epsilon(pod, 2, &eps));
  push(r, eps);
  OK(gk_sampler_new(pod, NULL, (uint64_t)t, &smp));
  OK(gk_sampler_draw(smp, 0, 2, r->radii, NULL));
  /* Read-only calls on the shared handles. */
  OK(gk_mesh_mass_properties(shared_mesh, &mp));
  push(r, mp.volume);
  OK(gk_mesh_descriptors(shared_mesh, NULL, &d));
  push(r, d.convexity);
  OK(gk_hausdorff(shared_mesh, hull, 100, 3, &hr));
  push(r, hr.symmetric);
  OK(gk_sampler_draw(shared_sampler, (uint64_t)t, 1, r->radii + 2 * DIRS, NULL));
#undef OK
  gk_sampler_free(smp);
  gk_pod_model_free(pod);
  gk_polyhedron_free(p);
  gk_mesh_free(sub);
  gk_mesh_free(dec);
  gk_mesh_free(hull);
  gk_cloud_free(c);
}

static result seq[THREADS], par[THREADS];

static void *thread_main(void *arg) {
  int t = (int)(intptr_t)arg;
  work(t, &par[t]);
  return NULL;
}

int main(void) {
  /* Shared handles: a sphere-like hull and a sampler of a small model. */
  double xyz[3 * POINTS];
  uint64_t s = 42;
  for (int i = 0; i < POINTS; i++) {
    double u = 2 * unit(&s) - 1, phi = 6.283185307179586 * unit(&s), q = sqrt(1 - u * u);
    xyz[3 * i] = 7 * q * cos(phi);
    xyz[3 * i + 1] = 7 * q * sin(phi);
    xyz[3 * i + 2] = 7 * u;
  }
  gk_cloud *c = NULL;
  if (gk_cloud_from_arrays(xyz, POINTS, &c) != GK_OK || gk_cloud_convex_hull(c, &shared_mesh) != GK_OK) {
    fprintf(stderr, "setup: %s\n", gk_last_error());
    return 1;
  }
  gk_cloud_free(c);
  double dirs[3 * DIRS], w[DIRS], radii[4 * DIRS];
  gk_sphere_directions(DIRS, dirs, w);
  for (int g = 0; g < 4; g++)
    for (int j = 0; j < DIRS; j++) radii[g * DIRS + j] = 5 + g + dirs[3 * j] * dirs[3 * j] * (1 + g);
  gk_pod_model *pod = NULL;
  if (gk_pod_fit(radii, 4, dirs, w, DIRS, &pod) != GK_OK || gk_sampler_new(pod, NULL, 9, &shared_sampler) != GK_OK) {
    fprintf(stderr, "setup: %s\n", gk_last_error());
    return 1;
  }

  for (int t = 0; t < THREADS; t++) work(t, &seq[t]);
  pthread_t th[THREADS];
  for (int t = 0; t < THREADS; t++) pthread_create(&th[t], NULL, thread_main, (void *)(intptr_t)t);
  for (int t = 0; t < THREADS; t++) pthread_join(th[t], NULL);

  int failures = 0;
  for (int t = 0; t < THREADS; t++) {
    if (!seq[t].ok || !par[t].ok) {
      fprintf(stderr, "FAIL thread %d: a call failed\n", t);
      failures++;
    } else if (seq[t].n != par[t].n || memcmp(seq[t].values, par[t].values, sizeof seq[t].values) != 0 ||
               memcmp(seq[t].radii, par[t].radii, sizeof seq[t].radii) != 0) {
      fprintf(stderr, "FAIL thread %d: results differ from the sequential run\n", t);
      failures++;
    }
  }
  gk_sampler_free(shared_sampler);
  gk_pod_model_free(pod);
  gk_mesh_free(shared_mesh);
  if (failures) return 1;
  printf("%d threads: every result bit-identical to the sequential run (%zu values + %d radii each)\n", THREADS,
         seq[0].n, 3 * DIRS);
  return 0;
}
