/* C11 test of gk_sampler: a model of grains made of three known modes, then generated grains
 * (determinism across ranges, coefficient statistics, star meshes) and misuse; and the
 * generation study on a small model: its volume row is the KS test of the sampler's grains'
 * volumes against the training grains' at k modes, its cells are reproducible, its summary
 * is the median over seeds. */
#include "check.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { N = 200, D = 162, M = 2000 };

static double lcg(unsigned long long *s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) / 9007199254740992.0;
}

int main(void) {
  static double dirs[3 * D], w[D], radii[N * D], gen[M * D], again[10 * D];
  CHECK(gk_sphere_directions(D, dirs, w) == GK_OK);
  /* r = 10 + a·z + b·x + c·(xy), a, b, c uniform in [-1, 1]. */
  unsigned long long s = 42;
  for (int i = 0; i < N; ++i) {
    double a = 2 * lcg(&s) - 1, b = 2 * lcg(&s) - 1, c = 2 * lcg(&s) - 1;
    for (int j = 0; j < D; ++j) {
      const double *u = dirs + 3 * j;
      radii[i * D + j] = 10 + a * u[2] + b * u[0] + c * u[0] * u[1] * 4;
    }
  }
  gk_pod_model *m = NULL;
  CHECK(gk_pod_fit(radii, N, dirs, w, D, &m) == GK_OK);
  gk_sampler_options o;
  /* The default keeps faces; the draws below are Soize's kernel alone, named. */
  CHECK(gk_sampler_options_default(&o) == GK_OK && o.modes == 100 && o.kernel == GK_KERNEL_SOIZE_FACES);
  o.kernel = GK_KERNEL_SOIZE;
  o.modes = 3;
  gk_sampler *smp = NULL;
  CHECK(gk_sampler_new(m, &o, 7, &smp) == GK_OK);
  size_t modes = 0, attempts = 0;
  double mult = 0, sw = 0, sh = 0;
  CHECK(gk_sampler_info(smp, &modes, &mult, &sw, &sh) == GK_OK && modes == 3 && mult == 1.0);
  CHECK(sh < sw && sh > 0);
  /* The default bandwidth is the kernel's own: 1, the paper's, with the faces kept too. */
  CHECK(o.bandwidth == GK_BANDWIDTH_KERNEL_DEFAULT);
  {
    gk_sampler_options f = o;
    f.kernel = GK_KERNEL_SOIZE_FACES;
    gk_sampler *faces = NULL;
    double fm = 0;
    CHECK(gk_sampler_new(m, &f, 7, &faces) == GK_OK);
    CHECK(gk_sampler_info(faces, NULL, &fm, NULL, NULL) == GK_OK && fm == 1.0);
    gk_sampler_free(faces);
    f.bandwidth = 1.3;
    CHECK(gk_sampler_new(m, &f, 7, &faces) == GK_OK);
    CHECK(gk_sampler_info(faces, NULL, &fm, NULL, NULL) == GK_OK && fm == 1.3);
    gk_sampler_free(faces);
  }
  CHECK(gk_sampler_draw(smp, 0, M, gen, &attempts) == GK_OK && attempts == M);
  /* Grains 5..14 drawn alone equal the same grains of the big draw. */
  CHECK(gk_sampler_draw(smp, 5, 10, again, NULL) == GK_OK);
  CHECK(memcmp(again, gen + 5 * D, sizeof again) == 0);
  /* Mean radius along +z-ish directions keeps the data's spread: compare the variance of
   * the projection on the first mode with the data's. */
  double proj_d = 0, proj_g = 0, c[D];
  for (int i = 0; i < N; ++i) {
    CHECK(gk_pod_project(m, radii + i * D, c) == GK_OK);
    proj_d += c[0] * c[0] / N;
  }
  for (int i = 0; i < M; ++i) {
    CHECK(gk_pod_project(m, gen + i * D, c) == GK_OK);
    proj_g += c[0] * c[0] / M;
  }
  CHECK(fabs(proj_g / proj_d - 1) < 0.15);
  /* A generated grain as a closed star-shaped mesh. */
  gk_mesh *mesh = NULL;
  CHECK(gk_pod_mesh(m, gen, &mesh) == GK_OK);
  gk_mass_properties mp;
  CHECK(gk_mesh_mass_properties(mesh, &mp) == GK_OK && mp.volume > 3000 && mp.volume < 5500);
  gk_mesh_free(mesh);
  /* The sampler outlives its model. */
  gk_pod_model_free(m);
  CHECK(gk_sampler_draw(smp, 5, 10, again, NULL) == GK_OK);
  CHECK(memcmp(again, gen + 5 * D, sizeof again) == 0);
  gk_sampler_free(smp);
  gk_sampler_free(NULL);

  /* Misuse. */
  CHECK(gk_pod_fit(radii, N, dirs, w, D, &m) == GK_OK);
  gk_sampler *bad = (gk_sampler *)0x1;
  o.modes = 0;
  CHECK(gk_sampler_new(m, &o, 1, &bad) == GK_ERR_INVALID_ARGUMENT && bad == NULL);
  o.modes = 3;
  o.kernel = 9;
  CHECK(gk_sampler_new(m, &o, 1, &bad) == GK_ERR_INVALID_ARGUMENT && strstr(gk_last_error(), "kernel"));
  CHECK(gk_sampler_new(NULL, NULL, 1, &bad) == GK_ERR_NULL);
  CHECK(gk_sampler_new(m, NULL, 1, &smp) == GK_OK); /* defaults, modes capped */
  CHECK(gk_sampler_draw(smp, 0, 4, NULL, NULL) == GK_ERR_NULL);
  CHECK(gk_sampler_draw(smp, 0, (size_t)-1, gen, NULL) == GK_ERR_INVALID_ARGUMENT);
  CHECK(gk_sampler_draw(NULL, 0, 1, gen, NULL) == GK_ERR_NULL);
  const double keep = radii[3];
  radii[3] = -1;
  CHECK(gk_pod_mesh(m, radii, &mesh) == GK_ERR_DEGENERATE && mesh == NULL);
  radii[3] = keep;
  gk_sampler_free(smp);
  gk_pod_model_free(m);

  /* The generation study: 24 training grains, k = 3, 12 grains drawn by Soize's KDE. */
  enum { NS = 24, G = 12, K = 3 };
  CHECK(gk_pod_fit(radii, NS, dirs, w, D, &m) == GK_OK);
  gk_generation_study *st = (gk_generation_study *)0x1;
  CHECK(gk_generation_study_new(NULL, &st) == GK_ERR_NULL && st == NULL);
  CHECK(gk_generation_study_new(m, &st) == GK_OK);
  gk_generation_cell cell, same;
  CHECK(gk_generation_study_cell(st, K, GK_KERNEL_SOIZE, G, 5, &cell) == GK_OK);
  CHECK(cell.grains == NS && cell.modes == K && cell.generated == G && cell.seed == 5);
  CHECK(cell.kernel == GK_KERNEL_SOIZE && strcmp(cell.rows[0].descriptor, "volume") == 0);
  for (int r = 0; r < GK_KS_ROWS_MAX; ++r)
    CHECK(cell.rows[r].p_k >= 0 && cell.rows[r].p_k <= 1 && cell.rows[r].d_k >= 0 && cell.rows[r].d_k <= 1);
  CHECK(cell.distinctness.copies >= 0 && cell.distinctness.copies <= 1);
  CHECK(cell.distinctness.generated_min <= cell.distinctness.generated_median);
  /* The volume row from the sampler's grains and the reconstructions, measured here. */
  static double star[NS * D], vg[G], vk[NS];
  o.modes = K;
  o.kernel = GK_KERNEL_SOIZE;
  CHECK(gk_sampler_new(m, &o, 5, &smp) == GK_OK);
  CHECK(gk_sampler_draw(smp, 0, G, star, NULL) == GK_OK);
  for (int i = 0; i < NS; ++i) {
    if (i < G) {
      CHECK(gk_pod_mesh(m, star + i * D, &mesh) == GK_OK);
      CHECK(gk_mesh_mass_properties(mesh, &mp) == GK_OK);
      vg[i] = mp.volume;
      gk_mesh_free(mesh);
    }
    CHECK(gk_pod_reconstruct(m, i, K, c) == GK_OK);
    CHECK(gk_pod_mesh(m, c, &mesh) == GK_OK);
    CHECK(gk_mesh_mass_properties(mesh, &mp) == GK_OK);
    vk[i] = mp.volume;
    gk_mesh_free(mesh);
  }
  double ks_d = 0, ks_p = 0;
  CHECK(gk_ks_2samp(vg, G, vk, NS, &ks_d, &ks_p, NULL) == GK_OK);
  CHECK(fabs(cell.rows[0].d_k - ks_d) < 1e-12 && fabs(cell.rows[0].p_k - ks_p) < 1e-9);
  gk_sampler_free(smp);
  /* Reproducible, and independent of the model handle once prepared. */
  gk_pod_model_free(m);
  CHECK(gk_generation_study_cell(st, K, GK_KERNEL_SOIZE, G, 5, &same) == GK_OK);
  /* Field by field: the struct's padding after `kernel` is not written. */
  CHECK(memcmp(cell.rows, same.rows, sizeof cell.rows) == 0);
  CHECK(memcmp(&cell.distinctness, &same.distinctness, sizeof cell.distinctness) == 0);
  CHECK(same.modes == K && same.kernel == GK_KERNEL_SOIZE && same.seed == 5);
  gk_generation_cell cells[2] = {cell, cell};
  CHECK(gk_generation_study_cell(st, K, GK_KERNEL_SOIZE, G, 6, &cells[1]) == GK_OK);
  gk_generation_verdict sum;
  CHECK(gk_generation_summarize(cells, 2, &sum) == GK_OK && sum.seeds == 2 && sum.modes == K);
  int passing = 0;
  for (int r = 0; r < GK_KS_ROWS_MAX; ++r) {
    double med = 0.5 * (cells[0].rows[r].p_k + cells[1].rows[r].p_k);
    CHECK(fabs(sum.rows[r].p_k - med) < 1e-15);
    passing += med > 0.05;
  }
  CHECK((int)sum.passing == passing && (sum.holds == 0 || sum.holds == 1));
  /* Misuse: a clear error, nothing written. */
  CHECK(gk_generation_study_cell(st, 0, GK_KERNEL_SOIZE, G, 5, &same) == GK_ERR_INVALID_ARGUMENT);
  CHECK(gk_generation_study_cell(st, NS + 1, GK_KERNEL_SOIZE, G, 5, &same) == GK_ERR_INVALID_ARGUMENT);
  CHECK(gk_generation_study_cell(st, K, 9, G, 5, &same) == GK_ERR_INVALID_ARGUMENT &&
        strstr(gk_last_error(), "kernel"));
  CHECK(gk_generation_study_cell(st, K, GK_KERNEL_SOIZE, 1, 5, &same) == GK_ERR_INVALID_ARGUMENT);
  CHECK(gk_generation_study_cell(st, K, GK_KERNEL_SOIZE, G, 5, NULL) == GK_ERR_NULL);
  CHECK(gk_generation_summarize(cells, 0, &sum) == GK_ERR_INVALID_ARGUMENT);
  cells[1].modes = K + 1;
  CHECK(gk_generation_summarize(cells, 2, &sum) == GK_ERR_INVALID_ARGUMENT &&
        strstr(gk_last_error(), "cells[1]"));
  CHECK(gk_generation_summarize(NULL, 2, &sum) == GK_ERR_NULL);
  gk_generation_study_free(st);
  gk_generation_study_free(NULL);
  return finish("c_generate");
}
