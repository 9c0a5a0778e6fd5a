/* Counts LMGC90's NLGS sweeps (benches/dem_vs_lmgc90.rs): preloaded into python
 * (LD_PRELOAD), it stands in for nlgs_3D's solve_nlgs, which compas_lmgc90's compute_one_step
 * calls through the PLT once per sweep (type 1: an iteration, 2: an iteration with the
 * convergence check, 3: the last one that stores the impulses), counts types 1 and 2, and
 * calls LMGC90's own, found in the wheel's module once python has loaded it
 * (gk_nlgs_bind). */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stddef.h>

long gk_nlgs_sweeps = 0;
static void (*lmgc90_solve_nlgs)(int *) = NULL;

int gk_nlgs_bind(const char *module) {
    void *h = dlopen(module, RTLD_NOW | RTLD_NOLOAD);
    if (!h) return 1;
    lmgc90_solve_nlgs = (void (*)(int *))dlsym(h, "__nlgs_3d_MOD_solve_nlgs");
    return lmgc90_solve_nlgs ? 0 : 2;
}

void __nlgs_3d_MOD_solve_nlgs(int *type) {
    if (*type == 1 || *type == 2) gk_nlgs_sweeps++;
    lmgc90_solve_nlgs(type);
}
