/* Ownership rules of the C API, checked one by one (and under valgrind by ctest):
 * every _free accepts NULL; a failed constructor sets *out to NULL; a failed call leaves its
 * handles usable; input arrays are copied; a too-small buffer gets GK_ERR_BUFFER_TOO_SMALL,
 * the required count, and no writes; outputs are new handles independent of their inputs.
 * Usage: c_ownership */
#include <grainkit.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

static int failures = 0;
#define CHECK(c)                                               \
  do {                                                         \
    if (!(c)) {                                                \
      fprintf(stderr, "FAIL %s:%d: %s\n", __FILE__, __LINE__, #c); \
      failures++;                                              \
    }                                                          \
  } while (0)

static const double CUBE[24] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1};
static const uint32_t CUBE_T[36] = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                                    2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};

int main(void) {
  /* 1. Every _free takes NULL. */
  gk_mesh_free(NULL);
  gk_cloud_free(NULL);
  gk_polyhedron_free(NULL);
  gk_dem_free(NULL);
  gk_sampler_free(NULL);
  gk_pod_model_free(NULL);
  gk_delaunay_free(NULL);
  gk_sh_free(NULL);

  /* 2. A failed constructor leaves *out NULL (poisoned first). */
  gk_mesh *m = (gk_mesh *)0x1;
  const double nan_xyz[9] = {0, 0, 0, 1, 0, NAN, 0, 1, 0};
  const uint32_t tri[3] = {0, 1, 2}, bad_tri[3] = {0, 1, 9};
  CHECK(gk_mesh_from_arrays(nan_xyz, 3, tri, 1, &m) == GK_ERR_INVALID_ARGUMENT && m == NULL);
  m = (gk_mesh *)0x1;
  CHECK(gk_mesh_from_arrays(CUBE, 8, bad_tri, 1, &m) != GK_OK && m == NULL);
  gk_cloud *c = (gk_cloud *)0x1;
  CHECK(gk_cloud_from_arrays(nan_xyz, 3, &c) == GK_ERR_INVALID_ARGUMENT && c == NULL);
  const double flat[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  CHECK(gk_cloud_from_arrays(flat, 4, &c) == GK_OK);
  gk_delaunay *dt = (gk_delaunay *)0x1;
  CHECK(gk_delaunay_new(c, &dt) == GK_ERR_DEGENERATE && dt == NULL);
  gk_mesh *h = (gk_mesh *)0x1;
  CHECK(gk_cloud_convex_hull(c, &h) == GK_ERR_DEGENERATE && h == NULL);
  gk_cloud_free(c);
  gk_polyhedron *p = (gk_polyhedron *)0x1;
  CHECK(gk_polyhedron_new(NULL, 1.0, &p) == GK_ERR_NULL && p == NULL);
  gk_pod_model *pm = (gk_pod_model *)0x1;
  const double r1[2] = {1, 1}, dirs[6] = {1, 0, 0, 0, 1, 0};
  CHECK(gk_pod_fit(r1, 1, dirs, NULL, 2, &pm) != GK_OK && pm == NULL); /* one grain */
  gk_sampler *s = (gk_sampler *)0x1;
  CHECK(gk_sampler_new(NULL, NULL, 1, &s) == GK_ERR_NULL && s == NULL);
  gk_dem_options dp;
  CHECK(gk_dem_options_default(&dp) == GK_OK);
  dp.dt = -1;
  gk_dem *d = (gk_dem *)0x1;
  CHECK(gk_dem_new(&dp, &d) == GK_ERR_INVALID_ARGUMENT && d == NULL);
  gk_sh *sh = (gk_sh *)0x1;
  CHECK(gk_sh_read("/nonexistent/particle.anm", &sh) == GK_ERR_IO && sh == NULL);

  /* Absurd lengths are refused before the arrays are read (MAX_ARRAY_ELEMENTS). */
  m = (gk_mesh *)0x1;
  CHECK(gk_mesh_from_arrays(CUBE, (size_t)1 << 40, CUBE_T, 12, &m) == GK_ERR_INVALID_ARGUMENT && m == NULL);
  CHECK(strstr(gk_last_error(), "limit") != NULL);
  c = (gk_cloud *)0x1;
  CHECK(gk_cloud_from_arrays(CUBE, (size_t)1 << 40, &c) == GK_ERR_INVALID_ARGUMENT && c == NULL);

  /* 3. Input arrays are copied: changing them afterwards changes nothing. */
  double xyz[24];
  memcpy(xyz, CUBE, sizeof xyz);
  CHECK(gk_mesh_from_arrays(xyz, 8, CUBE_T, 12, &m) == GK_OK);
  for (int i = 0; i < 24; i++) xyz[i] = 1e9;
  gk_mass_properties mp;
  CHECK(gk_mesh_mass_properties(m, &mp) == GK_OK && fabs(mp.volume - 1) < 1e-15);

  /* 4. Two-call buffers: too small is an error with the count, and nothing written. */
  double buf[30];
  for (int i = 0; i < 30; i++) buf[i] = -7;
  size_t n = 0;
  CHECK(gk_mesh_get_vertices(m, NULL, 0, &n) == GK_OK && n == 24);
  n = 0;
  CHECK(gk_mesh_get_vertices(m, buf, 23, &n) == GK_ERR_BUFFER_TOO_SMALL && n == 24);
  int untouched = 1;
  for (int i = 0; i < 30; i++) untouched = untouched && buf[i] == -7;
  CHECK(untouched);
  CHECK(gk_mesh_get_vertices(m, buf, 30, &n) == GK_OK && n == 24 && buf[3] == 1 && buf[24] == -7);

  /* 5. A failed call leaves the handle usable and unchanged. */
  gk_decimate_options o;
  CHECK(gk_decimate_options_default(&o) == GK_OK);
  o.target_fraction = 7; /* outside (0, 1] */
  gk_mesh *dm = (gk_mesh *)0x1;
  CHECK(gk_mesh_decimate(m, &o, NULL, 0, &dm, NULL) == GK_ERR_INVALID_ARGUMENT && dm == NULL);
  CHECK(gk_mesh_mass_properties(m, &mp) == GK_OK && fabs(mp.volume - 1) < 1e-15);
  size_t faces = 0;
  CHECK(gk_mesh_face_count(m, &faces) == GK_OK && faces == 12);

  /* 6. Outputs are new handles: the hull and a polyhedron outlive the mesh they came from. */
  CHECK(gk_mesh_convex_hull(m, &h) == GK_OK && h != m);
  CHECK(gk_polyhedron_new(m, 1000, &p) == GK_OK);
  gk_mesh_free(m);
  CHECK(gk_mesh_mass_properties(h, &mp) == GK_OK && fabs(mp.volume - 1) < 1e-15);
  gk_polyhedron_info info;
  CHECK(gk_polyhedron_get_info(p, &info) == GK_OK && fabs(info.mass - 1000) < 1e-9);
  /* A DEM scene copies the body it is given. */
  dp.dt = 1e-3;
  CHECK(gk_dem_new(&dp, &d) == GK_OK);
  gk_pose pose = {{0, 0, 0}, {1, 0, 0, 0}};
  size_t idx = 99;
  CHECK(gk_dem_add_grain(d, p, &pose, NULL, NULL, &idx) == GK_OK && idx == 0);
  gk_polyhedron_free(p);
  gk_dem_step_result st;
  CHECK(gk_dem_step(d, 2, &st) == GK_OK && st.steps == 2);
  gk_dem_free(d);
  gk_mesh_free(h);

  /* 7. Messages: a failure sets one, a status name exists for every code. */
  CHECK(gk_mesh_read(NULL, &m) == GK_ERR_NULL && strlen(gk_last_error()) > 0);
  for (int code = 0; code <= GK_ERR_CANCELLED; code++) CHECK(strcmp(gk_status_name(code), "unknown status") != 0);
  CHECK(strcmp(gk_status_name(GK_ERR_CANCELLED + 1), "unknown status") == 0);

  if (failures) {
    fprintf(stderr, "%d ownership check(s) failed\n", failures);
    return 1;
  }
  printf("ownership rules: all checks passed\n");
  return 0;
}
