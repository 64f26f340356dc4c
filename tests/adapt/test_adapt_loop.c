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
  {
    /* goal weighting: with a constant Hessian (u = (x^2 + y^2 + z^2, 0, 0)) the metric is uniform; weighted by
       1 + 8 exp(-(r/0.25)^2) about the corner (0,0,0), the trace there must grow by about 9^(4/7) = 3.5
       against the far corner (weight ~1): the L^2-optimal metric of w H is det(wH)^(-1/7) w H = w^(4/7) det(H)^(-1/7) H) */
    LmVolume w = NULL;
    double  *uu, *m0, *m1, t0[2] = {0, 0}, t1[2] = {0, 0};
    LmInt    near = -1, far = -1;
    LM_TRY(tm_cube(6, &w));
    PetscCall(PetscMalloc3(3 * (size_t)w->np, &uu, 6 * (size_t)w->np, &m0, 6 * (size_t)w->np, &m1));
    for (LmInt i = 0; i < w->np; i++) {
      const double *x = &w->xyz[3 * i];
      uu[3 * i] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2], uu[3 * i + 1] = uu[3 * i + 2] = 0;
      if (LmNorm3(x) < 1e-9) near = i;
      if (fabs(x[0] - 1) + fabs(x[1] - 1) + fabs(x[2] - 1) < 1e-9) far = i;
    }
    LM_EXPECT(near >= 0 && far >= 0, "cube corners found (%d, %d)", (int)near, (int)far);
    PetscCall(PetscMemzero(&lp, sizeof(lp)));
    lp.p = 2, lp.complexity = 500, lp.hmin = 1e-3, lp.hmax = 10, lp.amax = 100, lp.gradation = 100, lp.nwall = 0;
    LM_TRY(LmAdaptLoopMetric(&lp, w, uu, NULL, m0));
    lp.goal_weight = 8, lp.goal_width = 0.25;
    LM_TRY(LmAdaptLoopMetric(&lp, w, uu, NULL, m1));
    if (near >= 0 && far >= 0) {
      LmInt id[2] = {near, far};
      for (int k = 0; k < 2; k++) t0[k] = m0[6 * id[k]] + m0[6 * id[k] + 2] + m0[6 * id[k] + 5], t1[k] = m1[6 * id[k]] + m1[6 * id[k] + 2] + m1[6 * id[k] + 5];
      LM_EXPECT(fabs(t0[0] / t0[1] - 1) < 0.3, "unweighted metric uniform: trace %g at the goal, %g far", t0[0], t0[1]);
      LM_EXPECT(t1[0] / t1[1] > 2.5 * t0[0] / t0[1] && t1[0] / t1[1] < 4.5 * t0[0] / t0[1], "goal weight 9 at the corner: trace ratio %g (unweighted %g, expected ~3.5x)", t1[0] / t1[1], t0[0] / t0[1]);
    }
    PetscCall(PetscFree3(uu, m0, m1));
    PetscCall(LmVolumeDestroy(&w));
  }
  {
    /* a lone tetrahedron (all faces on the boundary) is split into 4 of positive volume summing to its own;
       a structured cube mesh (every tet has an interior diagonal or more) is left as it is */
    LmVolume     t1 = NULL, cube = NULL;
    const double X[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const LmInt  T[4] = {0, 1, 2, 3}, F[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    LmInt        ns = -1, nc = -1, ncube;
    double       vsum = 0, vmin = 1;
    LM_TRY(LmVolumeCreate(&t1));
    for (int k = 0; k < 4; k++) LM_TRY(LmVolumeAddPoint(t1, X[k], NULL));
    LM_TRY(LmVolumeAddTet(t1, T, 0, NULL));
    for (int k = 0; k < 4; k++) LM_TRY(LmVolumeAddBoundaryTri(t1, F[k], LM_TAG_WALL, NULL));
    LM_TRY(LmAdaptSplitClosedTets(t1, &ns));
    for (LmInt t = 0; t < t1->ntet; t++) {
      const double *a = &t1->xyz[3 * t1->tet[4 * t]], *b = &t1->xyz[3 * t1->tet[4 * t + 1]], *c = &t1->xyz[3 * t1->tet[4 * t + 2]], *d = &t1->xyz[3 * t1->tet[4 * t + 3]];
      double e1[3], e2[3], e3[3], n[3], vol;
      LmSub3(b, a, e1), LmSub3(c, a, e2), LmSub3(d, a, e3), LmCross3(e1, e2, n);
      vol = LmDot3(n, e3) / 6, vsum += vol, vmin = PetscMin(vmin, vol);
    }
    LM_EXPECT(ns == 1 && t1->ntet == 4 && t1->np == 5, "lone tet: %d split, %d tets, %d points", (int)ns, (int)t1->ntet, (int)t1->np);
    LM_EXPECT(vmin > 0 && fabs(vsum - 1.0 / 6) < 1e-12, "lone tet split: smallest volume %g, total %g (1/6)", vmin, vsum);
    LM_TRY(tm_cube(3, &cube));
    ncube = cube->ntet;
    LM_TRY(LmAdaptSplitClosedTets(cube, &nc));
    LM_EXPECT(nc == 0 && cube->ntet == ncube, "cube mesh: %d split (%d -> %d tets)", (int)nc, (int)ncube, (int)cube->ntet);
    PetscCall(LmVolumeDestroy(&t1));
    PetscCall(LmVolumeDestroy(&cube));
  }
  PetscCall(PetscFree(u));
  PetscCall(PetscFree(p));
  PetscCall(LmVolumeDestroy(&v));
  PetscCall(LmAdaptDestroy(&ad));
  LM_TEST_END();
}
