/* Handle removal: short non-separating loops are cut and both sides capped.
 *
 * For a base point b, a shortest-path tree T (Dijkstra) and a maximum spanning tree C* of the dual graph
 * over the edges not in T, weighted by the length of the loop sigma(e) = path(b,u) + e + path(w,b), leave
 * exactly 2g edges; their loops form the shortest system of loops through b and the shortest of them is the
 * shortest non-separating loop through b (Erickson and Whittlesey, "Greedy optimal homotopy and homology
 * generators", SODA 2005).  A handle whose shortest loop (meridian) has length l passes within delta of a
 * base of a delta-net, whose shortest based loop is then at most l + 2 delta; so the bases are a net with
 * delta = L/4 and every based loop is trimmed at the lowest common ancestor of u and w.  Candidates shorter
 * than L are cut in increasing length, each only if it is still non-separating (breadth-first search that
 * does not cross the loop), and both rims are capped with LmRepairTriangulateLoop.  Cost O(B n log n) for
 * B bases. */
#include "repair_impl.h"
#include <math.h>

typedef struct {
  LmInt   nv, ne;
  LmInt  *ev;      /* 2*ne endpoints */
  double *el;      /* ne lengths */
  LmInt  *vstart, *adj; /* CSR of (edge id) per vertex */
  LmInt  *he_edge; /* edge of each half-edge */
  LmInt  *e_he;    /* one half-edge per edge */
} Graph;

static PetscErrorCode graph_build(LmSurface s, const LmInt *twin, Graph *G)
{
  LmInt nh = 3 * s->ntri, *fill;

  PetscFunctionBegin;
  G->nv = s->np;
  G->ne = 0;
  for (LmInt h = 0; h < nh; h++)
    if (twin[h] < 0 || twin[h] > h) G->ne++;
  PetscCall(PetscMalloc4(2 * (size_t)G->ne + 2, &G->ev, (size_t)G->ne + 1, &G->el, (size_t)nh + 1, &G->he_edge, (size_t)G->ne + 1, &G->e_he));
  G->ne = 0;
  for (LmInt h = 0; h < nh; h++)
    if (twin[h] < 0 || twin[h] > h) {
      LmInt e = G->ne++;
      G->ev[2 * e]     = LmHeFrom(s, h);
      G->ev[2 * e + 1] = LmHeTo(s, h);
      G->el[e]         = LmDist3(&s->xyz[3 * (size_t)G->ev[2 * e]], &s->xyz[3 * (size_t)G->ev[2 * e + 1]]);
      G->he_edge[h]    = e;
      G->e_he[e]       = h;
      if (twin[h] >= 0) G->he_edge[twin[h]] = e;
    }
  PetscCall(PetscCalloc1((size_t)G->nv + 1, &G->vstart));
  PetscCall(PetscMalloc1(2 * (size_t)G->ne + 1, &G->adj));
  for (LmInt e = 0; e < G->ne; e++) {
    G->vstart[G->ev[2 * e] + 1]++;
    G->vstart[G->ev[2 * e + 1] + 1]++;
  }
  for (LmInt v = 0; v < G->nv; v++) G->vstart[v + 1] += G->vstart[v];
  PetscCall(PetscMalloc1((size_t)G->nv + 1, &fill));
  PetscCall(PetscArraycpy(fill, G->vstart, (size_t)G->nv + 1));
  for (LmInt e = 0; e < G->ne; e++) {
    G->adj[fill[G->ev[2 * e]]++]     = e;
    G->adj[fill[G->ev[2 * e + 1]]++] = e;
  }
  PetscCall(PetscFree(fill));
  PetscFunctionReturn(0);
}

static PetscErrorCode graph_destroy(Graph *G)
{
  PetscFunctionBegin;
  PetscCall(PetscFree4(G->ev, G->el, G->he_edge, G->e_he));
  PetscCall(PetscFree(G->vstart));
  PetscCall(PetscFree(G->adj));
  PetscFunctionReturn(0);
}

/* binary heap of (key, vertex) with lazy deletion */
typedef struct {
  LmInt   n, cap;
  double *k;
  LmInt  *v;
} Heap;
static PetscErrorCode heap_push(Heap *H, double k, LmInt v)
{
  PetscFunctionBegin;
  if (H->n == H->cap) {
    LmInt   nc = 2 * H->cap + 64, *nv;
    double *nk;
    PetscCall(PetscMalloc2(nc, &nk, nc, &nv));
    if (H->n) {
      PetscCall(PetscArraycpy(nk, H->k, H->n));
      PetscCall(PetscArraycpy(nv, H->v, H->n));
    }
    PetscCall(PetscFree2(H->k, H->v));
    H->k   = nk;
    H->v   = nv;
    H->cap = nc;
  }
  LmInt i = H->n++;
  while (i > 0 && H->k[(i - 1) / 2] > k) {
    H->k[i] = H->k[(i - 1) / 2];
    H->v[i] = H->v[(i - 1) / 2];
    i       = (i - 1) / 2;
  }
  H->k[i] = k;
  H->v[i] = v;
  PetscFunctionReturn(0);
}
static void heap_pop(Heap *H, double *k, LmInt *v)
{
  *k = H->k[0];
  *v = H->v[0];
  double lk = H->k[--H->n];
  LmInt  lv = H->v[H->n], i = 0;
  for (;;) {
    LmInt c = 2 * i + 1;
    if (c >= H->n) break;
    if (c + 1 < H->n && H->k[c + 1] < H->k[c]) c++;
    if (H->k[c] >= lk) break;
    H->k[i] = H->k[c];
    H->v[i] = H->v[c];
    i       = c;
  }
  H->k[i] = lk;
  H->v[i] = lv;
}

/* Dijkstra from b up to radius rmax: dist (PETSC_MAX_REAL if not reached), parent edge pe (-1) */
static PetscErrorCode dijkstra(const Graph *G, LmInt b, double rmax, double *dist, LmInt *pe, Heap *H, LmInt *touched, LmInt *ntouched)
{
  PetscFunctionBegin;
  H->n       = 0;
  *ntouched  = 0;
  dist[b]    = 0;
  pe[b]      = -1;
  touched[(*ntouched)++] = b;
  PetscCall(heap_push(H, 0, b));
  while (H->n) {
    double d;
    LmInt  v;
    heap_pop(H, &d, &v);
    if (d > dist[v]) continue;
    for (LmInt i = G->vstart[v]; i < G->vstart[v + 1]; i++) {
      LmInt  e = G->adj[i], w = G->ev[2 * e] == v ? G->ev[2 * e + 1] : G->ev[2 * e];
      double nd = d + G->el[e];
      if (nd < dist[w] && nd <= rmax) {
        if (dist[w] == PETSC_MAX_REAL) touched[(*ntouched)++] = w;
        dist[w] = nd;
        pe[w]   = e;
        PetscCall(heap_push(H, nd, w));
      }
    }
  }
  PetscFunctionReturn(0);
}

typedef struct {
  double len;
  LmInt  start, n;
} Cand;
static int cmp_cand(const void *x, const void *y)
{
  const Cand *a = (const Cand *)x, *b = (const Cand *)y;
  return (a->len > b->len) - (a->len < b->len);
}
typedef struct {
  double w;
  LmInt  e;
} WE;
static int cmp_we_desc(const void *x, const void *y)
{
  const WE *a = (const WE *)x, *b = (const WE *)y;
  return (a->w < b->w) - (a->w > b->w);
}

/* candidate loops shorter than maxlen from bases of a net of spacing delta.  Each search is local: the
   Dijkstra tree is cut at radius delta + maxlen/2 (a loop shorter than maxlen passing within delta of the base
   lies inside), and the triangles not inside the ball are one node of the dual graph, so loops parallel to
   the ball's rim are not generators.  Loops that are separating on the whole surface (around a thin tube)
   can still come out; cut_loop() rejects them. */
static PetscErrorCode find_candidates(LmSurface s, const LmInt *twin, const Graph *G, double maxlen, Cand **cand_out, LmInt *ncand_out, LmInt **cv_out)
{
  double *dist, *cover;
  LmInt  *pe, *touched, ntouched, *uf, *depth, *vstart, *corner, *ltri, *stamp, S = s->ntri;
  Heap    H = {0, 0, NULL, NULL};
  WE     *we;
  Cand   *cand = NULL;
  LmInt   ncand = 0, candcap = 0, *cv = NULL, ncv = 0, cvcap = 0, nbase = 0;
  double  delta = maxlen / 4, R;
  char   *intree;

  PetscFunctionBegin;
  PetscCall(PetscMalloc4((size_t)G->nv, &dist, (size_t)G->nv, &cover, (size_t)G->nv, &pe, (size_t)G->nv, &touched));
  PetscCall(PetscMalloc3((size_t)s->ntri + 1, &uf, (size_t)G->ne + 1, &we, (size_t)G->ne + 1, &intree));
  PetscCall(PetscMalloc3((size_t)G->nv + 1, &depth, (size_t)s->ntri + 1, &ltri, (size_t)s->ntri + 1, &stamp));
  PetscCall(LmRepairVertexCorners(s, &vstart, &corner));
  for (LmInt v = 0; v < G->nv; v++) {
    dist[v]  = PETSC_MAX_REAL;
    cover[v] = PETSC_MAX_REAL;
  }
  for (LmInt e = 0; e < G->ne; e++) intree[e] = 0;
  for (LmInt t = 0; t < s->ntri; t++) stamp[t] = -1;
  {
    double area = 0;
    for (LmInt t = 0; t < s->ntri; t++) area += LmRepairTriangleArea(s, t);
    while (area / (delta * delta * 2.5) > 20000) delta *= 1.4;
  }
  R = delta + 0.5 * maxlen;
  for (LmInt b = 0; b < G->nv; b++) {
    LmInt nlt = 0, nwe = 0;
    if (cover[b] <= delta || G->vstart[b] == G->vstart[b + 1]) continue;
    nbase++;
    PetscCall(dijkstra(G, b, R, dist, pe, &H, touched, &ntouched));
    for (LmInt i = 0; i < ntouched; i++) {
      LmInt v = touched[i];
      if (dist[v] < cover[v]) cover[v] = dist[v];
    }
    for (LmInt i = 0; i < ntouched; i++) depth[touched[i]] = -1;
    depth[b] = 0;
    for (LmInt i = 0; i < ntouched; i++) {
      LmInt v = touched[i], k = 0, w = v;
      while (depth[w] < 0) {
        LmInt e = pe[w];
        w       = G->ev[2 * e] == w ? G->ev[2 * e + 1] : G->ev[2 * e];
        k++;
      }
      LmInt dd = depth[w] + k;
      w        = v;
      while (depth[w] < 0) {
        depth[w] = dd--;
        LmInt e  = pe[w];
        w        = G->ev[2 * e] == w ? G->ev[2 * e + 1] : G->ev[2 * e];
      }
    }
    /* the ball's triangles (all three points reached) */
    for (LmInt i = 0; i < ntouched; i++) {
      LmInt v = touched[i];
      if (pe[v] >= 0) intree[pe[v]] = 1;
      for (LmInt k = vstart[v]; k < vstart[v + 1]; k++) {
        LmInt t = corner[k] / 3;
        if (stamp[t] == b) continue;
        stamp[t] = b;
        if (dist[s->tri[3 * t]] < PETSC_MAX_REAL && dist[s->tri[3 * t + 1]] < PETSC_MAX_REAL && dist[s->tri[3 * t + 2]] < PETSC_MAX_REAL) ltri[nlt++] = t;
      }
    }
    for (LmInt i = 0; i < nlt; i++) uf[ltri[i]] = ltri[i];
    uf[S] = S;
    /* non-tree edges inside the ball, by decreasing based-loop length: dual maximum spanning tree */
    for (LmInt i = 0; i < ntouched; i++) {
      LmInt v = touched[i];
      for (LmInt k = G->vstart[v]; k < G->vstart[v + 1]; k++) {
        LmInt e = G->adj[k], u = G->ev[2 * e], w = G->ev[2 * e + 1];
        if (u != v || intree[e] || dist[w] == PETSC_MAX_REAL || twin[G->e_he[e]] < 0) continue;
        we[nwe].w   = dist[u] + dist[w] + G->el[e];
        we[nwe++].e = e;
      }
    }
    qsort(we, (size_t)nwe, sizeof(WE), cmp_we_desc);
    for (LmInt i = 0; i < nwe; i++) {
      LmInt e = we[i].e, h = G->e_he[e], n1 = h / 3, n2 = twin[h] / 3;
      n1 = (n1 == S || (dist[s->tri[3 * n1]] < PETSC_MAX_REAL && dist[s->tri[3 * n1 + 1]] < PETSC_MAX_REAL && dist[s->tri[3 * n1 + 2]] < PETSC_MAX_REAL)) ? n1 : S;
      n2 = (dist[s->tri[3 * n2]] < PETSC_MAX_REAL && dist[s->tri[3 * n2 + 1]] < PETSC_MAX_REAL && dist[s->tri[3 * n2 + 2]] < PETSC_MAX_REAL) ? n2 : S;
      LmInt t1 = LmUFFind(uf, n1), t2 = LmUFFind(uf, n2);
      if (t1 != t2) {
        uf[t1] = t2;
        continue;
      }
      /* a generator: trim the based loop at the lowest common ancestor */
      LmInt u = G->ev[2 * e], w = G->ev[2 * e + 1], a = u, c = w;
      while (depth[a] > depth[c]) a = G->ev[2 * pe[a]] == a ? G->ev[2 * pe[a] + 1] : G->ev[2 * pe[a]];
      while (depth[c] > depth[a]) c = G->ev[2 * pe[c]] == c ? G->ev[2 * pe[c] + 1] : G->ev[2 * pe[c]];
      while (a != c) {
        a = G->ev[2 * pe[a]] == a ? G->ev[2 * pe[a] + 1] : G->ev[2 * pe[a]];
        c = G->ev[2 * pe[c]] == c ? G->ev[2 * pe[c] + 1] : G->ev[2 * pe[c]];
      }
      double len = we[i].w - 2 * dist[a];
      if (!(len < maxlen) || depth[u] - depth[a] + depth[w] - depth[a] + 1 < 3) continue;
      LmInt nloop = depth[u] - depth[a] + depth[w] - depth[a] + 1;
      if (ncv + nloop > cvcap) {
        LmInt *n2v;
        cvcap = 2 * (ncv + nloop) + 256;
        PetscCall(PetscMalloc1((size_t)cvcap, &n2v));
        if (ncv) PetscCall(PetscArraycpy(n2v, cv, ncv));
        PetscCall(PetscFree(cv));
        cv = n2v;
      }
      if (ncand == candcap) {
        Cand *n2c;
        candcap = 2 * candcap + 64;
        PetscCall(PetscMalloc1((size_t)candcap, &n2c));
        if (ncand) PetscCall(PetscArraycpy(n2c, cand, ncand));
        PetscCall(PetscFree(cand));
        cand = n2c;
      }
      LmInt k = depth[u] - depth[a], x = u;
      for (LmInt j = k; j >= 0; j--) { /* lca first */
        cv[ncv + j] = x;
        if (j) x = G->ev[2 * pe[x]] == x ? G->ev[2 * pe[x] + 1] : G->ev[2 * pe[x]];
      }
      x = w;
      for (LmInt j = k + 1; j < nloop; j++) {
        cv[ncv + j] = x;
        x           = G->ev[2 * pe[x]] == x ? G->ev[2 * pe[x] + 1] : G->ev[2 * pe[x]];
      }
      cand[ncand].len   = len;
      cand[ncand].start = ncv;
      cand[ncand].n     = nloop;
      ncand++;
      ncv += nloop;
    }
    for (LmInt i = 0; i < ntouched; i++) {
      LmInt v = touched[i];
      if (pe[v] >= 0) intree[pe[v]] = 0;
      dist[v] = PETSC_MAX_REAL;
    }
  }
  PetscCall(PetscInfo(NULL, "handles: %d bases (net spacing %g), %d candidate loops\n", (int)nbase, delta, (int)ncand));
  PetscCall(PetscFree4(dist, cover, pe, touched));
  PetscCall(PetscFree3(uf, we, intree));
  PetscCall(PetscFree3(depth, ltri, stamp));
  PetscCall(PetscFree(vstart));
  PetscCall(PetscFree(corner));
  PetscCall(PetscFree2(H.k, H.v));
  if (ncand) qsort(cand, (size_t)ncand, sizeof(Cand), cmp_cand);
  *cand_out  = cand;
  *ncand_out = ncand;
  *cv_out    = cv;
  PetscFunctionReturn(0);
}

/* half-edge a->b, or -1 */
static LmInt find_he(LmSurface s, const LmInt *vstart, const LmInt *corner, LmInt a, LmInt b)
{
  for (LmInt i = vstart[a]; i < vstart[a + 1]; i++)
    if (LmHeTo(s, corner[i]) == b) return corner[i];
  return -1;
}

/* adjacency of the current surface, rebuilt after each cut */
typedef struct {
  PetscBool valid;
  LmInt    *twin, *vstart, *corner, *side, *queue, *newid;
  char     *oncut, *seen;
  LmInt     cap;
} CutCtx;

static PetscErrorCode ctx_free(CutCtx *c)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(c->twin));
  PetscCall(PetscFree(c->vstart));
  PetscCall(PetscFree(c->corner));
  PetscCall(PetscFree(c->side));
  PetscCall(PetscFree(c->queue));
  PetscCall(PetscFree(c->oncut));
  PetscCall(PetscFree(c->seen));
  c->valid = PETSC_FALSE;
  PetscFunctionReturn(0);
}

static PetscErrorCode ctx_build(LmSurface s, CutCtx *c)
{
  PetscFunctionBegin;
  if (c->valid) PetscFunctionReturn(0);
  PetscCall(ctx_free(c));
  PetscCall(LmRepairHalfEdges(s, &c->twin, NULL));
  PetscCall(LmRepairVertexCorners(s, &c->vstart, &c->corner));
  PetscCall(PetscCalloc1(3 * (size_t)s->ntri + 1, &c->side));
  PetscCall(PetscCalloc1(3 * (size_t)s->ntri + 1, &c->oncut));
  PetscCall(PetscCalloc1((size_t)s->ntri + 1, &c->seen));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &c->queue));
  c->valid = PETSC_TRUE;
  PetscFunctionReturn(0);
}

/* try to cut along cycle v[0..n): *done when it was non-separating and is now cut, pulled apart and capped */
static PetscErrorCode cut_loop(LmSurface s, CutCtx *C, LmInt n, const LmInt *v, PetscBool *done)
{
  LmInt    *twin, *vstart, *corner, *side, *queue, nmark = 0, *marked, qh = 0, qt = 0, h0 = -1, target = -1;
  char     *oncut, *seen;
  PetscBool ok = PETSC_TRUE, reached = PETSC_FALSE;

  PetscFunctionBegin;
  *done = PETSC_FALSE;
  PetscCall(ctx_build(s, C));
  twin   = C->twin;
  vstart = C->vstart;
  corner = C->corner;
  side   = C->side;
  queue  = C->queue;
  oncut  = C->oncut;
  seen   = C->seen;
  PetscCall(PetscMalloc1(4 * (size_t)n + 64, &marked));
  for (LmInt i = 0; i < n && ok; i++) {
    LmInt a = v[i], b = v[(i + 1) % n], h = find_he(s, vstart, corner, a, b);
    if (h < 0 || twin[h] < 0 || oncut[h]) {
      ok = PETSC_FALSE;
      break;
    }
    oncut[h] = oncut[twin[h]] = 1;
    if (nmark + 2 > 4 * n + 64) {
      ok = PETSC_FALSE;
      break;
    }
    marked[nmark++] = h;
    marked[nmark++] = twin[h];
    if (i == 0) h0 = h;
  }
  if (ok) {
    target       = twin[h0] / 3;
    seen[h0 / 3] = 1;
    queue[qt++]  = h0 / 3;
    while (qh < qt && !reached) {
      LmInt t = queue[qh++];
      for (int e = 0; e < 3; e++) {
        LmInt h = 3 * t + e, g = twin[h];
        if (g < 0 || oncut[h] || seen[g / 3]) continue;
        if (g / 3 == target) reached = PETSC_TRUE;
        seen[g / 3] = 1;
        queue[qt++] = g / 3;
      }
    }
    for (LmInt i = 0; i < qt; i++) seen[queue[i]] = 0;
  }
  for (LmInt i = 0; i < nmark; i++) oncut[marked[i]] = 0;
  PetscCall(PetscFree(marked));
  if (!ok || !reached) PetscFunctionReturn(0);
  /* corners on the left of the directed cycle at each of its vertices */
  for (LmInt i = 0; i < n && ok; i++) {
    LmInt a = v[i], b = v[(i + 1) % n], c = v[(i + n - 1) % n], h = find_he(s, vstart, corner, a, b);
    for (LmInt guard = 0; guard < vstart[a + 1] - vstart[a] + 1; guard++) {
      side[h] = 1;
      if (s->tri[LmHePrev(h)] == c) break;
      h = twin[LmHePrev(h)];
      if (h < 0) {
        ok = PETSC_FALSE;
        break;
      }
    }
  }
  if (ok) {
    LmRepairLoops L;
    LmInt        *newid;
    double       *shift;
    PetscCall(PetscMalloc2((size_t)n, &newid, 6 * (size_t)n, &shift));
    for (LmInt i = 0; i < n; i++) {
      double x[3];
      PetscCall(PetscArraycpy(x, &s->xyz[3 * (size_t)v[i]], 3));
      PetscCall(LmSurfaceAddPoint(s, x, &newid[i]));
    }
    /* pull the two rims apart: each copy moves 20% towards the centroid of its side's one-ring, so the
       two caps do not coincide (formats without indices, like STL, would weld them again) */
    for (LmInt i = 0; i < n; i++) {
      double cl[3] = {0, 0, 0}, cr[3] = {0, 0, 0};
      LmInt  nl = 0, nr = 0;
      for (LmInt k = vstart[v[i]]; k < vstart[v[i] + 1]; k++) {
        LmInt h = corner[k], p = LmHeTo(s, h), q = s->tri[LmHePrev(h)];
        for (int d = 0; d < 3; d++) {
          if (side[h]) cl[d] += s->xyz[3 * (size_t)p + d] + s->xyz[3 * (size_t)q + d];
          else cr[d] += s->xyz[3 * (size_t)p + d] + s->xyz[3 * (size_t)q + d];
        }
        if (side[h]) nl += 2;
        else nr += 2;
      }
      for (int d = 0; d < 3; d++) {
        shift[6 * i + d]     = nl ? 0.2 * (cl[d] / nl - s->xyz[3 * (size_t)v[i] + d]) : 0;
        shift[6 * i + 3 + d] = nr ? 0.2 * (cr[d] / nr - s->xyz[3 * (size_t)v[i] + d]) : 0;
      }
    }
    for (LmInt i = 0; i < n; i++) {
      for (int d = 0; d < 3; d++) {
        s->xyz[3 * (size_t)newid[i] + d] += shift[6 * i + d];
        s->xyz[3 * (size_t)v[i] + d] += shift[6 * i + 3 + d];
      }
      for (LmInt k = vstart[v[i]]; k < vstart[v[i] + 1]; k++)
        if (side[corner[k]]) s->tri[corner[k]] = newid[i];
    }
    PetscCall(PetscFree2(newid, shift));
    PetscCall(LmSurfaceInvalidate(s));
    C->valid = PETSC_FALSE;
    /* the two rims are the only boundary loops of the (closed) surface now */
    PetscCall(LmRepairFindLoops(s, &L));
    PetscCall(LmRepairTriangulateLoops(s, &L, NULL, NULL, PETSC_TRUE, NULL, NULL, NULL, NULL));
    PetscCall(LmRepairLoopsDestroy(&L));
    *done = PETSC_TRUE;
  } else {
    for (LmInt i = 0; i < 3 * s->ntri; i++) side[i] = 0;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmRepairRemoveHandles(LmSurface s, double maxlen, LmRepairHandle **handles_out, LmInt *nhandles_out)
{
  LmRepairHandle   *hs  = NULL;
  LmInt             nhs = 0, hcap = 0;
  LmRepairTopo      topo;

  PetscFunctionBegin;
  PetscCheck(maxlen >= 0 && isfinite(maxlen), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "maximum handle length %g must be finite and >= 0", maxlen);
  *handles_out  = NULL;
  *nhandles_out = 0;
  if (maxlen <= 0) PetscFunctionReturn(0);
  for (int round = 0; round < 4; round++) {
    LmInt *twin, ncand = 0, *cv = NULL, ncut = 0;
    Cand  *cand = NULL;
    Graph  G;
    char  *used;
    PetscCall(LmRepairTopology(s, &topo));
    if (topo.genus <= 0 || topo.nboundary) break;
    PetscCall(LmRepairHalfEdges(s, &twin, NULL));
    PetscCall(graph_build(s, twin, &G));
    PetscCall(find_candidates(s, twin, &G, maxlen, &cand, &ncand, &cv));
    PetscCall(graph_destroy(&G));
    PetscCall(PetscFree(twin));
    PetscCall(PetscCalloc1((size_t)s->np + 1, &used));
    CutCtx C;
    PetscCall(PetscMemzero(&C, sizeof(C)));
    for (LmInt k = 0; k < ncand; k++) {
      PetscBool clash = PETSC_FALSE, done;
      for (LmInt i = 0; i < cand[k].n && !clash; i++) clash = used[cv[cand[k].start + i]] != 0;
      if (clash) continue;
      if (k > 0 && cand[k].len == cand[k - 1].len && cand[k].n == cand[k - 1].n && cv[cand[k].start] == cv[cand[k - 1].start]) continue; /* same loop again */
      PetscCall(cut_loop(s, &C, cand[k].n, &cv[cand[k].start], &done));
      if (!done) continue;
      ncut++;
      for (LmInt i = 0; i < cand[k].n; i++) used[cv[cand[k].start + i]] = 1;
      if (nhs == hcap) {
        LmRepairHandle *n2;
        hcap = 2 * hcap + 8;
        PetscCall(PetscMalloc1((size_t)hcap, &n2));
        if (nhs) PetscCall(PetscArraycpy(n2, hs, nhs));
        PetscCall(PetscFree(hs));
        hs = n2;
      }
      hs[nhs].length = cand[k].len;
      hs[nhs].nedges = cand[k].n;
      for (int d = 0; d < 3; d++) {
        hs[nhs].center[d] = 0;
        for (LmInt i = 0; i < cand[k].n; i++) hs[nhs].center[d] += s->xyz[3 * (size_t)cv[cand[k].start + i] + d] / cand[k].n;
      }
      nhs++;
    }
    PetscCall(ctx_free(&C));
    PetscCall(PetscFree(used));
    PetscCall(PetscFree(cand));
    PetscCall(PetscFree(cv));
    if (!ncut) break;
  }
  *handles_out  = hs;
  *nhandles_out = nhs;
  PetscFunctionReturn(0);
}
