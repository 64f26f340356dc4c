/* Collisions of layer fronts, and the triangle-intersection search they rely on.
 *
 * An AABB tree over triangles (median split on the longest axis; Ericson, "Real-Time Collision
 * Detection", 2005, ch. 6) answers two queries:
 *  - reach: the distance from each wall vertex along its direction to the first surface triangle
 *    (Moller and Trumbore, "Fast, minimum storage ray-triangle intersection", JGT 2(1), 1997).  A stack
 *    may use at most a fraction of it, since the opposite front grows towards it (narrow gaps, concave
 *    crotches, flattened lumens);
 *  - intersection: pairs of triangles that cross.  For non-coplanar triangles the intersection segment
 *    ends where an edge of one crosses the other, so six segment-triangle tests decide it, each from
 *    exact orientation signs (predicates.h; touching or coplanar counts as "no crossing").
 *  - ball: the radius of the largest ball tangent to the wall at a vertex on the fluid side that holds
 *    no wall vertex (the shrinking-ball estimate of the medial ball, Ma, Bae, Choi and Yoon, "3D medial
 *    axis point approximation using nearest neighbors and the normal field", Vis. Comput. 28, 2012:
 *    a vertex q shrinks the ball tangent at p along d to |q-p|^2 / (2 (q-p).d)).
 * Where the fronts would collide the stack scale is reduced, and the reduction is spread smoothly by a
 * gradient limit on the scale along wall edges (a Lipschitz bound, like the gradation control of size
 * fields: Borouchaki, Hecht and Frey, "Mesh gradation control", IJNME 43, 1998).
 */
#include "layersimpl.h"
#include <math.h>

typedef struct {
  LmInt   n, nnode;
  LmInt  *perm;  /* items in leaf order */
  double *box;   /* 6 per node */
  LmInt  *child; /* 2 per node: children, or (-1 - first item, count) for a leaf */
  double *ibox;  /* 6 per item */
} LmAABB;

static LmInt aabb_build_rec(LmAABB *T, LmInt lo, LmInt hi, double *cen)
{
  LmInt   id = T->nnode++;
  double *b  = &T->box[6 * id];
  for (int i = 0; i < 3; i++) {
    b[i]     = PETSC_MAX_REAL;
    b[i + 3] = -PETSC_MAX_REAL;
  }
  for (LmInt k = lo; k < hi; k++) {
    const double *q = &T->ibox[6 * T->perm[k]];
    for (int i = 0; i < 3; i++) {
      b[i]     = PetscMin(b[i], q[i]);
      b[i + 3] = PetscMax(b[i + 3], q[i + 3]);
    }
  }
  if (hi - lo <= 4) {
    T->child[2 * id]     = -1 - lo;
    T->child[2 * id + 1] = hi - lo;
    return id;
  }
  int ax = 0;
  for (int i = 1; i < 3; i++)
    if (b[i + 3] - b[i] > b[ax + 3] - b[ax]) ax = i;
  /* nth_element by quickselect on centroid coordinate ax */
  LmInt mid = (lo + hi) / 2, l = lo, r = hi - 1;
  while (l < r) {
    double pv = cen[3 * T->perm[(l + r) / 2] + ax];
    LmInt  i = l, j = r;
    while (i <= j) {
      while (cen[3 * T->perm[i] + ax] < pv) i++;
      while (cen[3 * T->perm[j] + ax] > pv) j--;
      if (i <= j) {
        LmInt tmp  = T->perm[i];
        T->perm[i] = T->perm[j];
        T->perm[j] = tmp;
        i++;
        j--;
      }
    }
    if (mid <= j) r = j;
    else if (mid >= i) l = i;
    else break;
  }
  LmInt c0             = aabb_build_rec(T, lo, mid, cen);
  LmInt c1             = aabb_build_rec(T, mid, hi, cen);
  T->child[2 * id]     = c0;
  T->child[2 * id + 1] = c1;
  return id;
}

/* tree over triangles tri[3*i] of points xyz, boxes inflated by pad */
static PetscErrorCode aabb_build(LmInt nt, const LmInt *tri, const double *xyz, double pad, LmAABB *T)
{
  double *cen;

  PetscFunctionBegin;
  T->n     = nt;
  T->nnode = 0;
  PetscCall(PetscMalloc1(PetscMax(nt, 1), &T->perm));
  PetscCall(PetscMalloc1(6 * (size_t)PetscMax(nt, 1), &T->ibox));
  PetscCall(PetscMalloc1(2 * (size_t)PetscMax(nt, 1) * 6, &T->box));
  PetscCall(PetscMalloc1(2 * (size_t)PetscMax(nt, 1) * 2, &T->child));
  PetscCall(PetscMalloc1(3 * (size_t)PetscMax(nt, 1), &cen));
  for (LmInt t = 0; t < nt; t++) {
    double *b = &T->ibox[6 * t];
    for (int i = 0; i < 3; i++) {
      double a = xyz[3 * tri[3 * t] + i], c = xyz[3 * tri[3 * t + 1] + i], d = xyz[3 * tri[3 * t + 2] + i];
      b[i]            = PetscMin(a, PetscMin(c, d)) - pad;
      b[i + 3]        = PetscMax(a, PetscMax(c, d)) + pad;
      cen[3 * t + i]  = (a + c + d) / 3;
    }
    T->perm[t] = t;
  }
  if (nt) aabb_build_rec(T, 0, nt, cen);
  PetscCall(PetscFree(cen));
  PetscFunctionReturn(0);
}

static PetscErrorCode aabb_free(LmAABB *T)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(T->perm));
  PetscCall(PetscFree(T->ibox));
  PetscCall(PetscFree(T->box));
  PetscCall(PetscFree(T->child));
  PetscFunctionReturn(0);
}

static int box_overlap(const double *a, const double *b)
{
  for (int i = 0; i < 3; i++)
    if (a[i] > b[i + 3] || b[i] > a[i + 3]) return 0;
  return 1;
}

/* slab test of ray o + s d, s in [0, smax], against a box */
static int ray_box(const double *o, const double *d, double smax, const double *b)
{
  double t0 = 0, t1 = smax;
  for (int i = 0; i < 3; i++) {
    if (d[i] == 0) {
      if (o[i] < b[i] || o[i] > b[i + 3]) return 0;
      continue;
    }
    double inv = 1.0 / d[i], ta = (b[i] - o[i]) * inv, tb = (b[i + 3] - o[i]) * inv;
    if (ta > tb) {
      double x = ta;
      ta       = tb;
      tb       = x;
    }
    t0 = PetscMax(t0, ta);
    t1 = PetscMin(t1, tb);
    if (t0 > t1) return 0;
  }
  return 1;
}

/* Moller-Trumbore: distance along unit d to triangle (a,b,c), or -1 */
static double ray_tri(const double *o, const double *d, const double *a, const double *b, const double *c)
{
  double e1[3], e2[3], p[3], q[3], tv[3];
  LmSub3(b, a, e1);
  LmSub3(c, a, e2);
  LmCross3(d, e2, p);
  double det = LmDot3(e1, p);
  if (PetscAbsReal(det) <= 1e-10 * LmNorm3(e1) * LmNorm3(e2)) return -1; /* ray (nearly) in the triangle's plane */
  double inv = 1.0 / det;
  LmSub3(o, a, tv);
  double u = LmDot3(tv, p) * inv;
  /* a small tolerance: a ray through an edge or a vertex must not slip between the triangles */
  if (u < -1e-9 || u > 1 + 1e-9) return -1;
  LmCross3(tv, e1, q);
  double w = LmDot3(d, q) * inv;
  if (w < -1e-9 || u + w > 1 + 1e-9) return -1;
  return LmDot3(e2, q) * inv;
}

PetscErrorCode LmBLRayReach(const LmBLTopo *t, LmBLStack *st)
{
  const LmSurface s = t->s;
  LmAABB          T;
  LmInt          *stack;

  PetscFunctionBegin;
  PetscCall(aabb_build(s->ntri, s->tri, s->xyz, 0, &T));
  PetscCall(PetscMalloc1(2 * (size_t)T.nnode + 64, &stack));
  for (LmInt v = 0; v < t->np; v++) {
    const double *o = &s->xyz[3 * v], *d = &st->dir[3 * v];
    double        best = PETSC_MAX_REAL;
    LmInt         top  = 0;
    if (t->widx[v] < 0) {
      st->reach[v] = PETSC_MAX_REAL;
      continue;
    }
    if (T.nnode) stack[top++] = 0;
    while (top) {
      LmInt nd = stack[--top];
      if (!ray_box(o, d, best, &T.box[6 * nd])) continue;
      if (T.child[2 * nd] >= 0) {
        stack[top++] = T.child[2 * nd];
        stack[top++] = T.child[2 * nd + 1];
        continue;
      }
      for (LmInt k = -1 - T.child[2 * nd], e = k + T.child[2 * nd + 1]; k < e; k++) {
        LmInt f = T.perm[k];
        if (s->tri[3 * f] == v || s->tri[3 * f + 1] == v || s->tri[3 * f + 2] == v) continue;
        double h = ray_tri(o, d, &s->xyz[3 * s->tri[3 * f]], &s->xyz[3 * s->tri[3 * f + 1]], &s->xyz[3 * s->tri[3 * f + 2]]);
        if (h > 0 && h < best) best = h;
      }
    }
    st->reach[v] = best;
  }
  PetscCall(PetscFree(stack));
  PetscCall(aabb_free(&T));
  PetscFunctionReturn(0);
}

/* squared distance from point c to box b */
static double box_dist2(const double *c, const double *b)
{
  double d2 = 0;
  for (int i = 0; i < 3; i++) {
    double e = c[i] < b[i] ? b[i] - c[i] : c[i] > b[i + 3] ? c[i] - b[i + 3] : 0;
    d2 += e * e;
  }
  return d2;
}

PetscErrorCode LmBLBallRadius(const LmBLTopo *t, const LmBLStack *st, const double *rmax, double *rad)
{
  const LmSurface s = t->s;
  LmAABB          T;
  LmInt          *stack;

  PetscFunctionBegin;
  PetscCall(aabb_build(s->ntri, s->tri, s->xyz, 0, &T));
  PetscCall(PetscMalloc1(2 * (size_t)T.nnode + 64, &stack));
  for (LmInt v = 0; v < t->np; v++) {
    const double *p = &s->xyz[3 * v], *d = &st->dir[3 * v];
    double        R = rmax[v], c[3];
    LmInt         top = 0;
    if (t->widx[v] < 0) {
      rad[v] = R;
      continue;
    }
    if (T.nnode) stack[top++] = 0;
    while (top) {
      LmInt nd = stack[--top];
      /* the balls of smaller radii tangent at p along d are nested in the current one: prune with it */
      for (int i = 0; i < 3; i++) c[i] = p[i] + R * d[i];
      if (box_dist2(c, &T.box[6 * nd]) >= R * R) continue;
      if (T.child[2 * nd] >= 0) {
        stack[top++] = T.child[2 * nd];
        stack[top++] = T.child[2 * nd + 1];
        continue;
      }
      for (LmInt k = -1 - T.child[2 * nd], e = k + T.child[2 * nd + 1]; k < e; k++) {
        LmInt f = T.perm[k];
        if (s->tag[f] != LM_TAG_WALL) continue;
        for (int i = 0; i < 3; i++) {
          LmInt  q = s->tri[3 * f + i];
          double x[3], a;
          if (q == v) continue;
          LmSub3(&s->xyz[3 * q], p, x);
          a = LmDot3(x, d);
          if (a > 0) R = PetscMin(R, LmDot3(x, x) / (2 * a));
        }
      }
    }
    rad[v] = R;
  }
  PetscCall(PetscFree(stack));
  PetscCall(aabb_free(&T));
  PetscFunctionReturn(0);
}

PetscErrorCode LmBLLimitGradient(const LmBLTopo *t, LmBLStack *st, double slope)
{
  const LmSurface s = t->s;

  PetscFunctionBegin;
  /* scale_v <= scale_w + slope |x_v - x_w| / T_v : repeated Gauss-Seidel sweeps until stable */
  for (int sweep = 0; sweep < 200; sweep++) {
    PetscBool changed = PETSC_FALSE;
    for (LmInt v = 0; v < t->np; v++) {
      if (t->widx[v] < 0) continue;
      for (LmInt k = t->vv_off[v]; k < t->vv_off[v + 1]; k++) {
        LmInt  w   = t->vv[k];
        double lim = st->scale[w] + slope * LmDist3(&s->xyz[3 * v], &s->xyz[3 * w]) / PetscMax(st->T[v], 1e-300);
        if (st->scale[v] > lim * (1 + 1e-12)) {
          st->scale[v] = lim;
          changed      = PETSC_TRUE;
        }
      }
    }
    if (!changed) break;
  }
  PetscFunctionReturn(0);
}

/* does segment pq cross triangle abc (proper crossing by orientation signs)?  Point in where. */
static int seg_tri(const double *p, const double *q, const double *a, const double *b, const double *c, double *where)
{
  double sp = LmBLOrient3d(a, b, c, p), sq = LmBLOrient3d(a, b, c, q);
  if (sp == 0 || sq == 0 || (sp > 0) == (sq > 0)) return 0;
  double s1 = LmBLOrient3d(p, q, a, b), s2 = LmBLOrient3d(p, q, b, c), s3 = LmBLOrient3d(p, q, c, a);
  if (s1 == 0 || s2 == 0 || s3 == 0) return 0;
  if (!((s1 > 0) == (s2 > 0) && (s2 > 0) == (s3 > 0))) return 0;
  double w = sp / (sp - sq);
  for (int i = 0; i < 3; i++) where[i] = p[i] + w * (q[i] - p[i]);
  return 1;
}

static int tri_tri(const double *X[3], const double *Y[3], double *where)
{
  for (int i = 0; i < 3; i++) {
    if (seg_tri(X[i], X[(i + 1) % 3], Y[0], Y[1], Y[2], where)) return 1;
    if (seg_tri(Y[i], Y[(i + 1) % 3], X[0], X[1], X[2], where)) return 1;
  }
  return 0;
}

PetscErrorCode LmBLMarkIntersections(LmSurface s, const LmInt *base, char *mark, LmInt *npairs, LmInt *t1, LmInt *t2, double where[3])
{
  LmAABB T;
  LmInt *stack;

  PetscFunctionBegin;
  *t1 = *t2 = -1;
  *npairs   = 0;
  PetscCall(aabb_build(s->ntri, s->tri, s->xyz, 0, &T));
  PetscCall(PetscMalloc1(2 * (size_t)T.nnode + 64, &stack));
  for (LmInt f = 0; f < s->ntri && (mark || *t1 < 0); f++) {
    const LmInt  *a = &s->tri[3 * f];
    const double *X[3] = {&s->xyz[3 * a[0]], &s->xyz[3 * a[1]], &s->xyz[3 * a[2]]};
    const double *fb   = &T.ibox[6 * f];
    LmInt         top  = 0;
    if (T.nnode) stack[top++] = 0;
    while (top && (mark || *t1 < 0)) {
      LmInt nd = stack[--top];
      if (!box_overlap(fb, &T.box[6 * nd])) continue;
      if (T.child[2 * nd] >= 0) {
        stack[top++] = T.child[2 * nd];
        stack[top++] = T.child[2 * nd + 1];
        continue;
      }
      for (LmInt k = -1 - T.child[2 * nd], e = k + T.child[2 * nd + 1]; k < e; k++) {
        LmInt g = T.perm[k];
        if (g <= f || !box_overlap(fb, &T.ibox[6 * g])) continue;
        const LmInt *b     = &s->tri[3 * g];
        int          share = 0;
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++) share |= a[i] == b[j] || (base && base[a[i]] == base[b[j]]);
        if (share) continue;
        const double *Y[3] = {&s->xyz[3 * b[0]], &s->xyz[3 * b[1]], &s->xyz[3 * b[2]]};
        double w[3];
        if (tri_tri(X, Y, w)) {
          if (*t1 < 0) {
            *t1 = f;
            *t2 = g;
            PetscCall(PetscArraycpy(where, w, 3));
          }
          (*npairs)++;
          if (!mark) break;
          mark[f] = mark[g] = 1;
        }
      }
    }
  }
  PetscCall(PetscFree(stack));
  PetscCall(aabb_free(&T));
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceFindIntersection(LmSurface s, const LmInt *base, LmInt *t1, LmInt *t2, double where[3])
{
  LmInt n;

  PetscFunctionBegin;
  PetscCall(LmBLMarkIntersections(s, base, NULL, &n, t1, t2, where));
  PetscFunctionReturn(0);
}
