/* LmAdapt: the adaptation driver.  Each iteration sweeps the tets with
 *   split    - the longest edge of a tet if longer than -adapt_lmax (sqrt 2) in the metric,
 *   collapse - the shortest edge of a tet if shorter than -adapt_lmin (1/sqrt 2),
 *   swap     - 2-3 face swaps and edge removals around tets of poor quality,
 *   smooth   - metric-space vertex relocation,
 * a tet changed in a sweep is left for the next one (stamps), until no split or collapse applies
 * (the scheme of MMG3D and MAdLib: Dobrzynski & Frey 2008, Compère et al. 2010). */
#include "adaptimpl.h"
#include <math.h>
#include <time.h>

struct _p_LmAdapt {
  PetscInt         maxit, nfinal, nsliver;
  PetscReal        qfloor, lmax, lmin, lcollmax, ridge_angle, bdy_angle, qswap;
  LmMetricInterp   interp;
  PetscBool        smooth, swap, verbose, wallsplit, reorder;
  LmAdaptProjectFn proj;
  void            *projctx;
  LmAdaptMetricFn  mfn;
  void            *mctx;
  LmAdaptNormalFn  nfn;
  void            *nctx;
  LmASurface       surf; /* LmAdaptSetSurface's hooks (owned) */
  LmAdaptReport    rep;
};

PetscErrorCode LmAdaptCreate(LmAdapt *ad)
{
  LmAdapt a;

  PetscFunctionBegin;
  PetscCall(PetscNew(&a));
  a->maxit       = 30;
  a->nfinal      = 6;
  a->nsliver     = 16;
  a->qfloor      = 0.1;
  a->lmax        = PetscSqrtReal(2.0);
  a->lmin        = 1.0 / PetscSqrtReal(2.0);
  a->lcollmax    = 1.48;
  a->ridge_angle = 45;
  a->bdy_angle   = 10;
  a->qswap       = 0.45;
  a->interp      = LM_METRIC_INTERP_LOG;
  a->smooth      = PETSC_TRUE;
  a->swap        = PETSC_TRUE;
  a->wallsplit   = PETSC_TRUE;
  a->reorder     = PETSC_TRUE;
  *ad            = a;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptDestroy(LmAdapt *ad)
{
  PetscFunctionBegin;
  if (!*ad) PetscFunctionReturn(0);
  PetscCall(LmASurfaceDestroy(&(*ad)->surf));
  PetscCall(PetscFree(*ad));
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptSetFromOptions(LmAdapt a)
{
  const char *interps[] = {"log", "linear", "LmMetricInterp", "LM_METRIC_INTERP_", NULL};
  PetscEnum   e = (PetscEnum)a->interp;
  PetscBool   nosmooth = PETSC_FALSE, noswap = PETSC_FALSE;

  PetscFunctionBegin;
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "Mesh adaptation (lumen adapt)", NULL);
  PetscCall(PetscOptionsInt("-adapt_maxit", "maximum split/collapse/swap/smooth iterations", NULL, a->maxit, &a->maxit, NULL));
  PetscCall(PetscOptionsInt("-adapt_final_rounds", "improvement rounds (sliver collapses and splits, swaps, smoothing, relocation) after the main loop", NULL, a->nfinal, &a->nfinal, NULL));
  PetscCall(PetscOptionsInt("-adapt_sliver_rounds", "rounds of the final sliver stage (tets below 3 x qfloor)", NULL, a->nsliver, &a->nsliver, NULL));
  PetscCall(PetscOptionsReal("-adapt_qfloor", "metric radius ratio below which no operation may go", NULL, a->qfloor, &a->qfloor, NULL));
  PetscCall(PetscOptionsReal("-adapt_lmax", "split edges longer than this (metric length)", NULL, a->lmax, &a->lmax, NULL));
  PetscCall(PetscOptionsReal("-adapt_lmin", "collapse edges shorter than this (metric length)", NULL, a->lmin, &a->lmin, NULL));
  PetscCall(PetscOptionsReal("-adapt_lcollapse", "longest edge a collapse may create", NULL, a->lcollmax, &a->lcollmax, NULL));
  PetscCall(PetscOptionsReal("-adapt_ridge_angle", "dihedral angle (degrees) above which a boundary edge is a ridge", NULL, a->ridge_angle, &a->ridge_angle, NULL));
  PetscCall(PetscOptionsReal("-adapt_bdy_angle", "largest rotation (degrees) of a boundary triangle by an operation", NULL, a->bdy_angle, &a->bdy_angle, NULL));
  PetscCall(PetscOptionsReal("-adapt_qswap", "try swaps around tets of quality below this", NULL, a->qswap, &a->qswap, NULL));
  PetscCall(PetscOptionsEnum("-adapt_interp", "metric interpolation", "LmMetricInterpolate", interps, e, &e, NULL));
  PetscCall(PetscOptionsBool("-adapt_nosmooth", "no vertex smoothing", NULL, nosmooth, &nosmooth, NULL));
  PetscCall(PetscOptionsBool("-adapt_noswap", "no swaps", NULL, noswap, &noswap, NULL));
  PetscCall(PetscOptionsBool("-adapt_wall_split", "split the interior edges of boundary tets whose four vertices are all on the boundary", NULL, a->wallsplit, &a->wallsplit, NULL));
  PetscCall(PetscOptionsBool("-adapt_reorder", "renumber tets and vertices along a space-filling curve after the main loop (memory locality)", NULL, a->reorder, &a->reorder, NULL));
  PetscCall(PetscOptionsBool("-adapt_verbose", "print each iteration", NULL, a->verbose, &a->verbose, NULL));
  PetscOptionsEnd();
  a->interp = (LmMetricInterp)e;
  if (nosmooth) a->smooth = PETSC_FALSE;
  if (noswap) a->swap = PETSC_FALSE;
  PetscCheck(a->nfinal >= 0 && a->nsliver >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-adapt_final_rounds %d / -adapt_sliver_rounds %d must be >= 0", (int)a->nfinal, (int)a->nsliver);
  PetscCheck(a->maxit >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-adapt_maxit %d must be >= 0", (int)a->maxit);
  PetscCheck(a->lmax > 1.0 && a->lmin < 1.0 && a->lmin > 0 && a->lmax > 2 * a->lmin - 1e-12, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-adapt_lmin %g / -adapt_lmax %g: need 0 < lmin < 1 < lmax and lmax >= 2 lmin", a->lmin, a->lmax);
  PetscCheck(a->qfloor >= 0 && a->qfloor < 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-adapt_qfloor %g must be in [0,1)", a->qfloor);
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptSetProjection(LmAdapt a, LmAdaptProjectFn fn, void *ctx)
{
  PetscFunctionBegin;
  a->proj    = fn;
  a->projctx = ctx;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptSetSurfaceNormal(LmAdapt a, LmAdaptNormalFn fn, void *ctx)
{
  PetscFunctionBegin;
  a->nfn  = fn;
  a->nctx = ctx;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptSetSurface(LmAdapt a, LmSurface s)
{
  PetscFunctionBegin;
  PetscCall(LmASurfaceDestroy(&a->surf));
  if (!s || !s->ntri) {
    PetscCall(LmAdaptSetProjection(a, NULL, NULL));
    PetscCall(LmAdaptSetSurfaceNormal(a, NULL, NULL));
    PetscFunctionReturn(0);
  }
  PetscCall(LmASurfaceCreate(s, &a->surf));
  PetscCall(LmAdaptSetProjection(a, LmASurfaceProject, a->surf));
  PetscCall(LmAdaptSetSurfaceNormal(a, LmASurfaceNormal, a->surf));
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptSetMetricFunction(LmAdapt a, LmAdaptMetricFn fn, void *ctx)
{
  PetscFunctionBegin;
  a->mfn  = fn;
  a->mctx = ctx;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptSetVerbose(LmAdapt a, PetscBool v)
{
  PetscFunctionBegin;
  a->verbose = v;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptGetReport(LmAdapt a, LmAdaptReport *rep)
{
  PetscFunctionBegin;
  *rep = a->rep;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptReportPrint(const LmAdaptReport *r)
{
  PetscFunctionBegin;
  PetscCall(LmMeshMetricStatsPrint(&r->before, "adapt: input "));
  PetscCall(LmMeshMetricStatsPrint(&r->after, "adapt: output"));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "adapt: %d iterations, %.3g s wall, %.3g s cpu (%.0f output tets per cpu second): %d splits, %d collapses, %d 3-2 swaps, %d edge swaps, %d 2-3 swaps, %d smoothings, %d refused (%d splits, %d collapses)\n", (int)r->iterations, r->seconds, r->cpu_seconds, r->cpu_seconds > 0 ? r->ntet_out / r->cpu_seconds : 0.0, (int)r->nsplit, (int)r->ncollapse, (int)r->nswap32, (int)r->nswapedge, (int)r->nswap23, (int)r->nsmooth, (int)r->nrejected, (int)r->nrej_split, (int)r->nrej_collapse));
  PetscFunctionReturn(0);
}

static PetscErrorCode sweep_split(LmAMesh *M, LmInt *count)
{
  LmInt nt = M->nt, c0 = M->rep->nsplit;

  PetscFunctionBegin;
  M->curstamp++;
  for (LmInt t = 0; t < nt; t++) {
    LmInt    *c = &M->tet[8 * t], a, b;
    double    lbest = M->lmax;
    int       ebest = -1;
    PetscBool done;
    if (c[0] < 0 || M->stamp[t] == M->curstamp || M->fail[0][t] > M->stamp[t]) continue;
    PetscBool shrt = PETSC_FALSE;
    for (int e = 0; e < 6; e++) {
      double lx, ly, l;
      LmAMeshEdgeEnds(M, c[LmAEdge[e][0]], c[LmAEdge[e][1]], &lx, &ly);
      if (!shrt && lx * ly < M->lmin * M->lmin && (0.5 * (lx + ly) < M->lmin || LmALogMean(lx, ly) < M->lmin)) shrt = PETSC_TRUE;
      if (0.5 * (lx + ly) <= lbest) continue; /* the log mean is below the arithmetic one */
      l = LmALogMean(lx, ly);
      if (l > lbest) lbest = l, ebest = e;
    }
    /* no short edge either: the collapse sweep that follows skips it unless it changes (the same test) */
    if (!shrt) M->fail[1][t] = M->curstamp;
    if (ebest < 0) { /* no long edge: skipped until the tet changes */
      M->fail[0][t] = M->curstamp;
      continue;
    }
    a = c[LmAEdge[ebest][0]], b = c[LmAEdge[ebest][1]];
    if (LmAMeshEdgeFailed(M, a, b)) { /* refused from another tet of its shell in this sweep */
      M->fail[0][t] = M->curstamp;
      continue;
    }
    PetscCall(LmAdaptSplitEdge(M, t, a, b, &done));
    if (!done && M->tet[8 * t] >= 0) {
      M->fail[0][t] = M->curstamp;
      PetscCall(LmAMeshEdgeSetFailed(M, a, b));
    }
  }
  *count = M->rep->nsplit - c0;
  PetscFunctionReturn(0);
}

static PetscErrorCode sweep_collapse(LmAMesh *M, LmInt *count)
{
  LmInt nt = M->nt, c0 = M->rep->ncollapse;

  PetscFunctionBegin;
  M->curstamp++;
  for (LmInt t = 0; t < nt; t++) {
    LmInt    *c = &M->tet[8 * t], a, b;
    double    lbest = M->lmin;
    int       ebest = -1;
    PetscBool done = PETSC_FALSE;
    if (c[0] < 0 || M->stamp[t] == M->curstamp || M->fail[1][t] > M->stamp[t]) continue;
    PetscBool lng = PETSC_FALSE;
    for (int e = 0; e < 6; e++) {
      double lx, ly, l;
      LmAMeshEdgeEnds(M, c[LmAEdge[e][0]], c[LmAEdge[e][1]], &lx, &ly);
      if (!lng && 0.5 * (lx + ly) > M->lmax && (lx * ly > M->lmax * M->lmax || LmALogMean(lx, ly) > M->lmax)) lng = PETSC_TRUE;
      if (lx * ly >= lbest * lbest) continue; /* the log mean is above the geometric one */
      l = LmALogMean(lx, ly);
      if (l < lbest) lbest = l, ebest = e;
    }
    /* no long edge either: the next split sweep skips it unless it changes (the same test) */
    if (!lng) M->fail[0][t] = M->curstamp;
    if (ebest < 0) { /* no short edge: skipped until the tet changes */
      M->fail[1][t] = M->curstamp;
      continue;
    }
    a = c[LmAEdge[ebest][0]], b = c[LmAEdge[ebest][1]];
    if (LmAMeshEdgeFailed(M, a, b)) {
      M->fail[1][t] = M->curstamp;
      continue;
    }
    PetscCall(LmAdaptCollapseEdge(M, t, a, b, &done));
    if (!done && M->tet[8 * t] >= 0) PetscCall(LmAdaptCollapseEdge(M, t, b, a, &done));
    if (!done && M->tet[8 * t] >= 0) {
      M->fail[1][t] = M->curstamp;
      PetscCall(LmAMeshEdgeSetFailed(M, a, b));
    }
  }
  *count = M->rep->ncollapse - c0;
  PetscFunctionReturn(0);
}

static PetscErrorCode sweep_swap(LmAMesh *M, double qswap, LmInt *count)
{
  LmInt nt = M->nt, c0 = M->rep->nswap23 + M->rep->nswap32 + M->rep->nswapedge;

  PetscFunctionBegin;
  M->curstamp++;
  for (LmInt t = 0; t < nt; t++) {
    PetscBool done = PETSC_FALSE;
    if (M->tet[8 * t] < 0 || M->stamp[t] == M->curstamp || M->qual[t] >= qswap || M->fail[2][t] > M->stamp[t]) continue;
    for (int e = 0; e < 6 && !done; e++) PetscCall(LmAdaptSwapEdge(M, t, M->tet[8 * t + LmAEdge[e][0]], M->tet[8 * t + LmAEdge[e][1]], qswap, &done));
    for (int f = 0; f < 4 && !done; f++) PetscCall(LmAdaptSwapFace(M, t, f, &done));
    if (!done && M->tet[8 * t] >= 0) M->fail[2][t] = M->curstamp;
  }
  *count = M->rep->nswap23 + M->rep->nswap32 + M->rep->nswapedge - c0;
  PetscFunctionReturn(0);
}

static PetscErrorCode sweep_smooth(LmAMesh *M, double qsmooth, LmInt *count)
{
  LmInt np = M->np, c0 = M->rep->nsmooth, G;

  PetscFunctionBegin;
  M->curstamp++;
  /* vertices of tets below qsmooth */
  M->vgen++;
  G = M->vgen;
  for (LmInt t = 0; t < M->nt; t++)
    if (M->tet[8 * t] >= 0 && M->qual[t] < qsmooth)
      for (int k = 0; k < 4; k++) M->vmark[M->tet[8 * t + k]] = -G;
  M->smemo = PETSC_TRUE;
  for (LmInt v = 0; v < np; v++) {
    PetscBool done;
    if (M->vmark[v] != -G) continue;
    PetscCall(LmAdaptSmoothVertex(M, v, &done));
  }
  M->smemo = PETSC_FALSE;
  *count = M->rep->nsmooth - c0;
  PetscFunctionReturn(0);
}

/* sliver removal: tets below qbad lose an edge by a collapse judged on quality alone, or get
   their longest edge split and the new vertex smoothed */
static PetscErrorCode sweep_bad(LmAMesh *M, double qbad, LmInt *count)
{
  LmInt nt = M->nt, c0 = M->rep->ncollapse + M->rep->nsplit;

  PetscFunctionBegin;
  M->curstamp++;
  M->relax = PETSC_TRUE;
  for (LmInt t = 0; t < nt; t++) {
    PetscBool done = PETSC_FALSE;
    if (M->tet[8 * t] < 0 || M->stamp[t] == M->curstamp || M->qual[t] >= qbad) continue;
    for (int e = 0; e < 6 && !done; e++) {
      LmInt a = M->tet[8 * t + LmAEdge[e][0]], b = M->tet[8 * t + LmAEdge[e][1]];
      PetscCall(LmAdaptCollapseEdge(M, t, a, b, &done));
      if (!done) PetscCall(LmAdaptCollapseEdge(M, t, b, a, &done));
    }
    if (!done) { /* a tet with two boundary faces: split the edge joining their opposite vertices */
      LmInt *c = &M->tet[8 * t];
      int    fb[4], nbf = 0;
      for (int f = 0; f < 4; f++)
        if (M->tet[8 * t + 4 + f] < 0) fb[nbf++] = f;
      if (nbf == 2) {
        PetscCall(LmAdaptSplitEdge(M, t, c[fb[0]], c[fb[1]], &done));
      }
    }
    if (!done && M->tet[8 * t] >= 0) { /* split its edges longer than 1, longest first, then relocate the new vertex */
      LmInt *c = &M->tet[8 * t];
      double len[6];
      int    order[6];
      for (int e = 0; e < 6; e++) len[e] = LmAMeshEdgeLength(M, c[LmAEdge[e][0]], c[LmAEdge[e][1]]), order[e] = e;
      for (int i = 1; i < 6; i++)
        for (int j = i; j > 0 && len[order[j]] > len[order[j - 1]]; j--) {
          int s = order[j];
          order[j] = order[j - 1], order[j - 1] = s;
        }
      for (int i = 0; i < 6 && !done && len[order[i]] > 1.0; i++) {
        PetscCall(LmAdaptSplitEdge(M, t, c[LmAEdge[order[i]][0]], c[LmAEdge[order[i]][1]], &done));
        if (done) {
          PetscBool moved;
          PetscCall(LmAdaptSmoothVertex(M, M->np - 1, &moved));
        }
      }
    }
  }
  M->relax = PETSC_FALSE;
  *count = M->rep->ncollapse + M->rep->nsplit - c0;
  PetscFunctionReturn(0);
}

/* a tet with a boundary face and all four vertices on the boundary has no interior node: the gradient of
   the flow in it, hence the wall shear stress of its wall face, comes from boundary values only (zero on a
   no-slip wall).  Its interior edges (joining two boundary points through the fluid, closed shell) are split
   at the midpoint and the new vertex smoothed, so every boundary face sees an interior vertex. */
static PetscErrorCode sweep_wall_tets(LmAMesh *M, LmInt *count)
{
  LmInt nt = M->nt, c0 = M->rep->nsplit;

  PetscFunctionBegin;
  M->curstamp++;
  M->relax = PETSC_TRUE;
  for (LmInt t = 0; t < nt; t++) {
    LmInt    *c = &M->tet[8 * t];
    PetscBool bface = PETSC_FALSE, done = PETSC_FALSE;
    if (c[0] < 0 || M->stamp[t] == M->curstamp) continue;
    for (int f = 0; f < 4; f++)
      if (M->tet[8 * t + 4 + f] < 0) bface = PETSC_TRUE;
    if (!bface || !(M->vflag[c[0]] & M->vflag[c[1]] & M->vflag[c[2]] & M->vflag[c[3]] & LM_AV_BDY)) continue;
    for (int e = 0; e < 6 && !done; e++) {
      LmInt     a = c[LmAEdge[e][0]], b = c[LmAEdge[e][1]], n, sh[64], ring[66];
      PetscBool open;
      PetscCall(LmAMeshShell(M, t, a, b, &n, sh, ring, &open));
      if (n <= 0 || open) continue;
      PetscCall(LmAdaptSplitEdge(M, t, a, b, &done));
      if (done) {
        PetscBool moved;
        PetscCall(LmAdaptSmoothVertex(M, M->np - 1, &moved));
      }
    }
  }
  M->relax = PETSC_FALSE;
  *count = M->rep->nsplit - c0;
  PetscFunctionReturn(0);
}

/* sliver removal by relocation: every vertex of a tet below qbad moves to maximise the worst quality
   of its ball (relocate.c) */
static PetscErrorCode sweep_relocate(LmAMesh *M, double qbad, LmInt *count)
{
  LmInt c0 = M->rep->nsmooth, G;

  PetscFunctionBegin;
  M->curstamp++;
  M->vgen++;
  G = M->vgen;
  {
    LmInt n = 0, *list;
    for (LmInt t = 0; t < M->nt; t++)
      if (M->tet[8 * t] >= 0 && M->qual[t] < qbad)
        for (int k = 0; k < 4; k++)
          if (M->vmark[M->tet[8 * t + k]] != -G) M->vmark[M->tet[8 * t + k]] = -G, n++;
    PetscCall(PetscMalloc1((size_t)n + 1, &list));
    n = 0;
    for (LmInt v = 0; v < M->np; v++)
      if (M->vmark[v] == -G) list[n++] = v;
    for (LmInt i = 0; i < n; i++) { /* relocate.c uses vmark itself */
      PetscBool done;
      PetscCall(LmAdaptRelocateVertex(M, list[i], &done));
    }
    PetscCall(PetscFree(list));
  }
  *count = M->rep->nsmooth - c0;
  PetscFunctionReturn(0);
}

/* final sliver removal: every tet still below qbad is attacked in turn by edge swaps and face swaps,
   max-min relocation of its vertices, collapse of its edges (shortest first) and strict splits of its
   edges (longest first, the split point searched and the new vertex relocated); every move is accepted
   only when all touched tets stay positive and the worst quality of the cavity rises (swaps, relocation
   and relaxed collapses test that themselves; the split through M->strict). */
static PetscErrorCode sweep_sliver(LmAMesh *M, double qbad, PetscBool swap, LmInt since, LmInt *count, LmInt *left)
{
  LmInt nt = M->nt, nbad = 0;

  PetscFunctionBegin;
  *count = 0;
  M->curstamp++;
  M->relax  = PETSC_TRUE;
  M->strict = PETSC_TRUE;
  for (LmInt t = 0; t < nt; t++) {
    PetscBool done = PETSC_FALSE;
    LmInt    *c    = &M->tet[8 * t];
    double    len[6];
    int       order[6];
    if (c[0] < 0 || M->qual[t] >= qbad) continue;
    nbad++;
    if (M->stamp[t] < since) continue; /* attacked in an earlier round and unchanged since */
    if (swap) {
      for (int e = 0; e < 6 && !done; e++) PetscCall(LmAdaptSwapEdge(M, t, c[LmAEdge[e][0]], c[LmAEdge[e][1]], qbad, &done));
      for (int f = 0; f < 4 && !done; f++) PetscCall(LmAdaptSwapFace(M, t, f, &done));
    }
    if (done) {
      (*count)++;
      continue;
    }
    {
      LmInt v[4] = {c[0], c[1], c[2], c[3]};
      for (int k = 0; k < 4; k++) {
        PetscBool moved;
        PetscCall(LmAdaptRelocateVertex(M, v[k], &moved));
        if (moved) (*count)++;
        if (M->tet[8 * t] != v[0] || M->qual[t] >= qbad) break;
      }
      if (M->qual[t] >= qbad) continue;
    }
    for (int e = 0; e < 6; e++) len[e] = LmAMeshEdgeLength(M, c[LmAEdge[e][0]], c[LmAEdge[e][1]]), order[e] = e;
    for (int i = 1; i < 6; i++)
      for (int j = i; j > 0 && len[order[j]] < len[order[j - 1]]; j--) {
        int s = order[j];
        order[j] = order[j - 1], order[j - 1] = s;
      }
    for (int i = 0; i < 6 && !done; i++) { /* collapses, shortest edge first */
      LmInt a = c[LmAEdge[order[i]][0]], b = c[LmAEdge[order[i]][1]];
      PetscCall(LmAdaptCollapseEdge(M, t, a, b, &done));
      if (!done && M->tet[8 * t] >= 0) PetscCall(LmAdaptCollapseEdge(M, t, b, a, &done));
    }
    for (int i = 5; i >= 0 && !done && M->tet[8 * t] >= 0; i--) { /* strict splits, longest edge first */
      PetscCall(LmAdaptSplitEdge(M, t, c[LmAEdge[order[i]][0]], c[LmAEdge[order[i]][1]], &done));
      if (done) {
        PetscBool moved;
        PetscCall(LmAdaptRelocateVertex(M, M->np - 1, &moved));
      }
    }
    if (done) (*count)++;
  }
  M->relax  = PETSC_FALSE;
  M->strict = PETSC_FALSE;
  *left     = nbad;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptApply(LmAdapt a, LmVolume in, const double *met, LmVolume *out, double **metout)
{
  LmAMesh        M;
  PetscLogDouble t0, t1;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(&a->rep, sizeof(a->rep)));
  PetscCall(LmMeshComputeMetricStats(in, met, &a->rep.before));
  PetscCall(PetscTime(&t0));
  clock_t c0 = clock();
  a->rep.np_in   = in->np;
  a->rep.ntet_in = in->ntet;
  PetscCall(LmAMeshCreate(in, met, cos(a->ridge_angle * PETSC_PI / 180.0), &M));
  M.rep      = &a->rep;
  M.interp   = a->interp;
  M.proj     = a->proj;
  M.projctx  = a->projctx;
  M.mfn      = a->mfn;
  M.mctx     = a->mctx;
  M.nfn      = a->nfn;
  M.nctx     = a->nctx;
  M.qfloor   = a->qfloor;
  M.lmax     = a->lmax;
  M.lmin     = a->lmin;
  M.lcollmax = a->lcollmax;
  M.cos_bdy  = cos(a->bdy_angle * PETSC_PI / 180.0);
  LmInt  prev = LM_INT_MAX, stall = 0;
  double tsw[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}; /* cpu s per sweep kind (-info) */
#define LM_ATIME(i, call) \
  do { \
    clock_t q_ = clock(); \
    call; \
    tsw[i] += (double)(clock() - q_) / CLOCKS_PER_SEC; \
  } while (0)
  for (LmInt it = 0; it < a->maxit; it++) {
    LmInt ns = 0, nc = 0, nw = 0, nm = 0;
    LM_ATIME(0, PetscCall(sweep_split(&M, &ns)));
    LM_ATIME(1, PetscCall(sweep_collapse(&M, &nc)));
    if (a->swap) LM_ATIME(2, PetscCall(sweep_swap(&M, a->qswap, &nw)));
    if (a->smooth) LM_ATIME(3, PetscCall(sweep_smooth(&M, a->qswap, &nm)));
    a->rep.iterations = it + 1;
    if (a->verbose) PetscCall(PetscPrintf(PETSC_COMM_SELF, "adapt: iteration %d: %d tets, %d splits, %d collapses, %d swaps, %d smoothings\n", (int)it, (int)M.nalive, (int)ns, (int)nc, (int)nw, (int)nm));
    /* stop when nothing changes, when the remaining work is a small fraction, or when it stalls
       (the same few edges split and collapse in turn) */
    /* oscillation: as many collapses as splits, and the work no longer shrinking */
    if (it >= 3 && nc > 0.3 * ns && ns + nc >= 0.8 * prev) stall++;
    else stall = 0;
    prev = ns + nc;
    if (ns + nc == 0 || (it >= 3 && (ns + nc < 0.01 * M.nalive || stall >= 3))) break;
  }
  if (a->reorder) LM_ATIME(8, PetscCall(LmAMeshReorder(&M, in->np)));
  clock_t c1 = clock();
  for (int k = 0; k < a->nfinal; k++) { /* final improvement */
    LmInt nw = 0, nm = 0, nb = 0;
    LmInt nr = 0;
    LM_ATIME(4, PetscCall(sweep_bad(&M, 2 * a->qfloor, &nb)));
    if (a->swap) LM_ATIME(5, PetscCall(sweep_swap(&M, a->qswap, &nw)));
    if (a->smooth) LM_ATIME(6, PetscCall(sweep_smooth(&M, a->qswap, &nm)));
    if (a->smooth) LM_ATIME(7, PetscCall(sweep_relocate(&M, 2 * a->qfloor, &nr)));
    PetscCall(PetscInfo(NULL, "final round %d: %d bad-tet moves, %d swaps, %d smoothings, %d relocations\n", k, (int)nb, (int)nw, (int)nm, (int)nr));
    if (nw + nm + nb + nr == 0) break;
  }
  clock_t c2 = clock();
  if (a->wallsplit) {
    LmInt nws = 0, nw = 0, nm = 0;
    PetscCall(sweep_wall_tets(&M, &nws));
    if (nws && a->swap) PetscCall(sweep_swap(&M, a->qswap, &nw));
    if (nws && a->smooth) PetscCall(sweep_smooth(&M, a->qswap, &nm));
    if (a->verbose) PetscCall(PetscPrintf(PETSC_COMM_SELF, "adapt: %d interior edges of all-boundary tets split\n", (int)nws));
  }
  clock_t c3 = clock();
  for (int k = 0, since = 0; k < a->nsliver; k++) { /* final sliver removal below the floor */
    LmInt   nmoves = 0, nleft = 0, s0 = M.curstamp + 1;
    clock_t q0     = clock();
    PetscCall(sweep_sliver(&M, 3 * a->qfloor, a->swap, since, &nmoves, &nleft));
    since = s0;
    PetscCall(PetscInfo(NULL, "sliver round %d: %d tets below %g, %d moves, %.2f cpu s\n", k, (int)nleft, 3 * a->qfloor, (int)nmoves, (double)(clock() - q0) / CLOCKS_PER_SEC));
    if (!nleft || !nmoves) break;
  }
  PetscCall(PetscInfo(NULL, "cpu s: main loop %.2f, final improvement %.2f, wall tets %.2f, sliver stage %.2f\n", (double)(c1 - c0) / CLOCKS_PER_SEC, (double)(c2 - c1) / CLOCKS_PER_SEC, (double)(c3 - c2) / CLOCKS_PER_SEC, (double)(clock() - c3) / CLOCKS_PER_SEC));
  PetscCall(PetscInfo(NULL, "cpu s: main loop split %.2f, collapse %.2f, swap %.2f, smooth %.2f; final bad %.2f, swap %.2f, smooth %.2f, relocate %.2f; reorder %.2f\n", tsw[0], tsw[1], tsw[2], tsw[3], tsw[4], tsw[5], tsw[6], tsw[7], tsw[8]));
  PetscCall(PetscInfo(NULL, "relocation: %.0f searches, %.0f candidates measured\n", M.nrelcall, M.nreleval));
#undef LM_ATIME
  PetscCall(LmAMeshExport(&M, in, out, metout));
  PetscCall(PetscTime(&t1));
  a->rep.seconds     = t1 - t0;
  a->rep.cpu_seconds = (double)(clock() - c0) / CLOCKS_PER_SEC;
  a->rep.np_out   = (*out)->np;
  a->rep.ntet_out = (*out)->ntet;
  PetscCall(LmAMeshDestroy(&M));
  if (metout) PetscCall(LmMeshComputeMetricStats(*out, *metout, &a->rep.after));
  else PetscCall(PetscMemzero(&a->rep.after, sizeof(a->rep.after)));
  PetscFunctionReturn(0);
}
