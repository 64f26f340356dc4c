/* Planar caps of boundary loops.
 *
 * A loop is closed by a triangulated disc: the rim is projected onto its least-squares plane (smallest
 * eigenvector of the rim's covariance, oriented like the Newell normal), triangulated by ear clipping
 * (Meisters, "Polygons have ears", Amer. Math. Monthly 82, 1975), made Delaunay by Lawson's edge flips
 * with LmIncircle (rim edges are constraints), and, for caps, refined with interior points on a hexagonal
 * lattice of the rim's mean edge length, each inserted by a 1-to-3 split and Lawson flips (incremental
 * constrained Delaunay, e.g. Shewchuk, "Delaunay refinement algorithms for triangular mesh generation",
 * CGTA 22, 2002).  An ear whose diagonal is already an edge of the surface is never cut (it would make a
 * non-manifold edge); if no ear is left, the rest is closed by a fan from a new centre point, so the
 * result is always a topological disc glued to the rim.  Interior points lie on the plane, rim points stay.
 *
 * LmRepairCapOpenEnds also recognises caps that are already there: input patches (triangles tagged neither
 * 0 nor wall, e.g. the BC*.stl patches of a capped coronary model) and, on closed untagged input, flat end
 * faces (planar regions bounded entirely by sharp edges); all caps are then tagged inlet / outlet_k. */
#include "repair_impl.h"
#include "predicates.h"
#include <math.h>

typedef struct {
  LmSurface s;
  LmInt     ntri0, np0;     /* triangles and points covered by the corner table */
  LmInt    *vstart, *corner; /* vertex -> corner CSR of the surface (NULL: no check) */
} EdgeOracle;

static PetscBool edge_exists(const EdgeOracle *o, LmInt a, LmInt b)
{
  if (!o->vstart || a < 0 || b < 0 || a >= o->np0 || b >= o->np0) return PETSC_FALSE;
  for (LmInt i = o->vstart[a]; i < o->vstart[a + 1]; i++) {
    LmInt h = o->corner[i];
    if (h >= 3 * o->ntri0) continue;
    if (LmHeTo(o->s, h) == b || o->s->tri[LmHePrev(h)] == b) return PETSC_TRUE;
  }
  return PETSC_FALSE;
}

/* local 2D triangulation */
typedef struct {
  LmInt   np, npcap, nt, ntcap, nrim;
  double *p;    /* 2*np */
  LmInt  *gid;  /* surface point of each local point (-1: new) */
  LmInt  *t;    /* 3*nt, counter-clockwise */
  LmInt  *nb;   /* 3*nt, triangle across edge (t[i], t[i+1]), -1 on the rim */
} Tri2;

static PetscErrorCode tri2_add_tri(Tri2 *T, LmInt a, LmInt b, LmInt c)
{
  PetscFunctionBegin;
  if (T->nt == T->ntcap) {
    LmInt  ncap = 2 * T->ntcap + 16, *nt, *nn;
    PetscCall(PetscMalloc1(3 * (size_t)ncap, &nt));
    PetscCall(PetscMalloc1(3 * (size_t)ncap, &nn));
    if (T->nt) {
      PetscCall(PetscArraycpy(nt, T->t, 3 * (size_t)T->nt));
      PetscCall(PetscArraycpy(nn, T->nb, 3 * (size_t)T->nt));
    }
    PetscCall(PetscFree(T->t));
    PetscCall(PetscFree(T->nb));
    T->t     = nt;
    T->nb    = nn;
    T->ntcap = ncap;
  }
  T->t[3 * T->nt] = a;
  T->t[3 * T->nt + 1] = b;
  T->t[3 * T->nt + 2] = c;
  T->nb[3 * T->nt] = T->nb[3 * T->nt + 1] = T->nb[3 * T->nt + 2] = -1;
  T->nt++;
  PetscFunctionReturn(0);
}

static PetscErrorCode tri2_add_point(Tri2 *T, double x, double y, LmInt gid)
{
  PetscFunctionBegin;
  if (T->np == T->npcap) {
    LmInt   ncap = 2 * T->npcap + 16, *ng;
    double *npp;
    PetscCall(PetscMalloc1(2 * (size_t)ncap, &npp));
    PetscCall(PetscMalloc1((size_t)ncap, &ng));
    if (T->np) {
      PetscCall(PetscArraycpy(npp, T->p, 2 * (size_t)T->np));
      PetscCall(PetscArraycpy(ng, T->gid, (size_t)T->np));
    }
    PetscCall(PetscFree(T->p));
    PetscCall(PetscFree(T->gid));
    T->p     = npp;
    T->gid   = ng;
    T->npcap = ncap;
  }
  T->p[2 * T->np]     = x;
  T->p[2 * T->np + 1] = y;
  T->gid[T->np]       = gid;
  T->np++;
  PetscFunctionReturn(0);
}

static inline double orient(const Tri2 *T, LmInt a, LmInt b, LmInt c) { return LmOrient2d(&T->p[2 * a], &T->p[2 * b], &T->p[2 * c]); }

/* neighbours by matching edges (m small: sort of edge keys) */
static int cmp_i64(const void *x, const void *y)
{
  int64_t a = *(const int64_t *)x, b = *(const int64_t *)y;
  return (a > b) - (a < b);
}
static PetscErrorCode tri2_build_nb(Tri2 *T)
{
  int64_t *k;
  size_t   m = 3 * (size_t)T->nt;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1(2 * m + 2, &k));
  for (size_t h = 0; h < m; h++) {
    LmInt a = T->t[h], b = T->t[h - h % 3 + (h % 3 + 1) % 3];
    k[2 * h]     = ((int64_t)PetscMin(a, b) << 32) | (int64_t)PetscMax(a, b);
    k[2 * h + 1] = (int64_t)h;
    T->nb[h]     = -1;
  }
  qsort(k, m, 2 * sizeof(int64_t), cmp_i64);
  for (size_t i = 0; i + 1 < m; i++)
    if (k[2 * i] == k[2 * i + 2]) {
      LmInt h = (LmInt)k[2 * i + 1], g = (LmInt)k[2 * i + 3];
      T->nb[h] = g / 3;
      T->nb[g] = h / 3;
      i++;
    }
  PetscCall(PetscFree(k));
  PetscFunctionReturn(0);
}

/* index of the edge of triangle u that borders triangle t */
static inline int edge_to(const Tri2 *T, LmInt u, LmInt t)
{
  for (int i = 0; i < 3; i++)
    if (T->nb[3 * u + i] == t) return i;
  return -1;
}

/* neighbour n (if any) pointed at triangle old across the shared edge: point it at new instead */
static inline void relink(Tri2 *T, LmInt n, LmInt old, LmInt new_t)
{
  if (n < 0) return;
  int k = edge_to(T, n, old);
  if (k >= 0) T->nb[3 * n + k] = new_t;
}

/* Lawson flip of edge i of triangle t when its neighbour's apex is inside the circumcircle.  Returns
   whether flipped.  With t = (a,b,c), edge i = (a,b) and u = (b,a,d), the flip gives t = (c,a,d) and
   u = (d,b,c). */
static PetscBool tri2_try_flip(Tri2 *T, LmInt t, int i, const EdgeOracle *o, LmInt *stack, LmInt *ns)
{
  LmInt u = T->nb[3 * t + i];
  if (u < 0) return PETSC_FALSE;
  int   j = edge_to(T, u, t);
  if (j < 0) return PETSC_FALSE;
  LmInt a = T->t[3 * t + i], b = T->t[3 * t + (i + 1) % 3], c = T->t[3 * t + (i + 2) % 3];
  LmInt d = T->t[3 * u + (j + 2) % 3];
  if (T->t[3 * u + j] != b || T->t[3 * u + (j + 1) % 3] != a) return PETSC_FALSE;
  if (!(LmIncircle(&T->p[2 * a], &T->p[2 * b], &T->p[2 * c], &T->p[2 * d]) > 0)) return PETSC_FALSE;
  if (!(orient(T, c, a, d) > 0 && orient(T, d, b, c) > 0)) return PETSC_FALSE;
  if (c < T->nrim && d < T->nrim && T->gid[c] >= 0 && T->gid[d] >= 0 && edge_exists(o, T->gid[c], T->gid[d])) return PETSC_FALSE;
  /* neighbours outside the quad */
  LmInt n_bc = T->nb[3 * t + (i + 1) % 3], n_ca = T->nb[3 * t + (i + 2) % 3];
  LmInt n_ad = T->nb[3 * u + (j + 1) % 3], n_db = T->nb[3 * u + (j + 2) % 3];
  /* t = (c, a, d): edges ca, ad, dc ; u = (d, b, c): edges db, bc, cd */
  T->t[3 * t] = c;
  T->t[3 * t + 1] = a;
  T->t[3 * t + 2] = d;
  T->nb[3 * t] = n_ca;
  T->nb[3 * t + 1] = n_ad;
  T->nb[3 * t + 2] = u;
  T->t[3 * u] = d;
  T->t[3 * u + 1] = b;
  T->t[3 * u + 2] = c;
  T->nb[3 * u] = n_db;
  T->nb[3 * u + 1] = n_bc;
  T->nb[3 * u + 2] = t;
  relink(T, n_ad, u, t);
  relink(T, n_bc, t, u);
  /* the four outer edges must be rechecked */
  stack[(*ns)++] = t;
  stack[(*ns)++] = u;
  return PETSC_TRUE;
}

/* make the triangulation (constrained) Delaunay: flip until no edge is illegal */
static PetscErrorCode tri2_delaunay(Tri2 *T, const EdgeOracle *o, LmInt *stack, LmInt stackcap, LmInt ns)
{
  LmInt guard = 0, maxflips = 50 * (T->nt + 10);

  PetscFunctionBegin;
  while (ns > 0 && guard < maxflips) {
    LmInt t = stack[--ns];
    for (int i = 0; i < 3; i++) {
      if (ns + 2 > stackcap) break;
      if (tri2_try_flip(T, t, i, o, stack, &ns)) {
        guard++;
        break;
      }
    }
  }
  PetscFunctionReturn(0);
}

/* ear clipping of polygon 0..n-1 (counter-clockwise in T->p); triangles appended to T */
static PetscErrorCode tri2_earclip(Tri2 *T, LmInt n, const EdgeOracle *o, PetscBool *ok)
{
  LmInt *prev, *next, left = n, i = 0, miss = 0;
  int    relax = 0;

  PetscFunctionBegin;
  *ok = PETSC_TRUE;
  PetscCall(PetscMalloc2(n, &prev, n, &next));
  for (LmInt k = 0; k < n; k++) {
    prev[k] = (k + n - 1) % n;
    next[k] = (k + 1) % n;
  }
  while (left > 3) {
    LmInt     a = prev[i], c = next[i];
    PetscBool ear = PETSC_TRUE;
    if (edge_exists(o, T->gid[a], T->gid[c])) ear = PETSC_FALSE;
    if (ear && relax < 2 && !(orient(T, a, i, c) > 0)) ear = PETSC_FALSE;
    if (ear && relax < 1) {
      for (LmInt k = next[c]; k != a; k = next[k]) {
        if (T->p[2 * k] == T->p[2 * i] && T->p[2 * k + 1] == T->p[2 * i + 1]) continue;
        if (orient(T, a, i, k) >= 0 && orient(T, i, c, k) >= 0 && orient(T, c, a, k) >= 0) {
          ear = PETSC_FALSE;
          break;
        }
      }
    }
    if (ear) {
      PetscCall(tri2_add_tri(T, a, i, c));
      next[a] = c;
      prev[c] = a;
      left--;
      miss = 0;
      i    = c;
      continue;
    }
    i = next[i];
    if (++miss > left) {
      miss = 0;
      if (++relax > 2) break;
    }
  }
  if (left > 3) *ok = PETSC_FALSE;
  else PetscCall(tri2_add_tri(T, prev[i], i, next[i]));
  PetscCall(PetscFree2(prev, next));
  PetscFunctionReturn(0);
}

static PetscBool in_triangle(const Tri2 *T, LmInt t, const double *q, PetscBool *onedge)
{
  double o0 = LmOrient2d(&T->p[2 * T->t[3 * t]], &T->p[2 * T->t[3 * t + 1]], q);
  double o1 = LmOrient2d(&T->p[2 * T->t[3 * t + 1]], &T->p[2 * T->t[3 * t + 2]], q);
  double o2 = LmOrient2d(&T->p[2 * T->t[3 * t + 2]], &T->p[2 * T->t[3 * t]], q);
  *onedge   = (o0 == 0 || o1 == 0 || o2 == 0);
  return o0 >= 0 && o1 >= 0 && o2 >= 0;
}

/* the triangle containing q: straight walk from start; where the walk leaves the (non-convex) domain or
   takes too long, a breadth-first search from start over the adjacency (local, since the lattice points
   come in rows).  stamp/queue: scratch of T->ntcap entries, stamp < *gen on entry. */
static LmInt tri2_locate(const Tri2 *T, LmInt start, const double *q, PetscBool *onedge, LmInt *stamp, LmInt *queue, LmInt *gen)
{
  LmInt t = start, maxstep = 64 + 4 * (LmInt)sqrt((double)T->nt), qh = 0, qt = 0;
  for (LmInt step = 0; t >= 0 && step < maxstep; step++) {
    int moved = 0;
    for (int i = 0; i < 3; i++) {
      if (LmOrient2d(&T->p[2 * T->t[3 * t + i]], &T->p[2 * T->t[3 * t + (i + 1) % 3]], q) < 0) {
        t     = T->nb[3 * t + i];
        moved = 1;
        break;
      }
    }
    if (!moved) {
      in_triangle(T, t, q, onedge);
      return t;
    }
  }
  (*gen)++;
  stamp[start] = *gen;
  queue[qt++]  = start;
  while (qh < qt) {
    LmInt u = queue[qh++];
    if (in_triangle(T, u, q, onedge)) return u;
    for (int i = 0; i < 3; i++) {
      LmInt w = T->nb[3 * u + i];
      if (w >= 0 && stamp[w] != *gen) {
        stamp[w]    = *gen;
        queue[qt++] = w;
      }
    }
  }
  return -1;
}

/* interior points on a hexagonal lattice of spacing h, inside the rim and at least 0.6 h from it.  Inside:
   per lattice row, the sorted crossings of the rim with the row; too close: each rim edge marks the lattice
   points near it.  Both O(rim x rows + points); insertion walks from the previous point (a row neighbour). */
static PetscErrorCode tri2_refine(Tri2 *T, LmInt n, double h, const EdgeOracle *o)
{
  double  lo[2] = {PETSC_MAX_REAL, PETSC_MAX_REAL}, hi[2] = {-PETSC_MAX_REAL, -PETSC_MAX_REAL}, dy = h * sqrt(3.0) / 2, *xc;
  LmInt   last = 0, *stack, stackcap, nrow, ncol, *lstamp = NULL, *lqueue = NULL, lcap = 0, lgen = 0;
  char   *near;

  PetscFunctionBegin;
  for (LmInt k = 0; k < n; k++)
    for (int d = 0; d < 2; d++) {
      lo[d] = PetscMin(lo[d], T->p[2 * k + d]);
      hi[d] = PetscMax(hi[d], T->p[2 * k + d]);
    }
  if (!(h > 0) || (hi[0] - lo[0]) / h * (hi[1] - lo[1]) / dy > 5e7) PetscFunctionReturn(0);
  nrow = (LmInt)((hi[1] - lo[1]) / dy) + 1;
  ncol = (LmInt)((hi[0] - lo[0]) / h) + 2;
  PetscCall(PetscCalloc1((size_t)nrow * ncol + 1, &near));
  PetscCall(PetscMalloc1((size_t)n + 1, &xc));
  for (LmInt k = 0; k < n; k++) {
    const double *a = &T->p[2 * k], *b = &T->p[2 * ((k + 1) % n)];
    double        ex = b[0] - a[0], ey = b[1] - a[1], l2 = ex * ex + ey * ey, r = 0.6 * h;
    LmInt         r0 = (LmInt)floor((PetscMin(a[1], b[1]) - r - lo[1]) / dy - 0.5), r1 = (LmInt)ceil((PetscMax(a[1], b[1]) + r - lo[1]) / dy - 0.5);
    for (LmInt row = PetscMax(0, r0); row <= PetscMin(nrow - 1, r1); row++) {
      double y = lo[1] + (row + 0.5) * dy, x0 = lo[0] + ((row & 1) ? 0.5 * h : 0);
      LmInt  c0 = (LmInt)floor((PetscMin(a[0], b[0]) - r - x0) / h), c1 = (LmInt)ceil((PetscMax(a[0], b[0]) + r - x0) / h);
      for (LmInt col = PetscMax(0, c0); col <= PetscMin(ncol - 1, c1); col++) {
        double x = x0 + col * h, t = l2 > 0 ? ((x - a[0]) * ex + (y - a[1]) * ey) / l2 : 0;
        t = PetscMax(0.0, PetscMin(1.0, t));
        if (PetscSqr(x - a[0] - t * ex) + PetscSqr(y - a[1] - t * ey) < r * r) near[(size_t)row * ncol + col] = 1;
      }
    }
  }
  stackcap = 64 * (n + 16);
  PetscCall(PetscMalloc1((size_t)stackcap, &stack));
  LmInt rowfirst = -1; /* triangle of the first point of the previous row: the walk for a row's first
                           point starts there (not across the whole cap from the previous row's end) */
  for (LmInt row = 0; row < nrow; row++) {
    double y = lo[1] + (row + 0.5) * dy, x0 = lo[0] + ((row & 1) ? 0.5 * h : 0);
    LmInt  nx = 0, rowtri = -1;
    for (LmInt k = 0; k < n; k++) {
      const double *a = &T->p[2 * k], *b = &T->p[2 * ((k + 1) % n)];
      if ((a[1] <= y) != (b[1] <= y)) xc[nx++] = a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
    }
    for (LmInt i = 1; i < nx; i++) { /* insertion sort (few crossings per row) */
      double v = xc[i];
      LmInt  j = i - 1;
      while (j >= 0 && xc[j] > v) {
        xc[j + 1] = xc[j];
        j--;
      }
      xc[j + 1] = v;
    }
    for (LmInt iv = 0; iv + 1 < nx; iv += 2) {
      LmInt cs = PetscMax(0, (LmInt)ceil((xc[iv] - x0) / h)), ce = PetscMin(ncol - 1, (LmInt)floor((xc[iv + 1] - x0) / h));
      for (LmInt col = cs; col <= ce; col++) {
        double    q[2] = {x0 + col * h, y};
        PetscBool onedge;
        if (near[(size_t)row * ncol + col]) continue;
        if (T->nt + 2 > lcap) { /* scratch for the point location, as large as the triangle arrays */
          PetscCall(PetscFree2(lstamp, lqueue));
          lcap = 2 * T->nt + 64;
          PetscCall(PetscMalloc2(lcap, &lstamp, lcap, &lqueue));
          for (LmInt i = 0; i < lcap; i++) lstamp[i] = 0;
          lgen = 0;
        }
        LmInt start = (rowtri < 0 && rowfirst >= 0) ? rowfirst : last;
        LmInt t     = tri2_locate(T, start < T->nt ? start : 0, q, &onedge, lstamp, lqueue, &lgen);
        if (t < 0 || onedge) continue;
        /* 1-to-3 split of t = (a,b,c) by point p */
        LmInt p, a = T->t[3 * t], b = T->t[3 * t + 1], c = T->t[3 * t + 2];
        LmInt nab = T->nb[3 * t], nbc = T->nb[3 * t + 1], nca = T->nb[3 * t + 2], t1, t2;
        PetscCall(tri2_add_point(T, q[0], q[1], -1));
        p  = T->np - 1;
        t1 = T->nt;
        t2 = T->nt + 1;
        PetscCall(tri2_add_tri(T, b, c, p));
        PetscCall(tri2_add_tri(T, c, a, p));
        T->t[3 * t + 2] = p; /* t = (a,b,p) */
        T->nb[3 * t] = nab;
        T->nb[3 * t + 1] = t1;
        T->nb[3 * t + 2] = t2;
        T->nb[3 * t1] = nbc;
        T->nb[3 * t1 + 1] = t2;
        T->nb[3 * t1 + 2] = t;
        T->nb[3 * t2] = nca;
        T->nb[3 * t2 + 1] = t;
        T->nb[3 * t2 + 2] = t1;
        relink(T, nbc, t, t1);
        relink(T, nca, t, t2);
        stack[0] = t;
        stack[1] = t1;
        stack[2] = t2;
        PetscCall(tri2_delaunay(T, o, stack, stackcap, 3));
        last = t2;
        if (rowtri < 0) rowtri = t2;
      }
    }
    if (rowtri >= 0) rowfirst = rowtri;
  }
  PetscCall(PetscFree(stack));
  PetscCall(PetscFree(near));
  PetscCall(PetscFree(xc));
  PetscCall(PetscFree2(lstamp, lqueue));
  PetscFunctionReturn(0);
}

/* the triangulation of one loop; o may have vstart NULL (no check) */
static PetscErrorCode triangulate_loop(LmSurface s, LmInt n, const LmInt *loop, LmInt tag, PetscBool refine, const EdgeOracle *o, double *area_out, LmInt *ntri_out, double center[3], double normal[3])
{
  Tri2      T;
  double    c[3] = {0, 0, 0}, A[9] = {0}, w[3], V[9], nw[3] = {0, 0, 0}, nrm[3], u[3], v[3], hmean = 0, area = 0;
  LmInt     ntri0 = s->ntri;
  PetscBool ok;

  PetscFunctionBegin;
  LmPredicatesInit();
  PetscCall(PetscMemzero(&T, sizeof(T)));
  if (area_out) *area_out = 0;
  if (ntri_out) *ntri_out = 0;
  if (n < 3) PetscFunctionReturn(0);
  /* rim reversed: cap triangles then carry the reversed boundary edges */
  for (LmInt i = 0; i < n; i++)
    for (int d = 0; d < 3; d++) c[d] += s->xyz[3 * (size_t)loop[i] + d] / n;
  for (LmInt i = 0; i < n; i++) {
    const double *a = &s->xyz[3 * (size_t)loop[n - 1 - i]], *b = &s->xyz[3 * (size_t)loop[(2 * n - 2 - i) % n]];
    double        x[3];
    LmSub3(a, c, x);
    for (int p = 0; p < 3; p++)
      for (int q = 0; q < 3; q++) A[3 * p + q] += x[p] * x[q];
    nw[0] += (a[1] - b[1]) * (a[2] + b[2]);
    nw[1] += (a[2] - b[2]) * (a[0] + b[0]);
    nw[2] += (a[0] - b[0]) * (a[1] + b[1]);
    hmean += LmDist3(a, b) / n;
  }
  LmRepairEigSym3(A, w, V);
  for (int d = 0; d < 3; d++) nrm[d] = V[3 * d];
  if (LmDot3(nrm, nw) < 0)
    for (int d = 0; d < 3; d++) nrm[d] = -nrm[d];
  if (LmNorm3(nw) > 0 && fabs(LmDot3(nrm, nw)) < 0.3 * LmNorm3(nw)) { /* badly non-planar: trust Newell */
    double l = LmNorm3(nw);
    for (int d = 0; d < 3; d++) nrm[d] = nw[d] / l;
  }
  {
    double e[3] = {1, 0, 0};
    if (fabs(nrm[0]) > 0.6) {
      e[0] = 0;
      e[1] = 1;
    }
    LmCross3(nrm, e, u);
    double l = LmNorm3(u);
    for (int d = 0; d < 3; d++) u[d] /= l;
    LmCross3(nrm, u, v);
    /* u x v = n:  v = n x u */
  }
  for (LmInt i = 0; i < n; i++) {
    LmInt  g = loop[n - 1 - i];
    double x[3];
    LmSub3(&s->xyz[3 * (size_t)g], c, x);
    PetscCall(tri2_add_point(&T, LmDot3(x, u), LmDot3(x, v), g));
  }
  T.nrim = n;
  PetscCall(tri2_earclip(&T, n, o, &ok));
  if (ok) {
    LmInt *stack, cap = 64 * (T.nt + 16);
    PetscCall(PetscMalloc1((size_t)cap, &stack));
    PetscCall(tri2_build_nb(&T));
    for (LmInt t = 0; t < T.nt; t++) stack[t] = t;
    PetscCall(tri2_delaunay(&T, o, stack, cap, T.nt));
    PetscCall(PetscFree(stack));
    if (refine) PetscCall(tri2_refine(&T, n, hmean, o));
  } else { /* fan from a centre point */
    T.nt = 0;
    PetscCall(tri2_add_point(&T, 0, 0, -1));
    for (LmInt i = 0; i < n; i++) PetscCall(tri2_add_tri(&T, i, (i + 1) % n, n));
  }
  /* lift */
  for (LmInt k = n; k < T.np; k++) {
    double x[3];
    for (int d = 0; d < 3; d++) x[d] = c[d] + T.p[2 * k] * u[d] + T.p[2 * k + 1] * v[d];
    if (!ok) PetscCall(PetscArraycpy(x, c, 3));
    PetscCall(LmSurfaceAddPoint(s, x, &T.gid[k]));
  }
  for (LmInt t = 0; t < T.nt; t++) {
    PetscCall(LmSurfaceAddTriangle(s, T.gid[T.t[3 * t]], T.gid[T.t[3 * t + 1]], T.gid[T.t[3 * t + 2]], tag, NULL));
    area += LmRepairTriangleArea(s, s->ntri - 1);
  }
  if (center) PetscCall(PetscArraycpy(center, c, 3));
  if (normal) PetscCall(PetscArraycpy(normal, nrm, 3));
  PetscCall(PetscFree(T.p));
  PetscCall(PetscFree(T.gid));
  PetscCall(PetscFree(T.t));
  PetscCall(PetscFree(T.nb));
  if (area_out) *area_out = area;
  if (ntri_out) *ntri_out = s->ntri - ntri0;
  PetscFunctionReturn(0);
}

PetscErrorCode LmRepairTriangulateLoop(LmSurface s, LmInt n, const LmInt *loop, LmInt tag, PetscBool refine, double *area, LmInt *ntri)
{
  EdgeOracle o;

  PetscFunctionBegin;
  o.s     = s;
  o.ntri0 = s->ntri;
  o.np0   = s->np;
  PetscCall(LmRepairVertexCorners(s, &o.vstart, &o.corner));
  PetscCall(triangulate_loop(s, n, loop, tag, refine, &o, area, ntri, NULL, NULL));
  PetscCall(PetscFree(o.vstart));
  PetscCall(PetscFree(o.corner));
  PetscFunctionReturn(0);
}

/* Close several loops in one batch (one corner table for all). Internal, also used by holes.c/handles.c. */
PetscErrorCode LmRepairTriangulateLoops(LmSurface s, const LmRepairLoops *L, const char *which, const LmInt *tags, PetscBool refine, double *areas, LmInt *ntris, double *centers, double *normals)
{
  EdgeOracle o;

  PetscFunctionBegin;
  o.s     = s;
  o.ntri0 = s->ntri;
  o.np0   = s->np;
  PetscCall(LmRepairVertexCorners(s, &o.vstart, &o.corner));
  for (LmInt k = 0; k < L->n; k++) {
    if (which && !which[k]) continue;
    /* points added by earlier loops are beyond the corner table: edge_exists() ignores them */
    PetscCall(triangulate_loop(s, L->start[k + 1] - L->start[k], &L->vert[L->start[k]], tags ? tags[k] : LM_TAG_WALL, refine, &o, areas ? &areas[k] : NULL, ntris ? &ntris[k] : NULL, centers ? &centers[3 * k] : NULL, normals ? &normals[3 * k] : NULL));
  }
  PetscCall(PetscFree(o.vstart));
  PetscCall(PetscFree(o.corner));
  PetscFunctionReturn(0);
}

/* flat end faces of a closed surface: maximal regions of triangles with normals within 2 degrees of the
   seed's, bounded only by sharp edges (normals differ by more than flat_angle); cap[t] = region id */
static PetscErrorCode find_flat_faces(LmSurface s, double flat_angle, LmInt *cap, LmInt *ncap)
{
  LmInt  *twin, *queue, nc = 0;
  double *nrm, total = 0, cos_sharp = cos(flat_angle * PETSC_PI / 180), cos_flat = cos(2 * PETSC_PI / 180);

  PetscFunctionBegin;
  PetscCall(LmRepairHalfEdges(s, &twin, NULL));
  PetscCall(PetscMalloc2(3 * (size_t)s->ntri + 3, &nrm, (size_t)s->ntri + 1, &queue));
  for (LmInt t = 0; t < s->ntri; t++) {
    const double *a = &s->xyz[3 * (size_t)s->tri[3 * t]], *b = &s->xyz[3 * (size_t)s->tri[3 * t + 1]], *c = &s->xyz[3 * (size_t)s->tri[3 * t + 2]];
    double        u[3], w[3], l;
    LmSub3(b, a, u);
    LmSub3(c, a, w);
    LmCross3(u, w, &nrm[3 * t]);
    l = LmNorm3(&nrm[3 * t]);
    total += 0.5 * l;
    for (int d = 0; d < 3; d++) nrm[3 * t + d] = l > 0 ? nrm[3 * t + d] / l : 0;
  }
  for (LmInt t = 0; t < s->ntri; t++) cap[t] = -2; /* unvisited */
  for (LmInt t0 = 0; t0 < s->ntri; t0++) {
    if (cap[t0] != -2) continue;
    LmInt     qh = 0, qt = 0;
    PetscBool sharp_border = PETSC_TRUE;
    double    area = 0;
    cap[t0]       = -3; /* in the current region */
    queue[qt++]   = t0;
    while (qh < qt) {
      LmInt t = queue[qh++];
      area += LmRepairTriangleArea(s, t);
      for (int e = 0; e < 3; e++) {
        LmInt g = twin[3 * t + e], u;
        if (g < 0) {
          sharp_border = PETSC_FALSE;
          continue;
        }
        u = g / 3;
        if (cap[u] == -3) continue;
        double cs = LmDot3(&nrm[3 * t], &nrm[3 * u]);
        if (cs < cos_sharp) continue; /* sharp edge: a border */
        if (cap[u] == -2 && LmDot3(&nrm[3 * t0], &nrm[3 * u]) >= cos_flat) {
          cap[u]      = -3;
          queue[qt++] = u;
        } else sharp_border = PETSC_FALSE;
      }
    }
    PetscBool is_cap = sharp_border && qt >= 2 && area < 0.25 * total;
    for (LmInt i = 0; i < qt; i++) cap[queue[i]] = is_cap ? nc : -1;
    nc += is_cap;
  }
  *ncap = nc;
  PetscCall(PetscFree2(nrm, queue));
  PetscCall(PetscFree(twin));
  PetscFunctionReturn(0);
}

static int cmp_cap(const void *x, const void *y)
{
  const LmRepairCap *a = (const LmRepairCap *)x, *b = (const LmRepairCap *)y;
  if (a->area != b->area) return a->area > b->area ? -1 : 1;
  for (int d = 0; d < 3; d++)
    if (a->center[d] != b->center[d]) return a->center[d] < b->center[d] ? -1 : 1;
  return 0;
}

PetscErrorCode LmRepairCapOpenEnds(LmSurface s, const LmRepairOptions *opt, LmRepairCap **caps_out, LmInt *ncaps_out)
{
  LmInt        *cap, ncap = 0, ntri0 = s->ntri, *twin, *order, nloopcaps = 0, *nrimloop;
  LmInt         tagval[4096], ntagval = 0;
  LmRepairLoops L;
  LmRepairCap  *caps;

  PetscFunctionBegin;
  *caps_out  = NULL;
  *ncaps_out = 0;
  PetscCall(LmRepairFindLoops(s, &L));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &cap));
  PetscCall(PetscMalloc1((size_t)L.n + 1, &nrimloop));
  /* 1. input cap patches: tags other than 0 and wall */
  for (LmInt t = 0; t < s->ntri; t++) {
    LmInt g = s->tag[t], k;
    cap[t]  = -1;
    if (g == 0 || g == LM_TAG_WALL) continue;
    for (k = 0; k < ntagval; k++)
      if (tagval[k] == g) break;
    if (k == ntagval) {
      PetscCheck(ntagval < 4096, PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: more than 4096 distinct surface tags", s->name);
      tagval[ntagval++] = g;
    }
    cap[t] = k;
  }
  ncap = ntagval;
  /* 2. flat end faces of closed, untagged input */
  if (!ncap && !L.n && opt->flat_caps) PetscCall(find_flat_faces(s, opt->flat_angle, cap, &ncap));
  /* 3. caps of the open ends */
  if (opt->cap && L.n) {
    LmInt *tags, *nt;
    PetscCall(PetscMalloc2(L.n, &tags, L.n, &nt));
    for (LmInt k = 0; k < L.n; k++) tags[k] = -1 - k; /* temporary, negative */
    PetscCall(LmRepairTriangulateLoops(s, &L, NULL, tags, opt->cap_refine, NULL, nt, NULL, NULL));
    {
      LmInt *nc;
      PetscCall(PetscMalloc1((size_t)s->ntri + 1, &nc));
      PetscCall(PetscArraycpy(nc, cap, (size_t)ntri0));
      for (LmInt t = ntri0; t < s->ntri; t++) nc[t] = ncap + (-1 - s->tag[t]);
      PetscCall(PetscFree(cap));
      cap = nc;
    }
    for (LmInt k = 0; k < L.n; k++) nrimloop[k] = L.start[k + 1] - L.start[k];
    ncap += L.n;
    nloopcaps = L.n;
    PetscCall(PetscFree2(tags, nt));
  }
  PetscCall(LmRepairLoopsDestroy(&L));
  /* 4. measures */
  PetscCall(PetscCalloc1((size_t)ncap + 1, &caps));
  if (ntri0 < s->ntri && nloopcaps == ncap) twin = NULL; /* only new caps: their rims are the loops */
  else PetscCall(LmRepairHalfEdges(s, &twin, NULL));
  for (LmInt t = 0; t < s->ntri; t++) {
    LmInt k = cap[t];
    if (k < 0) continue;
    const double *a = &s->xyz[3 * (size_t)s->tri[3 * t]], *b = &s->xyz[3 * (size_t)s->tri[3 * t + 1]], *c = &s->xyz[3 * (size_t)s->tri[3 * t + 2]];
    double        u[3], w[3], n[3], ar;
    LmSub3(b, a, u);
    LmSub3(c, a, w);
    LmCross3(u, w, n);
    ar = 0.5 * LmNorm3(n);
    caps[k].area += ar;
    caps[k].ntri++;
    caps[k].from_input = t < ntri0;
    for (int d = 0; d < 3; d++) {
      caps[k].center[d] += ar * (a[d] + b[d] + c[d]) / 3;
      caps[k].normal[d] += 0.5 * n[d];
    }
    for (int e = 0; e < 3 && twin; e++) {
      LmInt g = twin[3 * t + e];
      if (g < 0 || cap[g / 3] != k) caps[k].nrim++;
    }
  }
  if (!twin)
    for (LmInt k = 0; k < nloopcaps; k++) caps[k].nrim = nrimloop[k];
  PetscCall(PetscFree(twin));
  PetscCall(PetscFree(nrimloop));
  for (LmInt k = 0; k < ncap; k++) {
    double l = LmNorm3(caps[k].normal);
    for (int d = 0; d < 3; d++) {
      caps[k].center[d] /= caps[k].area > 0 ? caps[k].area : 1;
      caps[k].normal[d] /= l > 0 ? l : 1;
    }
    caps[k].tag = k; /* remember the group while sorting */
  }
  /* 5. order: inlet first (nearest the inlet point, else largest), outlets by decreasing area */
  qsort(caps, (size_t)ncap, sizeof(*caps), cmp_cap);
  if (opt->inlet_point_set && ncap > 1) {
    LmInt  best = 0;
    double dbest = PETSC_MAX_REAL;
    for (LmInt k = 0; k < ncap; k++) {
      double d = LmDist3(caps[k].center, opt->inlet_point);
      if (d < dbest) {
        dbest = d;
        best  = k;
      }
    }
    LmRepairCap tmp = caps[best];
    for (LmInt k = best; k > 0; k--) caps[k] = caps[k - 1];
    caps[0] = tmp;
  }
  PetscCall(PetscMalloc1((size_t)ncap + 1, &order));
  for (LmInt k = 0; k < ncap; k++) {
    order[caps[k].tag] = k;
    caps[k].tag        = k == 0 ? LM_TAG_INLET : LM_TAG_OUTLET0 + k;
  }
  /* 6. tags and names */
  for (LmInt t = 0; t < s->ntri; t++) s->tag[t] = cap[t] < 0 ? LM_TAG_WALL : caps[order[cap[t]]].tag;
  PetscCall(LmTagTableClear(&s->tags));
  PetscCall(LmTagTableSetStandard(&s->tags, LM_TAG_WALL));
  for (LmInt k = 0; k < ncap; k++) PetscCall(LmTagTableSetStandard(&s->tags, caps[k].tag));
  PetscCall(PetscFree(order));
  PetscCall(PetscFree(cap));
  PetscCall(LmSurfaceInvalidate(s));
  *caps_out  = caps;
  *ncaps_out = ncap;
  PetscFunctionReturn(0);
}
