/* Robust predicates: exact signs on near-degenerate inputs where plain double evaluation fails,
 * checked against an independent exact reference (two's-complement big integers on coordinates
 * scaled by 2^S to integers); zeros on exact degeneracies; sign changes under permutations. */
#include "predicates.h"
#include "lmtest.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

/* ---------------- reference: fixed-size two's complement integers, mod 2^(32*NL) ---------------- */
#define NL 24 /* 768 bits */
typedef struct {
  uint32_t l[NL];
} Big;

static Big BigFromDouble(double x, int S) /* x * 2^S, which must be an integer of < 2^700 */
{
  Big      r;
  double   v = ldexp(x, S), a = fabs(v), f;
  int      e, shift;
  uint64_t m;
  memset(&r, 0, sizeof(r));
  if (a == 0) return r;
  f     = frexp(a, &e);
  m     = (uint64_t)ldexp(f, 53);
  shift = e - 53;
  if (shift < 0) {
    m >>= -shift;
    shift = 0;
  }
  for (int k = 0; k < 2; k++) {
    int bit = shift + 32 * k, li = bit / 32, off = bit % 32;
    uint64_t part = (m >> (32 * k)) & 0xffffffffu;
    if (li < NL) r.l[li] |= (uint32_t)(part << off);
    if (off && li + 1 < NL) r.l[li + 1] |= (uint32_t)(part >> (32 - off));
  }
  if (v < 0) { /* negate */
    uint64_t c = 1;
    for (int i = 0; i < NL; i++) {
      uint64_t t = (uint64_t)(uint32_t)~r.l[i] + c;
      r.l[i]     = (uint32_t)t;
      c          = t >> 32;
    }
  }
  return r;
}
static Big BigAdd(Big a, Big b)
{
  Big      r;
  uint64_t c = 0;
  for (int i = 0; i < NL; i++) {
    uint64_t t = (uint64_t)a.l[i] + b.l[i] + c;
    r.l[i]     = (uint32_t)t;
    c          = t >> 32;
  }
  return r;
}
static Big BigNeg(Big a)
{
  Big      r;
  uint64_t c = 1;
  for (int i = 0; i < NL; i++) {
    uint64_t t = (uint64_t)(uint32_t)~a.l[i] + c;
    r.l[i]     = (uint32_t)t;
    c          = t >> 32;
  }
  return r;
}
static Big BigSub(Big a, Big b) { return BigAdd(a, BigNeg(b)); }
static Big BigMul(Big a, Big b)
{
  Big r;
  memset(&r, 0, sizeof(r));
  for (int i = 0; i < NL; i++) {
    uint64_t c = 0;
    if (!a.l[i]) continue;
    for (int j = 0; i + j < NL; j++) {
      uint64_t t     = (uint64_t)a.l[i] * b.l[j] + r.l[i + j] + c;
      r.l[i + j]     = (uint32_t)t;
      c              = t >> 32;
    }
  }
  return r;
}
static int BigSign(Big a)
{
  int nz = 0;
  if (a.l[NL - 1] & 0x80000000u) return -1;
  for (int i = 0; i < NL; i++) nz |= a.l[i] != 0;
  return nz;
}

#define SCALE 80 /* every coordinate used here is a multiple of 2^-80 */

static int RefOrient2d(const double *a, const double *b, const double *c)
{
  Big ax = BigFromDouble(a[0], SCALE), ay = BigFromDouble(a[1], SCALE), bx = BigFromDouble(b[0], SCALE), by = BigFromDouble(b[1], SCALE);
  Big cx = BigFromDouble(c[0], SCALE), cy = BigFromDouble(c[1], SCALE);
  Big d  = BigSub(BigMul(BigSub(ax, cx), BigSub(by, cy)), BigMul(BigSub(ay, cy), BigSub(bx, cx)));
  return BigSign(d);
}
static Big BigDet3(const Big r[3][3])
{
  Big m0 = BigSub(BigMul(r[1][1], r[2][2]), BigMul(r[1][2], r[2][1]));
  Big m1 = BigSub(BigMul(r[1][0], r[2][2]), BigMul(r[1][2], r[2][0]));
  Big m2 = BigSub(BigMul(r[1][0], r[2][1]), BigMul(r[1][1], r[2][0]));
  return BigAdd(BigSub(BigMul(r[0][0], m0), BigMul(r[0][1], m1)), BigMul(r[0][2], m2));
}
static int RefOrient3d(const double *a, const double *b, const double *c, const double *d)
{
  const double *p[3] = {b, c, d};
  Big           r[3][3];
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++) r[i][k] = BigSub(BigFromDouble(p[i][k], SCALE), BigFromDouble(a[k], SCALE));
  return BigSign(BigDet3(r));
}
static int RefIncircle(const double *a, const double *b, const double *c, const double *d)
{
  const double *p[3] = {a, b, c};
  Big           r[3][3];
  for (int i = 0; i < 3; i++) {
    for (int k = 0; k < 2; k++) r[i][k] = BigSub(BigFromDouble(p[i][k], SCALE), BigFromDouble(d[k], SCALE));
    r[i][2] = BigAdd(BigMul(r[i][0], r[i][0]), BigMul(r[i][1], r[i][1]));
  }
  return BigSign(BigDet3(r));
}
/* insphere reference: 4x4 determinant by cofactors along the lift column, negated (predicates.h) */
static int RefInsphere(const double *a, const double *b, const double *c, const double *d, const double *e)
{
  const double *p[4] = {a, b, c, d};
  Big           r[4][4], det;
  memset(&det, 0, sizeof(det));
  for (int i = 0; i < 4; i++) {
    for (int k = 0; k < 3; k++) r[i][k] = BigSub(BigFromDouble(p[i][k], SCALE), BigFromDouble(e[k], SCALE));
    r[i][3] = BigAdd(BigAdd(BigMul(r[i][0], r[i][0]), BigMul(r[i][1], r[i][1])), BigMul(r[i][2], r[i][2]));
  }
  for (int i = 0; i < 4; i++) {
    Big m[3][3], t;
    for (int j = 0, jj = 0; j < 4; j++) {
      if (j == i) continue;
      for (int k = 0; k < 3; k++) m[jj][k] = r[j][k];
      jj++;
    }
    t   = BigMul(r[i][3], BigDet3(m));
    det = (i % 2 == 0) ? BigSub(det, t) : BigAdd(det, t); /* (-1)^(i+3) with i 0-based */
  }
  return -BigSign(det);
}

static int Sgn(double x) { return (x > 0) - (x < 0); }

/* naive double evaluations, to show the cases are hard */
static double NaiveOrient2d(const double *a, const double *b, const double *c) { return (a[0] - c[0]) * (b[1] - c[1]) - (a[1] - c[1]) * (b[0] - c[0]); }
static double NaiveOrient3d(const double *a, const double *b, const double *c, const double *d)
{
  double u[3], v[3], w[3];
  for (int k = 0; k < 3; k++) {
    u[k] = b[k] - a[k];
    v[k] = c[k] - a[k];
    w[k] = d[k] - a[k];
  }
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
}
static double NaiveIncircle(const double *a, const double *b, const double *c, const double *d)
{
  double r[3][3];
  const double *p[3] = {a, b, c};
  for (int i = 0; i < 3; i++) {
    r[i][0] = p[i][0] - d[0];
    r[i][1] = p[i][1] - d[1];
    r[i][2] = r[i][0] * r[i][0] + r[i][1] * r[i][1];
  }
  return r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
}

/* deterministic generator (xorshift64*) */
static double Rand01(uint64_t *s)
{
  *s ^= *s >> 12;
  *s ^= *s << 25;
  *s ^= *s >> 27;
  return (double)((*s * 2685821657736338717ull) >> 11) * 0x1.0p-53;
}
/* round to a multiple of 2^-50 so that every ulp perturbation stays within the reference's scale */
static double Grid(double x) { return ldexp(nearbyint(ldexp(x, 50)), -50); }

int main(int argc, char **argv)
{
  uint64_t seed = 88172645463325252ull;
  int      bad, naive_bad, zero_ok, n;

  LM_TEST_BEGIN(argc, argv);
  LmPredicatesInit();

  /* conventions */
  {
    const double o[3] = {0, 0, 0}, x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1}, in[3] = {0.25, 0.25, 0.25}, out[3] = {2, 2, 2};
    LM_EXPECT(LmOrient2d(o, x, y) > 0, "ccw triangle positive");
    LM_EXPECT(LmOrient3d(o, x, y, z) > 0 && fabs(LmOrient3d(o, x, y, z) - 1) < 1e-15, "orient3d(o,x,y,z) = +1, got %g", LmOrient3d(o, x, y, z));
    LM_EXPECT(LmOrient3d(o, y, x, z) < 0, "swapped: negative");
    LM_EXPECT(LmInsphere(o, x, y, z, in) > 0, "insphere: centre-ish point inside");
    LM_EXPECT(LmInsphere(o, x, y, z, out) < 0, "insphere: far point outside");
    LM_EXPECT(LmIncircle(o, x, y, in) > 0 && LmIncircle(o, x, y, out) < 0, "incircle inside / outside");
    LM_EXPECT(fabs(LmIncircle(o, x, y, in) - NaiveIncircle(o, x, y, in)) < 1e-15, "well-conditioned value = naive value");
  }

  /* orient2d: the classic a = (0.5 + i u, 0.5 + j u), b = (12,12), c = (24,24), u = 2^-53 */
  bad = naive_bad = n = 0;
  for (int i = 0; i < 64; i++)
    for (int j = 0; j < 64; j++) {
      double a[2] = {0.5 + i * 0x1.0p-53, 0.5 + j * 0x1.0p-53}, b[2] = {12, 12}, c[2] = {24, 24};
      int    ref = RefOrient2d(a, b, c);
      bad += Sgn(LmOrient2d(a, b, c)) != ref;
      naive_bad += Sgn(NaiveOrient2d(a, b, c)) != ref;
      n++;
    }
  LM_EXPECT(bad == 0, "orient2d near-collinear: %d of %d signs wrong", bad, n);
  LM_EXPECT(naive_bad > 0, "orient2d near-collinear should defeat naive doubles (naive wrong %d of %d)", naive_bad, n);
  LM_TRY(PetscPrintf(PETSC_COMM_SELF, "orient2d near-collinear: naive wrong %d of %d, robust wrong %d\n", naive_bad, n, bad));

  /* orient3d: d on the (rounded) plane of random a, b, c, then perturbed by a few ulps */
  bad = naive_bad = n = 0;
  for (int t = 0; t < 3000; t++) {
    double a[3], b[3], c[3], d[3], s = Rand01(&seed), r = Rand01(&seed);
    for (int k = 0; k < 3; k++) {
      a[k] = Grid(Rand01(&seed));
      b[k] = Grid(Rand01(&seed) + 1);
      c[k] = Grid(Rand01(&seed) * 2);
    }
    for (int k = 0; k < 3; k++) d[k] = Grid(a[k] + s * (b[k] - a[k]) + r * (c[k] - a[k]) + ((t % 5) - 2) * 0x1.0p-50);
    if (t % 2) { /* move a to the origin, then off it by a tiny amount: differences from a become inexact */
      double a0[3] = {a[0], a[1], a[2]};
      for (int k = 0; k < 3; k++) {
        a[k] -= a0[k];
        b[k] -= a0[k];
        c[k] -= a0[k];
        d[k] -= a0[k];
      }
      a[1] = ((t % 7) - 3) * 0x1.0p-75;
    }
    {
      int ref = RefOrient3d(a, b, c, d);
      bad += Sgn(LmOrient3d(a, b, c, d)) != ref;
      naive_bad += Sgn(NaiveOrient3d(a, b, c, d)) != ref;
      n++;
    }
  }
  /* and the 3D version of the classic: a near the line through b, c */
  for (int i = 0; i < 32; i++)
    for (int j = 0; j < 32; j++) {
      double a[3] = {0.5 + i * 0x1.0p-53, 0.5 + j * 0x1.0p-53, 0.5}, b[3] = {12, 12, 12}, c[3] = {24, 24, 24}, d[3] = {3.25, -7.125, 1.75};
      int    ref = RefOrient3d(a, b, c, d);
      bad += Sgn(LmOrient3d(a, b, c, d)) != ref;
      naive_bad += Sgn(NaiveOrient3d(a, b, c, d)) != ref;
      n++;
    }
  LM_EXPECT(bad == 0, "orient3d near-coplanar: %d of %d signs wrong", bad, n);
  LM_EXPECT(naive_bad > 0, "orient3d cases should defeat naive doubles (naive wrong %d of %d)", naive_bad, n);
  LM_TRY(PetscPrintf(PETSC_COMM_SELF, "orient3d near-coplanar: naive wrong %d of %d, robust wrong %d\n", naive_bad, n, bad));

  /* incircle: four points on a circle (rounded), the fourth perturbed by ulps */
  bad = naive_bad = n = 0;
  for (int t = 0; t < 3000; t++) {
    double ctr[2] = {Grid(Rand01(&seed) * 10), Grid(Rand01(&seed) * 10)}, rad = 1 + Rand01(&seed), p[4][2];
    for (int i = 0; i < 4; i++) {
      double th = 2 * PETSC_PI * Rand01(&seed);
      p[i][0]   = Grid(ctr[0] + rad * cos(th) + (i == 3 ? ((t % 5) - 2) * 0x1.0p-50 : 0));
      p[i][1]   = Grid(ctr[1] + rad * sin(th));
    }
    if (t % 2) { /* d to the origin plus a tiny offset: inexact differences */
      double d0[2] = {p[3][0], p[3][1]};
      for (int i = 0; i < 4; i++)
        for (int k = 0; k < 2; k++) p[i][k] -= d0[k];
      p[3][1] = ((t % 7) - 3) * 0x1.0p-75;
    }
    {
      int ref = RefIncircle(p[0], p[1], p[2], p[3]);
      bad += Sgn(LmIncircle(p[0], p[1], p[2], p[3])) != ref;
      naive_bad += Sgn(NaiveIncircle(p[0], p[1], p[2], p[3])) != ref;
      n++;
    }
  }
  LM_EXPECT(bad == 0, "incircle near-cocircular: %d of %d signs wrong", bad, n);
  LM_EXPECT(naive_bad > 0, "incircle cases should defeat naive doubles (naive wrong %d of %d)", naive_bad, n);
  LM_TRY(PetscPrintf(PETSC_COMM_SELF, "incircle near-cocircular: naive wrong %d of %d, robust wrong %d\n", naive_bad, n, bad));

  /* insphere: five points on a sphere (rounded) */
  bad = n = 0;
  for (int t = 0; t < 2000; t++) {
    double ctr[3], rad = 1 + Rand01(&seed), p[5][3];
    for (int k = 0; k < 3; k++) ctr[k] = Grid(Rand01(&seed) * 4);
    for (int i = 0; i < 5; i++) {
      double v[3], nv;
      do {
        for (int k = 0; k < 3; k++) v[k] = 2 * Rand01(&seed) - 1;
        nv = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      } while (nv < 0.1 || nv > 1);
      for (int k = 0; k < 3; k++) p[i][k] = Grid(ctr[k] + rad * v[k] / nv + (i == 4 && k == 0 ? ((t % 5) - 2) * 0x1.0p-50 : 0));
    }
    if (t % 2) { /* e to the origin plus a tiny offset: inexact differences */
      double e0[3] = {p[4][0], p[4][1], p[4][2]};
      for (int i = 0; i < 5; i++)
        for (int k = 0; k < 3; k++) p[i][k] -= e0[k];
      p[4][2] = ((t % 7) - 3) * 0x1.0p-75;
    }
    {
      int ref = RefInsphere(p[0], p[1], p[2], p[3], p[4]);
      bad += Sgn(LmInsphere(p[0], p[1], p[2], p[3], p[4])) != ref;
      n++;
    }
  }
  LM_EXPECT(bad == 0, "insphere near-cospherical: %d of %d signs wrong", bad, n);
  LM_TRY(PetscPrintf(PETSC_COMM_SELF, "insphere near-cospherical: robust wrong %d of %d\n", bad, n));

  /* exact degeneracies give exactly 0: collinear, coplanar, cocircular, cospherical, at awkward
     offsets and scales (the translated coordinates are exact, the products are not) */
  zero_ok = 1;
  for (int t = 0; t < 200; t++) {
    double off = ldexp(nearbyint(ldexp(Rand01(&seed) * 1000, 20)), -20) - 333.0, h = ldexp(1.0, -(t % 30));
    {
      double a[2] = {off + 1 * h, off + 2 * h}, b[2] = {off + 7 * h, off + 14 * h}, c[2] = {off - 3 * h, off - 6 * h};
      zero_ok &= LmOrient2d(a, b, c) == 0.0;
    }
    {
      /* points on the plane x + 2y - 3z = 0 */
      double a[3] = {off + 3 * h, off + 0 * h, off + 1 * h}, b[3] = {off + 1 * h, off + 1 * h, off + 1 * h}, c[3] = {off - 4 * h, off + 5 * h, off + 2 * h}, d[3] = {off + 7 * h, off - 2 * h, off + 1 * h};
      zero_ok &= LmOrient3d(a, b, c, d) == 0.0;
    }
    {
      /* radius 5 circle */
      double a[2] = {off + 5 * h, off}, b[2] = {off + 3 * h, off + 4 * h}, c[2] = {off - 4 * h, off + 3 * h}, d[2] = {off, off - 5 * h};
      zero_ok &= LmIncircle(a, b, c, d) == 0.0;
    }
    {
      /* radius 3 sphere: (1,2,2), (2,-1,2), (-2,2,1), (3,0,0), (0,0,-3) */
      double a[3] = {off + 1 * h, off + 2 * h, off + 2 * h}, b[3] = {off + 2 * h, off - 1 * h, off + 2 * h}, c[3] = {off - 2 * h, off + 2 * h, off + 1 * h};
      double d[3] = {off + 3 * h, off, off}, e[3] = {off, off, off - 3 * h};
      zero_ok &= LmInsphere(a, b, c, d, e) == 0.0;
    }
  }
  LM_EXPECT(zero_ok, "exact degeneracies must give 0");

  /* permutation consistency on near-degenerate random inputs */
  {
    int okp = 1;
    for (int t = 0; t < 2000; t++) {
      double p[5][3];
      for (int i = 0; i < 5; i++)
        for (int k = 0; k < 3; k++) p[i][k] = Grid(0.5 + (Rand01(&seed) - 0.5) * ldexp(1.0, -40 + (t % 3) * 10) + (i == 4 ? 0 : 0));
      {
        int s = Sgn(LmOrient2d(p[0], p[1], p[2]));
        okp &= Sgn(LmOrient2d(p[1], p[2], p[0])) == s && Sgn(LmOrient2d(p[1], p[0], p[2])) == -s && Sgn(LmOrient2d(p[0], p[2], p[1])) == -s;
      }
      {
        int s = Sgn(LmOrient3d(p[0], p[1], p[2], p[3]));
        okp &= Sgn(LmOrient3d(p[1], p[0], p[2], p[3])) == -s && Sgn(LmOrient3d(p[0], p[1], p[3], p[2])) == -s;
        okp &= Sgn(LmOrient3d(p[1], p[2], p[0], p[3])) == s && Sgn(LmOrient3d(p[3], p[0], p[1], p[2])) == -s;
        okp &= s == RefOrient3d(p[0], p[1], p[2], p[3]);
      }
      {
        int s = Sgn(LmIncircle(p[0], p[1], p[2], p[3]));
        okp &= Sgn(LmIncircle(p[1], p[0], p[2], p[3])) == -s && Sgn(LmIncircle(p[1], p[2], p[0], p[3])) == s;
        okp &= s == RefIncircle(p[0], p[1], p[2], p[3]);
      }
      {
        int s = Sgn(LmInsphere(p[0], p[1], p[2], p[3], p[4]));
        okp &= Sgn(LmInsphere(p[1], p[0], p[2], p[3], p[4])) == -s && Sgn(LmInsphere(p[1], p[2], p[0], p[3], p[4])) == s;
        okp &= s == RefInsphere(p[0], p[1], p[2], p[3], p[4]);
      }
    }
    LM_EXPECT(okp, "permutation antisymmetry and agreement with the exact reference");
  }
  LM_TEST_END();
}
