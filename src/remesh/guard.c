/* Self-intersection guard of the mesh improvement (optimise.c): a proposed local change (a vertex
 * move, an edge collapse, flip or split) is only made when none of the triangles it creates meets a
 * triangle of the surface other than through shared vertices or edges, decided exactly
 * (LmTriTriIntersect / LmTriTriIntersectAdjacent on LmOrient3d, src/mesh/tritri.c).  The
 * candidates come from an AABB tree (src/mesh/aabb.h) over a snapshot of the surface, kept
 * conservative while the surface changes: a triangle of the snapshot that changed (moved vertices,
 * new vertices) gets its box in the tree enlarged to hold the new triangle too, up to the root, so
 * a box query still finds it; a new triangle (an edge split) is kept in a short list tested
 * directly.  The snapshot is retaken when the triangle ids change (compaction) or the list grows
 * long.  A remesher that starts from a surface without self-intersections never makes one. */
#include "remeshimpl.h"
#include <math.h>

static inline float fdown(double x)
{
  float f = (float)x;
  return (double)f > x ? nextafterf(f, -INFINITY) : f;
}
static inline float fup(double x)
{
  float f = (float)x;
  return (double)f < x ? nextafterf(f, INFINITY) : f;
}

PetscErrorCode LmGuardRebuild(LmGuard *g, LmSurface s)
{
  LmInt      n = 0;
  LmAABBTree T;

  PetscFunctionBegin;
  if (!g || g->off) PetscFunctionReturn(0);
  PetscCall(LmAABBTreeDestroy(&g->tree));
  if (!g->sh) PetscCall(LmSurfaceCreate(&g->sh));
  for (LmInt t = 0; t < s->ntri; t++) n += s->tri[3 * t] >= 0;
  PetscCall(LmSurfaceSetSize(g->sh, s->np, n));
  PetscCall(PetscArraycpy(g->sh->xyz, s->xyz, 3 * (size_t)s->np));
  PetscCall(PetscStrncpy(g->sh->name, s->name, sizeof(g->sh->name)));
  PetscCall(PetscFree3(g->sid, g->pos, g->leaf));
  PetscCall(PetscFree(g->parent));
  PetscCall(PetscFree(g->inv));
  PetscCall(PetscMalloc3((size_t)n + 1, &g->sid, (size_t)n + 1, &g->pos, (size_t)n + 1, &g->leaf));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &g->inv));
  g->ninv = s->ntri;
  n       = 0;
  for (LmInt t = 0; t < s->ntri; t++) {
    const LmInt *v = s->tri + 3 * t;
    g->inv[t]      = -1;
    if (v[0] < 0) continue;
    for (int k = 0; k < 3; k++) g->sh->tri[3 * n + k] = v[k];
    g->sh->tag[n] = s->tag[t];
    g->inv[t]     = n;
    g->sid[n++]   = t;
  }
  PetscCall(LmAABBTreeCreate(g->sh, &g->tree));
  T = g->tree;
  { /* planar tags (caps): pairs within one are not tested (see LmGuardClear) */
    double N[64][3], C[64][4], dev[64], ext[64];
    PetscCall(PetscArrayzero(&N[0][0], 64 * 3));
    PetscCall(PetscArrayzero(&C[0][0], 64 * 4));
    PetscCall(PetscArrayzero(dev, 64));
    PetscCall(PetscArrayzero(ext, 64));
    for (LmInt t = 0; t < s->ntri; t++) {
      const LmInt *v = s->tri + 3 * t;
      LmInt        tg = s->tag[t];
      double       e1[3], e2[3], n[3];
      if (v[0] < 0 || tg < 0 || tg >= 64) continue;
      LmSub3(s->xyz + 3 * v[1], s->xyz + 3 * v[0], e1);
      LmSub3(s->xyz + 3 * v[2], s->xyz + 3 * v[0], e2);
      LmCross3(e1, e2, n);
      for (int i = 0; i < 3; i++) N[tg][i] += n[i], C[tg][i] += s->xyz[3 * v[0] + i];
      C[tg][3] += 1;
    }
    for (LmInt t = 0; t < s->ntri; t++) {
      const LmInt *v = s->tri + 3 * t;
      LmInt        tg = s->tag[t];
      if (v[0] < 0 || tg < 0 || tg >= 64) continue;
      double nl = LmNorm3(N[tg]), c[3];
      for (int i = 0; i < 3; i++) c[i] = C[tg][i] / C[tg][3];
      for (int k = 0; k < 3; k++) {
        double d[3];
        LmSub3(s->xyz + 3 * v[k], c, d);
        ext[tg] = PetscMax(ext[tg], LmNorm3(d));
        dev[tg] = PetscMax(dev[tg], nl > 0 ? PetscAbsReal(LmDot3(d, N[tg])) / nl : PETSC_MAX_REAL);
      }
    }
    g->planar = 0;
    for (int tg = 0; tg < 64; tg++)
      if (C[tg][3] > 0 && dev[tg] <= 1e-7 * ext[tg]) g->planar |= (uint64_t)1 << tg;
  }
  /* parents, tree position of each snapshot triangle and the leaf holding it */
  PetscCall(PetscMalloc1((size_t)T->nnodes + 1, &g->parent));
  if (T->nnodes) g->parent[0] = -1;
  for (LmInt nd = 0; nd < T->nnodes; nd++) {
    if (T->child[nd] >= 0) g->parent[T->child[nd]] = g->parent[T->child[nd] + 1] = nd;
    else
      for (LmInt k = T->first[nd]; k < T->first[nd] + T->count[nd]; k++) {
        g->pos[T->perm[k]] = k;
        g->leaf[k]         = nd;
      }
  }
  for (LmInt i = 0; i < g->ndl; i++)
    if (g->dl[i] < g->dcap) g->dirty[g->dl[i]] = 0;
  g->ndl = 0;
  g->nrebuild++;
  PetscFunctionReturn(0);
}

PetscErrorCode LmGuardFree(LmGuard *g)
{
  PetscFunctionBegin;
  PetscCall(LmAABBTreeDestroy(&g->tree));
  PetscCall(LmSurfaceDestroy(&g->sh));
  PetscCall(PetscFree3(g->sid, g->pos, g->leaf));
  PetscCall(PetscFree(g->parent));
  PetscCall(PetscFree(g->inv));
  PetscCall(PetscFree(g->dirty));
  PetscCall(PetscFree(g->dl));
  PetscCall(PetscFree(g->cand));
  g->dcap = g->dlcap = g->ccap = g->ndl = g->ncand = g->ninv = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode LmGuardPoint(LmGuard *g, LmSurface s, LmInt v)
{
  PetscFunctionBegin;
  if (!g || !g->tree) PetscFunctionReturn(0);
  if (v >= g->sh->np) { /* new points (the tree does not look at np) */
    LmInt np0 = g->sh->np;
    PetscCall(LmSurfaceSetSize(g->sh, s->np, g->sh->ntri));
    PetscCall(PetscArraycpy(g->sh->xyz + 3 * np0, s->xyz + 3 * np0, 3 * (size_t)(s->np - np0)));
  }
  for (int i = 0; i < 3; i++) g->sh->xyz[3 * v + i] = s->xyz[3 * v + i];
  PetscFunctionReturn(0);
}

PetscErrorCode LmGuardTouch(LmGuard *g, LmSurface s, LmInt t)
{
  PetscFunctionBegin;
  if (!g || !g->tree || s->tri[3 * t] < 0) PetscFunctionReturn(0);
  if (t < g->ninv && g->inv[t] >= 0) { /* in the snapshot: copy it and enlarge its boxes */
    LmInt        q = g->inv[t], k = g->pos[q], nd = g->leaf[k];
    LmAABBTree   T = g->tree;
    const LmInt *v = s->tri + 3 * t;
    float        b[6];
    for (int i = 0; i < 3; i++) {
      PetscCheck(v[i] < g->sh->np, PETSC_COMM_SELF, PETSC_ERR_PLIB, "guard: triangle %d refers to point %d beyond the snapshot's %d", (int)t, (int)v[i], (int)g->sh->np);
      g->sh->tri[3 * q + i] = v[i];
    }
    for (int d = 0; d < 3; d++) {
      double a = s->xyz[3 * v[0] + d], bb = s->xyz[3 * v[1] + d], c = s->xyz[3 * v[2] + d];
      b[d]     = fdown(PetscMin(a, PetscMin(bb, c)));
      b[d + 3] = fup(PetscMax(a, PetscMax(bb, c)));
    }
    for (int d = 0; d < 3; d++) {
      T->tribox[6 * (size_t)k + d]     = PetscMin(T->tribox[6 * (size_t)k + d], b[d]);
      T->tribox[6 * (size_t)k + d + 3] = PetscMax(T->tribox[6 * (size_t)k + d + 3], b[d + 3]);
    }
    for (; nd >= 0; nd = g->parent[nd]) {
      int grew = 0;
      for (int d = 0; d < 3; d++) {
        if (b[d] < T->box[6 * (size_t)nd + d]) T->box[6 * (size_t)nd + d] = b[d], grew = 1;
        if (b[d + 3] > T->box[6 * (size_t)nd + d + 3]) T->box[6 * (size_t)nd + d + 3] = b[d + 3], grew = 1;
      }
      if (!grew) break; /* the ancestors hold this node's box already */
    }
    PetscFunctionReturn(0);
  }
  if (t >= g->dcap) { /* a new triangle: the list */
    unsigned char *d;
    LmInt          cap = PetscMax(2 * g->dcap, t + 1024);
    PetscCall(PetscCalloc1(cap, &d));
    if (g->dcap) PetscCall(PetscArraycpy(d, g->dirty, g->dcap));
    PetscCall(PetscFree(g->dirty));
    g->dirty = d, g->dcap = cap;
  }
  if (g->dirty[t]) PetscFunctionReturn(0);
  if (g->ndl >= g->dlcap) {
    LmInt *l, cap = PetscMax(2 * g->dlcap, 256);
    PetscCall(PetscMalloc1(cap, &l));
    if (g->ndl) PetscCall(PetscArraycpy(l, g->dl, g->ndl));
    PetscCall(PetscFree(g->dl));
    g->dl = l, g->dlcap = cap;
  }
  g->dirty[t]     = 1;
  g->dl[g->ndl++] = t;
  if (g->ndl > 256) PetscCall(LmGuardRebuild(g, s));
  PetscFunctionReturn(0);
}

static PetscErrorCode cand_add(void *ctx, LmInt k)
{
  LmGuard *g = (LmGuard *)ctx;

  PetscFunctionBegin;
  if (g->ncand >= g->ccap) {
    LmInt *c, cap = PetscMax(2 * g->ccap, 256);
    PetscCall(PetscMalloc1(cap, &c));
    if (g->ncand) PetscCall(PetscArraycpy(c, g->cand, g->ncand));
    PetscCall(PetscFree(g->cand));
    g->cand = c, g->ccap = cap;
  }
  g->cand[g->ncand++] = g->sid[k];
  PetscFunctionReturn(0);
}

/* does the new triangle (ids iv, corners P) meet triangle u of s (other than through shared ids)? */
static inline void tribox(const double *const P[3], double b[6])
{
  for (int d = 0; d < 3; d++) {
    b[d]     = PetscMin(P[0][d], PetscMin(P[1][d], P[2][d]));
    b[d + 3] = PetscMax(P[0][d], PetscMax(P[1][d], P[2][d]));
  }
}
static inline int box_overlap(const double *a, const double *b)
{
  return !(a[3] < b[0] || b[3] < a[0] || a[4] < b[1] || b[4] < a[1] || a[5] < b[2] || b[5] < a[2]);
}

PetscErrorCode LmGuardClear(LmGuard *g, LmSurface s, LmInt n, const LmInt *tv, const double *const *P, LmInt nex, const LmInt *excl, PetscBool *clear)
{
  PetscFunctionBegin;
  *clear = PETSC_TRUE;
  if (!g || !g->tree) PetscFunctionReturn(0);
  /* the region of the change has one tag when all its replaced triangles do; within a planar tag (a
     cap) the ring checks of the optimiser (every new triangle keeps its orientation in the plane, the
     ring's outline is kept) leave a valid planar triangulation, so pairs of that tag are not tested
     (they are nearly coplanar: exact arithmetic every time) */
  LmInt ptag = -1;
  if (nex > 0 && s->tag[excl[0]] >= 0 && s->tag[excl[0]] < 64 && (g->planar >> s->tag[excl[0]] & 1)) {
    ptag = s->tag[excl[0]];
    for (LmInt j = 1; j < nex; j++)
      if (s->tag[excl[j]] != ptag) ptag = -1;
  }
  /* the new triangles among themselves */
  for (LmInt k = 0; k < n && ptag < 0; k++)
    for (LmInt l = k + 1; l < n; l++)
      if (LmTriTriIntersectAdjacent(P + 3 * k, tv + 3 * k, P + 3 * l, tv + 3 * l)) {
        *clear = PETSC_FALSE;
        g->nreject++;
        PetscFunctionReturn(0);
      }
  double nb[6 * 64], box[6] = {PETSC_MAX_REAL, PETSC_MAX_REAL, PETSC_MAX_REAL, -PETSC_MAX_REAL, -PETSC_MAX_REAL, -PETSC_MAX_REAL};
  PetscCheck(n <= 64, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "guard: %d new triangles, at most 64", (int)n);
  for (LmInt k = 0; k < n; k++) { /* one tree query with the box of all the new triangles */
    tribox(P + 3 * k, nb + 6 * k);
    for (int d = 0; d < 3; d++) box[d] = PetscMin(box[d], nb[6 * k + d]), box[d + 3] = PetscMax(box[d + 3], nb[6 * k + d + 3]);
  }
  g->ncand = 0;
  PetscCall(LmAABBTreeBoxQuery(g->tree, box, PETSC_FALSE, cand_add, g));
  g->nquery++;
  for (LmInt i = 0; i < g->ncand + g->ndl; i++) {
    LmInt u = i < g->ncand ? g->cand[i] : g->dl[i - g->ncand];
    if (u >= s->ntri || s->tri[3 * u] < 0 || s->tag[u] == ptag) continue;
    const LmInt  *w    = s->tri + 3 * u;
    const double *Q[3] = {s->xyz + 3 * w[0], s->xyz + 3 * w[1], s->xyz + 3 * w[2]};
    double        ub[6];
    int           skip = 0;
    tribox(Q, ub);
    if (!box_overlap(ub, box)) continue;
    for (LmInt j = 0; j < nex && !skip; j++) skip = excl[j] == u;
    if (skip) continue;
    g->ntest++;
    for (LmInt k = 0; k < n; k++)
      if (box_overlap(ub, nb + 6 * k) && LmTriTriIntersectAdjacent(P + 3 * k, tv + 3 * k, Q, w)) {
        *clear = PETSC_FALSE;
        g->nreject++;
        PetscFunctionReturn(0);
      }
  }
  PetscFunctionReturn(0);
}
