/* C11 test of the POD API: fit, info, epsilon, reconstruct, project, save/load, misuse. */
#include "check.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { N = 30, D = 100 };

int main(void) {
  /* Directions on a golden spiral; grains = 5 + a cos-shaped mode with amplitude a_i. */
  static double dirs[3 * D], radii[N * D];
  for (int j = 0; j < D; ++j) {
    double z = 1.0 - (2.0 * j + 1) / D, r = sqrt(1 - z * z), t = 2.399963229728653 * j;
    dirs[3 * j] = r * cos(t);
    dirs[3 * j + 1] = r * sin(t);
    dirs[3 * j + 2] = z;
  }
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < D; ++j) radii[i * D + j] = 5.0 + 0.1 * (i - N / 2) * dirs[3 * j + 2];
  gk_pod_model *m = NULL;
  CHECK(gk_pod_fit(radii, N, dirs, NULL, D, &m) == GK_OK);
  size_t n = 0, d = 0, r = 0;
  double delta1 = 0, eps = -1;
  CHECK(gk_pod_info(m, &n, &d, &r, &delta1) == GK_OK && n == N && d == D && r == N && delta1 > 0);
  CHECK(gk_pod_epsilon(m, 1, &eps) == GK_OK && eps < 1e-20); /* one mode carries everything */
  CHECK(gk_pod_epsilon(m, 0, &eps) == GK_OK && eps == 1.0);
  size_t count = 0;
  CHECK(gk_pod_singular_values(m, NULL, 0, &count) == GK_OK && count == N);
  static double rec[D], coef[N];
  CHECK(gk_pod_reconstruct(m, 7, 1, rec) == GK_OK);
  double err = 0;
  for (int j = 0; j < D; ++j) err = fmax(err, fabs(rec[j] - radii[7 * D + j]));
  CHECK(err < 1e-12);
  CHECK(gk_pod_project(m, radii + 7 * D, coef) == GK_OK);
  CHECK(gk_pod_save(m, "c_pod.gkpod") == GK_OK);
  gk_pod_model *back = NULL;
  CHECK(gk_pod_load("c_pod.gkpod", &back) == GK_OK);
  double eps2 = -1;
  CHECK(gk_pod_epsilon(back, 1, &eps2) == GK_OK && eps2 < 1e-20);
  /* Misuse. */
  gk_pod_model *bad = (gk_pod_model *)0x1;
  CHECK(gk_pod_fit(radii, 1, dirs, NULL, D, &bad) == GK_ERR_INVALID_ARGUMENT && bad == NULL);
  CHECK(gk_pod_reconstruct(m, N, 1, rec) == GK_ERR_INVALID_ARGUMENT);
  CHECK(gk_pod_reconstruct(m, 0, 1, NULL) == GK_ERR_NULL);
  FILE *f = fopen("c_pod.gkpod", "r+b");
  fseek(f, 100, SEEK_SET);
  fputc(0x55, f);
  fclose(f);
  CHECK(gk_pod_load("c_pod.gkpod", &bad) == GK_ERR_PARSE && strstr(gk_last_error(), "checksum") != NULL);
  CHECK(gk_pod_load("/nonexistent.gkpod", &bad) == GK_ERR_IO);
  remove("c_pod.gkpod");
  gk_pod_model_free(m);
  gk_pod_model_free(back);
  gk_pod_model_free(NULL);
  return finish("c_pod");
}
