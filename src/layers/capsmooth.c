/* Inner-cap improvement: the part of each cap inside the last layer's ring is a planar triangulation
 * whose interior points followed the rim by a harmonic extension (extrude.c), so where the stack is thick
 * compared with the cap (a narrow lumen) its triangles are squeezed.  TetGen must keep them (-Y), and a
 * flat cap triangle forces a flat core tetrahedron.  Here, in each cap's plane: Lawson's edge flips
 * towards higher quality (a flip is kept when the smaller kappa of the two triangles rises; Lawson,
 * "Software for C1 surface interpolation", 1977, with kappa instead of the Delaunay angle test) and
 * a smart Laplacian smoothing of the cap-interior points (Freitag, "On combining Laplacian and
 * optimization-based mesh smoothing techniques", 1997: the star's centroid, kept only when the star's
 * worst kappa rises), alternated.  Rim points (layer points) never move; every triangle stays positively
 * oriented against the cap normal, so the inner cap stays a valid planar triangulation of the same
 * polygon and exactly planar (points are re-projected on the cap plane). */
#include "layersimpl.h"
#include <stdlib.h>

/* kappa of (a,b,c) when it is positively oriented against n, else -1 */
static double cap_quality(const double *P, const LmInt *q, const double *n)
{
  const double *a = &P[3 * q[0]], *b = &P[3 * q[1]], *c = &P[3 * q[2]];
  double        u[3], w[3], x[3], la = LmDist3(b, c), lb = LmDist3(c, a), lc = LmDist3(a, b);
  LmSub3(b, a, u);
  LmSub3(c, a, w);
  LmCross3(u, w, x);
  if (!(LmDot3(x, n) > 0) || !(la > 0 && lb > 0 && lc > 0)) return -1;
  return PetscMax(0.0, (-la + lb + lc) * (la - lb + lc) * (la + lb - lc) / (la * lb * lc));
}

typedef struct {
  LmInt a, b, t; /* edge a < b of triangle t */
} CapEdge;

static int cmp_edge(const void *x, const void *y)
{
  const CapEdge *e = (const CapEdge *)x, *f = (const CapEdge *)y;
  if (e->a != f->a) return e->a < f->a ? -1 : 1;
  if (e->b != f->b) return e->b < f->b ? -1 : 1;
  return e->t < f->t ? -1 : e->t > f->t;
}

/* one sweep of flips; returns their number */
static PetscErrorCode flip_sweep(double *P, LmInt nt, LmInt *tri, const LmInt *capof, const double *capn, LmInt *nflips)
{
  CapEdge *E;
  char    *used;
  LmInt    ne = 0;

  PetscFunctionBegin;
  *nflips = 0;
  PetscCall(PetscMalloc1(3 * (size_t)nt + 1, &E));
  PetscCall(PetscCalloc1((size_t)nt + 1, &used));
  for (LmInt t = 0; t < nt; t++)
    for (int i = 0; i < 3; i++) {
      LmInt a = tri[3 * t + i], b = tri[3 * t + (i + 1) % 3];
      E[ne].a   = PetscMin(a, b);
      E[ne].b   = PetscMax(a, b);
      E[ne++].t = t;
    }
  qsort(E, ne, sizeof(CapEdge), cmp_edge);
  for (LmInt k = 0; k + 1 < ne; k++) {
    if (E[k].a != E[k + 1].a || E[k].b != E[k + 1].b) continue;
    LmInt t = E[k].t, u = E[k + 1].t, a = -1, b = -1, c = -1, d = -1;
    if (used[t] || used[u] || capof[t] != capof[u]) continue;
    /* t = (a,b,c) with a->b the shared edge in t's order, u = (b,a,d) */
    for (int i = 0; i < 3; i++) {
      LmInt x = tri[3 * t + i], y = tri[3 * t + (i + 1) % 3];
      if ((x == E[k].a && y == E[k].b) || (x == E[k].b && y == E[k].a)) {
        a = x;
        b = y;
        c = tri[3 * t + (i + 2) % 3];
      }
    }
    for (int i = 0; i < 3; i++) {
      LmInt x = tri[3 * u + i];
      if (x != a && x != b) d = x;
    }
    if (a < 0 || d < 0 || c == d) continue;
    const double *n    = &capn[3 * capof[t]];
    LmInt         n0[3] = {a, d, c}, n1[3] = {d, b, c};
    double        qold = PetscMin(cap_quality(P, &tri[3 * t], n), cap_quality(P, &tri[3 * u], n));
    double        qnew = PetscMin(cap_quality(P, n0, n), cap_quality(P, n1, n));
    if (!(qnew > qold + 1e-3)) continue;
    for (int i = 0; i < 3; i++) {
      tri[3 * t + i] = n0[i];
      tri[3 * u + i] = n1[i];
    }
    used[t] = used[u] = 1;
    (*nflips)++;
  }
  PetscCall(PetscFree(E));
  PetscCall(PetscFree(used));
  PetscFunctionReturn(0);
}

/* LmBLImproveInnerCaps - flips and smoothing of the inner cap triangles tri[3*nt] (ids into P, tag[nt]
   the cap tags) in their caps' planes; points with movable[id] != 0 may move (the cap-interior points).
   Output: P and tri updated; *nflips, *nmoved counts and the smallest kappa before/after. */
PetscErrorCode LmBLImproveInnerCaps(const LmBLTopo *t, double *P, LmInt np, const char *movable, LmInt nt, LmInt *tri, const LmInt *tag, LmInt *nflips, LmInt *nmoved, double *kmin0, double *kmin1)
{
  LmInt  *capof, *off, *adj, *cnt;
  double *capn, *capc;

  PetscFunctionBegin;
  *nflips = *nmoved = 0;
  *kmin0 = *kmin1 = 1;
  if (!nt) PetscFunctionReturn(0);
  PetscCall(PetscMalloc1(nt, &capof));
  for (LmInt f = 0; f < nt; f++) {
    LmInt k;
    for (k = 0; k < t->ncap && t->cap_tag[k] != tag[f]; k++) {}
    PetscCheck(k < t->ncap, PETSC_COMM_SELF, PETSC_ERR_PLIB, "inner cap triangle %d has tag %d, not a cap's", (int)f, (int)tag[f]);
    capof[f] = k;
  }
  capn = t->cap_n;
  capc = t->cap_c;
  for (LmInt f = 0; f < nt; f++) *kmin0 = PetscMin(*kmin0, cap_quality(P, &tri[3 * f], &capn[3 * capof[f]]));
  PetscCall(PetscMalloc1((size_t)np + 1, &off));
  PetscCall(PetscMalloc1((size_t)np, &cnt));
  PetscCall(PetscMalloc1(3 * (size_t)nt, &adj));
  for (int sweep = 0; sweep < 10; sweep++) {
    LmInt nf, nm = 0;
    PetscCall(flip_sweep(P, nt, tri, capof, capn, &nf));
    *nflips += nf;
    /* vertex -> cap triangles */
    PetscCall(PetscArrayzero(off, (size_t)np + 1));
    PetscCall(PetscArrayzero(cnt, (size_t)np));
    for (LmInt k = 0; k < 3 * nt; k++) off[tri[k] + 1]++;
    for (LmInt v = 0; v < np; v++) off[v + 1] += off[v];
    for (LmInt f = 0; f < nt; f++)
      for (int i = 0; i < 3; i++) {
        LmInt v                = tri[3 * f + i];
        adj[off[v] + cnt[v]++] = f;
      }
    for (LmInt v = 0; v < np; v++) {
      double x0[3], y[3] = {0, 0, 0}, q0 = 1, q1 = 1, w = 0;
      if (!movable[v] || off[v + 1] == off[v]) continue;
      const double *n = &capn[3 * capof[adj[off[v]]]], *c = &capc[3 * capof[adj[off[v]]]];
      for (LmInt k = off[v]; k < off[v + 1]; k++) {
        const LmInt *q = &tri[3 * adj[k]];
        q0             = PetscMin(q0, cap_quality(P, q, n));
        for (int i = 0; i < 3; i++)
          if (q[i] != v)
            for (int d = 0; d < 3; d++) y[d] += P[3 * q[i] + d];
        w += 2;
      }
      for (int d = 0; d < 3; d++) {
        x0[d] = P[3 * v + d];
        y[d] /= w;
      }
      { /* on the cap plane exactly */
        double e[3], h;
        LmSub3(y, c, e);
        h = LmDot3(e, n);
        for (int d = 0; d < 3; d++) y[d] -= h * n[d];
      }
      for (int d = 0; d < 3; d++) P[3 * v + d] = y[d];
      for (LmInt k = off[v]; k < off[v + 1]; k++) q1 = PetscMin(q1, cap_quality(P, &tri[3 * adj[k]], n));
      if (q1 > q0 + 1e-6) nm++;
      else
        for (int d = 0; d < 3; d++) P[3 * v + d] = x0[d];
    }
    *nmoved += nm;
    if (!nf && !nm) break;
  }
  for (LmInt f = 0; f < nt; f++) *kmin1 = PetscMin(*kmin1, cap_quality(P, &tri[3 * f], &capn[3 * capof[f]]));
  PetscCall(PetscFree(off));
  PetscCall(PetscFree(cnt));
  PetscCall(PetscFree(adj));
  PetscCall(PetscFree(capof));
  PetscFunctionReturn(0);
}
