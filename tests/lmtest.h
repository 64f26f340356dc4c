/* Minimal test harness for lumen's C tests.
 *   LM_TEST_BEGIN(argc, argv);   -- initialises PETSc
 *   LM_EXPECT(cond, "fmt", ...); -- one check; a failure prints file:line and the message
 *   LM_TEST_END();               -- prints "N passed, N failed" and returns non-zero on failure
 * Paths: LmTestSourceRoot() is the repository root (env LUMEN_SOURCE_ROOT, set by meson), and
 * LmTestSharedCases() is ../shared/cases beside it (real anatomy; never copied into the repo). */
#ifndef LUMEN_TEST_H
#define LUMEN_TEST_H

#include <petscsys.h>
#include <stdio.h>
#include <stdlib.h>

static int lm_test_passed = 0, lm_test_failed = 0;

#define LM_EXPECT(cond, ...) \
  do { \
    if (cond) lm_test_passed++; \
    else { \
      lm_test_failed++; \
      fprintf(stderr, "FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond); \
      fprintf(stderr, __VA_ARGS__); \
      fprintf(stderr, "\n"); \
    } \
  } while (0)

/* A call that must succeed inside a test: on error, count a failure and stop this test. */
#define LM_TRY(call) \
  do { \
    PetscErrorCode lm_e_ = (call); \
    if (lm_e_) { \
      lm_test_failed++; \
      fprintf(stderr, "FAIL %s:%d: %s returned error %d\n", __FILE__, __LINE__, #call, (int)lm_e_); \
      goto lm_test_end; \
    } \
  } while (0)

#define LM_TEST_BEGIN(argc, argv) \
  do { \
    if (PetscInitialize(&(argc), &(argv), NULL, NULL)) return 2; \
  } while (0)

#define LM_TEST_END() \
  lm_test_end: \
  printf("%d passed, %d failed\n", lm_test_passed, lm_test_failed); \
  PetscFinalize(); \
  return lm_test_failed ? 1 : 0

static inline const char *LmTestSourceRoot(void)
{
  const char *r = getenv("LUMEN_SOURCE_ROOT");
  return r ? r : ".";
}

/* path of a file in ../shared/cases (static buffer) */
static inline const char *LmTestSharedCase(const char *rel)
{
  static char buf[4096];
  snprintf(buf, sizeof(buf), "%s/../shared/cases/%s", LmTestSourceRoot(), rel);
  return buf;
}

#endif
