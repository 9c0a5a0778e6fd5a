/* Negative control for the valgrind tests: leaks one mesh handle on purpose. ctest expects
 * valgrind to fail on it (WILL_FAIL), which proves the memory check can fail. */
#include <grainkit.h>

int main(void) {
  const double xyz[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const uint32_t tri[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  gk_mesh *m = 0;
  return gk_mesh_from_arrays(xyz, 4, tri, 4, &m) == GK_OK ? 0 : 1; /* m is never freed */
}
