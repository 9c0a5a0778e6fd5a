/* Shared assertion helper of the C tests: CHECK(cond) reports the failed condition with the
 * library's last error and counts it; finish("name") prints the verdict and gives the exit code. */
#ifndef GRAINKIT_TEST_CHECK_H
#define GRAINKIT_TEST_CHECK_H

#include <grainkit.h>
#include <stdio.h>

static int failures = 0;

#define CHECK(cond)                                                                       \
  do {                                                                                    \
    if (!(cond)) {                                                                        \
      fprintf(stderr, "%s:%d: CHECK failed: %s (last error: %s)\n", __FILE__, __LINE__, #cond, \
              gk_last_error());                                                           \
      failures++;                                                                         \
    }                                                                                     \
  } while (0)

static inline int finish(const char *name) {
  if (failures) {
    fprintf(stderr, "%s: %d failure(s)\n", name, failures);
    return 1;
  }
  printf("%s: all checks passed (grainkit %s)\n", name, gk_version());
  return 0;
}

#endif
