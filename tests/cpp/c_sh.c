/* C11 test of the spherical-harmonic API on a real NIST particle. Usage: c_sh DATA_DIR */
#include "check.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv) {
  if (argc < 2) return 2;
  char path[4096];
  snprintf(path, sizeof path, "%s/nist-anm/IN-coarse-anm-00005.dat", argv[1]);
  gk_sh *sh = NULL;
  CHECK(gk_sh_read(path, &sh) == GK_OK);
  size_t degree = 0, count = 0;
  CHECK(gk_sh_degree(sh, &degree) == GK_OK && degree == 30);
  CHECK(gk_sh_get_coefficients(sh, NULL, 0, &count) == GK_OK && count == 2 * 31 * 32 / 2);
  double *coef = malloc(count * sizeof *coef);
  CHECK(gk_sh_get_coefficients(sh, coef, count, &count) == GK_OK);
  CHECK(fabs(coef[0] - 22.5242010360) < 1e-12); /* a_00 */

  /* Round trip through the coefficient array. */
  gk_sh *copy = NULL;
  CHECK(gk_sh_from_coefficients(degree, coef, count, &copy) == GK_OK);

  /* Radii on 2000 Fibonacci directions, then a degree-12 fit of them. */
  enum { N = 2000 };
  static double tp[2 * N], r[N], r2[N];
  for (int i = 0; i < N; ++i) {
    double z = 1.0 - 2.0 * (i + 0.5) / N;
    tp[2 * i] = acos(z);
    tp[2 * i + 1] = fmod(2.399963229728653 * i, 2 * M_PI);
  }
  CHECK(gk_sh_radii(sh, tp, N, r) == GK_OK);
  CHECK(gk_sh_radii(copy, tp, N, r2) == GK_OK && memcmp(r, r2, sizeof r) == 0);
  double mean = 0;
  for (int i = 0; i < N; ++i) mean += r[i] / N;
  CHECK(mean > 5.0 && mean < 8.0);
  gk_sh *fitted = NULL;
  double err = -1;
  CHECK(gk_sh_fit(tp, r, NULL, N, 12, &fitted, &err) == GK_OK && err >= 0 && err < 1e-2);
  CHECK(gk_sh_degree(fitted, &degree) == GK_OK && degree == 12);

  /* Dense and parametric meshes are closed; the dense volume agrees with NIST (1173 mm^3). */
  gk_mesh *dense = NULL, *grid = NULL, *arc = NULL;
  CHECK(gk_sh_mesh_dense(sh, 40, &dense) == GK_OK);
  gk_mass_properties mp;
  CHECK(gk_mesh_mass_properties(dense, &mp) == GK_OK && fabs(mp.volume / 1173.0 - 1.0) < 0.015);
  CHECK(gk_sh_mesh_parametric(sh, GK_SH_GRID, 10, &grid) == GK_OK);
  CHECK(gk_sh_mesh_parametric(sh, GK_SH_EQUAL_ARC, 7, &arc) == GK_OK);
  size_t nf = 0;
  CHECK(gk_mesh_face_count(grid, &nf) == GK_OK && nf == 180);
  CHECK(gk_mesh_face_count(arc, &nf) == GK_OK && nf == 84);
  gk_mesh_check_result rep;
  CHECK(gk_mesh_check(arc, &rep) == GK_OK && rep.closed && rep.oriented && rep.genus == 0);

  /* Misuse. */
  gk_sh *bad = (gk_sh *)0x1;
  CHECK(gk_sh_read("/nonexistent.anm", &bad) == GK_ERR_IO && bad == NULL);
  gk_mesh_free(grid);
  CHECK(gk_sh_mesh_parametric(sh, 7, 10, &grid) == GK_ERR_INVALID_ARGUMENT && grid == NULL);
  CHECK(gk_sh_from_coefficients(3, coef, 5, &bad) == GK_ERR_INVALID_ARGUMENT);
  CHECK(gk_sh_fit(tp, r, NULL, 10, 12, &bad, NULL) == GK_ERR_INVALID_ARGUMENT);
  CHECK(strstr(gk_last_error(), "169 unknowns") != NULL);
  CHECK(gk_sh_radii(sh, tp, N, NULL) == GK_ERR_NULL);
  gk_mesh_free(dense);
  CHECK(gk_sh_mesh_dense(sh, 0, &dense) == GK_ERR_INVALID_ARGUMENT && dense == NULL);
  FILE *f = fopen("c_sh_bad.anm", "w");
  fputs("0 0 1.0 0.0\n1 1 0.1 0.2\n1 0 0.3 0.0\n1 -1 0.1 0.2\n", f);
  fclose(f);
  CHECK(gk_sh_read("c_sh_bad.anm", &bad) == GK_ERR_PARSE && strstr(gk_last_error(), ":4:") != NULL);
  remove("c_sh_bad.anm");

  free(coef);
  gk_sh_free(sh);
  gk_sh_free(copy);
  gk_sh_free(fitted);
  gk_sh_free(NULL);
  gk_mesh_free(arc);
  return finish("c_sh");
}
