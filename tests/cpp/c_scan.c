/* C11 test of the scan path: a noisy ellipsoid scan with strays -> outlier removal -> closed
 * surface -> principal radii on repulsion directions -> POD fit; checked against the analytic
 * ellipsoid (volume, semi-axes along the principal axes) and for misuse. */
#include "check.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { P = 30000, STRAYS = 40, D = 200, G = 4 };

static double lcg(unsigned long long *s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) / 9007199254740992.0;
}

/* Points on the ellipsoid with semi-axes (a, b, c), centred at (10, -5, 3), denser for z > 3,
 * with 0.01 noise, then STRAYS points far from the surface. */
static void ellipsoid_scan(double *xyz, double a, double b, double c, unsigned long long seed) {
  unsigned long long s = seed;
  int i = 0;
  while (i < P) {
    double z = 2 * lcg(&s) - 1, t = 6.283185307179586 * lcg(&s), r = sqrt(1 - z * z);
    if (z < 0 && lcg(&s) < 0.5) continue; /* the lower half is half as dense */
    xyz[3 * i] = 10 + a * r * cos(t) + 0.01 * (lcg(&s) - 0.5);
    xyz[3 * i + 1] = -5 + b * r * sin(t) + 0.01 * (lcg(&s) - 0.5);
    xyz[3 * i + 2] = 3 + c * z + 0.01 * (lcg(&s) - 0.5);
    ++i;
  }
  for (int k = 0; k < STRAYS; ++k) {
    double u = 2 * lcg(&s) - 1, t = 6.283185307179586 * lcg(&s), r = sqrt(1 - u * u);
    double f = 1.3 + lcg(&s); /* 1.3 to 2.3 times the surface's distance */
    xyz[3 * (P + k)] = 10 + f * a * r * cos(t);
    xyz[3 * (P + k) + 1] = -5 + f * b * r * sin(t);
    xyz[3 * (P + k) + 2] = 3 + f * c * u;
  }
}

int main(void) {
  static double xyz[3 * (P + STRAYS)], dirs[3 * D], w[D], radii[G * D];
  gk_scan_options o;
  CHECK(gk_scan_options_default(&o) == GK_OK && o.outlier_neighbours == 16 && o.median_filter);
  CHECK(gk_sphere_directions(D, dirs, w) == GK_OK);
  double wsum = 0;
  for (int j = 0; j < D; ++j) wsum += w[j];
  CHECK(fabs(wsum - 4 * 3.141592653589793) < 1e-9);
  for (int g = 0; g < G; ++g) {
    double a = 12 + g, b = 9, c = 6;
    ellipsoid_scan(xyz, a, b, c, 7 + g);
    gk_cloud *cloud = NULL;
    gk_mesh *mesh = NULL;
    CHECK(gk_cloud_from_arrays(xyz, P + STRAYS, &cloud) == GK_OK);
    gk_scan_result rep;
    memset(&rep, 0, sizeof rep);
    CHECK(gk_cloud_reconstruct(cloud, &o, &mesh, &rep) == GK_OK && mesh != NULL);
    CHECK(rep.points_in == P + STRAYS && rep.outliers_removed >= STRAYS);
    CHECK(rep.outliers_removed < STRAYS + P / 500);
    double exact = 4.0 / 3.0 * 3.141592653589793 * a * b * c;
    CHECK(fabs(rep.volume / exact - 1) < 0.01);
    /* The centre of mass, not the point average (which the uneven density pulls up). */
    CHECK(fabs(rep.centre_of_mass[0] - 10) < 0.02 && fabs(rep.centre_of_mass[1] + 5) < 0.02 &&
          fabs(rep.centre_of_mass[2] - 3) < 0.02);
    /* Long axis first: along x. */
    CHECK(fabs(fabs(rep.principal_axes[0]) - 1) < 1e-3);
    size_t multi = 99;
    CHECK(gk_mesh_principal_radii(mesh, dirs, D, radii + g * D, &multi) == GK_OK && multi == 0);
    double worst = 0;
    for (int j = 0; j < D; ++j) {
      const double *u = dirs + 3 * j;
      double want = 1 / sqrt(u[0] * u[0] / (a * a) + u[1] * u[1] / (b * b) + u[2] * u[2] / (c * c));
      worst = fmax(worst, fabs(radii[g * D + j] / want - 1));
    }
    CHECK(worst < 0.01);
    gk_mesh_free(mesh);
    gk_cloud_free(cloud);
  }
  gk_pod_model *m = NULL;
  CHECK(gk_pod_fit(radii, G, dirs, w, D, &m) == GK_OK);
  double eps = 1;
  CHECK(gk_pod_epsilon(m, 1, &eps) == GK_OK && eps < 0.05); /* one size mode dominates */
  gk_pod_model_free(m);

  /* Misuse. */
  gk_mesh *bad = (gk_mesh *)0x1;
  CHECK(gk_cloud_reconstruct(NULL, NULL, &bad, NULL) == GK_ERR_NULL && bad == NULL);
  gk_cloud *few = NULL;
  CHECK(gk_cloud_from_arrays(xyz, 10, &few) == GK_OK);
  CHECK(gk_cloud_reconstruct(few, NULL, &bad, NULL) == GK_ERR_INVALID_ARGUMENT &&
        strstr(gk_last_error(), "points") != NULL);
  gk_cloud_free(few);
  CHECK(gk_sphere_directions(2, dirs, NULL) == GK_ERR_INVALID_ARGUMENT);
  CHECK(gk_sphere_directions(D, NULL, NULL) == GK_ERR_NULL);
  return finish("c_scan");
}
