/* The solve -> metric -> adapt -> transfer loop with an analytic stand-in for the flow solver (a
 * shear layer u = (tanh((y-0.5)/0.08), 0.2 x, 0), p = x + y): the loop must run its cycles at the
 * requested complexity, and the transferred guess handed to the solver must be the interpolant of the
 * previous solution (its error against the exact field is the P2 interpolation error on the old mesh). */
#include "adapt_testmesh.h"

typedef struct {
  int    nsolve, nguess;
  double guess_err[8];
  LmInt  ntet[8];
} Ctx;

static void exact(const double *x, double *u, double *p)
{
  u[0] = tanh((x[1] - 0.5) / 0.08), u[1] = 0.2 * x[0], u[2] = 0;
  *p   = x[0] + x[1];
}

static PetscErrorCode solve(void *ctx, LmVolume v, LmInt ne, const LmInt *edges, PetscBool have_guess, double *u, double *p)
{
  Ctx   *c = (Ctx *)ctx;
  double err = 0;

  PetscFunctionBegin;
  for (LmInt i = 0; i < v->np + ne; i++) {
    double x[3], ue[3], pe;
    if (i < v->np) PetscCall(PetscArraycpy(x, &v->xyz[3 * i], 3));
    else
      for (int k = 0; k < 3; k++) x[k] = 0.5 * (v->xyz[3 * edges[2 * (i - v->np)] + k] + v->xyz[3 * edges[2 * (i - v->np) + 1] + k]);
    exact(x, ue, &pe);
    if (have_guess) {
      for (int k = 0; k < 3; k++) err = PetscMax(err, fabs(u[3 * i + k] - ue[k]));
      if (i < v->np) err = PetscMax(err, fabs(p[i] - pe));
    }
    for (int k = 0; k < 3; k++) u[3 * i + k] = ue[k];
    if (i < v->np) p[i] = pe;
  }
  if (have_guess) c->guess_err[c->nguess++] = err;
  c->ntet[c->nsolve++] = v->ntet;
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  LmVolume          v = NULL;
  LmAdapt           ad = NULL;
  LmAdaptLoopParams lp;
  LmAdaptSolver     s;
  Ctx               c;
  double           *u = NULL, *p = NULL;

  LM_TEST_BEGIN(argc, argv);
  PetscCall(PetscMemzero(&c, sizeof(c)));
  LM_TRY(tm_cube(6, &v));
  LM_TRY(LmAdaptCreate(&ad));
  LM_TRY(LmAdaptSetFromOptions(ad));
  LM_TRY(LmAdaptLoopParamsSetFromOptions(&lp));
  lp.cycles     = 3;
  lp.complexity = 2000;
  lp.hmin       = 0.005;
  lp.hmax       = 0.3;
  s.solve       = solve;
  s.summary     = NULL;
  s.wall        = NULL;
  s.ctx         = &c;
  LM_TRY(LmAdaptLoop(ad, &lp, &s, &v, &u, &p));
  LM_EXPECT(c.nsolve == 4 && c.nguess == 3, "%d solves, %d with a guess", c.nsolve, c.nguess);
  for (int k = 1; k < c.nsolve; k++) {
    double cpx = c.ntet[k] / (6 * sqrt(2.0)); /* tets of a unit mesh: C / vol(unit regular tet) */
    LM_EXPECT(cpx > 0.5 * lp.complexity && cpx < 2.0 * lp.complexity, "cycle %d: %d tets for complexity %g", k, (int)c.ntet[k], lp.complexity);
  }
  for (int k = 0; k < c.nguess; k++) LM_EXPECT(c.guess_err[k] < 0.1, "cycle %d: transferred guess off by %g", k + 1, c.guess_err[k]);
  LM_EXPECT(c.guess_err[c.nguess - 1] < c.guess_err[0] || c.guess_err[0] < 1e-3, "the guess improves as the mesh adapts: %g -> %g", c.guess_err[0], c.guess_err[c.nguess - 1]);
  {
    double err = 0;
    for (LmInt i = 0; i < v->np; i++) {
      double ue[3], pe;
      exact(&v->xyz[3 * i], ue, &pe);
      err = PetscMax(err, fabs(u[3 * i] - ue[0]) + fabs(p[i] - pe));
    }
    LM_EXPECT(err < 1e-12, "the loop returns the last solution (error %g)", err);
  }
  PetscCall(PetscFree(u));
  PetscCall(PetscFree(p));
  PetscCall(LmVolumeDestroy(&v));
  PetscCall(LmAdaptDestroy(&ad));
  LM_TEST_END();
}
