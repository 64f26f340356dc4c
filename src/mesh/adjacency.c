/* Triangle adjacency and surface topology (edges, boundary loops, components, Euler characteristic).
 *
 * Edges are bucketed by their smaller vertex (a counting sort, O(n)), then matched inside each bucket,
 * so the cost is linear in the number of triangles and independent of the point order. */
#include "lmmesh.h"
#include <math.h>

/* Half-edges bucketed by min vertex: start[v]..start[v+1] hold half-edge ids h = 3t+e. */
static PetscErrorCode bucket_halfedges(LmSurface s, LmInt **start_out, LmInt **he_out)
{
  LmInt *start, *he, *fill;
  size_t nh = 3 * (size_t)s->ntri;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1((size_t)s->np + 1, &start));
  PetscCall(PetscMalloc1(nh ? nh : 1, &he));
  for (size_t h = 0; h < nh; h++) {
    LmInt a = s->tri[h], b = s->tri[h - h % 3 + (h % 3 + 1) % 3];
    start[PetscMin(a, b) + 1]++;
  }
  for (LmInt v = 0; v < s->np; v++) start[v + 1] += start[v];
  PetscCall(PetscMalloc1((size_t)s->np + 1, &fill));
  PetscCall(PetscArraycpy(fill, start, (size_t)s->np + 1));
  for (size_t h = 0; h < nh; h++) {
    LmInt a = s->tri[h], b = s->tri[h - h % 3 + (h % 3 + 1) % 3];
    he[fill[PetscMin(a, b)]++] = (LmInt)h;
  }
  PetscCall(PetscFree(fill));
  *start_out = start;
  *he_out    = he;
  PetscFunctionReturn(0);
}

static inline LmInt he_to(LmSurface s, LmInt h) { return s->tri[h - h % 3 + (h % 3 + 1) % 3]; }

PetscErrorCode LmSurfaceBuildAdjacency(LmSurface s)
{
  LmInt *start, *he;

  PetscFunctionBegin;
  if (s->adjacency) PetscFunctionReturn(0);
  PetscCall(PetscFree(s->nbr));
  PetscCall(PetscMalloc1(3 * (size_t)s->ntri + 1, &s->nbr));
  PetscCall(bucket_halfedges(s, &start, &he));
  {
    LmInt *oth; /* the other end of each bucketed half-edge, computed once (not once per pair) */
    size_t nh = 3 * (size_t)s->ntri;
    PetscCall(PetscMalloc1(nh + 1, &oth));
    for (LmInt v = 0; v < s->np; v++)
      for (LmInt i = start[v]; i < start[v + 1]; i++) {
        LmInt hi = he[i], b = he_to(s, hi);
        oth[i]   = b == v ? s->tri[hi] : b;
      }
    for (LmInt v = 0; v < s->np; v++) {
      for (LmInt i = start[v]; i < start[v + 1]; i++) {
        LmInt hi = he[i], other = oth[i];
        LmInt cnt = 0, match = -1;
        for (LmInt j = start[v]; j < start[v + 1]; j++) {
          if (j == i || oth[j] != other) continue;
          cnt++;
          match = he[j];
        }
        if (cnt == 0) s->nbr[hi] = -1;
        else if (cnt == 1) s->nbr[hi] = match / 3;
        else s->nbr[hi] = -2;
      }
    }
    PetscCall(PetscFree(oth));
  }
  PetscCall(PetscFree(start));
  PetscCall(PetscFree(he));
  s->adjacency = PETSC_TRUE;
  PetscFunctionReturn(0);
}

static LmInt uf_find(LmInt *p, LmInt x)
{
  while (p[x] != x) {
    p[x] = p[p[x]];
    x    = p[x];
  }
  return x;
}

PetscErrorCode LmSurfaceComputeTopology(LmSurface s, LmSurfaceTopology *topo)
{
  LmInt *start, *he, *parent, *used, *bnext;
  LmInt  nedges = 0, nb = 0, nnm = 0, ninc = 0, nused = 0, ncomp = 0, nloops = 0;
  PetscBool manifold_boundary = PETSC_TRUE;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(topo, sizeof(*topo)));
  PetscCall(bucket_halfedges(s, &start, &he));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &parent));
  for (LmInt t = 0; t < s->ntri; t++) parent[t] = t;
  PetscCall(PetscMalloc1((size_t)s->np + 1, &bnext));
  for (LmInt v = 0; v < s->np; v++) bnext[v] = -1;
  for (LmInt v = 0; v < s->np; v++) {
    for (LmInt i = start[v]; i < start[v + 1]; i++) {
      LmInt hi = he[i], oi = he_to(s, hi) == v ? s->tri[hi] : he_to(s, hi), cnt = 1, first = 1, same = 0;
      for (LmInt j = start[v]; j < i; j++) {
        LmInt hj = he[j], oj = he_to(s, hj) == v ? s->tri[hj] : he_to(s, hj);
        if (oj == oi) first = 0;
      }
      if (!first) continue;
      for (LmInt j = i + 1; j < start[v + 1]; j++) {
        LmInt hj = he[j], oj = he_to(s, hj) == v ? s->tri[hj] : he_to(s, hj);
        if (oj != oi) continue;
        cnt++;
        if (s->tri[hj] == s->tri[hi]) same = 1;
        LmInt a = uf_find(parent, hi / 3), b = uf_find(parent, hj / 3);
        if (a != b) parent[a] = b;
      }
      nedges++;
      if (cnt == 1) {
        LmInt from = s->tri[hi];
        nb++;
        if (bnext[from] != -1) manifold_boundary = PETSC_FALSE;
        bnext[from] = he_to(s, hi);
      } else if (cnt > 2) nnm++;
      else if (same) ninc++;
    }
  }
  PetscCall(PetscCalloc1((size_t)s->np + 1, &used));
  for (size_t k = 0; k < 3 * (size_t)s->ntri; k++) used[s->tri[k]] = 1;
  for (LmInt v = 0; v < s->np; v++) nused += used[v];
  for (LmInt t = 0; t < s->ntri; t++)
    if (uf_find(parent, t) == t) ncomp++;
  /* boundary loops: follow bnext, marking visited by setting to -1 */
  if (manifold_boundary) {
    for (LmInt v = 0; v < s->np; v++) {
      if (bnext[v] < 0) continue;
      LmInt w = v, guard = 0;
      while (bnext[w] >= 0 && guard <= nb) {
        LmInt nx = bnext[w];
        bnext[w] = -1;
        w        = nx;
        guard++;
      }
      nloops++;
    }
  }
  topo->nboundary_edges    = nb;
  topo->nnonmanifold_edges = nnm;
  topo->nedges             = nedges;
  topo->ninconsistent_edges = ninc;
  topo->nused_points       = nused;
  topo->ncomponents        = ncomp;
  topo->nboundary_loops    = manifold_boundary ? nloops : -1;
  topo->euler              = nused - nedges + s->ntri;
  topo->genus              = (nnm == 0 && manifold_boundary) ? (2 * ncomp - topo->euler - nloops) / 2 : -1;
  {
    double area = 0, vol = 0;
    for (LmInt t = 0; t < s->ntri; t++) {
      const double *a = &s->xyz[3 * (size_t)s->tri[3 * t]], *b = &s->xyz[3 * (size_t)s->tri[3 * t + 1]], *c = &s->xyz[3 * (size_t)s->tri[3 * t + 2]];
      double        u[3], w[3], n[3];
      LmSub3(b, a, u);
      LmSub3(c, a, w);
      LmCross3(u, w, n);
      area += 0.5 * LmNorm3(n);
      LmCross3(b, c, n);
      vol += LmDot3(a, n) / 6.0;
    }
    topo->area   = area;
    topo->volume = vol;
  }
  for (int d = 0; d < 3; d++) {
    topo->bbox[d]     = PETSC_MAX_REAL;
    topo->bbox[d + 3] = -PETSC_MAX_REAL;
  }
  for (LmInt v = 0; v < s->np; v++)
    if (used[v])
      for (int d = 0; d < 3; d++) {
        topo->bbox[d]     = PetscMin(topo->bbox[d], s->xyz[3 * (size_t)v + d]);
        topo->bbox[d + 3] = PetscMax(topo->bbox[d + 3], s->xyz[3 * (size_t)v + d]);
      }
  if (!nused)
    for (int d = 0; d < 6; d++) topo->bbox[d] = 0;
  PetscCall(PetscFree(used));
  PetscCall(PetscFree(bnext));
  PetscCall(PetscFree(parent));
  PetscCall(PetscFree(start));
  PetscCall(PetscFree(he));
  PetscFunctionReturn(0);
}
