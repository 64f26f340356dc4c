/* The adaptation loop: solve -> metric -> adapt -> transfer -> solve.  The metric is the L^p-optimal
 * metric of the recovered Hessians of the velocity magnitude and of each velocity component
 * (intersected), optionally intersected with the boundary-layer metric, clamped and graded; the P2
 * velocity and P1 pressure are interpolated onto each new mesh and passed to the solver as the next
 * initial guess.  The solver is a callback (LmAdaptSolver) so the flow solver stage plugs in without
 * this library depending on it. */
#include "adaptimpl.h"
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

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
  PetscCall(PetscOptionsBool("-adapt_bl_fixed", "keep the layer and wall metric's sizes; scale only the flow metric to the complexity", NULL, lp->bl_fixed, &lp->bl_fixed, NULL));
  PetscCall(PetscOptionsReal("-adapt_wall_err", "wall metric from the surface Hessian of the wall field (WSS): relative error level (0: none)", NULL, lp->wall_err, &lp->wall_err, NULL));
  PetscCall(PetscOptionsReal("-adapt_wall_hmax", "largest tangential size of the wall metric (default -adapt_hmax)", NULL, lp->wall_hmax, &lp->wall_hmax, NULL));
  PetscCall(PetscOptionsReal("-adapt_goal_weight", "goal weighting: the metric's error weight is 1 + a exp(-(r/L)^2), r the distance to -adapt_goal_point (0: none)", NULL, lp->goal_weight, &lp->goal_weight, NULL));
  {
    PetscInt three = 3;
    PetscCall(PetscOptionsRealArray("-adapt_goal_point", "centre x,y,z of the goal weighting (e.g. the section's centre)", NULL, lp->goal_point, &three, NULL));
  }
  PetscCall(PetscOptionsReal("-adapt_goal_width", "width L of the goal weighting", NULL, lp->goal_width, &lp->goal_width, NULL));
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
  PetscCheck(lp->wall_err >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-adapt_wall_err %g must be >= 0", lp->wall_err);
  PetscCheck(lp->goal_weight >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-adapt_goal_weight %g must be >= 0", lp->goal_weight);
  PetscCheck(lp->goal_weight == 0 || lp->goal_width > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-adapt_goal_weight %g needs -adapt_goal_width > 0 (got %g)", lp->goal_weight, lp->goal_width);
  PetscCheck(lp->gradation > 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-adapt_gradation %g must be > 1", lp->gradation);
  PetscFunctionReturn(0);
}

/* the wall metric at the wall vertices (fix[6i], hasfix[i]): tangential sizes from the surface Hessian of the
   wall field, h^2 |lambda| = 8 err mean|f| (the P1 interpolation error bound on an edge, Frey & George), between
   hmin and the wall's hmax; wall-normal size the layer's first size (or the wall's hmax without a layer);
   not at cap-rim vertices */
static PetscErrorCode wall_metric(const LmAdaptLoopParams *lp, LmVolume v, const double *wallf, double *fix, PetscBool *hasfix)
{
  double *h, *nrm, mean = 0, cnt = 0, hmaxw = lp->wall_hmax > 0 ? lp->wall_hmax : (lp->hmax > 0 ? lp->hmax : 1e30);
  double  hn = lp->use_bl ? lp->bl.first : hmaxw;

  PetscFunctionBegin;
  PetscCall(PetscMalloc2(6 * (size_t)v->np + 6, &h, 3 * (size_t)v->np + 3, &nrm));
  PetscCall(LmRecoverSurfaceHessian(v, lp->nwall, lp->wall, wallf, h, nrm));
  /* not on a cap rim: the WSS is singular at an inlet rim (the inflow profile meets the no-slip wall) */
  for (LmInt b = 0; b < v->nbtri; b++) {
    PetscBool w = PETSC_FALSE;
    for (LmInt k = 0; k < lp->nwall; k++)
      if (v->btri_tag[b] == lp->wall[k]) w = PETSC_TRUE;
    if (!w)
      for (int j = 0; j < 3; j++)
        for (int k = 0; k < 3; k++) nrm[3 * v->btri[3 * b + j] + k] = 0;
  }
  for (LmInt i = 0; i < v->np; i++)
    if (LmNorm3(&nrm[3 * i]) > 0) mean += PetscAbsReal(wallf[i]), cnt += 1;
  if (cnt > 0) mean /= cnt;
  for (LmInt i = 0; i < v->np && mean > 0; i++) {
    double lam[3], vec[9], dn = -1, sz[3];
    int    kn = 0;
    const double *n = &nrm[3 * i];
    if (LmNorm3(n) == 0) continue;
    LmMetricEigen(&h[6 * i], lam, vec);
    for (int k = 0; k < 3; k++) { /* the eigenvector along the normal */
      double d = PetscAbsReal(vec[k] * n[0] + vec[3 + k] * n[1] + vec[6 + k] * n[2]);
      if (d > dn) dn = d, kn = k;
    }
    for (int k = 0; k < 3; k++) {
      double l = PetscAbsReal(lam[k]) / (8 * lp->wall_err * mean), hk = l > 0 ? 1 / sqrt(l) : hmaxw;
      sz[k] = k == kn ? hn : PetscMin(hmaxw, PetscMax(hk, lp->hmin > 0 ? lp->hmin : 0));
    }
    {
      double dir[9];
      for (int k = 0; k < 3; k++)
        for (int c = 0; c < 3; c++) dir[3 * k + c] = vec[3 * c + k];
      if (hasfix[i]) {
        double m[6];
        LmMetricFromSizes(sz, dir, m);
        LmMetricIntersect(&fix[6 * i], m, &fix[6 * i]);
      } else LmMetricFromSizes(sz, dir, &fix[6 * i]);
    }
    hasfix[i] = PETSC_TRUE;
  }
  PetscCall(PetscFree2(h, nrm));
  PetscFunctionReturn(0);
}

/* Goal weighting (a stand-in for the adjoint weight of goal-oriented adaptation, Loseille, Dervieux & Alauzet,
   J. Comput. Phys. 229 (2010)): the local interpolation error counts w = 1 + a exp(-(r/L)^2) times, r the
   distance to the goal point, so a Hessian H is taken as w H (an L^p-optimal size shrinks with w) and a fixed
   (layer or wall) metric M as w M (its sizes divided by sqrt(w)). */
static PetscErrorCode goal_weights(const LmAdaptLoopParams *lp, LmVolume v, double **wgt)
{
  PetscFunctionBegin;
  PetscCall(PetscMalloc1((size_t)v->np + 1, wgt));
  for (LmInt i = 0; i < v->np; i++) {
    double d[3], r2;
    for (int k = 0; k < 3; k++) d[k] = v->xyz[3 * i + k] - lp->goal_point[k];
    r2 = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / (lp->goal_width * lp->goal_width);
    (*wgt)[i] = 1 + lp->goal_weight * exp(-r2);
  }
  PetscFunctionReturn(0);
}

/* met = s flow, intersected with the fixed part where there is one, clamped and graded; *C its complexity */
static PetscErrorCode combine(const LmAdaptLoopParams *lp, LmVolume v, const double *flow, double s, const double *fix, const PetscBool *hasfix, double *met, double *C)
{
  PetscFunctionBegin;
  for (LmInt i = 0; i < 6 * v->np; i++) met[i] = s * flow[i];
  if (fix)
    for (LmInt i = 0; i < v->np; i++)
      if (hasfix[i]) LmMetricIntersect(&met[6 * i], &fix[6 * i], &met[6 * i]);
  LmMetricClampSizes(v->np, met, lp->hmin, lp->hmax, lp->amax);
  PetscCall(LmMetricGradation(v, met, lp->gradation));
  PetscCall(LmMetricComplexity(v, met, C));
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptLoopMetric(const LmAdaptLoopParams *lp, LmVolume v, const double *u, const double *wallf, double *met)
{
  double    *f, *h, *flow, *fix = NULL, *wgt = NULL, N = lp->complexity;
  PetscBool *hasfix = NULL;

  PetscFunctionBegin;
  if (N <= 0) N = v->ntet / 8.485;
  PetscCall(PetscMalloc3((size_t)v->np + 1, &f, 6 * (size_t)v->np + 6, &h, 6 * (size_t)v->np + 6, &flow));
  if (lp->goal_weight > 0) PetscCall(goal_weights(lp, v, &wgt));
  for (int comp = -1; comp < 3; comp++) { /* |u|, then u_x, u_y, u_z */
    for (LmInt i = 0; i < v->np; i++) f[i] = comp < 0 ? LmNorm3(&u[3 * i]) : u[3 * i + comp];
    PetscCall(LmRecoverHessian(v, f, h));
    if (wgt)
      for (LmInt i = 0; i < v->np; i++)
        for (int k = 0; k < 6; k++) h[6 * i + k] *= wgt[i];
    PetscCall(LmMetricNormalizeLp(v, h, lp->p, N, lp->hmin, lp->hmax, lp->amax));
    if (comp < 0) PetscCall(PetscArraycpy(flow, h, 6 * (size_t)v->np));
    else
      for (LmInt i = 0; i < v->np; i++) LmMetricIntersect(&flow[6 * i], &h[6 * i], &flow[6 * i]);
  }
  /* the fixed part: boundary-layer metric where the wall is near, wall metric on the wall */
  if (lp->use_bl || (wallf && lp->wall_err > 0)) {
    PetscCall(PetscCalloc2(6 * (size_t)v->np + 6, &fix, (size_t)v->np + 1, &hasfix));
    if (lp->use_bl) {
      double *dist, *nrm;
      PetscCall(PetscMalloc2((size_t)v->np + 1, &dist, 3 * (size_t)v->np + 3, &nrm));
      PetscCall(LmWallDistance(v, lp->nwall, lp->wall, dist, nrm));
      for (LmInt i = 0; i < v->np; i++) {
        if (dist[i] > lp->bl.thickness) continue;
        PetscCall(LmBLMetricFromDistance(&lp->bl, 1, &dist[i], &nrm[3 * i], PETSC_FALSE, &fix[6 * i]));
        hasfix[i] = PETSC_TRUE;
      }
      PetscCall(PetscFree2(dist, nrm));
    }
    if (wallf && lp->wall_err > 0) PetscCall(wall_metric(lp, v, wallf, fix, hasfix));
    if (wgt) /* the weighted error of the fixed sizes: sizes / sqrt(w) */
      for (LmInt i = 0; i < v->np; i++)
        if (hasfix[i])
          for (int k = 0; k < 6; k++) fix[6 * i + k] *= wgt[i];
  }
  if (!lp->bl_fixed) {
    /* intersections and gradation raise the complexity: scale the whole back to N (complexity ~ scale^(3/2)) */
    double C;
    PetscCall(combine(lp, v, flow, 1.0, fix, hasfix, met, &C));
    for (int it = 0; it < 3; it++) {
      double sc;
      PetscCall(LmMetricComplexity(v, met, &C));
      if (!(C > 0) || fabs(C - N) < 0.02 * N) break;
      sc = pow(N / C, 2.0 / 3.0);
      for (LmInt i = 0; i < 6 * v->np; i++) met[i] *= sc;
      LmMetricClampSizes(v->np, met, lp->hmin, lp->hmax, lp->amax);
    }
  } else {
    /* only the flow metric is scaled: bisection on log s for complexity N */
    double lo = log(1e-4), hi = log(1e2), C, used = lo;
    PetscCall(combine(lp, v, flow, exp(lo), fix, hasfix, met, &C));
    if (C >= N) PetscCall(PetscInfo(NULL, "adapt: the layer and wall metric alone have complexity %g > %g\n", C, N));
    else {
      for (int it = 0; it < 30 && hi - lo > 1e-3; it++) {
        used = 0.5 * (lo + hi);
        PetscCall(combine(lp, v, flow, exp(used), fix, hasfix, met, &C));
        if (fabs(C - N) < 0.01 * N) break;
        if (C > N) hi = used;
        else lo = used;
      }
    }
    PetscCall(PetscInfo(NULL, "adapt: metric complexity %g (target %g), flow metric scaled by %g\n", C, N, exp(used)));
  }
  PetscCall(PetscFree2(fix, hasfix));
  PetscCall(PetscFree(wgt));
  PetscCall(PetscFree3(f, h, flow));
  PetscFunctionReturn(0);
}

static int key_cmp(const void *a, const void *b)
{
  const uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return x < y ? -1 : x > y;
}

static uint64_t edge_key(LmInt a, LmInt b) { return a < b ? ((uint64_t)a << 32) | (uint64_t)b : ((uint64_t)b << 32) | (uint64_t)a; }

/* Taylor-Hood (P2-P1) needs free velocity nodes in the support of every pressure node: a tetrahedron whose six
   edges all lie on boundary triangles (e.g. a wall vertex of surface valence 3 in a single tet with three wall
   faces, which the adaptation can leave) has all ten velocity nodes on the boundary, and with no-slip walls its
   lonely vertex's pressure column is zero (MUMPS: numerically singular, INFOG(1) = -10).  Such a tet is split at
   its centroid into four (each with an interior vertex, the condition of Boffi, SIAM J. Numer. Anal. 34 (1997)
   for 3-D Taylor-Hood); orientation kept (each child replaces one vertex by the centroid). */
PetscErrorCode LmAdaptSplitClosedTets(LmVolume v, LmInt *nsplit)
{
  uint64_t *keys;
  LmInt     nk = 0, nt = v->ntet;

  PetscFunctionBegin;
  *nsplit = 0;
  PetscCall(PetscMalloc1(3 * (size_t)v->nbtri + 1, &keys));
  for (LmInt b = 0; b < v->nbtri; b++)
    for (int j = 0; j < 3; j++) keys[nk++] = edge_key(v->btri[3 * b + j], v->btri[3 * b + (j + 1) % 3]);
  qsort(keys, (size_t)nk, sizeof(*keys), key_cmp);
  for (LmInt t = 0; t < nt; t++) {
    LmInt  c[4], g, ch[4];
    double x[3] = {0, 0, 0};
    int    closed = 1;
    for (int k = 0; k < 4; k++) c[k] = v->tet[4 * t + k];
    for (int a = 0; a < 4 && closed; a++)
      for (int b = a + 1; b < 4 && closed; b++) {
        uint64_t e = edge_key(c[a], c[b]);
        if (!bsearch(&e, keys, (size_t)nk, sizeof(*keys), key_cmp)) closed = 0;
      }
    if (!closed) continue;
    for (int k = 0; k < 4; k++)
      for (int d = 0; d < 3; d++) x[d] += 0.25 * v->xyz[3 * c[k] + d];
    PetscCall(LmVolumeAddPoint(v, x, &g));
    for (int k = 1; k < 4; k++) {
      for (int j = 0; j < 4; j++) ch[j] = j == k ? g : c[j];
      PetscCall(LmVolumeAddTet(v, ch, v->tet_region[t], NULL));
    }
    v->tet[4 * t] = g;
    (*nsplit)++;
  }
  PetscCall(PetscFree(keys));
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
    double *wallf = NULL;
    PetscCall(PetscMalloc1(6 * (size_t)v->np, &met));
    if (solver->wall && q.wall_err > 0) {
      PetscCall(PetscCalloc1((size_t)v->np + 1, &wallf));
      PetscCall(solver->wall(solver->ctx, v, wallf));
    }
    PetscCall(LmAdaptLoopMetric(&q, v, u, wallf, met));
    PetscCall(PetscFree(wallf));
    PetscCall(LmAdaptApply(ad, v, met, &w, &mo));
    PetscCall(LmAdaptGetReport(ad, &rep));
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "adapt cycle %d: %d -> %d tets, %.1f%% unit edges, worst metric quality %.3g, %.2f s\n", (int)c, (int)rep.ntet_in, (int)rep.ntet_out, 100 * rep.after.frac_unit, rep.after.qmin, rep.seconds));
    PetscCall(LmMeshMetricStatsPrint(&rep.after, "adapt cycle"));
    {
      LmInt nsplit;
      PetscCall(LmAdaptSplitClosedTets(w, &nsplit));
      if (nsplit) PetscCall(PetscPrintf(PETSC_COMM_SELF, "adapt cycle %d: split %d tetrahedra whose six edges are all on the boundary (no free velocity node for a pressure node)\n", (int)c, (int)nsplit));
    }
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
