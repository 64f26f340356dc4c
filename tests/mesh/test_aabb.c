/* AABB tree, exact triangle-triangle tests and self-intersection search: tree queries against
 * brute force on random queries, known intersecting / non-intersecting configurations, and
 * self-intersecting meshes built here.  Option -aabb_bench N times the self-intersection check of
 * an N-triangle sphere (not part of the default run). */
#include "aabb.h"
#include "predicates.h"
#include "lmio.h"
#include "lmtest.h"

#include <math.h>
#include <time.h>

static double Rand01(uint64_t *s)
{
  *s ^= *s >> 12;
  *s ^= *s << 25;
  *s ^= *s >> 27;
  return (double)((*s * 2685821657736338717ull) >> 11) * 0x1.0p-53;
}

static double Now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
static double Cpu(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* UV sphere (closed, outward), centre c, radius r, nlon x nlat, optional radial noise */
static PetscErrorCode Sphere(LmSurface s, const double c[3], double r, int nlon, int nlat, double noise, uint64_t *seed, LmInt tag)
{
  LmInt base = s->np, north, south;

  PetscFunctionBegin;
  for (int i = 1; i < nlat; i++)
    for (int j = 0; j < nlon; j++) {
      double th = PETSC_PI * i / nlat, ph = 2 * PETSC_PI * j / nlon, rr = r * (1 + noise * (Rand01(seed) - 0.5));
      double x[3] = {c[0] + rr * sin(th) * cos(ph), c[1] + rr * sin(th) * sin(ph), c[2] + rr * cos(th)};
      PetscCall(LmSurfaceAddPoint(s, x, NULL));
    }
  {
    double n[3] = {c[0], c[1], c[2] + r}, so[3] = {c[0], c[1], c[2] - r};
    PetscCall(LmSurfaceAddPoint(s, n, &north));
    PetscCall(LmSurfaceAddPoint(s, so, &south));
  }
#define V(i, j) (base + ((i) - 1) * nlon + ((j) % nlon))
  for (int j = 0; j < nlon; j++) {
    PetscCall(LmSurfaceAddTriangle(s, north, V(1, j), V(1, j + 1), tag, NULL));
    PetscCall(LmSurfaceAddTriangle(s, south, V(nlat - 1, j + 1), V(nlat - 1, j), tag, NULL));
  }
  for (int i = 1; i < nlat - 1; i++)
    for (int j = 0; j < nlon; j++) {
      PetscCall(LmSurfaceAddTriangle(s, V(i, j), V(i + 1, j), V(i + 1, j + 1), tag, NULL));
      PetscCall(LmSurfaceAddTriangle(s, V(i, j), V(i + 1, j + 1), V(i, j + 1), tag, NULL));
    }
#undef V
  PetscFunctionReturn(0);
}

static const double *P(LmSurface s, LmInt t, int k) { return &s->xyz[3 * (size_t)s->tri[3 * (size_t)t + k]]; }

/* independent ray-triangle test for the brute force (plane intersection + same-side tests) */
static int RefRay(const double o[3], const double d[3], const double *a, const double *b, const double *c, double *t)
{
  double e1[3], e2[3], n[3], w[3], x[3], nd, tt;
  LmSub3(b, a, e1);
  LmSub3(c, a, e2);
  LmCross3(e1, e2, n);
  nd = LmDot3(n, d);
  if (nd == 0) return 0;
  LmSub3(a, o, w);
  tt = LmDot3(n, w) / nd;
  for (int k = 0; k < 3; k++) x[k] = o[k] + tt * d[k];
  {
    const double *v[3] = {a, b, c};
    for (int i = 0; i < 3; i++) {
      double ed[3], xv[3], cr[3];
      LmSub3(v[(i + 1) % 3], v[i], ed);
      LmSub3(x, v[i], xv);
      LmCross3(ed, xv, cr);
      if (LmDot3(cr, n) < -1e-12 * LmDot3(n, n)) return 0;
    }
  }
  *t = tt;
  return 1;
}

/* floating-point reference for triangle pairs: 1 intersect, 0 apart, -1 ambiguous */
static int RefTriTri(const double *const a[3], const double *const b[3])
{
  double dmin = PETSC_MAX_REAL, q[3], bc[3];
  int    pierce = 0, amb = 0;
  for (int w = 0; w < 2; w++) {
    const double *const *x = w ? b : a, *const *y = w ? a : b;
    for (int i = 0; i < 3; i++) {
      double d[3], t;
      dmin = PetscMin(dmin, sqrt(LmClosestPointTriangle(x[i], y[0], y[1], y[2], q, bc)));
      LmSub3(x[(i + 1) % 3], x[i], d);
      if (RefRay(x[i], d, y[0], y[1], y[2], &t)) {
        if (t > 1e-9 && t < 1 - 1e-9) pierce = 1;
        else if (t > -1e-9 && t < 1 + 1e-9) amb = 1;
      }
    }
  }
  if (pierce) return 1;
  if (amb) return -1;
  if (dmin > 1e-6) return 0;
  return -1;
}

/* brute-force self-intersecting pairs (bounding-box prefilter), compared with the tree's list */
static PetscErrorCode BruteCompare(LmSurface s, LmInt *np_tree, LmInt *np_brute, PetscBool *same)
{
  LmInt  np, *pairs, nb = 0;
  double *loc, *bb;

  PetscFunctionBegin;
  PetscCall(LmSurfaceFindSelfIntersections(s, 0, &np, NULL, NULL));
  PetscCall(PetscMalloc1(2 * (size_t)np + 2, &pairs));
  PetscCall(PetscMalloc1(3 * (size_t)np + 3, &loc));
  PetscCall(LmSurfaceFindSelfIntersections(s, np, &np, pairs, loc));
  PetscCall(PetscMalloc1(6 * (size_t)s->ntri, &bb));
  for (LmInt i = 0; i < s->ntri; i++)
    for (int d = 0; d < 3; d++) {
      bb[6 * i + d]     = PetscMin(P(s, i, 0)[d], PetscMin(P(s, i, 1)[d], P(s, i, 2)[d]));
      bb[6 * i + 3 + d] = PetscMax(P(s, i, 0)[d], PetscMax(P(s, i, 1)[d], P(s, i, 2)[d]));
    }
  *same = PETSC_TRUE;
  for (LmInt i = 0; i < s->ntri; i++)
    for (LmInt j = i + 1; j < s->ntri; j++) {
      const double *X[3], *Y[3];
      if (bb[6 * i] > bb[6 * j + 3] || bb[6 * j] > bb[6 * i + 3] || bb[6 * i + 1] > bb[6 * j + 4] || bb[6 * j + 1] > bb[6 * i + 4] || bb[6 * i + 2] > bb[6 * j + 5] || bb[6 * j + 2] > bb[6 * i + 5]) continue;
      for (int k = 0; k < 3; k++) {
        X[k] = P(s, i, k);
        Y[k] = P(s, j, k);
      }
      if (LmTriTriIntersectAdjacent(X, &s->tri[3 * i], Y, &s->tri[3 * j])) {
        if (nb >= np || pairs[2 * nb] != i || pairs[2 * nb + 1] != j) *same = PETSC_FALSE;
        nb++;
      }
    }
  *same     = (PetscBool)(*same && nb == np);
  *np_tree  = np;
  *np_brute = nb;
  PetscCall(PetscFree(pairs));
  PetscCall(PetscFree(loc));
  PetscCall(PetscFree(bb));
  PetscFunctionReturn(0);
}

/* the boundary of a voxelised ball (radius r voxels): coplanar staircase faces, shared grid vertices */
static PetscErrorCode VoxelBall(LmSurface s, int r)
{
  int n = 2 * r + 3;
#define IN(i, j, k) ((i) >= 1 && (j) >= 1 && (k) >= 1 && (i) < n - 1 && (j) < n - 1 && (k) < n - 1 && ((i) - r - 1) * ((i) - r - 1) + ((j) - r - 1) * ((j) - r - 1) + ((k) - r - 1) * ((k) - r - 1) <= r * r)
#define G(i, j, k) ((LmInt)(((k) * (n + 1) + (j)) * (n + 1) + (i)))
  PetscFunctionBegin;
  for (int k = 0; k <= n; k++)
    for (int j = 0; j <= n; j++)
      for (int i = 0; i <= n; i++) {
        double x[3] = {i, j, 2.5 * k}; /* anisotropic, like a CT stack */
        PetscCall(LmSurfaceAddPoint(s, x, NULL));
      }
  for (int k = 0; k < n; k++)
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n; i++) {
        if (!IN(i, j, k)) continue;
        for (int d = 0; d < 3; d++)
          for (int sg = -1; sg <= 1; sg += 2) {
            int   o[3] = {i, j, k}, c[4][3], e1 = (d + 1) % 3, e2 = (d + 2) % 3;
            LmInt v[4];
            o[d] += sg;
            if (IN(o[0], o[1], o[2])) continue;
            for (int q = 0; q < 4; q++) {
              c[q][0] = i, c[q][1] = j, c[q][2] = k;
              c[q][d] += sg > 0;
            }
            c[1][e1]++;
            c[2][e1]++, c[2][e2]++;
            c[3][e2]++;
            for (int q = 0; q < 4; q++) v[q] = G(c[q][0], c[q][1], c[q][2]);
            if (sg > 0) {
              PetscCall(LmSurfaceAddTriangle(s, v[0], v[1], v[2], 1, NULL));
              PetscCall(LmSurfaceAddTriangle(s, v[0], v[2], v[3], 1, NULL));
            } else {
              PetscCall(LmSurfaceAddTriangle(s, v[0], v[2], v[1], 1, NULL));
              PetscCall(LmSurfaceAddTriangle(s, v[0], v[3], v[2], 1, NULL));
            }
          }
      }
#undef IN
#undef G
  PetscCall(LmSurfaceRemoveUnusedPoints(s, NULL));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  uint64_t   seed = 12345;
  LmSurface  s = NULL, u = NULL;
  LmAABBTree tree = NULL;
  PetscInt   bench = 0;

  LM_TEST_BEGIN(argc, argv);
  LM_TRY(PetscOptionsGetInt(NULL, NULL, "-aabb_bench", &bench, NULL));
  if (bench > 0) {
    int       nlon = (int)sqrt(bench / 2.0), nlat = (int)(bench / (2.0 * nlon)) + 1;
    double    c[3] = {0, 0, 0}, t0, t1, t2, t3, c0, c1, c2, c3, sum = 0;
    LmInt     np, nq = 100000, hits = 0;
    char      out[PETSC_MAX_PATH_LEN];
    PetscBool wr = PETSC_FALSE;
    LM_TRY(PetscOptionsGetString(NULL, NULL, "-aabb_bench_write", out, sizeof(out), &wr));
    LM_TRY(LmSurfaceCreate(&s));
    LM_TRY(Sphere(s, c, 1, nlon, nlat, 0.001, &seed, 1));
    if (wr) LM_TRY(LmSurfaceWrite(s, out));
    t0 = Now();
    c0 = Cpu();
    LM_TRY(LmAABBTreeCreate(s, &tree));
    t1 = Now() - t0;
    c1 = Cpu() - c0;
    LM_TRY(PetscPrintf(PETSC_COMM_SELF, "bench: %d triangles, tree build %.3f s (cpu %.3f s)\n", (int)s->ntri, t1, c1));
    /* closest points: nq points in [-1.5,1.5]^3 and nq points near the surface (radius 0.9..1.1), the
       same sequences as bench/geom_bench_vtk.py */
    for (int pass = 0; pass < 2; pass++) {
      sum = 0;
      t0  = Now();
      c0  = Cpu();
      for (LmInt q = 0; q < nq; q++) {
        double    u = (double)(((int64_t)q * 7919) % nq) / nq, v = (double)(((int64_t)q * 104729) % nq) / nq, w = (double)(((int64_t)q * 1299709) % nq) / nq, x[3];
        LmAABBHit h;
        if (pass == 0) x[0] = -1.5 + 3 * u, x[1] = -1.5 + 3 * v, x[2] = -1.5 + 3 * w;
        else {
          double th = PETSC_PI * u, ph = 2 * PETSC_PI * v, r = 0.9 + 0.2 * w;
          x[0] = r * sin(th) * cos(ph), x[1] = r * sin(th) * sin(ph), x[2] = r * cos(th);
        }
        LM_TRY(LmAABBTreeClosestPoint(tree, x, LM_AABB_ANY_TAG, 0, &h));
        sum += h.dist;
      }
      t3 = Now() - t0;
      c3 = Cpu() - c0;
      LM_TRY(PetscPrintf(PETSC_COMM_SELF, "bench: %d closest points %s: %.3f s (cpu %.3f s, %.2f us each, mean distance %.6f)\n", (int)nq, pass ? "near the surface" : "in the box", t3, c3, 1e6 * c3 / nq, sum / nq));
    }
    t0 = Now();
    c0 = Cpu();
    for (LmInt q = 0; q < nq; q++) {
      double    o[3] = {0.5 * (((int64_t)q * 7919) % nq) / nq - 0.25, 0.5 * (((int64_t)q * 104729) % nq) / nq - 0.25, 0}, d[3] = {cos(q * 0.001), sin(q * 0.001), 0.3};
      LmAABBHit h;
      LM_TRY(LmAABBTreeRayHit(tree, o, d, 0, PETSC_MAX_REAL, &h));
      hits += h.tri >= 0;
    }
    t3 = Now() - t0;
    c3 = Cpu() - c0;
    LM_TRY(PetscPrintf(PETSC_COMM_SELF, "bench: %d rays %.3f s (cpu %.3f s, %.2f us each), %d hits\n", (int)nq, t3, c3, 1e6 * c3 / nq, (int)hits));
    LM_TRY(LmAABBTreeDestroy(&tree));
    t0 = Now();
    c0 = Cpu();
    LM_TRY(LmSurfaceFindSelfIntersections(s, 0, &np, NULL, NULL));
    t2 = Now() - t0;
    c2 = Cpu() - c0;
    LM_TRY(PetscPrintf(PETSC_COMM_SELF, "bench: self-intersection check incl. tree build %.3f s (cpu %.3f s, %.2f Mtri/s), %d pairs\n", t2, c2, s->ntri / c2 / 1e6, (int)np));
    LM_EXPECT(np == 0 && hits == nq, "noisy sphere is not self-intersecting (%d pairs), every ray from inside hits it", (int)np);
    LM_TRY(LmSurfaceDestroy(&s));
    goto lm_test_end;
  }

  /* a noisy sphere plus a cloud of random small triangles, tags 1..3 */
  LM_TRY(LmSurfaceCreate(&s));
  {
    double c[3] = {0.1, -0.2, 0.3};
    LM_TRY(Sphere(s, c, 1.0, 60, 40, 0.05, &seed, 1));
    for (int i = 0; i < 3000; i++) {
      double x[3], y[3], z[3];
      LmInt  a, b, cc;
      for (int k = 0; k < 3; k++) {
        x[k] = 3 * Rand01(&seed) - 1.5;
        y[k] = x[k] + 0.1 * (Rand01(&seed) - 0.5);
        z[k] = x[k] + 0.1 * (Rand01(&seed) - 0.5);
      }
      LM_TRY(LmSurfaceAddPoint(s, x, &a));
      LM_TRY(LmSurfaceAddPoint(s, y, &b));
      LM_TRY(LmSurfaceAddPoint(s, z, &cc));
      LM_TRY(LmSurfaceAddTriangle(s, a, b, cc, 2 + (i % 2), NULL));
    }
  }
  LM_TRY(LmAABBTreeCreate(s, &tree));
  LM_EXPECT(tree->nnodes > 0 && tree->nnodes <= 2 * s->ntri - 1, "node count %d for %d triangles", (int)tree->nnodes, (int)s->ntri);

  /* closest point vs brute force, any tag / one tag / with a max distance */
  {
    int bad = 0, badtag = 0, badmax = 0, badbary = 0;
    for (int q = 0; q < 300; q++) {
      double    x[3] = {4 * Rand01(&seed) - 2, 4 * Rand01(&seed) - 2, 4 * Rand01(&seed) - 2}, best = PETSC_MAX_REAL, bestt = PETSC_MAX_REAL, qq[3], bc[3];
      LmInt     tag = 1 + q % 3;
      LmAABBHit h, ht, hm;
      for (LmInt t = 0; t < s->ntri; t++) {
        double d = sqrt(LmClosestPointTriangle(x, P(s, t, 0), P(s, t, 1), P(s, t, 2), qq, bc));
        best     = PetscMin(best, d);
        if (s->tag[t] == tag) bestt = PetscMin(bestt, d);
      }
      LM_TRY(LmAABBTreeClosestPoint(tree, x, LM_AABB_ANY_TAG, 0, &h));
      LM_TRY(LmAABBTreeClosestPoint(tree, x, tag, 0, &ht));
      bad += h.tri < 0 || h.dist != best;
      badtag += ht.tri < 0 || ht.dist != bestt || s->tag[ht.tri] != tag;
      if (h.tri >= 0) { /* bary reproduces the point, and the point is on the triangle */
        double y[3], e = 0;
        for (int k = 0; k < 3; k++) y[k] = h.bary[0] * P(s, h.tri, 0)[k] + h.bary[1] * P(s, h.tri, 1)[k] + h.bary[2] * P(s, h.tri, 2)[k];
        e = LmDist3(y, h.x);
        badbary += e > 1e-12 || h.bary[0] < -1e-12 || h.bary[1] < -1e-12 || h.bary[2] < -1e-12 || fabs(LmDist3(x, h.x) - h.dist) > 1e-12;
      }
      LM_TRY(LmAABBTreeClosestPoint(tree, x, LM_AABB_ANY_TAG, 0.5 * best, &hm));
      badmax += hm.tri != -1;
      LM_TRY(LmAABBTreeClosestPoint(tree, x, LM_AABB_ANY_TAG, 1.01 * best, &hm));
      badmax += hm.tri < 0 || hm.dist != best;
    }
    LM_EXPECT(bad == 0, "closest point differs from brute force in %d of 300 queries", bad);
    LM_EXPECT(badtag == 0, "tagged closest point differs from brute force in %d of 300 queries", badtag);
    LM_EXPECT(badmax == 0, "max-distance queries wrong in %d cases", badmax);
    LM_EXPECT(badbary == 0, "barycentric coordinates inconsistent in %d cases", badbary);
  }

  /* rays from inside the sphere and random segments, vs brute force */
  {
    int bad = 0, hits = 0;
    for (int q = 0; q < 300; q++) {
      double    o[3] = {0.6 * Rand01(&seed) - 0.3, 0.6 * Rand01(&seed) - 0.3, 0.6 * Rand01(&seed) - 0.3}, d[3], best = PETSC_MAX_REAL, tmax;
      LmInt     bt = -1;
      LmAABBHit h;
      for (int k = 0; k < 3; k++) d[k] = 2 * Rand01(&seed) - 1;
      tmax = q % 2 ? PETSC_MAX_REAL : 0.4; /* odd: rays, even: short segments */
      for (LmInt t = 0; t < s->ntri; t++) {
        double tt;
        if (RefRay(o, d, P(s, t, 0), P(s, t, 1), P(s, t, 2), &tt) && tt >= 0 && tt <= tmax && tt < best) {
          best = tt;
          bt   = t;
        }
      }
      LM_TRY(LmAABBTreeRayHit(tree, o, d, 0, tmax, &h));
      if (bt < 0) bad += h.tri != -1;
      else {
        hits++;
        bad += h.tri < 0 || fabs(h.dist - best) > 1e-9 * (1 + best);
        if (h.tri >= 0) {
          double y[3];
          for (int k = 0; k < 3; k++) y[k] = h.bary[0] * P(s, h.tri, 0)[k] + h.bary[1] * P(s, h.tri, 1)[k] + h.bary[2] * P(s, h.tri, 2)[k];
          bad += LmDist3(y, h.x) > 1e-9;
        }
      }
    }
    LM_EXPECT(bad == 0 && hits > 150, "ray/segment first hits differ from brute force in %d queries (%d hits)", bad, hits);
  }

  /* boxes vs brute force */
  {
    int bad = 0, total = 0, badexact = 0;
    for (int q = 0; q < 200; q++) {
      double box[6];
      LmInt  n, *list, ne, *liste, cnt = 0, k = 0;
      for (int d = 0; d < 3; d++) {
        double a = 3 * Rand01(&seed) - 1.5, w = 0.3 * Rand01(&seed);
        box[d]     = a;
        box[d + 3] = a + w;
      }
      LM_TRY(LmAABBTreeBoxList(tree, box, PETSC_FALSE, &n, &list));
      LM_TRY(LmAABBTreeBoxList(tree, box, PETSC_TRUE, &ne, &liste));
      for (LmInt t = 0; t < s->ntri; t++) {
        int in = 1;
        for (int d = 0; d < 3; d++) {
          double mn = PetscMin(P(s, t, 0)[d], PetscMin(P(s, t, 1)[d], P(s, t, 2)[d])), mx = PetscMax(P(s, t, 0)[d], PetscMax(P(s, t, 1)[d], P(s, t, 2)[d]));
          if (mn > box[d + 3] || mx < box[d]) in = 0;
        }
        if (in) {
          bad += cnt >= n || list[cnt] != t;
          cnt++;
        }
        /* a triangle with a sample point inside the box must be in the exact list */
        {
          int samp = 0;
          for (int i = 0; i <= 8 && !samp; i++)
            for (int j = 0; i + j <= 8 && !samp; j++) {
              double y[3], in2 = 1;
              for (int d = 0; d < 3; d++) {
                y[d] = P(s, t, 0)[d] + i / 8.0 * (P(s, t, 1)[d] - P(s, t, 0)[d]) + j / 8.0 * (P(s, t, 2)[d] - P(s, t, 0)[d]);
                if (y[d] < box[d] || y[d] > box[d + 3]) in2 = 0;
              }
              samp = in2 != 0;
            }
          if (samp) {
            while (k < ne && liste[k] < t) k++;
            badexact += k >= ne || liste[k] != t;
          }
        }
      }
      bad += cnt != n;
      total += n;
      badexact += ne > n;
      PetscFree(list);
      PetscFree(liste);
    }
    LM_EXPECT(bad == 0 && total > 0, "box query lists differ from brute force (%d differences, %d found)", bad, (int)total);
    LM_EXPECT(badexact == 0, "exact box query misses triangles meeting the box (%d)", badexact);
    {
      double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0}, box[6] = {0.8, 0.8, -0.1, 0.9, 0.9, 0.1};
      LmInt  n, *list;
      LM_TRY(LmSurfaceCreate(&u));
      LM_TRY(LmSurfaceAddPoint(u, a, NULL));
      LM_TRY(LmSurfaceAddPoint(u, b, NULL));
      LM_TRY(LmSurfaceAddPoint(u, c, NULL));
      LM_TRY(LmSurfaceAddTriangle(u, 0, 1, 2, 1, NULL));
      LM_TRY(LmAABBTreeDestroy(&tree));
      LM_TRY(LmAABBTreeCreate(u, &tree));
      LM_TRY(LmAABBTreeBoxList(tree, box, PETSC_FALSE, &n, &list));
      LM_EXPECT(n == 1, "bounding boxes overlap");
      PetscFree(list);
      LM_TRY(LmAABBTreeBoxList(tree, box, PETSC_TRUE, &n, &list));
      LM_EXPECT(n == 0, "exact test: triangle misses the box corner");
      PetscFree(list);
      box[0] = box[1] = 0.45;
      box[3] = box[4] = 0.52;
      LM_TRY(LmAABBTreeBoxList(tree, box, PETSC_TRUE, &n, &list));
      LM_EXPECT(n == 1, "exact test: hypotenuse crosses the box");
      PetscFree(list);
      LM_TRY(LmSurfaceDestroy(&u));
    }
  }
  LM_TRY(LmAABBTreeDestroy(&tree));

  /* refit after moving the points (a stretch and a shear) and retagging */
  {
    int bad = 0;
    LM_TRY(LmAABBTreeCreate(s, &tree));
    for (LmInt i = 0; i < s->np; i++) {
      s->xyz[3 * i] = 1.7 * s->xyz[3 * i] + 0.4 * s->xyz[3 * i + 2];
      s->xyz[3 * i + 1] -= 0.3;
    }
    for (LmInt t = 0; t < s->ntri; t++) s->tag[t] = 5 + (t % 2);
    LM_TRY(LmAABBTreeRefit(tree));
    for (int q = 0; q < 100; q++) {
      double    x[3] = {5 * Rand01(&seed) - 2.5, 4 * Rand01(&seed) - 2, 4 * Rand01(&seed) - 2}, best = PETSC_MAX_REAL, qq[3], bc[3];
      LmAABBHit h;
      for (LmInt t = 0; t < s->ntri; t++)
        if (s->tag[t] == 6) best = PetscMin(best, sqrt(LmClosestPointTriangle(x, P(s, t, 0), P(s, t, 1), P(s, t, 2), qq, bc)));
      LM_TRY(LmAABBTreeClosestPoint(tree, x, 6, 0, &h));
      bad += h.tri < 0 || h.dist != best;
    }
    LM_EXPECT(bad == 0, "refitted tree: %d of 100 tagged closest points differ from brute force", bad);
    LM_TRY(LmAABBTreeDestroy(&tree));
  }

  /* known triangle-triangle configurations */
  {
    double A0[3] = {0, 0, 0}, A1[3] = {2, 0, 0}, A2[3] = {0, 2, 0};
    const double *A[3] = {A0, A1, A2};
    struct {
      double    b[3][3];
      PetscBool expect;
      const char *what;
    } cs[] = {
      {{{0.5, 0.5, -1}, {0.5, 0.5, 1}, {1.5, 1.5, 1}}, PETSC_TRUE, "crossing through the interior"},
      {{{0.5, 0.5, 0.1}, {0.5, 0.5, 1}, {1.5, 1.5, 1}}, PETSC_FALSE, "above, apart"},
      {{{0.5, 0.5, 0}, {0.5, 0.5, 1}, {1.5, 1.5, 1}}, PETSC_TRUE, "vertex touching the face"},
      {{{2, 0, 0}, {3, 0, 1}, {3, 1, 0}}, PETSC_TRUE, "touching at a vertex"},
      {{{1, 1, -1}, {1, 1, 1}, {3, 3, 0}}, PETSC_TRUE, "edge through the hypotenuse"},
      {{{1.0000001, 1, -1}, {1.0000001, 1, 1}, {3, 3, 0}}, PETSC_FALSE, "edge just beyond the hypotenuse"},
      {{{0.5, 0.5, 0}, {1.5, 0.2, 0}, {0.2, 1.5, 0}}, PETSC_TRUE, "coplanar, inside"},
      {{{1.5, 1.5, 0}, {3, 1.5, 0}, {1.5, 3, 0}}, PETSC_FALSE, "coplanar, apart"},
      {{{1, 1, 0}, {3, 1.5, 0}, {1.5, 3, 0}}, PETSC_TRUE, "coplanar, touching at the hypotenuse"},
      {{{-1, 0.5, 0}, {3, 0.5, 0}, {1, 5, 0}}, PETSC_TRUE, "coplanar, crossing edges"},
      {{{0.5, 0.5, 0x1p-60}, {0.5, 0.5, 1}, {1.5, 1.5, 1}}, PETSC_FALSE, "vertex 2^-60 above the face"},
      {{{0.5, 0.5, -0x1p-60}, {0.5, 0.5, 1}, {1.5, 1.5, 1}}, PETSC_TRUE, "vertex 2^-60 below the face"},
    };
    for (size_t i = 0; i < sizeof(cs) / sizeof(cs[0]); i++) {
      const double *B[3] = {cs[i].b[0], cs[i].b[1], cs[i].b[2]}, *Bp[3] = {cs[i].b[2], cs[i].b[0], cs[i].b[1]}, *Br[3] = {cs[i].b[1], cs[i].b[0], cs[i].b[2]};
      PetscBool     r = LmTriTriIntersect(A, B);
      LM_EXPECT(r == cs[i].expect, "tri-tri %s: got %d", cs[i].what, (int)r);
      LM_EXPECT(LmTriTriIntersect(B, A) == r && LmTriTriIntersect(A, Bp) == r && LmTriTriIntersect(Br, A) == r, "tri-tri %s: symmetric under swaps", cs[i].what);
    }
    /* degenerate triangle (a needle) crossing A */
    {
      double        n0[3] = {1, 0.5, -1}, n1[3] = {1, 0.5, 1}, n2[3] = {1, 0.5, 3};
      const double *N[3] = {n0, n1, n2};
      LM_EXPECT(LmTriTriIntersect(A, N) && LmTriTriIntersect(N, A), "needle through the face");
      n0[2] = 0.5;
      LM_EXPECT(!LmTriTriIntersect(A, N), "needle above the face");
    }
    /* adjacent variants */
    {
      double        c1[3] = {1, 1, 1}, c3[3] = {0.5, 0.5, 0}, c4[3] = {-1, -1, 0}, c5[3] = {0.3, 0.3, 1}, c6[3] = {0.3, 0.3, -1};
      const double *B1[3] = {A1, A0, c1}, *B2[3] = {A1, A0, c3}, *B3[3] = {A1, A0, c4};
      LmInt         ia[3] = {0, 1, 2}, ib[3] = {1, 0, 5};
      LM_EXPECT(!LmTriTriIntersectAdjacent(A, ia, B1, ib), "shared edge, folded out of plane: no intersection");
      ib[2] = 6;
      LM_EXPECT(LmTriTriIntersectAdjacent(A, ia, B2, ib), "shared edge, coplanar folded back over: intersection");
      LM_EXPECT(!LmTriTriIntersectAdjacent(A, ia, B3, ib), "shared edge, coplanar flat: no intersection");
      LM_EXPECT(LmTriTriIntersect(A, B1), "the plain test sees the shared edge");
      {
        const double *V1[3] = {A0, c5, c6}, *V2[3] = {A0, c1, c5};
        LmInt         iv[3] = {0, 7, 8};
        LM_EXPECT(LmTriTriIntersectAdjacent(A, ia, V1, iv), "shared vertex, crossing the face: intersection");
        LM_EXPECT(!LmTriTriIntersectAdjacent(A, ia, V2, iv), "shared vertex, above: no intersection");
      }
      LM_EXPECT(LmTriTriIntersectAdjacent(A, ia, A, ia), "duplicate triangle intersects");
    }
    /* coplanar triangles sharing one vertex (the wedge test) against the edge-versus-triangle rule,
       on small integer grids in a tilted plane x + 2y + 3z = 0, so that collinear and touching cases abound */
    {
      int bad = 0, yes = 0, no = 0;
      for (int q = 0; q < 20000; q++) {
        double        P6[5][3];
        LmInt         ia[3] = {0, 1, 2}, ib[3] = {0, 3, 4};
        const double *X[3] = {P6[0], P6[1], P6[2]}, *Y[3] = {P6[0], P6[3], P6[4]};
        PetscBool     r, ref;
        for (int i = 0; i < 5; i++) {
          double u = floor(7 * Rand01(&seed)) - 3, w = floor(7 * Rand01(&seed)) - 3;
          P6[i][0] = 3 * u + 2 * w;
          P6[i][1] = -3 * u - w;
          P6[i][2] = u; /* x + 2y + 3z = 3u + 2w - 6u - 2w + 3u = 0 */
          if (i == 0) P6[i][0] = P6[i][1] = P6[i][2] = 0;
        }
        if (q % 2) { /* sometimes the second triangle's vertex order is reversed */
          Y[1] = P6[4];
          Y[2] = P6[3];
        }
        r   = LmTriTriIntersectAdjacent(X, ia, Y, ib);
        ref = (LmSegmentTriangleIntersect(X[1], X[2], Y[0], Y[1], Y[2]) || LmSegmentTriangleIntersect(Y[1], Y[2], X[0], X[1], X[2])) ? PETSC_TRUE : PETSC_FALSE;
        bad += r != ref;
        yes += ref;
        no += !ref;
      }
      LM_EXPECT(bad == 0 && yes > 1000 && no > 1000, "coplanar shared-vertex pairs: %d of 20000 differ from the edge rule (%d meet, %d apart)", bad, yes, no);
    }
    /* random pairs vs a floating-point reference where it is unambiguous */
    {
      int bad = 0, decided = 0, yes = 0;
      for (int q = 0; q < 20000; q++) {
        double        v[6][3];
        const double *X[3] = {v[0], v[1], v[2]}, *Y[3] = {v[3], v[4], v[5]};
        int           ref;
        for (int i = 0; i < 6; i++)
          for (int k = 0; k < 3; k++) v[i][k] = Rand01(&seed) + (i >= 3 ? 0.3 : 0);
        ref = RefTriTri(X, Y);
        if (ref < 0) continue;
        decided++;
        yes += ref;
        bad += (int)LmTriTriIntersect(X, Y) != ref;
      }
      LM_EXPECT(bad == 0 && decided > 15000 && yes > 1000, "random tri-tri: %d of %d disagree with the reference (%d intersecting)", bad, decided, yes);
    }
  }

  /* self-intersections: a clean sphere has none; two overlapping spheres in one surface match brute force */
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TRY(LmSurfaceCreate(&s));
  {
    double c1[3] = {0, 0, 0}, c2[3] = {0.7, 0.1, 0.05};
    LmInt  np, *pairs, nb = 0, match = 1;
    double *loc;
    LM_TRY(Sphere(s, c1, 1.0, 40, 30, 0.02, &seed, 1));
    LM_TRY(LmSurfaceFindSelfIntersections(s, 0, &np, NULL, NULL));
    LM_EXPECT(np == 0, "closed noisy sphere: %d self-intersections", (int)np);
    LM_TRY(Sphere(s, c2, 0.8, 30, 20, 0.02, &seed, 1));
    LM_TRY(PetscMalloc1(2 * s->ntri, &pairs));
    LM_TRY(PetscMalloc1(3 * s->ntri, &loc));
    LM_TRY(LmSurfaceFindSelfIntersections(s, s->ntri, &np, pairs, loc));
    for (LmInt i = 0; i < s->ntri; i++)
      for (LmInt j = i + 1; j < s->ntri; j++) {
        const double *X[3] = {P(s, i, 0), P(s, i, 1), P(s, i, 2)}, *Y[3] = {P(s, j, 0), P(s, j, 1), P(s, j, 2)};
        int           apart = 0;
        for (int d = 0; d < 3; d++)
          apart |= PetscMax(X[0][d], PetscMax(X[1][d], X[2][d])) < PetscMin(Y[0][d], PetscMin(Y[1][d], Y[2][d])) || PetscMax(Y[0][d], PetscMax(Y[1][d], Y[2][d])) < PetscMin(X[0][d], PetscMin(X[1][d], X[2][d]));
        if (!apart && LmTriTriIntersectAdjacent(X, &s->tri[3 * i], Y, &s->tri[3 * j])) {
          match &= nb < np && pairs[2 * nb] == i && pairs[2 * nb + 1] == j;
          nb++;
        }
      }
    LM_EXPECT(np > 50 && np == nb && match, "two spheres: tree found %d pairs, brute force %d (same list: %d)", (int)np, (int)nb, (int)match);
    {
      /* locations lie near both spheres (on the intersection circle) */
      int far = 0;
      for (LmInt k = 0; k < np; k++) far += fabs(LmDist3(&loc[3 * k], c1) - 1.0) > 0.08 || fabs(LmDist3(&loc[3 * k], c2) - 0.8) > 0.08;
      LM_EXPECT(far == 0, "%d locations off the intersection curve", far);
    }
    /* truncated output still counts every pair */
    {
      LmInt np2;
      LM_TRY(LmSurfaceFindSelfIntersections(s, 5, &np2, pairs, loc));
      LM_EXPECT(np2 == np, "truncated run reports the full count %d (got %d)", (int)np, (int)np2);
    }
    LM_TRY(PetscFree(pairs));
    LM_TRY(PetscFree(loc));
  }
  /* a sphere with one vertex pushed through to the other side: pairs around it */
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TRY(LmSurfaceCreate(&s));
  {
    double c[3] = {0, 0, 0}, loc[3 * 64];
    LmInt  np, pairs[2 * 64], v = -1;
    LM_TRY(Sphere(s, c, 1.0, 40, 30, 0.0, &seed, 1));
    for (LmInt i = 0; i < s->np; i++)
      if (fabs(s->xyz[3 * i + 2]) < 1e-9 && s->xyz[3 * i] > 0.999) v = i;
    LM_EXPECT(v >= 0, "equator vertex found");
    if (v >= 0) {
      s->xyz[3 * v] = -1.3; /* through the far side at (-1, 0, 0) */
      LM_TRY(LmSurfaceFindSelfIntersections(s, 64, &np, pairs, loc));
      LM_EXPECT(np > 0, "pushed-through vertex: %d pairs", (int)np);
      {
        int nearfar = 0;
        for (LmInt k = 0; k < PetscMin(np, 64); k++) nearfar += loc[3 * k] < -0.9;
        LM_EXPECT(nearfar > 0, "a location at the far side where the spike exits");
      }
    }
  }
  /* staircase surface (coplanar neighbours everywhere): clean, then with a vertex pushed inwards
     through the opposite wall; tree vs brute force */
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TRY(LmSurfaceCreate(&s));
  {
    LmInt             nt, nb;
    PetscBool         same;
    LmSurfaceTopology top;
    LM_TRY(VoxelBall(s, 6));
    LM_TRY(LmSurfaceComputeTopology(s, &top));
    LM_EXPECT(top.nboundary_edges == 0 && top.volume > 0, "voxel ball is closed (%d boundary edges), volume %g", (int)top.nboundary_edges, top.volume);
    LM_TRY(BruteCompare(s, &nt, &nb, &same));
    LM_EXPECT(nt == 0 && nb == 0, "voxel ball: %d / %d self-intersections", (int)nt, (int)nb);
    {
      /* inside test vs the voxel set; rays from points on the staircase planes hit edges often */
      int bad = 0, nin = 0, onface = 1;
      LM_TRY(LmAABBTreeCreate(s, &tree));
      for (int q = 0; q < 2000; q++) {
        const int r = 6, n = 2 * r + 3;
        double    x[3] = {n * Rand01(&seed), n * Rand01(&seed), 2.5 * n * Rand01(&seed)};
        int       i = (int)floor(x[0]), j = (int)floor(x[1]), k = (int)floor(x[2] / 2.5), in;
        PetscBool got;
        if (q % 4 == 0) x[1] = j; /* on a grid plane: exact degeneracies */
        in = i >= 1 && j >= 1 && k >= 1 && i < n - 1 && j < n - 1 && k < n - 1 && (i - r - 1) * (i - r - 1) + (j - r - 1) * (j - r - 1) + (k - r - 1) * (k - r - 1) <= r * r;
        if (q % 4 == 0) {
          int in2 = j - 1 >= 1 && i >= 1 && k >= 1 && i < n - 1 && j - 1 < n - 1 && k < n - 1 && (i - r - 1) * (i - r - 1) + (j - 1 - r - 1) * (j - 1 - r - 1) + (k - r - 1) * (k - r - 1) <= r * r;
          if (in != in2) in = 1; /* on the surface: counts as inside */
        }
        LM_TRY(LmAABBTreePointInside(tree, x, &got));
        bad += (int)got != in;
        nin += in;
      }
      {
        double    x[3] = {s->xyz[0], s->xyz[1], s->xyz[2]};
        PetscBool got;
        LM_TRY(LmAABBTreePointInside(tree, x, &got));
        onface = got;
      }
      LM_EXPECT(bad == 0 && nin > 200 && onface, "point-in-voxel-ball: %d of 2000 wrong (%d inside), vertex counted inside %d", bad, nin, onface);
      LM_TRY(LmAABBTreeDestroy(&tree));
    }
    {
      LmInt  v = 0;
      double best = -PETSC_MAX_REAL;
      for (LmInt i = 0; i < s->np; i++)
        if (s->xyz[3 * i] > best) best = s->xyz[3 * i], v = i;
      s->xyz[3 * v] -= 20; /* through the far wall */
    }
    LM_TRY(BruteCompare(s, &nt, &nb, &same));
    LM_EXPECT(nt > 0 && same, "voxel ball with a spike: tree %d pairs, brute force %d, same list %d", (int)nt, (int)nb, (int)same);
  }
  /* real anatomy: tree vs brute force */
  {
    const char *f = LmTestSharedCase("carotid_bifurcation/bifurcation.stl");
    LmInt       nt, nb;
    PetscBool   same;
    LM_TRY(LmSurfaceDestroy(&s));
    LM_TRY(LmSurfaceRead(f, &s));
    LM_TRY(BruteCompare(s, &nt, &nb, &same));
    LM_EXPECT(same, "%s: tree %d pairs, brute force %d", f, (int)nt, (int)nb);
    LM_TRY(PetscPrintf(PETSC_COMM_SELF, "%s: %d triangles, %d self-intersecting pairs (brute force agrees: %d)\n", f, (int)s->ntri, (int)nt, (int)same));
  }
  /* moderate size timing (the 2M-triangle figure comes from -aabb_bench 2000000) */
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TRY(LmSurfaceCreate(&s));
  {
    double c[3] = {0, 0, 0}, t0;
    LmInt  np;
    LM_TRY(Sphere(s, c, 1.0, 300, 334, 0.001, &seed, 1));
    t0 = Now();
    LM_TRY(LmSurfaceFindSelfIntersections(s, 0, &np, NULL, NULL));
    LM_TRY(PetscPrintf(PETSC_COMM_SELF, "self-intersection check of %d triangles: %.3f s, %d pairs\n", (int)s->ntri, Now() - t0, (int)np));
    LM_EXPECT(np == 0, "fine sphere: %d pairs", (int)np);
  }
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TEST_END();
}
