/* The adaptation loop: solve -> metric -> adapt -> transfer -> solve.  The metric is the L^p-optimal
 * metric of the recovered Hessians of the velocity magnitude and of each velocity component
 * (intersected), optionally intersected with the boundary-layer metric, clamped and graded; the P2
 * velocity and P1 pressure are interpolated onto each new mesh and passed to the solver as the next
 * initial guess.  The solver is a callback (LmAdaptSolver) so the flow solver stage plugs in without
 * this library depending on it. */
#include "adaptimpl.h"
#include <math.h>

PetscErrorCode LmAdaptLoopParamsSetFromOptions(LmAdaptLoopParams *lp)
{
  PetscInt nwall = 8, wall[8];

  PetscFunctionBegin;
  PetscCall(PetscMemzero(lp, sizeof(*lp)));
  lp->cycles     = 4;
  lp->complexity = -1;
  lp->p          = 2;
  lp->hmin       = 0;
  lp->hmax       = 0;
  lp->amax       = 1000;
  lp->gradation  = 1.3;
  lp->nwall      = 1;
  lp->wall[0]    = LM_TAG_WALL;
  PetscCall(LmBLMetricSetFromOptions(&lp->bl));
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "Adaptation loop (lumen adapt)", NULL);
  PetscCall(PetscOptionsInt("-adapt_cycles", "solve -> adapt cycles", NULL, lp->cycles, &lp->cycles, NULL));
  PetscCall(PetscOptionsReal("-adapt_complexity", "target complexity N (a unit mesh has about 8.5 N tets; default: that of the input mesh)", NULL, lp->complexity, &lp->complexity, NULL));
  PetscCall(PetscOptionsReal("-adapt_lp", "L^p norm of the interpolation error the metric minimises", NULL, lp->p, &lp->p, NULL));
  PetscCall(PetscOptionsReal("-adapt_hmin", "smallest size", NULL, lp->hmin, &lp->hmin, NULL));
  PetscCall(PetscOptionsReal("-adapt_hmax", "largest size", NULL, lp->hmax, &lp->hmax, NULL));
  PetscCall(PetscOptionsReal("-adapt_amax", "largest anisotropy ratio", NULL, lp->amax, &lp->amax, NULL));
  PetscCall(PetscOptionsReal("-adapt_gradation", "size gradation (> 1)", NULL, lp->gradation, &lp->gradation, NULL));
  PetscCall(PetscOptionsBool("-adapt_bl", "intersect with the boundary-layer metric", NULL, lp->use_bl, &lp->use_bl, NULL));
  for (int k = 0; k < 8; k++) wall[k] = 0;
  {
    PetscBool set;
    PetscCall(PetscOptionsIntArray("-adapt_wall_tags", "face tags of the wall (for the layer metric)", NULL, wall, &nwall, &set));
    if (set) {
      lp->nwall = (LmInt)nwall;
      for (int k = 0; k < nwall; k++) lp->wall[k] = (LmInt)wall[k];
    }
  }
  PetscOptionsEnd();
  PetscCheck(lp->cycles >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-adapt_cycles %d must be >= 0", (int)lp->cycles);
  PetscCheck(lp->gradation > 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-adapt_gradation %g must be > 1", lp->gradation);
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptLoopMetric(const LmAdaptLoopParams *lp, LmVolume v, const double *u, double *met)
{
  double *f, *h, N = lp->complexity;

  PetscFunctionBegin;
  if (N <= 0) N = v->ntet / 8.485;
  PetscCall(PetscMalloc2((size_t)v->np + 1, &f, 6 * (size_t)v->np + 6, &h));
  for (int comp = -1; comp < 3; comp++) { /* |u|, then u_x, u_y, u_z */
    for (LmInt i = 0; i < v->np; i++) f[i] = comp < 0 ? LmNorm3(&u[3 * i]) : u[3 * i + comp];
    PetscCall(LmRecoverHessian(v, f, h));
    PetscCall(LmMetricNormalizeLp(v, h, lp->p, N, lp->hmin, lp->hmax, lp->amax));
    if (comp < 0) PetscCall(PetscArraycpy(met, h, 6 * (size_t)v->np));
    else
      for (LmInt i = 0; i < v->np; i++) LmMetricIntersect(&met[6 * i], &h[6 * i], &met[6 * i]);
  }
  if (lp->use_bl) {
    double *dist, *nrm;
    PetscCall(PetscMalloc2((size_t)v->np + 1, &dist, 3 * (size_t)v->np + 3, &nrm));
    PetscCall(LmWallDistance(v, lp->nwall, lp->wall, dist, nrm));
    PetscCall(LmBLMetricFromDistance(&lp->bl, v->np, dist, nrm, PETSC_TRUE, met));
    PetscCall(PetscFree2(dist, nrm));
  }
  LmMetricClampSizes(v->np, met, lp->hmin, lp->hmax, lp->amax);
  PetscCall(LmMetricGradation(v, met, lp->gradation));
  /* intersections and gradation raise the complexity: scale back to N (complexity ~ scale^(3/2)) */
  for (int it = 0; it < 3; it++) {
    double C, s;
    PetscCall(LmMetricComplexity(v, met, &C));
    if (!(C > 0) || fabs(C - N) < 0.02 * N) break;
    s = pow(N / C, 2.0 / 3.0);
    for (LmInt i = 0; i < 6 * v->np; i++) met[i] *= s;
    LmMetricClampSizes(v->np, met, lp->hmin, lp->hmax, lp->amax);
  }
  PetscCall(PetscFree2(f, h));
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptLoop(LmAdapt ad, const LmAdaptLoopParams *lp, const LmAdaptSolver *solver, LmVolume *mesh, double **uout, double **pout)
{
  LmVolume      v = *mesh;
  LmInt         ne, *edges;
  double       *u, *p;
  LmAdaptLoopParams q = *lp;

  PetscFunctionBegin;
  PetscCheck(solver && solver->solve, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "LmAdaptLoop: no solver given");
  if (q.complexity <= 0) q.complexity = v->ntet / 8.485;
  PetscCall(LmVolumeEdges(v, &ne, &edges));
  PetscCall(PetscCalloc2(3 * ((size_t)v->np + ne), &u, (size_t)v->np + 1, &p));
  PetscCall(solver->solve(solver->ctx, v, ne, edges, PETSC_FALSE, u, p));
  if (solver->summary) PetscCall(solver->summary(solver->ctx, 0, v, ne, edges, u, p));
  for (LmInt c = 1; c <= q.cycles; c++) {
    double       *met, *mo, *un, *pn;
    LmVolume      w;
    LmInt         nen, *en;
    LmAdaptReport rep;
    PetscCall(PetscMalloc1(6 * (size_t)v->np, &met));
    PetscCall(LmAdaptLoopMetric(&q, v, u, met));
    PetscCall(LmAdaptApply(ad, v, met, &w, &mo));
    PetscCall(LmAdaptGetReport(ad, &rep));
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "adapt cycle %d: %d -> %d tets, %.1f%% unit edges, worst metric quality %.3g, %.2f s\n", (int)c, (int)rep.ntet_in, (int)rep.ntet_out, 100 * rep.after.frac_unit, rep.after.qmin, rep.seconds));
    PetscCall(LmMeshMetricStatsPrint(&rep.after, "adapt cycle"));
    PetscCall(LmVolumeEdges(w, &nen, &en));
    PetscCall(PetscMalloc2(3 * ((size_t)w->np + nen), &un, (size_t)w->np + 1, &pn));
    PetscCall(LmTransferP2(v, ne, edges, 3, u, w, nen, en, un));
    PetscCall(LmTransferP1(v, 1, p, w, pn));
    PetscCall(PetscFree2(u, p));
    PetscCall(PetscFree(edges));
    PetscCall(PetscFree(met));
    PetscCall(PetscFree(mo));
    if (v != *mesh) PetscCall(LmVolumeDestroy(&v));
    v = w, u = un, p = pn, edges = en, ne = nen;
    PetscCall(solver->solve(solver->ctx, v, ne, edges, PETSC_TRUE, u, p));
    if (solver->summary) PetscCall(solver->summary(solver->ctx, c, v, ne, edges, u, p));
  }
  if (v != *mesh) {
    PetscCall(LmVolumeDestroy(mesh));
    *mesh = v;
  }
  PetscCall(PetscFree(edges));
  if (uout) {
    PetscCall(PetscMalloc1(3 * ((size_t)v->np) + 3, uout));
    PetscCall(PetscArraycpy(*uout, u, 3 * (size_t)v->np));
  }
  if (pout) {
    PetscCall(PetscMalloc1((size_t)v->np + 1, pout));
    PetscCall(PetscArraycpy(*pout, p, (size_t)v->np));
  }
  PetscCall(PetscFree2(u, p));
  PetscFunctionReturn(0);
}
