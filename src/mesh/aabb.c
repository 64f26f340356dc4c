/* AABB tree over a surface's triangles: a linear bounding-volume hierarchy.
 *
 * Construction (Lauterbach et al., "Fast BVH construction on GPUs", Eurographics 2009, the LBVH):
 * triangle centroids are quantised to 21 bits per axis and interleaved into 63-bit Morton codes,
 * sorted by an LSD radix sort (stable, so ties keep id order and the tree is deterministic), and
 * each node's range of the sorted list is split where its highest differing code bit changes
 * (halved when all codes are equal), down to leaves of at most LM_AABB_LEAF triangles.  Boxes are
 * then fitted bottom-up.  Everything is O(n log n) (O(n) but for the binary searches) and stored in
 * flat arrays; node boxes are floats rounded outwards, so every test against them is conservative.
 *
 * Queries are depth-first with an explicit stack, nearer child first, pruned by the best distance
 * so far (closest point: Ericson, "Real-Time Collision Detection", 2005, section 5.1.5 for the
 * point-triangle distance; rays: Moller & Trumbore 1997 and the slab test; box/triangle overlap:
 * the separating-axis test of Akenine-Moller 2001). */
#include "aabb.h"
#include "predicates.h"

#include <math.h>
#include <string.h>

#define LM_AABB_LEAF  4
#define LM_AABB_STACK 512

/* float neighbours below / above a finite float (bit manipulation, no libm call) */
static inline float FloatPrev(float f)
{
  union {
    float    f;
    uint32_t u;
  } x;
  if (f == 0) return -1.4e-45f;
  x.f = f;
  x.u = f > 0 ? x.u - 1 : x.u + 1;
  return x.f;
}
static inline float FloatDown(double x)
{
  float f = (float)x;
  return (double)f > x ? FloatPrev(f) : f;
}
static inline float FloatUp(double x)
{
  float f = -(float)(-x);
  return (double)f < x ? -FloatPrev(-f) : f;
}

/* spread the low 21 bits of x to every third bit */
static inline uint64_t Spread3(uint64_t x)
{
  x &= 0x1fffffull;
  x = (x | x << 32) & 0x1f00000000ffffull;
  x = (x | x << 16) & 0x1f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

/* stable LSD radix sort of (key, val) by the low 66 bits of key: six passes of 11-bit digits,
   ping-ponging with the tmp arrays (an even number of passes ends in key/val) */
static void RadixSort64(LmInt n, uint64_t *key, LmInt *val, uint64_t *tkey, LmInt *tval, LmInt *cnt /* 2048 */)
{
  uint64_t *ka = key, *kb = tkey;
  LmInt    *va = val, *vb = tval;
  for (int pass = 0; pass < 6; pass++) {
    int shift = 11 * pass;
    memset(cnt, 0, sizeof(LmInt) * 2048);
    for (LmInt i = 0; i < n; i++) cnt[(ka[i] >> shift) & 0x7ff]++;
    {
      LmInt sum = 0;
      for (int b = 0; b < 2048; b++) {
        LmInt c = cnt[b];
        cnt[b]  = sum;
        sum += c;
      }
    }
    for (LmInt i = 0; i < n; i++) {
      LmInt pos = cnt[(ka[i] >> shift) & 0x7ff]++;
      kb[pos]   = ka[i];
      vb[pos]   = va[i];
    }
    {
      uint64_t *tk = ka;
      LmInt    *tv = va;
      ka = kb, kb = tk;
      va = vb, vb = tv;
    }
  }
}

/* where the sorted range [a,b) of Morton codes splits: at the first code with the highest bit in which
   code[a] and code[b-1] differ set, or in the middle when all codes are equal */
static inline LmInt SplitRange(const uint64_t *code, LmInt a, LmInt b)
{
  if (code[a] == code[b - 1]) return a + (b - a) / 2;
  {
    uint64_t mask = 1ull << (63 - __builtin_clzll(code[a] ^ code[b - 1]));
    LmInt    l = a, r = b - 1; /* code[l] lacks the bit, code[r] has it */
    while (r - l > 1) {
      LmInt mid = l + (r - l) / 2;
      if (code[mid] & mask) r = mid;
      else l = mid;
    }
    return r;
  }
}

/* node boxes and tag masks from the triangle boxes, bottom-up (children have larger indices) */
static void FitNodes(LmAABBTree t)
{
  LmSurface s = t->s;
  for (LmInt nd = t->nnodes - 1; nd >= 0; nd--) {
    float   *bx = &t->box[6 * (size_t)nd];
    uint64_t tm = 0;
    if (t->child[nd] < 0) {
      for (int d = 0; d < 3; d++) {
        bx[d]     = INFINITY;
        bx[d + 3] = -INFINITY;
      }
      for (LmInt k = t->first[nd]; k < t->first[nd] + t->count[nd]; k++) {
        const float *tb = &t->tribox[6 * (size_t)k];
        for (int d = 0; d < 3; d++) {
          bx[d]     = PetscMin(bx[d], tb[d]);
          bx[d + 3] = PetscMax(bx[d + 3], tb[d + 3]);
        }
        tm |= 1ull << ((unsigned)s->tag[t->perm[k]] & 63u);
      }
    } else {
      const float *l = &t->box[6 * (size_t)t->child[nd]], *r = l + 6;
      for (int d = 0; d < 3; d++) {
        bx[d]     = PetscMin(l[d], r[d]);
        bx[d + 3] = PetscMax(l[d + 3], r[d + 3]);
      }
      tm = t->tagmask[t->child[nd]] | t->tagmask[t->child[nd] + 1];
    }
    t->tagmask[nd] = tm;
  }
}

PetscErrorCode LmAABBTreeRefit(LmAABBTree t)
{
  LmSurface s = t->s;

  PetscFunctionBegin;
  PetscCheck(s->ntri == t->ntri, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "%s: %d triangles, but the AABB tree was built over %d: rebuild it", s->name, (int)s->ntri, (int)t->ntri);
  for (LmInt k = 0; k < t->ntri; k++) {
    const LmInt *v = &s->tri[3 * (size_t)t->perm[k]];
    for (int d = 0; d < 3; d++) {
      double a = s->xyz[3 * (size_t)v[0] + d], b = s->xyz[3 * (size_t)v[1] + d], c = s->xyz[3 * (size_t)v[2] + d];
      t->tribox[6 * (size_t)k + d]     = FloatDown(PetscMin(a, PetscMin(b, c)));
      t->tribox[6 * (size_t)k + 3 + d] = FloatUp(PetscMax(a, PetscMax(b, c)));
    }
  }
  FitNodes(t);
  PetscFunctionReturn(0);
}

PetscErrorCode LmAABBTreeCreate(LmSurface s, LmAABBTree *tree)
{
  LmAABBTree t;
  LmInt      n = s->ntri, maxn, nn, *stack, sp;
  uint64_t  *code, *tcode;
  LmInt     *tval, *cnt;
  float     *tb;
  double     lo[3] = {PETSC_MAX_REAL, PETSC_MAX_REAL, PETSC_MAX_REAL}, hi[3] = {-PETSC_MAX_REAL, -PETSC_MAX_REAL, -PETSC_MAX_REAL}, scale[3];

  PetscFunctionBegin;
  PetscCall(PetscCalloc1(1, &t));
  t->s    = s;
  t->ntri = n;
  *tree   = t;
  if (n == 0) PetscFunctionReturn(0);
  for (LmInt i = 0; i < 3 * n; i++) PetscCheck(s->tri[i] >= 0 && s->tri[i] < s->np, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "%s: triangle %d refers to point %d, out of range [0,%d)", s->name, (int)(i / 3), (int)s->tri[i], (int)s->np);
  PetscCall(PetscMalloc1(n, &t->perm));
  PetscCall(PetscMalloc1(6 * (size_t)n, &t->tribox));
  PetscCall(PetscMalloc1(n, &code));
  PetscCall(PetscMalloc1(n, &tcode));
  PetscCall(PetscMalloc1(n, &tval));
  PetscCall(PetscMalloc1(2048, &cnt));

  /* triangle boxes in id order (sequential access), Morton codes of their centres */
  PetscCall(PetscMalloc1(6 * (size_t)n, &tb));
  for (LmInt i = 0; i < n; i++) {
    const LmInt *v = &s->tri[3 * (size_t)i];
    for (int d = 0; d < 3; d++) {
      double a = s->xyz[3 * (size_t)v[0] + d], b = s->xyz[3 * (size_t)v[1] + d], c = s->xyz[3 * (size_t)v[2] + d];
      double mn = PetscMin(a, PetscMin(b, c)), mx = PetscMax(a, PetscMax(b, c)), ctr = 0.5 * (mn + mx);
      tb[6 * (size_t)i + d]     = FloatDown(mn);
      tb[6 * (size_t)i + 3 + d] = FloatUp(mx);
      if (ctr < lo[d]) lo[d] = ctr;
      if (ctr > hi[d]) hi[d] = ctr;
    }
  }
  for (int d = 0; d < 3; d++) scale[d] = hi[d] > lo[d] ? 2097151.0 / (hi[d] - lo[d]) : 0.0;
  for (LmInt i = 0; i < n; i++) {
    uint64_t c = 0;
    for (int d = 0; d < 3; d++) {
      double   x = 0.5 * ((double)tb[6 * (size_t)i + d] + (double)tb[6 * (size_t)i + 3 + d]);
      double   q = (x - lo[d]) * scale[d];
      uint64_t k = q <= 0 ? 0 : (q >= 2097151.0 ? 2097151u : (uint64_t)q);
      c |= Spread3(k) << (2 - d);
    }
    code[i]    = c;
    t->perm[i] = i;
  }
  RadixSort64(n, code, t->perm, tcode, tval, cnt);

  /* triangle boxes in tree order */
  for (LmInt k = 0; k < n; k++) {
    const float *src = &tb[6 * (size_t)t->perm[k]];
    float       *dst = &t->tribox[6 * (size_t)k];
    for (int d = 0; d < 6; d++) dst[d] = src[d];
  }
  PetscCall(PetscFree(tb));

  /* count the nodes of the top-down splits (a dry run), then allocate exactly */
  PetscCall(PetscMalloc1(2 * (size_t)n + 2, &stack)); /* pending ranges: at most depth + 1 <= n */
  sp    = 0;
  maxn  = 1;
  stack[sp++] = 0;
  stack[sp++] = n;
  while (sp > 0) {
    LmInt b = stack[--sp], a = stack[--sp], split;
    if (b - a <= LM_AABB_LEAF) continue;
    split = SplitRange(code, a, b);
    maxn += 2;
    stack[sp++] = a;
    stack[sp++] = split;
    stack[sp++] = split;
    stack[sp++] = b;
  }
  PetscCall(PetscMalloc1(6 * (size_t)maxn, &t->box));
  PetscCall(PetscMalloc1(maxn, &t->child));
  PetscCall(PetscMalloc1(maxn, &t->first));
  PetscCall(PetscMalloc1(maxn, &t->count));
  PetscCall(PetscMalloc1(maxn, &t->tagmask));

  /* top-down splits (children of a node are allocated together, after it) */
  sp    = 0;
  nn    = 1;
  t->first[0] = 0;
  t->count[0] = n;
  stack[sp++] = 0;
  while (sp > 0) {
    LmInt nd = stack[--sp], a = t->first[nd], m = t->count[nd], b = a + m, split;
    if (m <= LM_AABB_LEAF) {
      t->child[nd] = -1;
      continue;
    }
    split = SplitRange(code, a, b);
    t->child[nd]     = nn;
    t->first[nn]     = a;
    t->count[nn]     = split - a;
    t->first[nn + 1] = split;
    t->count[nn + 1] = b - split;
    stack[sp++]      = nn;
    stack[sp++]      = nn + 1;
    nn += 2;
  }
  t->nnodes = nn;

  FitNodes(t);
  PetscCall(PetscFree(code));
  PetscCall(PetscFree(tcode));
  PetscCall(PetscFree(tval));
  PetscCall(PetscFree(cnt));
  PetscCall(PetscFree(stack));
  PetscFunctionReturn(0);
}

PetscErrorCode LmAABBTreeDestroy(LmAABBTree *tree)
{
  LmAABBTree t = *tree;

  PetscFunctionBegin;
  if (!t) PetscFunctionReturn(0);
  PetscCall(PetscFree(t->box));
  PetscCall(PetscFree(t->child));
  PetscCall(PetscFree(t->first));
  PetscCall(PetscFree(t->count));
  PetscCall(PetscFree(t->tagmask));
  PetscCall(PetscFree(t->perm));
  PetscCall(PetscFree(t->tribox));
  PetscCall(PetscFree(t));
  *tree = NULL;
  PetscFunctionReturn(0);
}

/* ---------------------------------------------------------------------------------------------- */
/* closest point                                                                                   */
/* ---------------------------------------------------------------------------------------------- */
static double ClosestPointSegment(const double x[3], const double a[3], const double b[3], double q[3], double *s)
{
  double ab[3], ax[3], l2, u, d2 = 0;
  LmSub3(b, a, ab);
  LmSub3(x, a, ax);
  l2 = LmDot3(ab, ab);
  u  = l2 > 0 ? LmDot3(ax, ab) / l2 : 0;
  u  = u < 0 ? 0 : (u > 1 ? 1 : u);
  for (int d = 0; d < 3; d++) {
    q[d] = a[d] + u * ab[d];
    d2 += (x[d] - q[d]) * (x[d] - q[d]);
  }
  *s = u;
  return d2;
}

double LmClosestPointTriangle(const double x[3], const double a[3], const double b[3], const double c[3], double q[3], double bary[3])
{
  double ab[3], ac[3], ap[3], bp[3], cp[3], n[3], d1, d2, d3, d4, d5, d6, va, vb, vc, v, w, den, r2 = 0;

  LmSub3(b, a, ab);
  LmSub3(c, a, ac);
  LmCross3(ab, ac, n);
  if (LmDot3(n, n) <= 1e-28 * LmDot3(ab, ab) * LmDot3(ac, ac) || !(LmDot3(n, n) > 0)) {
    /* degenerate (needle or point): closest of the three edges */
    double qq[3], u, best = PETSC_MAX_REAL;
    const double *e[3][2] = {{a, b}, {b, c}, {c, a}};
    for (int k = 0; k < 3; k++) {
      double dd = ClosestPointSegment(x, e[k][0], e[k][1], qq, &u);
      if (dd < best) {
        best = dd;
        for (int d = 0; d < 3; d++) q[d] = qq[d];
        bary[k] = 1 - u;
        bary[(k + 1) % 3] = u;
        bary[(k + 2) % 3] = 0;
      }
    }
    return best;
  }
  LmSub3(x, a, ap);
  d1 = LmDot3(ab, ap);
  d2 = LmDot3(ac, ap);
  if (d1 <= 0 && d2 <= 0) {
    bary[0] = 1, bary[1] = 0, bary[2] = 0;
    goto done;
  }
  LmSub3(x, b, bp);
  d3 = LmDot3(ab, bp);
  d4 = LmDot3(ac, bp);
  if (d3 >= 0 && d4 <= d3) {
    bary[0] = 0, bary[1] = 1, bary[2] = 0;
    goto done;
  }
  vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    v       = d1 / (d1 - d3);
    bary[0] = 1 - v, bary[1] = v, bary[2] = 0;
    goto done;
  }
  LmSub3(x, c, cp);
  d5 = LmDot3(ab, cp);
  d6 = LmDot3(ac, cp);
  if (d6 >= 0 && d5 <= d6) {
    bary[0] = 0, bary[1] = 0, bary[2] = 1;
    goto done;
  }
  vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    w       = d2 / (d2 - d6);
    bary[0] = 1 - w, bary[1] = 0, bary[2] = w;
    goto done;
  }
  va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    w       = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    bary[0] = 0, bary[1] = 1 - w, bary[2] = w;
    goto done;
  }
  den     = 1.0 / (va + vb + vc);
  v       = vb * den;
  w       = vc * den;
  bary[0] = 1 - v - w, bary[1] = v, bary[2] = w;
done:
  for (int d = 0; d < 3; d++) {
    q[d] = bary[0] * a[d] + bary[1] * b[d] + bary[2] * c[d];
    r2 += (x[d] - q[d]) * (x[d] - q[d]);
  }
  return r2;
}

static inline double BoxDist2(const float *b, const double x[3])
{
  double d2 = 0;
  for (int d = 0; d < 3; d++) {
    double e = 0;
    if (x[d] < b[d]) e = b[d] - x[d];
    else if (x[d] > b[d + 3]) e = x[d] - b[d + 3];
    d2 += e * e;
  }
  return d2;
}

static inline const double *Vtx(LmSurface s, LmInt tri, int k) { return &s->xyz[3 * (size_t)s->tri[3 * (size_t)tri + k]]; }

PetscErrorCode LmAABBTreeClosestPoint(LmAABBTree t, const double x[3], LmInt tag, double maxdist, LmAABBHit *hit)
{
  LmInt    stack[LM_AABB_STACK], sp = 0;
  double   sd2[LM_AABB_STACK]; /* box distances of the pending nodes */
  double   best2 = (maxdist > 0 && maxdist < PETSC_MAX_REAL) ? maxdist * maxdist : PETSC_MAX_REAL;
  uint64_t bit   = tag >= 0 ? 1ull << ((unsigned)tag & 63u) : ~0ull;
  LmSurface s    = t->s;

  PetscFunctionBegin;
  hit->tri  = -1;
  hit->dist = PETSC_MAX_REAL;
  if (t->nnodes == 0) PetscFunctionReturn(0);
  sd2[sp]     = BoxDist2(&t->box[0], x);
  stack[sp++] = 0;
  while (sp > 0) {
    LmInt nd = stack[--sp];
    if (!(t->tagmask[nd] & bit) || sd2[sp] > best2) continue;
    if (t->child[nd] < 0) {
      for (LmInt k = t->first[nd]; k < t->first[nd] + t->count[nd]; k++) {
        LmInt  tri = t->perm[k];
        double q[3], bc[3], d2;
        if (tag >= 0 && s->tag[tri] != tag) continue;
        if (BoxDist2(&t->tribox[6 * (size_t)k], x) > best2) continue;
        d2 = LmClosestPointTriangle(x, Vtx(s, tri, 0), Vtx(s, tri, 1), Vtx(s, tri, 2), q, bc);
        if (d2 < best2 || (d2 == best2 && (hit->tri < 0 || tri < hit->tri))) {
          best2    = d2;
          hit->tri = tri;
          for (int d = 0; d < 3; d++) {
            hit->x[d]    = q[d];
            hit->bary[d] = bc[d];
          }
        }
      }
    } else {
      LmInt  l = t->child[nd], r = l + 1, n1 = l, n2 = r;
      double dl = BoxDist2(&t->box[6 * (size_t)l], x), dr = BoxDist2(&t->box[6 * (size_t)r], x), d1 = dl, d2 = dr;
      PetscCheck(sp + 2 <= LM_AABB_STACK, PETSC_COMM_SELF, PETSC_ERR_PLIB, "AABB tree deeper than %d", LM_AABB_STACK);
      if (dl <= dr) { /* push the farther first, so the nearer is popped first */
        n1 = r, d1 = dr;
        n2 = l, d2 = dl;
      }
      if (d1 <= best2) {
        sd2[sp]     = d1;
        stack[sp++] = n1;
      }
      if (d2 <= best2) {
        sd2[sp]     = d2;
        stack[sp++] = n2;
      }
    }
  }
  if (hit->tri >= 0) hit->dist = sqrt(best2);
  PetscFunctionReturn(0);
}

/* ---------------------------------------------------------------------------------------------- */
/* rays                                                                                            */
/* ---------------------------------------------------------------------------------------------- */
/* entry parameter of the ray into box b within [t0, t1], or -1 (as a flag: returns 0 on miss) */
static inline int RayBox(const float *b, const double o[3], const double d[3], double t0, double t1, double *tentry)
{
  for (int k = 0; k < 3; k++) {
    double lo = b[k], hi = b[k + 3], pad = 1e-9 * (hi - lo) + 1e-12 * (fabs(lo) + fabs(hi));
    lo -= pad;
    hi += pad;
    if (d[k] == 0) {
      if (o[k] < lo || o[k] > hi) return 0;
    } else {
      double inv = 1.0 / d[k], ta = (lo - o[k]) * inv, tb = (hi - o[k]) * inv;
      if (ta > tb) {
        double tmp = ta;
        ta         = tb;
        tb         = tmp;
      }
      if (ta > t0) t0 = ta;
      if (tb < t1) t1 = tb;
      if (t0 > t1) return 0;
    }
  }
  *tentry = t0;
  return 1;
}

/* Moller-Trumbore; returns 1 and t, u, v on a hit with t in [tmin, tmax] */
static inline int RayTri(const double o[3], const double d[3], const double a[3], const double b[3], const double c[3], double tmin, double tmax, double *tt, double *uu, double *vv)
{
  const double tol = 1e-12;
  double       e1[3], e2[3], p[3], q[3], s[3], det, inv, u, v, t;
  LmSub3(b, a, e1);
  LmSub3(c, a, e2);
  LmCross3(d, e2, p);
  det = LmDot3(e1, p);
  if (det == 0 || !isfinite(det)) return 0;
  inv = 1.0 / det;
  LmSub3(o, a, s);
  u = LmDot3(s, p) * inv;
  if (u < -tol || u > 1 + tol) return 0;
  LmCross3(s, e1, q);
  v = LmDot3(d, q) * inv;
  if (v < -tol || u + v > 1 + tol) return 0;
  t = LmDot3(e2, q) * inv;
  if (t < tmin || t > tmax) return 0;
  *tt = t;
  *uu = u;
  *vv = v;
  return 1;
}

PetscErrorCode LmAABBTreeRayHit(LmAABBTree t, const double o[3], const double d[3], double tmin, double tmax, LmAABBHit *hit)
{
  LmInt     stack[LM_AABB_STACK], sp = 0;
  double    best = tmax, te;
  LmSurface s    = t->s;

  PetscFunctionBegin;
  hit->tri  = -1;
  hit->dist = PETSC_MAX_REAL;
  if (t->nnodes == 0) PetscFunctionReturn(0);
  stack[sp++] = 0;
  while (sp > 0) {
    LmInt nd = stack[--sp];
    if (!RayBox(&t->box[6 * (size_t)nd], o, d, tmin, best, &te)) continue;
    if (t->child[nd] < 0) {
      for (LmInt k = t->first[nd]; k < t->first[nd] + t->count[nd]; k++) {
        LmInt  tri = t->perm[k];
        double tt, u, v;
        if (!RayTri(o, d, Vtx(s, tri, 0), Vtx(s, tri, 1), Vtx(s, tri, 2), tmin, best, &tt, &u, &v)) continue;
        if (tt < best || (tt == best && (hit->tri < 0 || tri < hit->tri))) {
          best         = tt;
          hit->tri     = tri;
          hit->bary[0] = 1 - u - v;
          hit->bary[1] = u;
          hit->bary[2] = v;
        }
      }
    } else {
      LmInt  l = t->child[nd], r = l + 1;
      double tl = PETSC_MAX_REAL, tr = PETSC_MAX_REAL;
      int    hl = RayBox(&t->box[6 * (size_t)l], o, d, tmin, best, &tl), hr = RayBox(&t->box[6 * (size_t)r], o, d, tmin, best, &tr);
      PetscCheck(sp + 2 <= LM_AABB_STACK, PETSC_COMM_SELF, PETSC_ERR_PLIB, "AABB tree deeper than %d", LM_AABB_STACK);
      if (hl && hr) {
        if (tl <= tr) {
          stack[sp++] = r;
          stack[sp++] = l;
        } else {
          stack[sp++] = l;
          stack[sp++] = r;
        }
      } else if (hl) stack[sp++] = l;
      else if (hr) stack[sp++] = r;
    }
  }
  if (hit->tri >= 0) {
    hit->dist = best;
    for (int k = 0; k < 3; k++) hit->x[k] = o[k] + best * d[k];
  }
  PetscFunctionReturn(0);
}

/* ---------------------------------------------------------------------------------------------- */
/* boxes                                                                                           */
/* ---------------------------------------------------------------------------------------------- */
static inline int BoxOverlap(const float *b, const double q[6])
{
  return !(b[0] > q[3] || b[3] < q[0] || b[1] > q[4] || b[4] < q[1] || b[2] > q[5] || b[5] < q[2]);
}

/* separating-axis test of triangle (a,b,c) against the closed box q */
static int TriBoxOverlap(const double q[6], const double a[3], const double b[3], const double c[3])
{
  double ctr[3], h[3], v[3][3], e[3][3], n[3], r, p0, p1, p2, mn, mx;
  for (int d = 0; d < 3; d++) {
    ctr[d]  = 0.5 * (q[d] + q[d + 3]);
    h[d]    = 0.5 * (q[d + 3] - q[d]);
    v[0][d] = a[d] - ctr[d];
    v[1][d] = b[d] - ctr[d];
    v[2][d] = c[d] - ctr[d];
  }
  for (int d = 0; d < 3; d++) {
    mn = PetscMin(v[0][d], PetscMin(v[1][d], v[2][d]));
    mx = PetscMax(v[0][d], PetscMax(v[1][d], v[2][d]));
    if (mn > h[d] || mx < -h[d]) return 0;
  }
  for (int k = 0; k < 3; k++) LmSub3(v[(k + 1) % 3], v[k], e[k]);
  for (int k = 0; k < 3; k++)
    for (int ax = 0; ax < 3; ax++) {
      /* axis = unit(ax) x e[k] */
      double A[3] = {0, 0, 0}, u[3] = {0, 0, 0};
      u[ax] = 1;
      LmCross3(u, e[k], A);
      p0 = LmDot3(A, v[0]);
      p1 = LmDot3(A, v[1]);
      p2 = LmDot3(A, v[2]);
      r  = h[0] * fabs(A[0]) + h[1] * fabs(A[1]) + h[2] * fabs(A[2]);
      mn = PetscMin(p0, PetscMin(p1, p2));
      mx = PetscMax(p0, PetscMax(p1, p2));
      if (mn > r * (1 + 1e-12) || mx < -r * (1 + 1e-12)) return 0;
    }
  LmCross3(e[0], e[1], n);
  r  = h[0] * fabs(n[0]) + h[1] * fabs(n[1]) + h[2] * fabs(n[2]);
  p0 = LmDot3(n, v[0]);
  if (fabs(p0) > r * (1 + 1e-12) + 1e-300) return 0;
  return 1;
}

PetscErrorCode LmAABBTreeBoxQuery(LmAABBTree t, const double box[6], PetscBool exact, PetscErrorCode (*f)(void *, LmInt), void *ctx)
{
  LmInt     stack[LM_AABB_STACK], sp = 0;
  LmSurface s = t->s;

  PetscFunctionBegin;
  if (t->nnodes == 0) PetscFunctionReturn(0);
  stack[sp++] = 0;
  while (sp > 0) {
    LmInt nd = stack[--sp];
    if (!BoxOverlap(&t->box[6 * (size_t)nd], box)) continue;
    if (t->child[nd] < 0) {
      for (LmInt k = t->first[nd]; k < t->first[nd] + t->count[nd]; k++) {
        LmInt          tri = t->perm[k];
        const float   *tb  = &t->tribox[6 * (size_t)k];
        const LmInt   *v   = &s->tri[3 * (size_t)tri];
        PetscErrorCode ierr;
        int            in = 1;
        for (int d = 0; d < 3; d++) {
          double mn = PetscMin(s->xyz[3 * (size_t)v[0] + d], PetscMin(s->xyz[3 * (size_t)v[1] + d], s->xyz[3 * (size_t)v[2] + d]));
          double mx = PetscMax(s->xyz[3 * (size_t)v[0] + d], PetscMax(s->xyz[3 * (size_t)v[1] + d], s->xyz[3 * (size_t)v[2] + d]));
          if (tb[d] > box[d + 3] || tb[d + 3] < box[d] || mn > box[d + 3] || mx < box[d]) in = 0;
        }
        if (!in) continue;
        if (exact && !TriBoxOverlap(box, Vtx(s, tri, 0), Vtx(s, tri, 1), Vtx(s, tri, 2))) continue;
        ierr = f(ctx, tri);
        if (ierr) return ierr;
      }
    } else {
      PetscCheck(sp + 2 <= LM_AABB_STACK, PETSC_COMM_SELF, PETSC_ERR_PLIB, "AABB tree deeper than %d", LM_AABB_STACK);
      stack[sp++] = t->child[nd] + 1;
      stack[sp++] = t->child[nd];
    }
  }
  PetscFunctionReturn(0);
}

typedef struct {
  LmInt  n, cap;
  LmInt *a;
} IdList;

static PetscErrorCode IdListAdd(void *ctx, LmInt tri)
{
  IdList *l = (IdList *)ctx;

  PetscFunctionBegin;
  if (l->n == l->cap) {
    LmInt *b;
    l->cap = l->cap ? 2 * l->cap : 64;
    PetscCall(PetscMalloc1(l->cap, &b));
    if (l->n) PetscCall(PetscArraycpy(b, l->a, l->n));
    PetscCall(PetscFree(l->a));
    l->a = b;
  }
  l->a[l->n++] = tri;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAABBTreeBoxList(LmAABBTree t, const double box[6], PetscBool exact, LmInt *n, LmInt **list)
{
  IdList l = {0, 0, NULL};

  PetscFunctionBegin;
  PetscCall(LmAABBTreeBoxQuery(t, box, exact, IdListAdd, &l));
  PetscCall(LmSortInt(l.n, l.a));
  *n    = l.n;
  *list = l.a;
  PetscFunctionReturn(0);
}

/* ---------------------------------------------------------------------------------------------- */
/* inside / outside by exact ray parity                                                            */
/* ---------------------------------------------------------------------------------------------- */
static inline int Sgn3(const double *a, const double *b, const double *c, const double *d)
{
  double v = LmOrient3d(a, b, c, d);
  return (v > 0) - (v < 0);
}

PetscErrorCode LmAABBTreePointInside(LmAABBTree t, const double x[3], PetscBool *inside)
{
  LmSurface s = t->s;
  double    bb[6], diag2 = 0, far2 = 0;
  uint64_t  seed = 0x9e3779b97f4a7c15ull;

  PetscFunctionBegin;
  *inside = PETSC_FALSE;
  if (t->nnodes == 0) PetscFunctionReturn(0);
  for (int d = 0; d < 6; d++) bb[d] = t->box[d];
  for (int d = 0; d < 3; d++) {
    double e = PetscMax(fabs(x[d] - bb[d]), fabs(x[d] - bb[d + 3]));
    diag2 += (bb[d + 3] - bb[d]) * (bb[d + 3] - bb[d]);
    far2 += e * e;
  }
  for (int attempt = 0; attempt < 64; attempt++) {
    LmInt  stack[LM_AABB_STACK], sp = 0, crossings = 0;
    double dir[3], q[3], len = 2 * sqrt(diag2 + far2) + 1, te, nd;
    int    degenerate = 0;
    /* a pseudo-random direction (deterministic sequence) */
    do {
      for (int d = 0; d < 3; d++) {
        seed ^= seed >> 12;
        seed ^= seed << 25;
        seed ^= seed >> 27;
        dir[d] = (double)((seed * 2685821657736338717ull) >> 11) * 0x1.0p-52 - 1.0;
      }
      nd = sqrt(LmDot3(dir, dir));
    } while (nd < 0.1 || nd > 1);
    for (int d = 0; d < 3; d++) {
      dir[d] *= len / nd;
      q[d] = x[d] + dir[d];
    }
    stack[sp++] = 0;
    while (sp > 0 && !degenerate) {
      LmInt n = stack[--sp];
      if (!RayBox(&t->box[6 * (size_t)n], x, dir, 0, 1, &te)) continue;
      if (t->child[n] < 0) {
        for (LmInt k = t->first[n]; k < t->first[n] + t->count[n] && !degenerate; k++) {
          LmInt         tri = t->perm[k];
          const double *a = Vtx(s, tri, 0), *b = Vtx(s, tri, 1), *c = Vtx(s, tri, 2);
          int           sx = Sgn3(a, b, c, x), sq = Sgn3(a, b, c, q), s1, s2, s3;
          if (sx == 0) {
            if (LmSegmentTriangleIntersect(x, x, a, b, c)) { /* on the surface: counted as inside */
              *inside = PETSC_TRUE;
              PetscFunctionReturn(0);
            }
            if (LmSegmentTriangleIntersect(x, q, a, b, c)) degenerate = 1; /* ray in the triangle's plane */
            continue;
          }
          if (sx == sq) continue;
          if (sq == 0) {
            degenerate = 1;
            continue;
          }
          s1 = Sgn3(x, q, a, b);
          s2 = Sgn3(x, q, b, c);
          s3 = Sgn3(x, q, c, a);
          if ((s1 > 0 && s2 > 0 && s3 > 0) || (s1 < 0 && s2 < 0 && s3 < 0)) crossings++;
          else if ((s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0)) degenerate = 1; /* through an edge or vertex */
        }
      } else {
        PetscCheck(sp + 2 <= LM_AABB_STACK, PETSC_COMM_SELF, PETSC_ERR_PLIB, "AABB tree deeper than %d", LM_AABB_STACK);
        stack[sp++] = t->child[n];
        stack[sp++] = t->child[n] + 1;
      }
    }
    if (!degenerate) {
      *inside = (crossings % 2) ? PETSC_TRUE : PETSC_FALSE;
      PetscFunctionReturn(0);
    }
  }
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_PLIB, "%s: every ray from (%g, %g, %g) met an edge or vertex of the surface", s->name, x[0], x[1], x[2]);
}
