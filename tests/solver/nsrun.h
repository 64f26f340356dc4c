/* Shared by the solver tests that compare runs of one mesh under different options (test_pcd, test_graddiv_weak). */
#ifndef LUMEN_TEST_NSRUN_H
#define LUMEN_TEST_NSRUN_H
#include "lmsolver.h"

typedef struct {
  double   *u, *p;
  LmInt     nu, np;
  LmNSStats st;
  double    kpn; /* outer Krylov iterations per Newton iteration (the Newton steps, Stokes guess excluded) */
} LmTestNSRun;

/* LmTestNSSolve - solve mesh v (mm) at Re 450 with the options given as name/value pairs (NULL-terminated, set
   for this run only), keeping the solution in r (r->u, r->p PetscMalloc'ed: LmTestNSRunFree); the error
   code of the options or the solve in *solve_err (returned, not raised).  Collective on PETSC_COMM_WORLD. */
PetscErrorCode LmTestNSSolve(LmVolume v, const char *const *opt, LmTestNSRun *r, PetscErrorCode *solve_err);
PetscErrorCode LmTestNSRunFree(LmTestNSRun *r);
/* max |a - b| / max |b| over n values */
double LmTestMaxRel(const double *a, const double *b, LmInt n);
#endif
