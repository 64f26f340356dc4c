/* remesh self-intersection guard (guard.c) and its use by the optimiser (optimise.c):
 *  1. two parallel sheets 0.3 apart facing each other: moving a vertex of one through the other, or
 *     a flip / new triangle that reaches it, is refused; a harmless move is admitted; after a vertex
 *     of the other sheet moved (its boxes in the snapshot tree enlarged in place, no rebuild) a move
 *     that meets only its new position is still refused; a triangle added after the snapshot (the
 *     list) is found too.
 *  2. the regression of issue 3: the spacing-1.0 aortic-arch phantom, repaired with caps and remeshed
 *     with the radius-relative size field (0.4 r) at 1500 triangles -- the setting of `lumen mesh` that
 *     gave a surface with 3 intersecting triangle pairs near the branches (kappa_min 0.12) which the
 *     volume stage rejected -- now has none (exact test of every pair, LmSurfaceFindSelfIntersections),
 *     and is a closed 2-manifold with every cap tag kept. */
#include "remeshimpl.h"
#include "lmphantom.h"
#include "lmrepair.h"
#include "lmtest.h"

/* an n x n grid of unit spacing / n on [0,1]^2 at height z, facing up (+z) or down */
static PetscErrorCode sheet(LmSurface s, LmInt n, double z, PetscBool up, LmInt *base)
{
  PetscFunctionBegin;
  *base = s->np;
  for (LmInt j = 0; j <= n; j++)
    for (LmInt i = 0; i <= n; i++) {
      double x[3] = {(double)i / n, (double)j / n, z};
      PetscCall(LmSurfaceAddPoint(s, x, NULL));
    }
  for (LmInt j = 0; j < n; j++)
    for (LmInt i = 0; i < n; i++) {
      LmInt a = *base + j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      if (up) {
        PetscCall(LmSurfaceAddTriangle(s, a, b, c, 1, NULL));
        PetscCall(LmSurfaceAddTriangle(s, a, c, d, 1, NULL));
      } else {
        PetscCall(LmSurfaceAddTriangle(s, a, c, b, 1, NULL));
        PetscCall(LmSurfaceAddTriangle(s, a, d, c, 1, NULL));
      }
    }
  PetscFunctionReturn(0);
}

/* would moving vertex v of s to x be admitted? (its ring replaced) */
static PetscErrorCode try_move(LmGuard *g, LmSurface s, LmInt v, const double x[3], PetscBool *clear)
{
  LmInt         tv[3 * 64], ex[64], n = 0;
  const double *P[3 * 64];

  PetscFunctionBegin;
  for (LmInt t = 0; t < s->ntri && n < 64; t++) {
    const LmInt *w = s->tri + 3 * t;
    if (w[0] != v && w[1] != v && w[2] != v) continue;
    ex[n] = t;
    for (int k = 0; k < 3; k++) {
      tv[3 * n + k] = w[k];
      P[3 * n + k]  = w[k] == v ? x : s->xyz + 3 * w[k];
    }
    n++;
  }
  PetscCall(LmGuardClear(g, s, n, tv, P, n, ex, clear));
  PetscFunctionReturn(0);
}

static PetscErrorCode commit_move(LmGuard *g, LmSurface s, LmInt v, const double x[3])
{
  PetscFunctionBegin;
  for (int i = 0; i < 3; i++) s->xyz[3 * v + i] = x[i];
  PetscCall(LmGuardPoint(g, s, v));
  for (LmInt t = 0; t < s->ntri; t++) {
    const LmInt *w = s->tri + 3 * t;
    if (w[0] == v || w[1] == v || w[2] == v) PetscCall(LmGuardTouch(g, s, t));
  }
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  LM_TEST_BEGIN(argc, argv);
  { /* 1. the guard on two facing sheets */
    LmSurface s;
    LmGuard   g = {0};
    LmInt     lo, hi, n = 8;
    PetscBool clear;
    LM_TRY(LmSurfaceCreate(&s));
    LM_TRY(sheet(s, n, 0.0, PETSC_TRUE, &lo));
    LM_TRY(sheet(s, n, 0.3, PETSC_FALSE, &hi));
    LM_TRY(LmGuardRebuild(&g, s));
    LmInt  v  = lo + 4 * (n + 1) + 4, w = hi + 4 * (n + 1) + 4; /* the centres */
    double up[3] = {0.5, 0.5, 0.5}, small[3] = {0.52, 0.5, 0.1}, side[3] = {0.5, 0.5, 0.0};
    LM_TRY(try_move(&g, s, v, up, &clear));
    LM_EXPECT(!clear, "a vertex moved through the facing sheet is refused");
    LM_TRY(try_move(&g, s, v, small, &clear));
    LM_EXPECT(clear, "a move that keeps the sheets apart is admitted");
    /* move the upper sheet's centre down to z = 0.05 over (0.5, 0.5) + 0.25 in x: stale boxes would miss it */
    double wdown[3] = {0.75, 0.5, 0.05};
    LM_TRY(try_move(&g, s, w, wdown, &clear));
    LM_EXPECT(clear, "the upper sheet's vertex may come down to 0.05 (nothing below it moved)");
    LM_TRY(commit_move(&g, s, w, wdown));
    double v2[3] = {0.75, 0.5, 0.1};
    LmInt  vr = lo + 4 * (n + 1) + 6; /* the lower vertex at (0.75, 0.5, 0) */
    LM_TRY(try_move(&g, s, vr, v2, &clear));
    LM_EXPECT(!clear, "a move that meets only the new position of a moved triangle is refused (enlarged boxes)");
    LM_TRY(try_move(&g, s, v, side, &clear));
    LM_EXPECT(clear, "the lower centre staying in its plane is admitted");
    /* a triangle added after the snapshot, between the sheets: found through the list */
    {
      double p[3][3] = {{0.1, 0.1, 0.15}, {0.3, 0.1, 0.15}, {0.1, 0.3, 0.15}};
      LmInt  ids[3], t;
      for (int k = 0; k < 3; k++) LM_TRY(LmSurfaceAddPoint(s, p[k], &ids[k]));
      LM_TRY(LmSurfaceAddTriangle(s, ids[0], ids[1], ids[2], 1, &t));
      for (int k = 0; k < 3; k++) LM_TRY(LmGuardPoint(&g, s, ids[k]));
      LM_TRY(LmGuardTouch(&g, s, t));
      LmInt  u  = lo + 1 * (n + 1) + 1; /* (0.125, 0.125, 0) */
      double uu[3] = {0.125, 0.125, 0.2};
      LM_TRY(try_move(&g, s, u, uu, &clear));
      LM_EXPECT(!clear, "a move through a triangle added after the snapshot is refused");
    }
    LM_EXPECT(g.nrebuild == 1, "no snapshot retaken (%d)", (int)g.nrebuild);
    LM_TRY(LmGuardFree(&g));
    LM_TRY(LmSurfaceDestroy(&s));
  }
  { /* 2. the arch phantom at 1500 triangles with radius grading (lumen mesh's default sizing) */
    LmPhantomOptions  o;
    LmSurface         s = NULL, out = NULL;
    LmRepair          rp;
    LmRemesh          rm;
    LmRemeshReport    rep;
    LmSurfaceTopology topo;
    LmInt             nx = -1, ntags = 0, seen[64] = {0};
    LM_TRY(LmPhantomOptionsDefault(LM_PHANTOM_ARCH, &o));
    o.spacing = 1.0;
    LM_TRY(LmPhantomGenerate(&o, &s, NULL));
    for (LmInt i = 0; i < 3 * s->np; i++) s->xyz[i] = (double)(float)s->xyz[i]; /* as written to STL */
    LM_TRY(PetscOptionsSetValue(NULL, "-repair_cap", "1"));
    LM_TRY(LmRepairCreate(&rp));
    LM_TRY(LmRepairSetFromOptions(rp));
    LM_TRY(LmRepairApply(rp, s));
    LM_TRY(LmRepairDestroy(&rp));
    LM_TRY(PetscOptionsSetValue(NULL, "-remesh_size_radius", "0.4"));
    LM_TRY(PetscOptionsSetValue(NULL, "-remesh_triangles", "1500"));
    LM_TRY(LmRemeshCreate(PETSC_COMM_SELF, &rm));
    LM_TRY(LmRemeshSetFromOptions(rm));
    LM_TRY(LmRemeshApply(rm, s, &out));
    LM_TRY(LmRemeshGetReport(rm, &rep));
    LM_TRY(LmRemeshDestroy(&rm));
    LM_TRY(LmSurfaceFindSelfIntersections(out, 0, &nx, NULL, NULL));
    LM_EXPECT(nx == 0, "arch phantom, 0.4 r at 1500 triangles: %d self-intersecting pairs (kappa min %.3f mean %.3f, %d triangles)", (int)nx, rep.kappa_min, rep.kappa_mean, (int)out->ntri);
    LM_TRY(LmSurfaceComputeTopology(out, &topo));
    LM_EXPECT(topo.nboundary_edges == 0 && topo.nnonmanifold_edges == 0 && topo.ncomponents == 1, "closed 2-manifold (%d boundary, %d non-manifold edges, %d components)", (int)topo.nboundary_edges, (int)topo.nnonmanifold_edges, (int)topo.ncomponents);
    for (LmInt t = 0; t < out->ntri; t++)
      if (out->tag[t] >= 0 && out->tag[t] < 64 && !seen[out->tag[t]]++) ntags++;
    LM_EXPECT(ntags == 6, "wall and 5 caps kept: %d tags", (int)ntags);
    LM_EXPECT(PetscAbsReal(out->ntri / 1500.0 - 1) <= 0.1, "%d triangles for 1500", (int)out->ntri);
    LM_TRY(LmSurfaceDestroy(&out));
    LM_TRY(LmSurfaceDestroy(&s));
  }
  LM_TEST_END();
}
