/* Robust geometric predicates: orient2d, orient3d, incircle, insphere with exact signs.
 *
 * Method: J. R. Shewchuk, "Adaptive precision floating-point arithmetic and fast robust geometric
 * predicates", Discrete & Computational Geometry 18:305-363, 1997.
 *  - error-free transformations: Two-Sum, Two-Diff (Knuth / Dekker), Split and Two-Product (Dekker,
 *    Veltkamp splitter 2^27 + 1), section 2.5 of the paper;
 *  - expansion arithmetic: Expansion-Sum by merging (Fast-Expansion-Sum, Theorem 13) and
 *    Scale-Expansion (Theorem 19), both with zero elimination; an expansion is a nonoverlapping
 *    sequence of doubles sorted by increasing magnitude whose exact sum is the value;
 *  - stage A: a floating-point filter, the determinant evaluated in doubles from translated
 *    coordinates and accepted when |det| > errboundA * permanent (semi-static bound, section 4.3);
 *  - stage B: the determinant of the rounded differences evaluated exactly with expansions; it is
 *    the exact answer when every difference was exact, else accepted when above errboundB * permanent;
 *  - stage D: the exact determinant from the exact differences (each a two-component expansion).
 * The error-bound constants are those of the paper for the same evaluation order.
 *
 * Requirements: IEEE 754 binary64 with round-to-nearest-even, no extended-precision evaluation
 * (FLT_EVAL_METHOD == 0, true on x86-64 SSE2 and AArch64) and no contraction of a*b+c into fused
 * multiply-adds (C11 mode of GCC defaults to -ffp-contract=off; clang gets the pragma below).
 * No overflow or underflow is assumed (coordinates of sane magnitude, |x| < 1e60 or so).
 *
 * Sign conventions are in predicates.h.  No global state: the constants are compile-time. */
#include "predicates.h"

#include <float.h>
#include <math.h>

#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif
#if !defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD != 0
#error "lumen predicates need FLT_EVAL_METHOD == 0 (SSE2 / no x87 extended precision)"
#endif
#if DBL_MANT_DIG != 53
#error "lumen predicates need IEEE 754 binary64 doubles"
#endif

#define EPS      (DBL_EPSILON * 0.5) /* 2^-53, half an ulp of 1 */
#define SPLITTER 134217729.0         /* 2^27 + 1 */

#define CCW_ERRBOUND_A ((3.0 + 16.0 * EPS) * EPS)
#define CCW_ERRBOUND_B ((2.0 + 12.0 * EPS) * EPS)
#define O3D_ERRBOUND_A ((7.0 + 56.0 * EPS) * EPS)
#define O3D_ERRBOUND_B ((3.0 + 28.0 * EPS) * EPS)
#define ICC_ERRBOUND_A ((10.0 + 96.0 * EPS) * EPS)
#define ICC_ERRBOUND_B ((4.0 + 48.0 * EPS) * EPS)
#define ISP_ERRBOUND_A ((16.0 + 224.0 * EPS) * EPS)
#define ISP_ERRBOUND_B ((5.0 + 72.0 * EPS) * EPS)

/* Any zero-eliminated nonoverlapping expansion of doubles has at most 2098 components (one per bit
   position from 2^-1074 to 2^1023); buffers whose length bound exceeds that are capped here. */
#define EXP_CAP 2112

/* ---------------------------------------------------------------------------------------------- */
/* Error-free transformations                                                                      */
/* ---------------------------------------------------------------------------------------------- */
/* x + y == a + b exactly, x = fl(a + b) */
static inline void TwoSum(double a, double b, double *x, double *y)
{
  double s  = a + b;
  double bv = s - a;
  double av = s - bv;
  *x        = s;
  *y        = (a - av) + (b - bv);
}

/* x + y == a - b exactly, x = fl(a - b) */
static inline void TwoDiff(double a, double b, double *x, double *y)
{
  double s  = a - b;
  double bv = a - s;
  double av = s + bv;
  *x        = s;
  *y        = (a - av) + (bv - b);
}

/* a == hi + lo, each with at most 26 significant bits */
static inline void Split(double a, double *hi, double *lo)
{
  double c    = SPLITTER * a;
  double abig = c - a;
  *hi         = c - abig;
  *lo         = a - *hi;
}

/* x + y == a * b exactly, x = fl(a * b); b already split into bhi + blo */
static inline void TwoProductPresplit(double a, double b, double bhi, double blo, double *x, double *y)
{
  double p = a * b, ahi, alo, e1, e2, e3;
  Split(a, &ahi, &alo);
  e1 = p - ahi * bhi;
  e2 = e1 - alo * bhi;
  e3 = e2 - ahi * blo;
  *x = p;
  *y = alo * blo - e3;
}

/* ---------------------------------------------------------------------------------------------- */
/* Expansion arithmetic (components sorted by increasing magnitude, zeros eliminated, length >= 1) */
/* ---------------------------------------------------------------------------------------------- */
/* h = e + f (merge by magnitude then a chain of Two-Sums, Theorem 13).  h aliases neither. */
static int ExpSum(int elen, const double *e, int flen, const double *f, double *h)
{
  int    i = 0, j = 0, k = 0;
  double q, g, hh;

  if (j >= flen || (i < elen && fabs(e[i]) <= fabs(f[j]))) q = e[i++];
  else q = f[j++];
  while (i < elen || j < flen) {
    if (j >= flen || (i < elen && fabs(e[i]) <= fabs(f[j]))) g = e[i++];
    else g = f[j++];
    TwoSum(q, g, &q, &hh);
    if (hh != 0.0) h[k++] = hh;
  }
  if (q != 0.0 || k == 0) h[k++] = q;
  return k;
}

/* h = b * e (Theorem 19).  h does not alias e. */
static int ExpScale(int elen, const double *e, double b, double *h)
{
  double bhi, blo, q, p1, p0, s, hh;
  int    k = 0;

  Split(b, &bhi, &blo);
  TwoProductPresplit(e[0], b, bhi, blo, &q, &hh);
  if (hh != 0.0) h[k++] = hh;
  for (int i = 1; i < elen; i++) {
    TwoProductPresplit(e[i], b, bhi, blo, &p1, &p0);
    TwoSum(q, p0, &s, &hh);
    if (hh != 0.0) h[k++] = hh;
    TwoSum(p1, s, &q, &hh); /* |p1| >= |s|: the Fast-Two-Sum of the paper, same result */
    if (hh != 0.0) h[k++] = hh;
  }
  if (q != 0.0 || k == 0) h[k++] = q;
  return k;
}

static inline int ExpNegate(int n, double *e)
{
  for (int i = 0; i < n; i++) e[i] = -e[i];
  return n;
}

/* h = e * f as the sum over components of f of Scale-Expansion.  w1 holds >= 2*elen doubles, w2
   as many as h.  None aliases another. */
static int ExpMul(int elen, const double *e, int flen, const double *f, double *h, double *w1, double *w2)
{
  int n = ExpScale(elen, e, f[0], h);
  for (int j = 1; j < flen; j++) {
    int m = ExpScale(elen, e, f[j], w1);
    n     = ExpSum(n, h, m, w1, w2);
    for (int i = 0; i < n; i++) h[i] = w2[i];
  }
  return n;
}

static inline double Estimate(int n, const double *e)
{
  double s = e[0];
  for (int i = 1; i < n; i++) s += e[i];
  return s;
}

/* exact difference a - b as an expansion of 1 or 2 components; returns the length */
static inline int DiffExp(double a, double b, double *h)
{
  double x, y;
  TwoDiff(a, b, &x, &y);
  if (y != 0.0) {
    h[0] = y;
    h[1] = x;
    return 2;
  }
  h[0] = x;
  return 1;
}

/* An expansion of at most 2 components (one coordinate difference). */
typedef struct {
  int    n;
  double v[2];
} Diff;

/* differences of point coordinates: full (exact) or heads only (the rounded doubles) */
static int MakeDiffs(int dim, int npts, const double *const *p, const double *o, Diff *d, int heads_only)
{
  int exact = 1;
  for (int i = 0; i < npts; i++)
    for (int k = 0; k < dim; k++) {
      Diff *x = &d[i * dim + k];
      x->n    = DiffExp(p[i][k], o[k], x->v);
      if (x->n == 2) {
        exact = 0;
        if (heads_only) {
          x->v[0] = x->v[1];
          x->n    = 1;
        }
      }
    }
  return exact;
}

/* x + y == a * b exactly */
static inline void TwoProduct(double a, double b, double *x, double *y)
{
  double bhi, blo;
  Split(b, &bhi, &blo);
  TwoProductPresplit(a, b, bhi, blo, x, y);
}

/* 2x2 minor p*s - q*r of expansions (lengths <= 2): up to 16 components */
static int Minor2(const Diff *p, const Diff *s, const Diff *q, const Diff *r, double *h)
{
  double a[8], b[8], w1[4], w2[8];
  int    na, nb;
  if (p->n == 1 && s->n == 1 && q->n == 1 && r->n == 1) { /* exact differences: two Two-Products */
    TwoProduct(p->v[0], s->v[0], &a[1], &a[0]);
    TwoProduct(q->v[0], r->v[0], &b[1], &b[0]);
    b[0] = -b[0];
    b[1] = -b[1];
    return ExpSum(2, a, 2, b, h);
  }
  na = ExpMul(p->n, p->v, s->n, s->v, a, w1, w2);
  nb = ExpMul(q->n, q->v, r->n, r->v, b, w1, w2);
  ExpNegate(nb, b);
  return ExpSum(na, a, nb, b, h);
}

/* lift x^2 + y^2 (+ z^2) of a difference row: up to 8*dim components */
static int Lift(int dim, const Diff *x, double *h)
{
  double sq[3][8], t[16], w1[4], w2[8];
  int    n[3];
  for (int k = 0; k < dim; k++) n[k] = ExpMul(x[k].n, x[k].v, x[k].n, x[k].v, sq[k], w1, w2);
  if (dim == 2) return ExpSum(n[0], sq[0], n[1], sq[1], h);
  {
    int nt = ExpSum(n[0], sq[0], n[1], sq[1], t);
    return ExpSum(nt, t, n[2], sq[2], h);
  }
}

/* 3x3 determinant of difference rows r0, r1, r2 (each 3 Diffs): up to 192 components */
static int Det3(const Diff *r0, const Diff *r1, const Diff *r2, double *h)
{
  /* r0z (r1x r2y - r2x r1y) + r1z (r2x r0y - r0x r2y) + r2z (r0x r1y - r1x r0y) */
  const Diff *rows[3] = {r0, r1, r2};
  double      m[16], t[3][64], s[128], w1[32], w2[64];
  int         nt[3], ns;
  for (int i = 0; i < 3; i++) {
    const Diff *a = rows[(i + 1) % 3], *b = rows[(i + 2) % 3];
    int         nm = Minor2(&a[0], &b[1], &b[0], &a[1], m);
    nt[i]          = ExpMul(nm, m, rows[i][2].n, rows[i][2].v, t[i], w1, w2);
  }
  ns = ExpSum(nt[0], t[0], nt[1], t[1], s);
  return ExpSum(ns, s, nt[2], t[2], h);
}

static inline double Top(int n, const double *e) { return e[n - 1]; }

/* ---------------------------------------------------------------------------------------------- */
/* orient2d                                                                                        */
/* ---------------------------------------------------------------------------------------------- */
static int Orient2dExact(const Diff *d, double *h)
{
  /* d = [acx acy bcx bcy]: acx*bcy - acy*bcx */
  return Minor2(&d[0], &d[3], &d[1], &d[2], h);
}

static double Orient2dAdapt(const double a[2], const double b[2], const double c[2], double detsum)
{
  const double *p[2] = {a, b};
  Diff          d[4];
  double        h[16], est;
  int           n, exact;

  exact = MakeDiffs(2, 2, p, c, d, 1);
  n     = Orient2dExact(d, h);
  if (exact) return Top(n, h);
  est = Estimate(n, h);
  if (fabs(est) >= CCW_ERRBOUND_B * detsum) return est;
  MakeDiffs(2, 2, p, c, d, 0);
  n = Orient2dExact(d, h);
  return Top(n, h);
}

double LmOrient2d(const double a[2], const double b[2], const double c[2])
{
  double detleft  = (a[0] - c[0]) * (b[1] - c[1]);
  double detright = (a[1] - c[1]) * (b[0] - c[0]);
  double det      = detleft - detright, detsum;

  if (detleft > 0.0) {
    if (detright <= 0.0) return det;
    detsum = detleft + detright;
  } else if (detleft < 0.0) {
    if (detright >= 0.0) return det;
    detsum = -detleft - detright;
  } else return det;
  if (det >= CCW_ERRBOUND_A * detsum || -det >= CCW_ERRBOUND_A * detsum) return det;
  return Orient2dAdapt(a, b, c, detsum);
}

/* ---------------------------------------------------------------------------------------------- */
/* orient3d: (b-a).((c-a)x(d-a)) = det[b-a; c-a; d-a]                                             */
/* ---------------------------------------------------------------------------------------------- */
static double Orient3dAdapt(const double a[3], const double b[3], const double c[3], const double d[3], double permanent)
{
  const double *p[3] = {b, c, d};
  Diff          r[9];
  double        h[192], est;
  int           n, exact;

  exact = MakeDiffs(3, 3, p, a, r, 1);
  n     = Det3(&r[0], &r[3], &r[6], h);
  if (exact) return Top(n, h);
  est = Estimate(n, h);
  if (fabs(est) >= O3D_ERRBOUND_B * permanent) return est;
  MakeDiffs(3, 3, p, a, r, 0);
  n = Det3(&r[0], &r[3], &r[6], h);
  return Top(n, h);
}

double LmOrient3d(const double a[3], const double b[3], const double c[3], const double d[3])
{
  /* rows u = b - a, v = c - a, w = d - a (the paper's ad, bd, cd) */
  double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
  double vxwy = vx * wy, wxvy = wx * vy;
  double wxuy = wx * uy, uxwy = ux * wy;
  double uxvy = ux * vy, vxuy = vx * uy;
  double det  = uz * (vxwy - wxvy) + vz * (wxuy - uxwy) + wz * (uxvy - vxuy);
  double perm = (fabs(vxwy) + fabs(wxvy)) * fabs(uz) + (fabs(wxuy) + fabs(uxwy)) * fabs(vz) + (fabs(uxvy) + fabs(vxuy)) * fabs(wz);
  double err  = O3D_ERRBOUND_A * perm;

  if (det > err || -det > err) return det;
  return Orient3dAdapt(a, b, c, d, perm);
}

/* ---------------------------------------------------------------------------------------------- */
/* incircle: det[a-d, |a-d|^2; b-d, |b-d|^2; c-d, |c-d|^2]                                          */
/* ---------------------------------------------------------------------------------------------- */
static int IncircleExact(const Diff *r, double *h)
{
  /* r = rows a, b, c of (x, y) differences from d.
     alift (bx cy - cx by) + blift (cx ay - ax cy) + clift (ax by - bx ay) */
  double lift[16], m[16], t[3][512], s[1024], w1[32], w2[512];
  int    nt[3], ns;
  for (int i = 0; i < 3; i++) {
    const Diff *p = &r[2 * ((i + 1) % 3)], *q = &r[2 * ((i + 2) % 3)];
    int         nl = Lift(2, &r[2 * i], lift);
    int         nm = Minor2(&p[0], &q[1], &q[0], &p[1], m);
    nt[i]          = ExpMul(nm, m, nl, lift, t[i], w1, w2);
  }
  ns = ExpSum(nt[0], t[0], nt[1], t[1], s);
  return ExpSum(ns, s, nt[2], t[2], h);
}

static double IncircleAdapt(const double a[2], const double b[2], const double c[2], const double d[2], double permanent)
{
  const double *p[3] = {a, b, c};
  Diff          r[6];
  double        h[1536], est;
  int           n, exact;

  exact = MakeDiffs(2, 3, p, d, r, 1);
  n     = IncircleExact(r, h);
  if (exact) return Top(n, h);
  est = Estimate(n, h);
  if (fabs(est) >= ICC_ERRBOUND_B * permanent) return est;
  MakeDiffs(2, 3, p, d, r, 0);
  n = IncircleExact(r, h);
  return Top(n, h);
}

double LmIncircle(const double a[2], const double b[2], const double c[2], const double d[2])
{
  double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
  double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
  double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy, alift = adx * adx + ady * ady;
  double cdxady = cdx * ady, adxcdy = adx * cdy, blift = bdx * bdx + bdy * bdy;
  double adxbdy = adx * bdy, bdxady = bdx * ady, clift = cdx * cdx + cdy * cdy;
  double det    = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
  double perm   = (fabs(bdxcdy) + fabs(cdxbdy)) * alift + (fabs(cdxady) + fabs(adxcdy)) * blift + (fabs(adxbdy) + fabs(bdxady)) * clift;
  double err    = ICC_ERRBOUND_A * perm;

  if (det > err || -det > err) return det;
  return IncircleAdapt(a, b, c, d, perm);
}

/* ---------------------------------------------------------------------------------------------- */
/* insphere: -det[a-e, |a-e|^2; ...; d-e, |d-e|^2]                                                 */
/* (the 4x4 determinant is positive for e inside when det[a-d; b-d; c-d] > 0, i.e. LmOrient3d < 0;  */
/* the sign is flipped to match LmOrient3d's convention)                                           */
/* ---------------------------------------------------------------------------------------------- */
static int InsphereExact(const Diff *r, double *h)
{
  /* D = dlift [abc] - clift [abd] + blift [acd] - alift [bcd], rows r[3i..3i+2] for i = a, b, c, d */
  static const int tri[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}}; /* minor without row i */
  double           lift[24], m[192], t[EXP_CAP], w1[384], w2[EXP_CAP], acc[EXP_CAP];
  int              nacc = 0;
  for (int i = 0; i < 4; i++) {
    int nl = Lift(3, &r[3 * i], lift);
    int nm = Det3(&r[3 * tri[i][0]], &r[3 * tri[i][1]], &r[3 * tri[i][2]], m);
    int nt = ExpMul(nm, m, nl, lift, t, w1, w2);
    if (i % 2 == 0) ExpNegate(nt, t); /* cofactor sign (-1)^(i+4) with i = 1..4 */
    if (i == 0) {
      for (int k = 0; k < nt; k++) acc[k] = t[k];
      nacc = nt;
    } else {
      nacc = ExpSum(nacc, acc, nt, t, h);
      for (int k = 0; k < nacc; k++) acc[k] = h[k];
    }
  }
  for (int k = 0; k < nacc; k++) h[k] = -acc[k];
  return nacc;
}

static double InsphereAdapt(const double a[3], const double b[3], const double c[3], const double d[3], const double e[3], double permanent)
{
  const double *p[4] = {a, b, c, d};
  Diff          r[12];
  double        h[EXP_CAP], est;
  int           n, exact;

  exact = MakeDiffs(3, 4, p, e, r, 1);
  n     = InsphereExact(r, h);
  if (exact) return Top(n, h);
  est = Estimate(n, h);
  if (fabs(est) >= ISP_ERRBOUND_B * permanent) return est;
  MakeDiffs(3, 4, p, e, r, 0);
  n = InsphereExact(r, h);
  return Top(n, h);
}

double LmInsphere(const double a[3], const double b[3], const double c[3], const double d[3], const double e[3])
{
  double aex = a[0] - e[0], bex = b[0] - e[0], cex = c[0] - e[0], dex = d[0] - e[0];
  double aey = a[1] - e[1], bey = b[1] - e[1], cey = c[1] - e[1], dey = d[1] - e[1];
  double aez = a[2] - e[2], bez = b[2] - e[2], cez = c[2] - e[2], dez = d[2] - e[2];
  double aexbey = aex * bey, bexaey = bex * aey, ab = aexbey - bexaey;
  double bexcey = bex * cey, cexbey = cex * bey, bc = bexcey - cexbey;
  double cexdey = cex * dey, dexcey = dex * cey, cd = cexdey - dexcey;
  double dexaey = dex * aey, aexdey = aex * dey, da = dexaey - aexdey;
  double aexcey = aex * cey, cexaey = cex * aey, ac = aexcey - cexaey;
  double bexdey = bex * dey, dexbey = dex * bey, bd = bexdey - dexbey;
  double abc = aez * bc - bez * ac + cez * ab;
  double bcd = bez * cd - cez * bd + dez * bc;
  double cda = cez * da + dez * ac + aez * cd;
  double dab = dez * ab + aez * bd + bez * da;
  double alift = aex * aex + aey * aey + aez * aez;
  double blift = bex * bex + bey * bey + bez * bez;
  double clift = cex * cex + cey * cey + cez * cez;
  double dlift = dex * dex + dey * dey + dez * dez;
  double det   = (dlift * abc - clift * dab) + (blift * cda - alift * bcd);
  double aezp = fabs(aez), bezp = fabs(bez), cezp = fabs(cez), dezp = fabs(dez);
  double aexbeyp = fabs(aexbey), bexaeyp = fabs(bexaey), bexceyp = fabs(bexcey), cexbeyp = fabs(cexbey);
  double cexdeyp = fabs(cexdey), dexceyp = fabs(dexcey), dexaeyp = fabs(dexaey), aexdeyp = fabs(aexdey);
  double aexceyp = fabs(aexcey), cexaeyp = fabs(cexaey), bexdeyp = fabs(bexdey), dexbeyp = fabs(dexbey);
  double perm = ((cexdeyp + dexceyp) * bezp + (dexbeyp + bexdeyp) * cezp + (bexceyp + cexbeyp) * dezp) * alift +
                ((dexaeyp + aexdeyp) * cezp + (aexceyp + cexaeyp) * dezp + (cexdeyp + dexceyp) * aezp) * blift +
                ((aexbeyp + bexaeyp) * dezp + (bexdeyp + dexbeyp) * aezp + (dexaeyp + aexdeyp) * bezp) * clift +
                ((bexceyp + cexbeyp) * aezp + (cexaeyp + aexceyp) * bezp + (aexbeyp + bexaeyp) * cezp) * dlift;
  double err = ISP_ERRBOUND_A * perm;

  if (det > err || -det > err) return -det;
  return InsphereAdapt(a, b, c, d, e, perm);
}

void LmPredicatesInit(void)
{
  /* Nothing to compute: the splitter and error bounds are compile-time constants for binary64
     (checked by the preprocessor tests above).  Kept for API compatibility; idempotent. */
}
