/* Solution transfer between tetrahedral meshes by point location: each target node is located in
 * the old mesh by a visibility walk (Devillers, Pion & Teillaud, "Walking in a triangulation", 2002)
 * through the tet adjacency, started from a bucket grid of tet centroids; the P1 / P2 Lagrange
 * interpolant of the old tet is evaluated at its barycentric coordinates.  A point outside the old
 * mesh (a boundary point projected onto a curved wall) uses the unclamped coordinates of the boundary
 * tet the walk ends in, so polynomials of the element degree are still reproduced exactly. */
#include "adaptimpl.h"
#include <math.h>

PetscErrorCode LmVolumeEdges(LmVolume v, LmInt *ne_out, LmInt **edges_out)
{
  LmInt *start, *b, *edges, ne = 0;
  size_t n6 = 6 * (size_t)v->ntet;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1((size_t)v->np + 2, &start));
  PetscCall(PetscMalloc1(n6 + 1, &b));
  for (LmInt t = 0; t < v->ntet; t++)
    for (int e = 0; e < 6; e++) {
      LmInt x = v->tet[4 * t + LmAEdge[e][0]], y = v->tet[4 * t + LmAEdge[e][1]];
      start[PetscMin(x, y) + 1]++;
    }
  for (LmInt i = 0; i < v->np; i++) start[i + 1] += start[i];
  for (LmInt t = 0; t < v->ntet; t++)
    for (int e = 0; e < 6; e++) {
      LmInt x = v->tet[4 * t + LmAEdge[e][0]], y = v->tet[4 * t + LmAEdge[e][1]];
      b[start[PetscMin(x, y)]++] = PetscMax(x, y);
    }
  PetscCall(PetscMalloc1(2 * n6 + 2, &edges));
  for (LmInt i = 0, s = 0; i < v->np; i++) {
    LmInt e = start[i], n = e - s;
    PetscCall(LmSortInt(n, &b[s]));
    for (LmInt k = 0; k < n; k++)
      if (k == 0 || b[s + k] != b[s + k - 1]) {
        edges[2 * ne]     = i;
        edges[2 * ne + 1] = b[s + k];
        ne++;
      }
    s = e;
  }
  PetscCall(PetscFree(start));
  PetscCall(PetscFree(b));
  *ne_out    = ne;
  *edges_out = edges;
  PetscFunctionReturn(0);
}

static double det3(const double *a, const double *b, const double *c, const double *d)
{
  double u[3], w[3], z[3], n[3];
  LmSub3(b, a, u);
  LmSub3(c, a, w);
  LmSub3(d, a, z);
  LmCross3(w, z, n);
  return LmDot3(u, n);
}

static void bary(LmVolume v, LmInt t, const double *p, double l[4])
{
  const double *x[4];
  double        V;
  for (int k = 0; k < 4; k++) x[k] = &v->xyz[3 * v->tet[4 * t + k]];
  V    = det3(x[0], x[1], x[2], x[3]);
  l[0] = det3(p, x[1], x[2], x[3]) / V;
  l[1] = det3(x[0], p, x[2], x[3]) / V;
  l[2] = det3(x[0], x[1], p, x[3]) / V;
  l[3] = 1.0 - l[0] - l[1] - l[2];
}

typedef struct {
  double lo[3], h[3];
  LmInt  n[3];
  LmInt *cell; /* a tet per cell, -1 if none */
} Grid;

static PetscErrorCode grid_build(LmVolume v, Grid *g)
{
  double hi[3];
  LmInt  nc;

  PetscFunctionBegin;
  for (int k = 0; k < 3; k++) g->lo[k] = 1e300, hi[k] = -1e300;
  for (LmInt i = 0; i < v->np; i++)
    for (int k = 0; k < 3; k++) g->lo[k] = PetscMin(g->lo[k], v->xyz[3 * i + k]), hi[k] = PetscMax(hi[k], v->xyz[3 * i + k]);
  {
    double vol = 1, side;
    for (int k = 0; k < 3; k++) vol *= PetscMax(hi[k] - g->lo[k], 1e-300);
    side = cbrt(vol / PetscMax(v->ntet / 4.0, 1.0));
    for (int k = 0; k < 3; k++) {
      g->n[k] = (LmInt)PetscMin(PetscMax((hi[k] - g->lo[k]) / side, 1.0), 256.0);
      g->h[k] = PetscMax(hi[k] - g->lo[k], 1e-300) / g->n[k];
    }
  }
  nc = g->n[0] * g->n[1] * g->n[2];
  PetscCall(PetscMalloc1((size_t)nc, &g->cell));
  for (LmInt i = 0; i < nc; i++) g->cell[i] = -1;
  for (LmInt t = 0; t < v->ntet; t++) {
    double c[3] = {0, 0, 0};
    LmInt  id[3];
    for (int j = 0; j < 4; j++)
      for (int k = 0; k < 3; k++) c[k] += 0.25 * v->xyz[3 * v->tet[4 * t + j] + k];
    for (int k = 0; k < 3; k++) id[k] = PetscMin(PetscMax((LmInt)((c[k] - g->lo[k]) / g->h[k]), 0), g->n[k] - 1);
    g->cell[(id[2] * g->n[1] + id[1]) * g->n[0] + id[0]] = t;
  }
  PetscFunctionReturn(0);
}

static LmInt grid_start(const Grid *g, const double *p, LmInt fallback)
{
  LmInt id[3];
  for (int k = 0; k < 3; k++) id[k] = PetscMin(PetscMax((LmInt)((p[k] - g->lo[k]) / g->h[k]), 0), g->n[k] - 1);
  {
    LmInt t = g->cell[(id[2] * g->n[1] + id[1]) * g->n[0] + id[0]];
    return t >= 0 ? t : fallback;
  }
}

PetscErrorCode LmTransferLocate(LmVolume v, LmInt n, const double *pts, LmInt *tet, double *bc)
{
  LmInt *adj, last = 0;
  Grid   g;

  PetscFunctionBegin;
  PetscCheck(v->ntet > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: no tets to locate points in", v->name);
  PetscCall(LmAdaptTetAdjacency(v, &adj));
  PetscCall(grid_build(v, &g));
  for (LmInt i = 0; i < n; i++) {
    const double *p = &pts[3 * i];
    LmInt         t = grid_start(&g, p, last), best = -1, steps = 0, prev = -1;
    double        l[4], bestmin = -1e300;
    for (;;) {
      int    f = -1;
      double mn = 0;
      bary(v, t, p, l);
      {
        double lm = PetscMin(PetscMin(l[0], l[1]), PetscMin(l[2], l[3]));
        if (lm > bestmin) bestmin = lm, best = t;
        if (lm >= -1e-12) break;
      }
      /* leave by the most negative coordinate whose face has a neighbour (not the one we came from) */
      for (int k = 0; k < 4; k++) {
        int kk = (k + (int)(steps % 4)) % 4;
        if (l[kk] < mn && adj[4 * t + kk] >= 0 && (adj[4 * t + kk] >> 2) != prev) mn = l[kk], f = kk;
      }
      if (f < 0 || ++steps > 4 * (v->ntet + 16) || steps > 100000) break;
      prev = t;
      t    = adj[4 * t + f] >> 2;
    }
    if (bestmin < -1e-6) { /* outside or the walk failed: scan for the tet that contains p best */
      for (LmInt s = 0; s < v->ntet; s++) {
        double lm;
        bary(v, s, p, l);
        lm = PetscMin(PetscMin(l[0], l[1]), PetscMin(l[2], l[3]));
        if (lm > bestmin) bestmin = lm, best = s;
      }
    }
    tet[i] = best;
    bary(v, best, p, &bc[4 * i]);
    last = best;
  }
  PetscCall(PetscFree(g.cell));
  PetscCall(PetscFree(adj));
  PetscFunctionReturn(0);
}

PetscErrorCode LmTransferP1(LmVolume vo, LmInt bs, const double *fo, LmVolume vn, double *fn)
{
  LmInt  *tet;
  double *bc;

  PetscFunctionBegin;
  PetscCall(PetscMalloc2((size_t)vn->np + 1, &tet, 4 * (size_t)vn->np + 4, &bc));
  PetscCall(LmTransferLocate(vo, vn->np, vn->xyz, tet, bc));
  for (LmInt i = 0; i < vn->np; i++)
    for (LmInt k = 0; k < bs; k++) {
      double s = 0;
      for (int j = 0; j < 4; j++) s += bc[4 * i + j] * fo[bs * vo->tet[4 * tet[i] + j] + k];
      fn[bs * i + k] = s;
    }
  PetscCall(PetscFree2(tet, bc));
  PetscFunctionReturn(0);
}

static LmInt edge_index(LmInt ne, const LmInt *e, LmInt a, LmInt b)
{
  LmInt lo = 0, hi = ne, x = PetscMin(a, b), y = PetscMax(a, b);
  while (lo < hi) {
    LmInt m = (lo + hi) / 2;
    if (e[2 * m] < x || (e[2 * m] == x && e[2 * m + 1] < y)) lo = m + 1;
    else hi = m;
  }
  return (lo < ne && e[2 * lo] == x && e[2 * lo + 1] == y) ? lo : -1;
}

PetscErrorCode LmTransferP2(LmVolume vo, LmInt neo, const LmInt *eo, LmInt bs, const double *fo, LmVolume vn, LmInt nen, const LmInt *en, double *fn)
{
  LmInt   n = vn->np + nen, *tet;
  double *pts, *bc;

  PetscFunctionBegin;
  PetscCall(PetscMalloc3(3 * (size_t)n + 3, &pts, (size_t)n + 1, &tet, 4 * (size_t)n + 4, &bc));
  PetscCall(PetscArraycpy(pts, vn->xyz, 3 * (size_t)vn->np));
  for (LmInt e = 0; e < nen; e++)
    for (int k = 0; k < 3; k++) pts[3 * (vn->np + e) + k] = 0.5 * (vn->xyz[3 * en[2 * e] + k] + vn->xyz[3 * en[2 * e + 1] + k]);
  PetscCall(LmTransferLocate(vo, n, pts, tet, bc));
  for (LmInt i = 0; i < n; i++) {
    const LmInt  *c = &vo->tet[4 * tet[i]];
    const double *l = &bc[4 * i];
    LmInt         eid[6];
    for (int e = 0; e < 6; e++) {
      eid[e] = edge_index(neo, eo, c[LmAEdge[e][0]], c[LmAEdge[e][1]]);
      PetscCheck(eid[e] >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: edge (%d,%d) of tet %d is not in the P2 edge list", vo->name, (int)c[LmAEdge[e][0]], (int)c[LmAEdge[e][1]], (int)tet[i]);
    }
    for (LmInt k = 0; k < bs; k++) {
      double s = 0;
      for (int j = 0; j < 4; j++) s += l[j] * (2 * l[j] - 1) * fo[bs * c[j] + k];
      for (int e = 0; e < 6; e++) s += 4 * l[LmAEdge[e][0]] * l[LmAEdge[e][1]] * fo[bs * (vo->np + eid[e]) + k];
      fn[bs * i + k] = s;
    }
  }
  PetscCall(PetscFree3(pts, tet, bc));
  PetscFunctionReturn(0);
}
