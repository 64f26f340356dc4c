/* Patch partition for the parametrization (paper, "Results": max-cut partitioner on a multiscale
 * Laplacian map, after Marchandise et al.): the surface is first cut along tag boundaries (caps and
 * tagged regions are patch boundaries) and into edge-connected components; a patch that is not a disc
 * (genus 0 from its Euler characteristic chi = V - E + F, one boundary loop) or whose geometric aspect
 * ratio pi D^2/(4A) (D its geodesic diameter, A its area) exceeds the bound, or that is bag-like
 * (isoperimetric ratio 4 pi A / L^2 > 2.5, L its boundary length: its conformal map would distort
 * areas exponentially), or that has more input triangles than a cap (the map's sparse Cholesky costs
 * O(n^1.5)), is bisected recursively.  Patches under a minimum area (a few output triangles) are not
 * split for aspect or shape: a bound below about pi could otherwise never be met (a right-angled
 * triangular piece has aspect pi) and the recursion would only stop at single triangles.
 *
 * A bisection solves the Laplace equation (clamped cotangent weights, so the discrete maximum principle
 * holds) with u = 0 and u = 1 at the two geodesically farthest vertices A and B -- the Laplacian map,
 * whose level sets are smooth cross-sections of a vessel -- and cuts at the area median.  Multiscale:
 * the large scales come from the geodesic field dA/(dA+dB) (two Dijkstra sweeps), which starts a short
 * Jacobi-preconditioned conjugate gradient run that only has to remove the small-scale error; the cut
 * is then smoothed by relabelling triangles that have two neighbours across it, and a vertex whose fan
 * would change sides more than twice (a pinched side) gives its fan to the majority.  Everything works on
 * the surface's adjacency (s->nbr) with scratch arrays of the surface size, so a bisection costs
 * O(n log n) in the part's size and the whole partition O(n log n log P).
 * Pieces that are disconnected become separate patches.  The recursion runs level by level: the parts
 * of one level are checked and bisected as independent tasks on threads, and the part ids then come
 * from a replay of the serial depth-first recursion, so the partition is the serial one. */
#include "remeshimpl.h"
#include "../mesh/lmtasks.h"
#include <math.h>

/* A part of the surface in local numbering: vertex graph (CSR, symmetric) with edge lengths and
   clamped cotangent weights, plus the counts for its Euler characteristic. */
typedef struct {
  LmInt   nt, nv, ne, nb;  /* triangles, vertices, edges, boundary edges */
  LmInt   nloops;          /* boundary loops; -1 when a vertex is pinched (two boundary fans) */
  LmInt  *gv;              /* nv: surface vertex */
  LmInt  *lt;              /* 3*nt local vertices */
  LmInt  *rs, *ra;         /* CSR rows (nv+1) and neighbours */
  double *len, *w;         /* per CSR entry: edge length, weight */
  double *xyz;             /* 3*nv */
  double  area, blen;       /* area, boundary length */
} Part;

static void part_free(Part *P)
{
  (void)PetscFree(P->gv);
  (void)PetscFree(P->lt);
  (void)PetscFree(P->rs);
  (void)PetscFree(P->ra);
  (void)PetscFree(P->len);
  (void)PetscFree(P->w);
  (void)PetscFree(P->xyz);
}

static inline double dist3(const double *a, const double *b)
{
  double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  return sqrt(x * x + y * y + z * z);
}

static LmInt csr_find(const Part *P, LmInt a, LmInt b)
{
  for (LmInt j = P->rs[a]; j < P->rs[a + 1]; j++)
    if (P->ra[j] == b) return j;
  return -1;
}

/* area (when weights is false) or the weights: w_ab = (cot alpha + cot beta)/2, clamped at 0.01
   (maximum principle) -- added to a part built without them, so that a split does not rebuild it */
static PetscErrorCode part_area_weights(Part *P, PetscBool weights)
{
  PetscFunctionBegin;
  if (weights) PetscCall(PetscCalloc1((size_t)P->rs[P->nv] + 1, &P->w));
  else P->area = 0;
  for (LmInt i = 0; i < P->nt; i++) {
    const LmInt *v = P->lt + 3 * i;
    double       e[3][3], c[3], a2;
    for (int k = 0; k < 3; k++) LmSub3(P->xyz + 3 * v[(k + 2) % 3], P->xyz + 3 * v[(k + 1) % 3], e[k]); /* opposite k */
    LmCross3(e[1], e[2], c);
    a2 = sqrt(LmDot3(c, c));
    if (!weights) {
      P->area += 0.5 * a2;
      continue;
    }
    if (!(a2 > 0)) continue;
    for (int k = 0; k < 3; k++) {
      /* angle at k between edges k->k+1 = -e[k+2] and k->k+2 = e[k+1] */
      double cot = -LmDot3(e[(k + 2) % 3], e[(k + 1) % 3]) / a2;
      LmInt  j   = csr_find(P, v[(k + 1) % 3], v[(k + 2) % 3]), jj = csr_find(P, v[(k + 2) % 3], v[(k + 1) % 3]);
      if (j >= 0) P->w[j] += 0.5 * cot;
      if (jj >= 0) P->w[jj] += 0.5 * cot;
    }
  }
  if (weights)
    for (LmInt j = 0; j < P->rs[P->nv]; j++) P->w[j] = PetscMax(P->w[j], 0.01);
  PetscFunctionReturn(0);
}

/* Build the part of the triangles gtri (all with part[] == which; part[] is only read).  g2l: s->np
   scratch, all -1 on entry and on return.  weights: also compute the cotangent weights. */
static PetscErrorCode part_build(LmSurface s, const LmInt *part, LmInt which, LmInt nt, const LmInt *gtri, LmInt *g2l, PetscBool weights, Part *P)
{
  LmInt *next, *fill;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(P, sizeof(*P)));
  P->nt = nt;
  PetscCall(PetscMalloc1(3 * (size_t)nt + 1, &P->lt));
  PetscCall(PetscMalloc1(3 * (size_t)nt + 1, &P->gv));
  for (LmInt i = 0; i < nt; i++)
    for (int k = 0; k < 3; k++) {
      LmInt g = s->tri[3 * gtri[i] + k];
      if (g2l[g] < 0) {
        g2l[g]         = P->nv;
        P->gv[P->nv++] = g;
      }
      P->lt[3 * i + k] = g2l[g];
    }
  PetscCall(PetscMalloc1(3 * (size_t)P->nv + 1, &P->xyz));
  for (LmInt v = 0; v < P->nv; v++)
    for (int i = 0; i < 3; i++) P->xyz[3 * v + i] = s->xyz[3 * P->gv[v] + i];
  /* undirected edges once: interior edges from the triangle with the smaller index, boundary edges
     (no neighbour in the part) from their only triangle */
  PetscCall(PetscCalloc1((size_t)P->nv + 1, &P->rs));
  PetscCall(PetscMalloc1((size_t)P->nv + 1, &next));
  for (LmInt v = 0; v < P->nv; v++) next[v] = -1;
  PetscBool pinched = PETSC_FALSE;
  for (LmInt i = 0; i < nt; i++) {
    LmInt g = gtri[i];
    for (int e = 0; e < 3; e++) {
      LmInt u = s->nbr[3 * g + e], a = P->lt[3 * i + e], b = P->lt[3 * i + (e + 1) % 3];
      if (u >= 0 && part[u] == which) {
        if (g > u) continue;
      } else {
        if (next[a] >= 0) pinched = PETSC_TRUE;
        next[a] = b;
        P->nb++;
        P->blen += dist3(s->xyz + 3 * s->tri[3 * g + e], s->xyz + 3 * s->tri[3 * g + (e + 1) % 3]);
      }
      P->ne++;
      P->rs[a + 1]++;
      P->rs[b + 1]++;
    }
  }
  for (LmInt v = 0; v < P->nv; v++) P->rs[v + 1] += P->rs[v];
  PetscCall(PetscMalloc1((size_t)P->rs[P->nv] + 1, &P->ra));
  PetscCall(PetscMalloc1((size_t)P->rs[P->nv] + 1, &P->len));
  PetscCall(PetscMalloc1((size_t)P->nv + 1, &fill));
  PetscCall(PetscArraycpy(fill, P->rs, P->nv));
  for (LmInt i = 0; i < nt; i++) {
    LmInt g = gtri[i];
    for (int e = 0; e < 3; e++) {
      LmInt u = s->nbr[3 * g + e], a = P->lt[3 * i + e], b = P->lt[3 * i + (e + 1) % 3];
      if (u >= 0 && part[u] == which && g > u) continue;
      double l           = dist3(P->xyz + 3 * a, P->xyz + 3 * b);
      P->len[fill[a]]    = l;
      P->ra[fill[a]++]   = b;
      P->len[fill[b]]    = l;
      P->ra[fill[b]++]   = a;
    }
  }
  PetscCall(PetscFree(fill));
  /* boundary loops (a pinched vertex has two outgoing boundary edges: not a disc) */
  if (pinched) P->nloops = -1;
  else {
    LmInt traced = 0;
    for (LmInt v = 0; v < P->nv; v++) {
      if (next[v] < 0) continue;
      LmInt w = v, cnt = 0;
      while (w >= 0 && next[w] >= 0 && cnt <= P->nb) {
        LmInt n2 = next[w];
        next[w]  = -2 - n2; /* visited, keeps the successor */
        w        = n2;
        cnt++;
      }
      if (w != v) pinched = PETSC_TRUE; /* did not close */
      traced += cnt;
      P->nloops++;
    }
    if (pinched || traced != P->nb) P->nloops = -1;
  }
  PetscCall(PetscFree(next));
  PetscCall(part_area_weights(P, PETSC_FALSE));
  if (weights) PetscCall(part_area_weights(P, PETSC_TRUE));
  for (LmInt v = 0; v < P->nv; v++) g2l[P->gv[v]] = -1;
  PetscFunctionReturn(0);
}

static PetscBool part_is_disc(const Part *P)
{
  LmInt chi = P->nv - P->ne + P->nt;
  return P->nloops == 1 && chi == 1 ? PETSC_TRUE : PETSC_FALSE; /* genus (2 - chi - loops)/2 = 0 */
}

/* Dijkstra over edge lengths from src; d: nv output; heap, pos: nv scratch; returns the farthest vertex.
   The binary heap keeps each entry's key beside its vertex (no indirection through d[] while sifting);
   comparisons and so the pop order are those of a heap keyed by d[]. */
typedef struct {
  double d;
  LmInt  v;
} HeapEntry;

static LmInt dijkstra(const Part *P, LmInt src, double *d, HeapEntry *heap, LmInt *pos)
{
  LmInt n = 1, far = src;

  for (LmInt v = 0; v < P->nv; v++) {
    d[v]   = PETSC_MAX_REAL;
    pos[v] = -1;
  }
  d[src]   = 0;
  heap[0].d = 0;
  heap[0].v = src;
  pos[src] = 0;
  while (n > 0) {
    LmInt u = heap[0].v;
    heap[0] = heap[--n];
    pos[heap[0].v] = 0;
    pos[u]         = -2; /* done */
    {                    /* sift down */
      LmInt     i = 0;
      HeapEntry e = heap[0];
      for (;;) {
        LmInt  l = 2 * i + 1, r = l + 1, m = i;
        double dm = e.d;
        if (l < n && heap[l].d < dm) m = l, dm = heap[l].d;
        if (r < n && heap[r].d < dm) m = r;
        if (m == i) break;
        heap[i]          = heap[m];
        pos[heap[i].v]   = i;
        i                = m;
      }
      if (n > 0) {
        heap[i]  = e;
        pos[e.v] = i;
      }
    }
    if (d[u] > d[far]) far = u;
    for (LmInt j = P->rs[u]; j < P->rs[u + 1]; j++) {
      LmInt w = P->ra[j];
      if (pos[w] == -2) continue;
      double nd = d[u] + P->len[j];
      if (nd >= d[w]) continue;
      d[w]    = nd;
      LmInt i = pos[w];
      if (i < 0) i = n++;
      while (i > 0 && heap[(i - 1) / 2].d > nd) { /* sift up */
        heap[i]        = heap[(i - 1) / 2];
        pos[heap[i].v] = i;
        i              = (i - 1) / 2;
      }
      heap[i].d = nd;
      heap[i].v = w;
      pos[w]    = i;
    }
  }
  return far;
}

/* farthest pair (two sweeps from the first vertex): A, B, D = d(A,B); dA: distances from A */
static PetscErrorCode far_pair(const Part *P, LmInt *A, LmInt *B, double *D, double *dA)
{
  HeapEntry *heap;
  LmInt     *pos;

  PetscFunctionBegin;
  PetscCall(PetscMalloc2(P->nv, &heap, P->nv, &pos));
  *A = dijkstra(P, 0, dA, heap, pos);
  *B = dijkstra(P, *A, dA, heap, pos);
  *D = dA[*B];
  PetscCall(PetscFree2(heap, pos));
  PetscFunctionReturn(0);
}

static double aspect_of(const Part *P, double D) { return PETSC_PI * D * D / (4 * PetscMax(P->area, PETSC_SMALL * D * D)); }

PetscErrorCode LmPartitionAspect(LmSurface s, LmInt ntri, const LmInt *gtri, double *aspect)
{
  Part    P;
  LmInt  *g2l, *part, A, B;
  double *d, D;

  PetscFunctionBegin;
  *aspect = 1;
  if (ntri < 1) PetscFunctionReturn(0);
  PetscCall(LmSurfaceBuildAdjacency(s));
  /* a private part[] marking exactly these triangles */
  PetscCall(PetscMalloc2(s->np, &g2l, s->ntri, &part));
  for (LmInt v = 0; v < s->np; v++) g2l[v] = -1;
  for (LmInt t = 0; t < s->ntri; t++) part[t] = 0;
  for (LmInt i = 0; i < ntri; i++) part[gtri[i]] = 1;
  PetscCall(part_build(s, part, 1, ntri, gtri, g2l, PETSC_FALSE, &P));
  PetscCall(PetscMalloc1((size_t)P.nv + 1, &d));
  PetscCall(far_pair(&P, &A, &B, &D, d));
  *aspect = aspect_of(&P, D);
  PetscCall(PetscFree(d));
  part_free(&P);
  PetscCall(PetscFree2(g2l, part));
  PetscFunctionReturn(0);
}

/* Jacobi-preconditioned CG on the Laplacian of P with x fixed where fixed[v]; x: initial guess in,
   approximate solution out; at most maxit iterations or relative residual rtol. */
static PetscErrorCode laplace_cg(const Part *P, const unsigned char *fixed, double *x, LmInt maxit, double rtol)
{
  double *r, *z, *p, *q, *dg, rz, r0 = 0;

  PetscFunctionBegin;
  PetscCall(PetscMalloc5(P->nv, &r, P->nv, &z, P->nv, &p, P->nv, &q, P->nv, &dg));
  rz = 0;
  for (LmInt v = 0; v < P->nv; v++) {
    double s = 0, dd = 0;
    for (LmInt j = P->rs[v]; j < P->rs[v + 1]; j++) {
      s += P->w[j] * (x[P->ra[j]] - x[v]);
      dd += P->w[j];
    }
    dg[v] = dd > 0 ? dd : 1;
    r[v]  = fixed[v] ? 0 : s; /* r = b - K x on the free unknowns */
    z[v]  = r[v] / dg[v];
    p[v]  = z[v];
    rz += r[v] * z[v];
    r0 += r[v] * r[v];
  }
  r0 = sqrt(r0);
  for (LmInt it = 0; it < maxit && rz > 0; it++) {
    double pq = 0, rr = 0, rzn = 0;
    for (LmInt v = 0; v < P->nv; v++) {
      if (fixed[v]) {
        q[v] = 0;
        continue;
      }
      double s = dg[v] * p[v];
      /* p is exactly 0 at the fixed vertices (r and z are), so their columns need no test */
      for (LmInt j = P->rs[v]; j < P->rs[v + 1]; j++) s -= P->w[j] * p[P->ra[j]];
      q[v] = s;
      pq += p[v] * s;
    }
    if (!(pq > 0)) break;
    double alpha = rz / pq;
    for (LmInt v = 0; v < P->nv; v++) {
      x[v] += alpha * p[v];
      r[v] -= alpha * q[v];
      z[v] = r[v] / dg[v];
      rzn += r[v] * z[v];
      rr += r[v] * r[v];
    }
    if (sqrt(rr) <= rtol * r0) break;
    double beta = rzn / rz;
    rz          = rzn;
    for (LmInt v = 0; v < P->nv; v++) p[v] = z[v] + beta * p[v];
  }
  PetscCall(PetscFree5(r, z, p, q, dg));
  PetscFunctionReturn(0);
}

/* idx: the triangles in increasing key order (only the rare degenerate fall-backs need it) */
static PetscErrorCode sorted_order(LmInt n, const double *key, LmInt *idx)
{
  double *kr;
  PetscFunctionBegin;
  PetscCall(PetscMalloc1(n + 1, &kr));
  for (LmInt t = 0; t < n; t++) kr[t] = key[t], idx[t] = t;
  PetscCall(PetscSortRealWithPermutation(n, kr, idx));
  PetscCall(PetscFree(kr));
  PetscFunctionReturn(0);
}

PetscErrorCode LmPartListsFree(LmPartLists *L)
{
  PetscFunctionBegin;
  for (LmInt i = 0; i < L->n; i++) PetscCall(PetscFree(L->tri[i]));
  PetscCall(PetscFree(L->tri));
  PetscCall(PetscFree(L->cnt));
  PetscCall(PetscMemzero(L, sizeof(*L)));
  PetscFunctionReturn(0);
}

static PetscErrorCode lists_grow(LmPartLists *L, LmInt n)
{
  PetscFunctionBegin;
  if (n > L->cap) {
    LmInt   cap = PetscMax(2 * L->cap, n + 16), *cnt;
    LmInt **tri;
    PetscCall(PetscCalloc1(cap, &cnt));
    PetscCall(PetscCalloc1(cap, &tri));
    if (L->n) {
      PetscCall(PetscArraycpy(cnt, L->cnt, L->n));
      PetscCall(PetscArraycpy(tri, L->tri, L->n));
    }
    PetscCall(PetscFree(L->cnt));
    PetscCall(PetscFree(L->tri));
    L->cnt = cnt, L->tri = tri, L->cap = cap;
  }
  for (LmInt i = L->n; i < n; i++) L->cnt[i] = 0, L->tri[i] = NULL;
  if (n > L->n) L->n = n;
  PetscFunctionReturn(0);
}

/* The recursion as a tree of nodes.  A node is a set of triangles (in list order) whose split depends
   on those triangles only, not on the part ids: the nodes of one level of the tree (a wave) are checked
   and bisected as independent tasks on the -remesh_threads pool, then a serial replay of the depth-first
   stack of the serial recursion gives the part ids, so the partition does not depend on the thread
   count.  While a wave runs, nodeof[] (the node of each triangle, -1 outside the recursion) is only
   read; a task writes side[], seen[] and comp[] of its own triangles only, and reads them for a neighbour only
   once nodeof[] says the neighbour is in its node. */
typedef struct {
  LmInt  nt, *tri; /* triangles, in list order */
  LmInt *lab;      /* after a split: per triangle its piece, 0 .. nlab-1 (0 keeps the part id) */
  LmInt  nlab;     /* 0: a leaf */
  LmInt  child0;   /* the pieces' nodes: child0 .. child0 + nlab - 1 */
} PNode;

typedef struct {
  LmSurface      s;
  double         maxaspect, minarea;
  LmInt          mintri, maxtri, its;
  PetscBool      force; /* split every node of the wave (LmPartitionSplit) */
  PNode         *nodes;
  LmInt          w0;     /* first node of the wave */
  LmInt         *nodeof; /* s->ntri */
  unsigned char *side, *seen;
  LmInt         *comp;
  LmInt         *g2l; /* per thread: s->np, all -1 */
} PCtx;

/* components of one side of node `me` (the triangles list[0..n) with side[] == sd): comp[t] = 0 for
   the first component in list order, 1, 2, ... for the later ones; *ncomp components */
static PetscErrorCode side_components(const PCtx *c, LmInt me, unsigned char sd, LmInt n, const LmInt *list, LmInt *ncomp, LmInt *stack)
{
  LmSurface s = c->s;

  PetscFunctionBegin;
  *ncomp = 0;
  for (LmInt i = 0; i < n; i++) {
    LmInt t0 = list[i];
    if (c->seen[t0]) continue;
    LmInt id = (*ncomp)++, k = 0;
    stack[k++]  = t0;
    c->seen[t0] = 1;
    while (k) {
      LmInt t    = stack[--k];
      c->comp[t] = id;
      for (int e = 0; e < 3; e++) {
        LmInt u = s->nbr[3 * t + e];
        if (u < 0 || c->nodeof[u] != me || c->side[u] != sd || c->seen[u]) continue;
        c->seen[u] = 1;
        stack[k++] = u;
      }
    }
  }
  for (LmInt i = 0; i < n; i++) c->seen[list[i]] = 0;
  PetscFunctionReturn(0);
}

/* Bisect node `me` (built as P, with the far pair A, B and the distances dA from A): N->lab, N->nlab.
   Pieces: 0 and 1 the first components of the low and the high side, then the low side's further
   components, then the high side's (the part ids a serial split hands out in that order). */
static PetscErrorCode bisect(const PCtx *c, LmInt me, Part *P, LmInt A, LmInt B, double *dA)
{
  LmSurface      s = c->s;
  PNode         *N = &c->nodes[me];
  LmInt          ntri = N->nt, *gtri = N->tri, *pos, *idx;
  HeapEntry     *heap;
  double        *dB, *f, *key, cut = 0.5;
  unsigned char *fixed, *lt;

  PetscFunctionBegin;
  PetscCall(PetscMalloc3(P->nv, &dB, P->nv, &f, P->nv, &fixed));
  PetscCall(PetscMalloc2(P->nv, &heap, P->nv, &pos));
  (void)dijkstra(P, B, dB, heap, pos);
  PetscCall(PetscFree2(heap, pos));
  for (LmInt v = 0; v < P->nv; v++) {
    f[v]     = dA[v] / PetscMax(dA[v] + dB[v], PETSC_SMALL);
    fixed[v] = v == A || v == B;
  }
  f[A] = 0;
  f[B] = 1;
  /* the Laplacian map from the geodesic guess: 60 CG steps smooth the small scales of the cut */
  if (c->its > 0) PetscCall(laplace_cg(P, fixed, f, c->its, 1e-4));
  /* area median of the triangle values */
  PetscCall(PetscMalloc3(ntri, &key, ntri, &idx, ntri, &lt));
  {
    double  tot = 0, *area, *kr;
    PetscCall(PetscMalloc2(ntri, &area, ntri, &kr));
    for (LmInt t = 0; t < ntri; t++) {
      const LmInt *v = P->lt + 3 * t;
      double       e1[3], e2[3], cr[3];
      key[t] = (f[v[0]] + f[v[1]] + f[v[2]]) / 3;
      LmSub3(P->xyz + 3 * v[1], P->xyz + 3 * v[0], e1);
      LmSub3(P->xyz + 3 * v[2], P->xyz + 3 * v[0], e2);
      LmCross3(e1, e2, cr);
      area[t] = 0.5 * sqrt(LmDot3(cr, cr));
      tot += area[t];
      kr[t]  = key[t];
      idx[t] = t;
    }
    /* the area median of the keys by selection (O(n) expected) rather than a full sort: the smallest
       key value v with (area of the keys <= v) >= tot / 2, the value the sorted scan stops at */
    {
      LmInt  lo = 0, hi = ntri - 1;
      double below = 0, half = 0.5 * tot;
      while (lo < hi) {
        double a0 = kr[lo], a1 = kr[lo + (hi - lo) / 2], a2 = kr[hi], piv = a0 < a1 ? (a1 < a2 ? a1 : (a0 < a2 ? a2 : a0)) : (a0 < a2 ? a0 : (a1 < a2 ? a2 : a1));
        LmInt  lt_ = lo, i = lo, gt = hi; /* [lo, lt_) < piv, [lt_, i) == piv, (gt, hi] > piv */
        double sl = 0, se = 0;
        while (i <= gt) {
          double k = kr[i], ar = area[idx[i]];
          if (k < piv) {
            kr[i] = kr[lt_], kr[lt_] = k;
            LmInt x = idx[i];
            idx[i] = idx[lt_], idx[lt_] = x;
            sl += ar;
            lt_++, i++;
          } else if (k > piv) {
            kr[i] = kr[gt], kr[gt] = k;
            LmInt x = idx[i];
            idx[i] = idx[gt], idx[gt] = x;
            gt--;
          } else {
            se += ar;
            i++;
          }
        }
        if (below + sl >= half) hi = lt_ - 1;
        else if (below + sl + se >= half) {
          lo = hi = lt_;
          break;
        } else {
          below += sl + se;
          lo = gt + 1;
        }
      }
      cut = kr[PetscClipInterval(lo, 0, ntri - 1)];
    }
    PetscCall(PetscFree2(area, kr));
  }
  LmInt nhi = 0;
  for (LmInt t = 0; t < ntri; t++) nhi += (lt[t] = key[t] > cut);
  if (nhi == 0 || nhi == ntri) { /* degenerate field: split by the field order */
    PetscCall(sorted_order(ntri, key, idx));
    for (LmInt i = 0; i < ntri; i++) lt[idx[i]] = i >= ntri / 2;
  }
  /* smooth the cut: a triangle with >= 2 neighbours on the other side changes side; a vertex whose
     triangle fan changes side more than twice (once on the part's boundary) would pinch a side, so
     its fan takes the majority side */
  {
    LmInt *vs, *vt, *fill;
    PetscCall(PetscMalloc1((size_t)P->nv + 1, &vs));
    PetscCall(PetscMalloc2(3 * (size_t)ntri, &vt, (size_t)P->nv + 1, &fill));
    LmVertexTriangles(P->nv, ntri, P->lt, vs, vt, fill);
    for (int pass = 0; pass < 8; pass++) {
      LmInt changed = 0;
      for (LmInt t = 0; t < ntri; t++) c->side[gtri[t]] = lt[t];
      for (LmInt t = 0; t < ntri; t++) {
        LmInt g = gtri[t], other = 0, same = 0;
        for (int e = 0; e < 3; e++) {
          LmInt u = s->nbr[3 * g + e];
          if (u < 0 || c->nodeof[u] != me) continue;
          if (c->side[u] == c->side[g]) same++;
          else other++;
        }
        if (other >= 2 && same <= 1) {
          lt[t]       = !lt[t];
          c->side[g] = lt[t];
          changed++;
        }
      }
      for (LmInt v = 0; v < P->nv; v++) {
        LmInt n1 = 0, nch = 0, nbd = 0, deg = vs[v + 1] - vs[v];
        for (LmInt j = vs[v]; j < vs[v + 1]; j++) {
          LmInt t = vt[j], g = gtri[t];
          n1 += lt[t];
          for (int e = 0; e < 3; e++) { /* the two edges of t at v */
            if (P->lt[3 * t + e] != v && P->lt[3 * t + (e + 1) % 3] != v) continue;
            LmInt u = s->nbr[3 * g + e];
            if (u < 0 || c->nodeof[u] != me) nbd++;
            else if (c->side[u] != c->side[g]) nch++;
          }
        }
        nch /= 2; /* each change seen from both triangles */
        if (nch > (nbd ? 1 : 2)) {
          unsigned char sd = 2 * n1 >= deg;
          for (LmInt j = vs[v]; j < vs[v + 1]; j++) {
            LmInt t = vt[j];
            if (lt[t] != sd) {
              lt[t]             = sd;
              c->side[gtri[t]] = sd;
              changed++;
            }
          }
        }
      }
      if (!changed) break;
    }
    PetscCall(PetscFree2(vt, fill));
    PetscCall(PetscFree(vs));
  }
  nhi = 0;
  for (LmInt t = 0; t < ntri; t++) nhi += lt[t];
  if (nhi == 0 || nhi == ntri) { /* the smoothing emptied a side */
    PetscCall(sorted_order(ntri, key, idx));
    for (LmInt i = 0; i < ntri; i++) lt[idx[i]] = i >= ntri / 2;
  }
  for (LmInt t = 0; t < ntri; t++) c->side[gtri[t]] = lt[t];
  /* each side may fall apart into several components */
  {
    LmInt *l0, *l1, *stack, n0 = 0, n1 = 0, k0, k1;
    PetscCall(PetscMalloc3(ntri, &l0, ntri, &l1, ntri + 1, &stack));
    for (LmInt t = 0; t < ntri; t++) {
      if (lt[t]) l1[n1++] = gtri[t];
      else l0[n0++] = gtri[t];
    }
    PetscCall(side_components(c, me, 0, n0, l0, &k0, stack));
    PetscCall(side_components(c, me, 1, n1, l1, &k1, stack));
    PetscCall(PetscMalloc1(ntri + 1, &N->lab));
    for (LmInt t = 0; t < ntri; t++) {
      LmInt k = c->comp[gtri[t]];
      N->lab[t] = lt[t] ? (k ? k0 + k : 1) : (k ? 1 + k : 0);
    }
    N->nlab = k0 + k1;
    PetscCall(PetscFree3(l0, l1, stack));
  }
  PetscCall(PetscFree3(key, idx, lt));
  PetscCall(PetscFree3(dB, f, fixed));
  PetscFunctionReturn(0);
}

/* one node of a wave: check it (as the serial recursion did) and bisect it when it fails */
static PetscErrorCode node_task(void *ctx, LmInt k, LmInt thread)
{
  PCtx     *c = (PCtx *)ctx;
  LmInt     me = c->w0 + k, nl = c->nodes[me].nt, A = -1, B = -1;
  Part      P;
  double   *dA, D;
  PetscBool split;

  PetscFunctionBegin;
  if (nl <= 1) PetscFunctionReturn(0);
  PetscCall(part_build(c->s, c->nodeof, me, nl, c->nodes[me].tri, c->g2l + (size_t)thread * c->s->np, c->force && c->its > 0 ? PETSC_TRUE : PETSC_FALSE, &P));
  PetscCall(PetscMalloc1((size_t)P.nv + 1, &dA));
  split = c->force || !part_is_disc(&P);
  if (!split && nl >= c->mintri && P.area > c->minarea) {
    double bag = 4 * PETSC_PI * P.area / PetscMax(P.blen * P.blen, PETSC_SMALL);
    PetscCall(far_pair(&P, &A, &B, &D, dA));
    /* a bag-like disc (isoperimetric ratio 4 pi A / L^2 above 2.5; a hemisphere has 2, a flat disc 1)
       maps with exponential area distortion (half of a closed vessel: 1e7 on the aorta) and would be
       split after its map anyway: split it before solving the map */
    split = aspect_of(&P, D) > c->maxaspect || bag > 2.5;
    if (split) PetscCall(PetscInfo(NULL, "partition: node %d, %d triangles, aspect %g, isoperimetric ratio %g: split\n", (int)me, (int)nl, aspect_of(&P, D), bag));
  } else if (split && !c->force) PetscCall(PetscInfo(NULL, "partition: node %d, %d triangles, chi %d, loops %d: split\n", (int)me, (int)nl, (int)(P.nv - P.ne + P.nt), (int)P.nloops));
  if (!split && nl > c->maxtri) { /* the map's sparse Cholesky costs O(n^1.5) in the patch size, and big
                                     patches of a fine input distort more */
    split = PETSC_TRUE;
    PetscCall(PetscInfo(NULL, "partition: node %d, %d triangles: split for its size\n", (int)me, (int)nl));
  }
  if (split) {
    if (!P.w && c->its > 0) PetscCall(part_area_weights(&P, PETSC_TRUE));
    if (A < 0) PetscCall(far_pair(&P, &A, &B, &D, dA));
    PetscCall(bisect(c, me, &P, A, B, dA));
  }
  PetscCall(PetscFree(dA));
  part_free(&P);
  PetscFunctionReturn(0);
}

static PetscErrorCode nodes_grow(PNode **nodes, LmInt *cap, LmInt n)
{
  PetscFunctionBegin;
  if (n > *cap) {
    PNode *nn;
    LmInt  c = PetscMax(2 * *cap, n + 64);
    PetscCall(PetscCalloc1(c, &nn));
    if (*nodes) PetscCall(PetscArraycpy(nn, *nodes, *cap));
    PetscCall(PetscFree(*nodes));
    *nodes = nn;
    *cap   = c;
  }
  PetscFunctionReturn(0);
}

/* Check parts `first` and [from, *npart) (and the parts their splits create) on nthreads threads: split
   every part that is not a disc, or has an aspect ratio above maxaspect or is bag-like while its area
   exceeds minarea and it has at least mintri triangles, or has more than maxtri triangles (force: split
   `first` once, unconditionally, and nothing else).  The part ids are those of a serial depth-first
   recursion on a stack (the parts a split makes pushed after the split part). */
static PetscErrorCode check_parts(LmSurface s, double maxaspect, double minarea, LmInt mintri, LmInt maxtri, LmInt its, PetscBool force, LmInt nthreads, LmInt *part, LmInt *npart, LmPartLists *L, LmInt first, LmInt from)
{
  PCtx   c;
  LmInt  nnodes = 0, ncap = 0, *todo, ntodo = 0, cap, *pnode, pncap;
  LmInt  nroot = (first >= 0) + (*npart - from), np_in = *npart;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(&c, sizeof(c)));
  c.s = s, c.maxaspect = maxaspect, c.minarea = minarea, c.mintri = mintri, c.maxtri = maxtri, c.its = its, c.force = force;
  nthreads = PetscMax(1, PetscMin(nthreads, 16));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &c.nodeof));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &c.comp));
  PetscCall(PetscCalloc2((size_t)s->ntri + 1, &c.side, (size_t)s->ntri + 1, &c.seen));
  PetscCall(PetscMalloc1((size_t)nthreads * s->np + 1, &c.g2l));
  for (size_t v = 0; v < (size_t)nthreads * s->np; v++) c.g2l[v] = -1;
  for (LmInt t = 0; t < s->ntri; t++) c.nodeof[t] = -1;
  /* roots: the parts to check, in stack order (their lists move into the nodes) */
  PetscCall(nodes_grow(&c.nodes, &ncap, nroot));
  for (LmInt i = 0; i < nroot; i++) {
    LmInt  q = (first >= 0) ? (i == 0 ? first : from + i - 1) : from + i;
    PNode *N = &c.nodes[nnodes++];
    N->nt = L->cnt[q], N->tri = L->tri[q];
    L->tri[q] = NULL, L->cnt[q] = 0;
    for (LmInt j = 0; j < N->nt; j++) c.nodeof[N->tri[j]] = nnodes - 1;
  }
  /* waves: the nodes of one level in parallel, then their pieces become the next level */
  for (LmInt w0 = 0, w1 = nnodes; w0 < w1; w0 = w1, w1 = nnodes) {
    c.w0 = w0;
    PetscCall(LmTasksRun(nthreads, w1 - w0, node_task, &c));
    for (LmInt m = w0; m < w1; m++) {
      if (!c.nodes[m].nlab) continue;
      LmInt nlab = c.nodes[m].nlab, *cnt;
      PetscCall(nodes_grow(&c.nodes, &ncap, nnodes + nlab));
      PNode *N = &c.nodes[m];
      N->child0 = nnodes;
      PetscCall(PetscCalloc1(nlab, &cnt));
      for (LmInt j = 0; j < N->nt; j++) cnt[N->lab[j]]++;
      for (LmInt l = 0; l < nlab; l++) {
        c.nodes[nnodes + l].nt = 0;
        PetscCall(PetscMalloc1(cnt[l] + 1, &c.nodes[nnodes + l].tri));
      }
      for (LmInt j = 0; j < N->nt; j++) {
        PNode *C = &c.nodes[nnodes + N->lab[j]];
        C->tri[C->nt++] = N->tri[j];
        c.nodeof[N->tri[j]] = nnodes + N->lab[j];
      }
      nnodes += nlab;
      PetscCall(PetscFree(cnt));
      PetscCall(PetscFree(N->tri));
      PetscCall(PetscFree(N->lab));
      N->nt = 0;
    }
    if (force) break; /* LmPartitionSplit: one level */
  }
  /* replay of the serial stack: part ids, then every leaf's list becomes its part's list */
  pncap = *npart + nnodes + 16;
  PetscCall(PetscMalloc1(pncap, &pnode));
  cap = nroot + nnodes + 16;
  PetscCall(PetscMalloc1(cap, &todo));
  for (LmInt i = 0; i < nroot; i++) {
    LmInt q  = (first >= 0) ? (i == 0 ? first : from + i - 1) : from + i;
    pnode[q] = i;
    if (!force) todo[ntodo++] = q;
  }
  if (force) { /* one split of `first`: its pieces are parts first, *npart, *npart + 1, ... */
    PNode *N = &c.nodes[0];
    for (LmInt l = 0; l < N->nlab; l++) {
      LmInt id  = l ? (*npart)++ : first;
      pnode[id] = N->child0 + l;
    }
  }
  while (ntodo) {
    LmInt  which = todo[--ntodo], np0 = *npart;
    PNode *N     = &c.nodes[pnode[which]];
    if (!N->nlab) continue;
    for (LmInt l = 0; l < N->nlab; l++) {
      LmInt id  = l ? (*npart)++ : which;
      pnode[id] = N->child0 + l;
    }
    todo[ntodo++] = which;
    for (LmInt q = np0; q < *npart; q++) todo[ntodo++] = q;
  }
  PetscCall(lists_grow(L, *npart));
  for (LmInt i = 0; i < nroot + (*npart - np_in); i++) {
    LmInt  q = i < nroot ? ((first >= 0) ? (i == 0 ? first : from + i - 1) : from + i) : np_in + i - nroot;
    PNode *N = &c.nodes[pnode[q]];
    PetscCall(PetscFree(L->tri[q]));
    L->tri[q] = N->tri, L->cnt[q] = N->nt;
    N->tri    = NULL;
    for (LmInt j = 0; j < L->cnt[q]; j++) part[L->tri[q][j]] = q;
  }
  for (LmInt m = 0; m < nnodes; m++) { /* nothing is left but in case of an early error path */
    PetscCall(PetscFree(c.nodes[m].tri));
    PetscCall(PetscFree(c.nodes[m].lab));
  }
  PetscCall(PetscFree(c.nodes));
  PetscCall(PetscFree(c.nodeof));
  PetscCall(PetscFree(c.comp));
  PetscCall(PetscFree2(c.side, c.seen));
  PetscCall(PetscFree(c.g2l));
  PetscCall(PetscFree(todo));
  PetscCall(PetscFree(pnode));
  PetscFunctionReturn(0);
}

PetscErrorCode LmPartitionSplit(LmSurface s, LmInt *part, LmInt which, LmInt *npart, LmPartLists *L, LmInt its)
{
  PetscFunctionBegin;
  PetscCall(LmSurfaceBuildAdjacency(s));
  if (L->cnt[which] <= 1) PetscFunctionReturn(0);
  PetscCall(check_parts(s, 0, 0, 16, 0, its, PETSC_TRUE, 1, part, npart, L, which, *npart));
  PetscFunctionReturn(0);
}

PetscErrorCode LmPartitionRefine(LmSurface s, double maxaspect, double minarea, LmInt maxtri, LmInt its, LmInt nthreads, LmInt *part, LmInt *npart, LmPartLists *L, LmInt which, LmInt from)
{
  PetscFunctionBegin;
  PetscCall(LmSurfaceBuildAdjacency(s));
  PetscCall(check_parts(s, maxaspect, minarea, 16, maxtri, its, PETSC_FALSE, nthreads, part, npart, L, which, from));
  PetscFunctionReturn(0);
}

PetscErrorCode LmPartitionSurface(LmSurface s, double maxaspect, double minarea, LmInt maxtri, LmInt its, LmInt nthreads, LmInt *part, LmInt *npart, LmPartLists *L)
{
  LmInt *stack, n;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(L, sizeof(*L)));
  PetscCall(LmSurfaceBuildAdjacency(s));
  /* components of equal tag (tag changes and non-manifold edges cut) */
  for (LmInt t = 0; t < s->ntri; t++) part[t] = -1;
  *npart = 0;
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &stack));
  for (LmInt t0 = 0; t0 < s->ntri; t0++) {
    if (part[t0] >= 0) continue;
    LmInt id = (*npart)++;
    n          = 0;
    stack[n++] = t0;
    part[t0]   = id;
    while (n) {
      LmInt t = stack[--n];
      for (int e = 0; e < 3; e++) {
        LmInt u = s->nbr[3 * t + e];
        if (u < 0 || part[u] >= 0 || s->tag[u] != s->tag[t]) continue;
        part[u]    = id;
        stack[n++] = u;
      }
    }
  }
  PetscCall(PetscFree(stack));
  PetscCall(lists_grow(L, *npart));
  for (LmInt t = 0; t < s->ntri; t++) L->cnt[part[t]]++;
  for (LmInt q = 0; q < *npart; q++) {
    PetscCall(PetscMalloc1(L->cnt[q] + 1, &L->tri[q]));
    L->cnt[q] = 0;
  }
  for (LmInt t = 0; t < s->ntri; t++) L->tri[part[t]][L->cnt[part[t]]++] = t;
  /* recursive bisection */
  PetscCall(check_parts(s, maxaspect, minarea, 16, maxtri, its, PETSC_FALSE, nthreads, part, npart, L, -1, 0));
  PetscFunctionReturn(0);
}
