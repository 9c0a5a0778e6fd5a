/* C11 test of the descriptor API: a box, a sampled cube, the KS test, and two populations of
 * boxes described and compared (gk_population_describe, gk_population_ks). */
#include "check.h"

#include <math.h>
#include <string.h>
#include <stdio.h>
#include <stdlib.h>

int main(void) {
  /* A 3 x 2 x 1 box, rotated 30 degrees about z. */
  const double c = cos(M_PI / 6), s = sin(M_PI / 6);
  double xyz[24];
  for (int i = 0; i < 8; ++i) {
    double x = (i & 1) ? 3 : 0, y = (i & 2) ? 2 : 0, z = (i & 4) ? 1 : 0;
    xyz[3 * i] = c * x - s * y;
    xyz[3 * i + 1] = s * x + c * y;
    xyz[3 * i + 2] = z;
  }
  const uint32_t tri[36] = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                            2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  gk_mesh *box = NULL;
  CHECK(gk_mesh_from_arrays(xyz, 8, tri, 12, &box) == GK_OK);
  gk_descriptor_options opts;
  CHECK(gk_descriptor_options_default(&opts) == GK_OK && opts.k == 9 && fabs(opts.epsilon - 0.116) < 1e-15);
  opts.skip_faces = true;
  gk_descriptors d;
  CHECK(gk_mesh_descriptors(box, &opts, &d) == GK_OK);
  CHECK(fabs(d.volume - 6) < 1e-12 && fabs(d.convexity - 1) < 1e-12);
  for (int k = 0; k < 3; ++k) {
    const double want[3] = {3, 2, 1};
    CHECK(fabs(d.dims_obb[k] - want[k]) < 1e-9 && fabs(d.dims_caliper[k] - want[k]) < 1e-9);
  }
  CHECK(fabs(d.flatness - 0.5) < 1e-9 && fabs(d.elongation - 2.0 / 3.0) < 1e-9);
  CHECK(d.large_faces == -1 && isnan(d.zeta_lf));

  /* A sampled cube surface: six large faces. */
  enum { N = 12 };
  static double pts[3 * (N + 1) * (N + 1) * (N + 1)];
  size_t n = 0;
  for (int i = 0; i <= N; ++i)
    for (int j = 0; j <= N; ++j)
      for (int k = 0; k <= N; ++k)
        if (i == 0 || j == 0 || k == 0 || i == N || j == N || k == N) {
          pts[3 * n] = (double)i / N;
          pts[3 * n + 1] = (double)j / N;
          pts[3 * n + 2] = (double)k / N;
          n++;
        }
  double *normals = malloc(3 * n * sizeof(double)), *sigma = malloc(n * sizeof(double));
  int32_t *labels = malloc(n * sizeof(int32_t));
  uint8_t *classes = malloc(n);
  size_t large = 0;
  double zeta = 0;
  gk_descriptor_options_default(&opts);
  opts.large_face_points = 20;
  CHECK(gk_points_local_features(pts, n, NULL, &opts, normals, sigma, labels, classes, &large, &zeta) == GK_OK);
  CHECK(large == 6 && zeta > 0.3);
  CHECK(gk_points_local_features(pts, n, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL) == GK_OK);

  /* KS: identical samples, then shifted ones (scipy ks_2samp: D = 0.5, p = 0.474025974025974). */
  const double a[6] = {1, 2, 3, 4, 5, 6}, b[6] = {4, 5, 6, 7, 8, 9};
  double D = -1, p = -1;
  bool exact = false;
  CHECK(gk_ks_2samp(a, 6, a, 6, &D, &p, &exact) == GK_OK && D == 0 && p == 1 && exact);
  CHECK(gk_ks_2samp(a, 6, b, 6, &D, &p, NULL) == GK_OK && fabs(D - 0.5) < 1e-15);
  CHECK(fabs(p - 0.474025974025974) < 1e-12);
  CHECK(gk_ks_2samp(a, 0, b, 6, &D, &p, NULL) == GK_ERR_INVALID_ARGUMENT);
  CHECK(gk_mesh_descriptors(NULL, NULL, &d) == GK_ERR_NULL);

  /* Populations: six boxes of 1-6 and six of 20-25 in length (the box above scaled). */
  gk_mesh *small[6], *big[6];
  for (int m = 0; m < 6; ++m) {
    double sx[24], lx[24];
    for (int i = 0; i < 24; ++i) {
      sx[i] = xyz[i] * (i % 3 == 2 ? 1.0 : (1.0 + m) / 3.0);
      lx[i] = xyz[i] * (i % 3 == 2 ? 1.0 : (20.0 + m) / 3.0);
    }
    CHECK(gk_mesh_from_arrays(sx, 8, tri, 12, &small[m]) == GK_OK);
    CHECK(gk_mesh_from_arrays(lx, 8, tri, 12, &big[m]) == GK_OK);
  }
  const gk_mesh *const *pa = (const gk_mesh *const *)small, *const *pb = (const gk_mesh *const *)big;
  opts.skip_faces = true;
  gk_descriptors each[6];
  CHECK(gk_population_describe(pa, 6, &opts, each) == GK_OK);
  for (int m = 0; m < 6; ++m) {
    CHECK(gk_mesh_descriptors(small[m], &opts, &d) == GK_OK);
    CHECK(each[m].volume == d.volume && each[m].sphericity == d.sphericity);
  }
  size_t rows = 0;
  CHECK(gk_population_ks(pa, 6, pb, 6, &opts, NULL, 0, &rows) == GK_OK && rows >= 1 && rows <= GK_KS_ROWS_MAX);
  gk_ks_row table[GK_KS_ROWS_MAX];
  CHECK(gk_population_ks(pa, 6, pb, 6, &opts, table, 1, &rows) == GK_ERR_BUFFER_TOO_SMALL);
  CHECK(gk_population_ks(pa, 6, pb, 6, &opts, table, GK_KS_ROWS_MAX, &rows) == GK_OK);
  int volumes = 0;
  for (size_t r = 0; r < rows; ++r) {
    CHECK(table[r].n_a == 6 && table[r].n_b == 6 && strcmp(table[r].descriptor, "large_faces") != 0);
    if (strcmp(table[r].descriptor, "volume") == 0) {
      /* Complete separation: D = 1, exact two-sided p = 2 / C(12, 6) (scipy: 0.0021645). */
      CHECK(table[r].statistic == 1.0 && fabs(table[r].pvalue - 2.0 / 924.0) < 1e-12);
      volumes++;
    }
  }
  CHECK(volumes == 1);
  /* Bad options are the library's error; a NULL member is named. */
  gk_descriptor_options bad = opts;
  bad.k = 2;
  CHECK(gk_population_ks(pa, 6, pb, 6, &bad, table, GK_KS_ROWS_MAX, &rows) == GK_ERR_INVALID_ARGUMENT);
  const gk_mesh *holes[2] = {small[0], NULL};
  CHECK(gk_population_describe(holes, 2, &opts, each) == GK_ERR_NULL);
  for (int m = 0; m < 6; ++m) {
    gk_mesh_free(small[m]);
    gk_mesh_free(big[m]);
  }

  free(normals);
  free(sigma);
  free(labels);
  free(classes);
  gk_mesh_free(box);
  return finish("c_descriptors");
}
