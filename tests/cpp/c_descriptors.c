/* C11 test of the descriptor API: a box, a sampled cube, and the KS test. */
#include "check.h"

#include <math.h>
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

  free(normals);
  free(sigma);
  free(labels);
  free(classes);
  gk_mesh_free(box);
  return finish("c_descriptors");
}
