#include "nsrun.h"
#include <math.h>

PetscErrorCode LmTestNSSolve(LmVolume v, const char *const *opt, LmTestNSRun *r, PetscErrorCode *solve_err)
{
  LmNS          ns;
  LmInt         nv, ne;
  const double *u, *p;

  PetscFunctionBegin;
  for (int i = 0; opt[i]; i += 2) PetscCall(PetscOptionsSetValue(NULL, opt[i], opt[i + 1]));
  PetscCall(LmNSCreate(PETSC_COMM_WORLD, &ns));
  PetscCall(LmNSSetMesh(ns, v));
  PetscCall(LmNSSetMeshUnit(ns, 1e-3));
  PetscCall(LmNSSetReynolds(ns, 450));
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
  *solve_err = LmNSSetFromOptions(ns);
  if (!*solve_err) *solve_err = LmNSSolve(ns);
  PetscCall(PetscPopErrorHandler());
  if (!*solve_err) {
    PetscCall(LmNSGetStats(ns, &r->st));
    PetscCall(LmNSGetSolution(ns, &nv, &ne, NULL, &u, &p));
    r->nu = 3 * (nv + ne);
    r->np = nv;
    PetscCall(PetscMalloc1(r->nu, &r->u));
    PetscCall(PetscMalloc1(r->np, &r->p));
    for (LmInt i = 0; i < r->nu; i++) r->u[i] = u[i];
    for (LmInt i = 0; i < r->np; i++) r->p[i] = p[i];
    r->kpn = r->st.nse_newton_its ? (double)r->st.nse_krylov_its / r->st.nse_newton_its : 0;
  }
  PetscCall(LmNSDestroy(&ns));
  for (int i = 0; opt[i]; i += 2) PetscCall(PetscOptionsClearValue(NULL, opt[i]));
  PetscFunctionReturn(0);
}

PetscErrorCode LmTestNSRunFree(LmTestNSRun *r)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(r->u));
  PetscCall(PetscFree(r->p));
  PetscFunctionReturn(0);
}

double LmTestMaxRel(const double *a, const double *b, LmInt n)
{
  double d = 0, s = 0;
  for (LmInt i = 0; i < n; i++) {
    d = PetscMax(d, fabs(a[i] - b[i]));
    s = PetscMax(s, fabs(b[i]));
  }
  return s > 0 ? d / s : d;
}
