/* Self-intersections of a triangulated surface: a dual (self-)traversal of the AABB tree
 * (node pairs whose boxes overlap, descending into the larger node; cf. Gottschalk, Lin & Manocha,
 * "OBBTree", SIGGRAPH 1996, for the tandem descent) collects candidate triangle pairs whose boxes
 * overlap; each is decided exactly by LmTriTriIntersectAdjacent (which ignores contact through
 * shared vertices and edges).  Cost O(n + candidate pairs). */
#include "aabb.h"
#include "predicates.h"
#include "lmtasks.h"

#include <math.h>
#include <stdlib.h>

typedef struct {
  LmInt a, b;
} Pair;

typedef struct {
  LmInt  n, cap;
  Pair  *p;
} PairList;

static PetscErrorCode PairListPush(PairList *l, LmInt a, LmInt b)
{
  PetscFunctionBegin;
  if (l->n == l->cap) {
    Pair *q;
    l->cap = l->cap ? 2 * l->cap : 256;
    PetscCall(PetscMalloc1(l->cap, &q));
    if (l->n) PetscCall(PetscArraycpy(q, l->p, l->n));
    PetscCall(PetscFree(l->p));
    l->p = q;
  }
  l->p[l->n].a = a;
  l->p[l->n].b = b;
  l->n++;
  PetscFunctionReturn(0);
}

static int PairCmp(const void *x, const void *y)
{
  const Pair *p = (const Pair *)x, *q = (const Pair *)y;
  if (p->a != q->a) return (p->a > q->a) - (p->a < q->a);
  return (p->b > q->b) - (p->b < q->b);
}

static inline int FBoxOverlap(const float *x, const float *y)
{
  return !(x[0] > y[3] || x[3] < y[0] || x[1] > y[4] || x[4] < y[1] || x[2] > y[5] || x[5] < y[2]);
}

/* test tree positions k1, k2 (indices into perm) */
static PetscErrorCode TestPair(LmAABBTree t, LmInt k1, LmInt k2, LmInt nskip, const LmInt *skip, PairList *out)
{
  LmSurface     s = t->s;
  LmInt         t1 = t->perm[k1], t2 = t->perm[k2];
  const LmInt  *i1 = &s->tri[3 * (size_t)t1], *i2 = &s->tri[3 * (size_t)t2];
  const double *a[3], *b[3];

  PetscFunctionBegin;
  if (!FBoxOverlap(&t->tribox[6 * (size_t)k1], &t->tribox[6 * (size_t)k2])) PetscFunctionReturn(0);
  if (nskip && s->tag[t1] == s->tag[t2])
    for (LmInt k = 0; k < nskip; k++)
      if (s->tag[t1] == skip[k]) PetscFunctionReturn(0);
  for (int k = 0; k < 3; k++) {
    a[k] = &s->xyz[3 * (size_t)i1[k]];
    b[k] = &s->xyz[3 * (size_t)i2[k]];
  }
  if (LmTriTriIntersectAdjacent(a, i1, b, i2)) PetscCall(PairListPush(out, PetscMin(t1, t2), PetscMax(t1, t2)));
  PetscFunctionReturn(0);
}

/* approximate location: centroid of the points where edges of one triangle cross the other */
static void PairLocation(LmSurface s, LmInt t1, LmInt t2, double x[3])
{
  const double *v[2][3];
  double        sum[3] = {0, 0, 0};
  int           cnt    = 0;
  for (int k = 0; k < 3; k++) {
    v[0][k] = &s->xyz[3 * (size_t)s->tri[3 * (size_t)t1 + k]];
    v[1][k] = &s->xyz[3 * (size_t)s->tri[3 * (size_t)t2 + k]];
  }
  for (int w = 0; w < 2; w++) {
    const double *const *e = v[w], *const *o = v[1 - w];
    for (int i = 0; i < 3; i++) {
      const double *p = e[i], *q = e[(i + 1) % 3];
      double        dp, dq;
      if (!LmSegmentTriangleIntersect(p, q, o[0], o[1], o[2])) continue;
      dp = LmOrient3d(o[0], o[1], o[2], p);
      dq = LmOrient3d(o[0], o[1], o[2], q);
      if (dp == dq) continue; /* in the plane */
      for (int d = 0; d < 3; d++) sum[d] += p[d] + dp / (dp - dq) * (q[d] - p[d]);
      cnt++;
    }
  }
  if (!cnt) {
    for (int w = 0; w < 2; w++)
      for (int k = 0; k < 3; k++)
        for (int d = 0; d < 3; d++) sum[d] += v[w][k][d];
    cnt = 6;
  }
  for (int d = 0; d < 3; d++) x[d] = sum[d] / cnt;
}

PetscErrorCode LmSurfaceFindSelfIntersections(LmSurface s, LmInt maxpairs, LmInt *npairs, LmInt *pairs, double *locations)
{
  PetscFunctionBegin;
  PetscCall(LmSurfaceFindSelfIntersectionsSkip(s, 0, NULL, maxpairs, npairs, pairs, locations));
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceFindSelfIntersectionsSkip(LmSurface s, LmInt nskip, const LmInt *skip, LmInt maxpairs, LmInt *npairs, LmInt *pairs, double *locations)
{
  PetscFunctionBegin;
  PetscCall(LmSurfaceFindSelfIntersectionsThreads(s, nskip, skip, 1, maxpairs, npairs, pairs, locations));
  PetscFunctionReturn(0);
}

/* the tandem descent from the node pairs (x0, y0): candidate pairs into out */
static PetscErrorCode Traverse(LmAABBTree t, LmInt x0, LmInt y0, LmInt nskip, const LmInt *skip, PairList *out)
{
  LmInt *stack, sp = 0, cap = 1024;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1(2 * cap, &stack));
  stack[sp++] = x0;
  stack[sp++] = y0;
  while (sp > 0) {
    LmInt y = stack[--sp], x = stack[--sp];
    if (sp + 6 > 2 * cap) {
      LmInt *ns;
      PetscCall(PetscMalloc1(4 * cap, &ns));
      PetscCall(PetscArraycpy(ns, stack, sp));
      PetscCall(PetscFree(stack));
      stack = ns;
      cap *= 2;
    }
    if (x == y) {
      if (t->child[x] < 0) {
        LmInt f = t->first[x], e = f + t->count[x];
        for (LmInt i = f; i < e; i++)
          for (LmInt j = i + 1; j < e; j++) PetscCall(TestPair(t, i, j, nskip, skip, out));
      } else {
        LmInt l = t->child[x], r = l + 1;
        stack[sp++] = l, stack[sp++] = r;
        stack[sp++] = r, stack[sp++] = r;
        stack[sp++] = l, stack[sp++] = l;
      }
      continue;
    }
    if (!FBoxOverlap(&t->box[6 * (size_t)x], &t->box[6 * (size_t)y])) continue;
    if (t->child[x] < 0 && t->child[y] < 0) {
      LmInt fx = t->first[x], ex = fx + t->count[x], fy = t->first[y], ey = fy + t->count[y];
      for (LmInt i = fx; i < ex; i++)
        for (LmInt j = fy; j < ey; j++) PetscCall(TestPair(t, i, j, nskip, skip, out));
    } else if (t->child[x] < 0 || (t->child[y] >= 0 && t->count[y] > t->count[x])) {
      LmInt c = t->child[y];
      stack[sp++] = x, stack[sp++] = c + 1;
      stack[sp++] = x, stack[sp++] = c;
    } else {
      LmInt c = t->child[x];
      stack[sp++] = c + 1, stack[sp++] = y;
      stack[sp++] = c, stack[sp++] = y;
    }
  }
  PetscCall(PetscFree(stack));
  PetscFunctionReturn(0);
}

typedef struct {
  LmAABBTree   t;
  LmInt        nskip;
  const LmInt *skip;
  const LmInt *roots; /* 2 per task */
  PairList    *out;   /* per task */
} TraverseCtx;

static PetscErrorCode TraverseTask(void *ctx, LmInt k, LmInt thread)
{
  TraverseCtx *c = (TraverseCtx *)ctx;
  PetscFunctionBegin;
  PetscCall(Traverse(c->t, c->roots[2 * k], c->roots[2 * k + 1], c->nskip, c->skip, &c->out[k]));
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceFindSelfIntersectionsThreads(LmSurface s, LmInt nskip, const LmInt *skip, LmInt nthreads, LmInt maxpairs, LmInt *npairs, LmInt *pairs, double *locations)
{
  LmAABBTree t;
  PairList   out = {0, 0, NULL};

  PetscFunctionBegin;
  PetscCheck(maxpairs >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "%s: maxpairs %d < 0", s->name, (int)maxpairs);
  PetscCheck(maxpairs == 0 || (pairs && locations), PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "%s: pairs/locations needed for maxpairs %d", s->name, (int)maxpairs);
  *npairs = 0;
  PetscCall(LmAABBTreeCreate(s, &t));
  if (t->nnodes == 0) {
    PetscCall(LmAABBTreeDestroy(&t));
    PetscFunctionReturn(0);
  }
  PetscCall(LmTasksThreads(nthreads, &nthreads));
  if (nthreads <= 1) PetscCall(Traverse(t, 0, 0, nskip, skip, &out));
  else {
    /* the top of the descent, breadth first, until there are enough independent node pairs; each is
       then traversed as a task; every leaf pair is still visited exactly once and the pairs are sorted
       below, so the result is that of one traversal */
    LmInt *buf0, *buf1, *roots, *next, nr = 1, cap = 64 * nthreads + 8;
    PetscCall(PetscMalloc2(2 * cap, &buf0, 2 * cap, &buf1));
    roots = buf0, next = buf1;
    roots[0] = roots[1] = 0;
    for (int level = 0; level < 64 && nr < 8 * nthreads; level++) {
      LmInt nn = 0, grew = 0;
      for (LmInt k = 0; k < nr && nn + 3 <= cap; k++) {
        LmInt x = roots[2 * k], y = roots[2 * k + 1];
        if (x == y && t->child[x] >= 0) {
          LmInt l = t->child[x], r = l + 1;
          next[2 * nn] = l, next[2 * nn + 1] = l, nn++;
          next[2 * nn] = r, next[2 * nn + 1] = r, nn++;
          next[2 * nn] = l, next[2 * nn + 1] = r, nn++;
          grew = 1;
        } else if (x != y && !FBoxOverlap(&t->box[6 * (size_t)x], &t->box[6 * (size_t)y])) {
          grew = 1; /* dropped */
        } else if (x != y && !(t->child[x] < 0 && t->child[y] < 0)) {
          LmInt c;
          if (t->child[x] < 0 || (t->child[y] >= 0 && t->count[y] > t->count[x])) {
            c            = t->child[y];
            next[2 * nn] = x, next[2 * nn + 1] = c, nn++;
            next[2 * nn] = x, next[2 * nn + 1] = c + 1, nn++;
          } else {
            c            = t->child[x];
            next[2 * nn] = c, next[2 * nn + 1] = y, nn++;
            next[2 * nn] = c + 1, next[2 * nn + 1] = y, nn++;
          }
          grew = 1;
        } else next[2 * nn] = x, next[2 * nn + 1] = y, nn++; /* a leaf pair */
        if (nn + 3 > cap) { /* keep the rest as they are */
          for (LmInt q = k + 1; q < nr; q++) next[2 * nn] = roots[2 * q], next[2 * nn + 1] = roots[2 * q + 1], nn++;
          break;
        }
      }
      LmInt *tmp = roots;
      roots      = next;
      next       = tmp;
      nr         = nn;
      if (!grew) break;
    }
    TraverseCtx ctx = {t, nskip, skip, roots, NULL};
    PetscCall(PetscCalloc1(nr + 1, &ctx.out));
    PetscCall(LmTasksRun(nthreads, nr, TraverseTask, &ctx));
    for (LmInt k = 0; k < nr; k++) {
      for (LmInt i = 0; i < ctx.out[k].n; i++) PetscCall(PairListPush(&out, ctx.out[k].p[i].a, ctx.out[k].p[i].b));
      PetscCall(PetscFree(ctx.out[k].p));
    }
    PetscCall(PetscFree(ctx.out));
    PetscCall(PetscFree2(buf0, buf1));
  }
  if (out.n > 1) qsort(out.p, (size_t)out.n, sizeof(Pair), PairCmp);
  *npairs = out.n;
  for (LmInt k = 0; k < PetscMin(out.n, maxpairs); k++) {
    pairs[2 * k]     = out.p[k].a;
    pairs[2 * k + 1] = out.p[k].b;
    PairLocation(s, out.p[k].a, out.p[k].b, &locations[3 * (size_t)k]);
  }
  PetscCall(PetscFree(out.p));
  PetscCall(LmAABBTreeDestroy(&t));
  PetscFunctionReturn(0);
}
