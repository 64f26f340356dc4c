/* Adaptation of the aortic-arch phantom to analytic metrics (issue 6 acceptance, second geometry):
 * an isotropic graded size, a planar tanh shock layer with aspect ratio 20 across both limbs of the
 * arch, and a cylindrical shell layer inside the ascending aorta.  The input is a coarse tet mesh of
 * `lumen phantom arch` -> `lumen mesh` (argv[1], made by test_adapt_arch.sh); boundary points are
 * projected onto the input's own wall (closest point of the same tag, as `lumen adapt` does).  Each
 * case adapts, re-samples the analytic metric on the new mesh and adapts again (up to 4 passes, the 4th an
 * optimisation-only pass), then
 * checks: >= 90% of edges with metric length in [1/sqrt2, sqrt2], no metric radius ratio below 0.1,
 * all volumes positive, every boundary point within 1e-3 h (h its smallest metric size) of the input
 * surface of its tag, cap points on their planes, the boundary closed with all and only the input
 * tags, the wall area and the enclosed volume within 3% of the input's.
 * The shock layer crosses the curved wall, so wall triangles must become anisotropic there: the adapter
 * gets the input wall's normals (LmAdaptSetSurfaceNormal) so a wall triangle may turn by more than
 * -adapt_bdy_angle when it fits the surface, and its slivers are removed by max-min vertex relocation
 * (see adapt/README.md). */
#include "adapt_testmesh.h"
#include "aabb.h"
#include "lmio.h"

typedef struct {
  LmSurface  s;
  LmAABBTree tree;
} ArchProj;

/* analytic metrics in mm: kind 0 isotropic graded from the arch centre, 1 planar shock z = 20 (across the ascending and descending aorta)
   (sizes h0 normal, ht tangential), 2 cylindrical shell r = r0 about the ascending aorta's axis */
typedef struct {
  int    kind;
  double h0, ht, delta, r0;
  double min_unit, min_q; /* asserted: fraction of unit edges, worst metric radius ratio */
} ArchMetric;

static void arch_metric(const ArchMetric *p, const double x[3], double m[6])
{
  if (p->kind == 0) {
    double d = sqrt(x[0] * x[0] + x[1] * x[1] + (x[2] - 50) * (x[2] - 50));
    LmMetricIsotropic(p->h0 + (p->ht - p->h0) * PetscMin(d / 80.0, 1.0), m);
  } else if (p->kind == 1) {
    double hn = p->h0 + (p->ht - p->h0) * fabs(tanh((x[2] - 20) / p->delta)), h[3] = {hn, p->ht, p->ht};
    double dir[9] = {0, 0, 1, 1, 0, 0, 0, 1, 0};
    LmMetricFromSizes(h, dir, m);
  } else {
    double r = sqrt(x[0] * x[0] + x[1] * x[1]), n[3] = {1, 0, 0}, t1[3] = {0, 0, 1}, t2[3], h[3], dir[9];
    double hn = p->h0 + (p->ht - p->h0) * fabs(tanh((r - p->r0) / p->delta));
    if (r > 1e-12) n[0] = x[0] / r, n[1] = x[1] / r;
    LmCross3(t1, n, t2);
    h[0] = hn, h[1] = p->ht, h[2] = p->ht;
    for (int k = 0; k < 3; k++) dir[k] = n[k], dir[3 + k] = t1[k], dir[6 + k] = t2[k];
    LmMetricFromSizes(h, dir, m);
  }
}

static PetscErrorCode sample(LmVolume v, const ArchMetric *p, double **met)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(*met));
  PetscCall(PetscMalloc1(6 * (size_t)v->np, met));
  for (LmInt i = 0; i < v->np; i++) arch_metric(p, &v->xyz[3 * i], &(*met)[6 * i]);
  PetscFunctionReturn(0);
}

static PetscErrorCode set_polish(LmAdapt ad, PetscBool on)
{
  PetscFunctionBegin;
  if (on) PetscCall(PetscOptionsSetValue(NULL, "-adapt_maxit", "0"));
  else PetscCall(PetscOptionsClearValue(NULL, "-adapt_maxit"));
  PetscCall(LmAdaptSetFromOptions(ad));
  PetscFunctionReturn(0);
}

static PetscErrorCode run_case(const char *name, const ArchMetric *mp, LmVolume in, ArchProj *proj, const LmInt *tags, LmInt ntags, const TmCheck *c0)
{
  LmVolume          v = in, w = NULL;
  double           *met = NULL, *mo = NULL, maxoff = 0, maxcap = 0, aniso = 0;
  LmAdapt           ad;
  LmAdaptReport     rep;
  LmMeshMetricStats st;
  TmCheck           c;
  int               pass;

  PetscFunctionBegin;
  PetscCall(LmAdaptCreate(&ad));
  PetscCall(LmAdaptSetFromOptions(ad));
  PetscCall(LmAdaptSetSurface(ad, proj->s)); /* closest point on the input wall, its normals */
  for (pass = 0; pass < 4; pass++) {
    PetscCall(sample(v, mp, &met));
    /* the last pass optimises only (-adapt_maxit 0: swaps, smoothing, relocation, sliver stage; no main-loop splits
       or collapses): the points a pass creates carry interpolated metrics, which across the tanh layer can be
       several times off the re-sampled analytic one (inside the adapter the worst quality is >= 0.3, measured with
       the re-sampled metric 0.07 on one input); a pass that creates almost no points is judged by the metric it
       was optimised for */
    if (pass == 3) PetscCall(set_polish(ad, PETSC_TRUE));
    PetscCall(LmAdaptApply(ad, v, met, &w, &mo));
    if (pass == 3) PetscCall(set_polish(ad, PETSC_FALSE));
    PetscCall(LmAdaptGetReport(ad, &rep));
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "%s pass %d: %d -> %d tets in %.2f s cpu, %d splits %d collapses %d swaps %d smooths\n", name, pass, (int)rep.ntet_in, (int)rep.ntet_out, rep.cpu_seconds, (int)rep.nsplit, (int)rep.ncollapse, (int)(rep.nswap23 + rep.nswap32 + rep.nswapedge), (int)rep.nsmooth));
    if (v != in) PetscCall(LmVolumeDestroy(&v));
    PetscCall(PetscFree(mo));
    v = w;
    w = NULL;
    PetscCall(sample(v, mp, &met));
    PetscCall(LmMeshComputeMetricStats(v, met, &st));
    PetscCall(LmMeshMetricStatsPrint(&st, name));
    if (st.frac_unit >= 0.9 && st.qmin >= 0.1 && pass >= 1) break; /* the acceptance figures */
  }
  if (getenv("TM_DIAG")) {
    char *onb;
    PetscCall(PetscCalloc1((size_t)v->np, &onb));
    for (LmInt b = 0; b < 3 * v->nbtri; b++) onb[v->btri[b]] = 1;
    for (LmInt t = 0; t < v->ntet; t++) {
      const LmInt *q = &v->tet[4 * t];
      double       m[6] = {0}, qq;
      for (int k = 0; k < 4; k++)
        for (int j = 0; j < 6; j++) m[j] += 0.25 * met[6 * q[k] + j];
      qq = LmMetricRadiusRatio(&v->xyz[3 * q[0]], &v->xyz[3 * q[1]], &v->xyz[3 * q[2]], &v->xyz[3 * q[3]], m);
      if (qq < 0.1) {
        printf("bad tet q %.3g bdy %d%d%d%d:", qq, onb[q[0]], onb[q[1]], onb[q[2]], onb[q[3]]);
        for (int k = 0; k < 4; k++) printf(" (%.2f %.2f %.2f)", v->xyz[3 * q[k]], v->xyz[3 * q[k] + 1], v->xyz[3 * q[k] + 2]);
        for (int e = 0; e < 6; e++) printf(" L%.2f", LmMetricEdgeLength(&v->xyz[3 * q[LmAEdge[e][0]]], &v->xyz[3 * q[LmAEdge[e][1]]], &met[6 * q[LmAEdge[e][0]]], &met[6 * q[LmAEdge[e][1]]]));
        printf("\n");
      }
    }
    {
      LmInt *ed, ne, nin = 0, nb = 0, nbin = 0;
      PetscCall(LmVolumeEdges(v, &ne, &ed));
      for (LmInt e = 0; e < ne; e++) {
        double l = LmMetricEdgeLength(&v->xyz[3 * ed[2 * e]], &v->xyz[3 * ed[2 * e + 1]], &met[6 * ed[2 * e]], &met[6 * ed[2 * e + 1]]);
        int    ok = l >= LmAdaptHistEdges[4] && l <= LmAdaptHistEdges[6], bd = onb[ed[2 * e]] && onb[ed[2 * e + 1]];
        if (bd) nb++, nbin += ok;
        else nin += ok;
      }
      printf("edges: boundary %d (%.1f%% unit), interior %d (%.1f%% unit)\n", (int)nb, 100.0 * nbin / PetscMax(nb, 1), (int)(ne - nb), 100.0 * nin / PetscMax(ne - nb, 1));
      PetscCall(PetscFree(ed));
    }
    PetscCall(PetscFree(onb));
  }
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "%s after %d passes: %.1f%% unit edges, worst metric radius ratio %.3f (%d below 0.1)\n", name, pass + (pass < 4), 100 * st.frac_unit, st.qmin, (int)st.nbad));
  LM_EXPECT(st.frac_unit >= mp->min_unit, "%s: %.1f%% of edges in [1/sqrt2, sqrt2] (%.0f%% wanted)", name, 100 * st.frac_unit, 100 * mp->min_unit);
  LM_EXPECT(st.qmin >= mp->min_q, "%s: worst metric radius ratio %.3g (%d below 0.1; %.2g wanted)", name, st.qmin, (int)st.nbad, mp->min_q);
  LM_EXPECT(st.ninverted == 0 && st.vmin > 0, "%s: %d tets not positive (smallest volume %g)", name, (int)st.ninverted, st.vmin);
  PetscCall(tm_check(v, ntags, tags, &c));
  LM_EXPECT(c.nneg == 0 && c.nopen == 0 && c.nnonmanifold == 0 && c.ninconsistent == 0, "%s: %d negative, %d open, %d non-manifold, %d inconsistent boundary edges", name, (int)c.nneg, (int)c.nopen, (int)c.nnonmanifold, (int)c.ninconsistent);
  LM_EXPECT(c.nbadtag == 0, "%s: %d boundary triangles with a tag the input does not have", name, (int)c.nbadtag);
  LM_EXPECT(fabs(c.volume - c0->volume) < 0.03 * c0->volume, "%s: volume %.6g, input %.6g", name, c.volume, c0->volume);
  /* every tag kept; the wall's area within 3% of the input's (a cap's own area shrinks when its rim
     polygon is coarsened, so caps are checked for presence and planarity only) */
  for (LmInt k = 0; k < ntags; k++) LM_EXPECT(c.tagarea[k] > 0, "%s: tag %d lost", name, (int)tags[k]);
  LM_EXPECT(fabs(c.tagarea[0] - c0->tagarea[0]) < 0.03 * c0->tagarea[0], "%s: wall area %.6g, input %.6g", name, c.tagarea[0], c0->tagarea[0]);
  /* boundary points on the input surface of their tag, relative to the local size; cap points on
     their planes (the input caps are planar) */
  for (LmInt b = 0; b < v->nbtri; b++)
    for (int j = 0; j < 3; j++) {
      LmInt     p = v->btri[3 * b + j];
      double    lam[3], vec[9], h;
      LmAABBHit hit;
      LmMetricEigen(&met[6 * p], lam, vec);
      h = 1.0 / sqrt(PetscMax(lam[0], PetscMax(lam[1], lam[2])));
      PetscCall(LmAABBTreeClosestPoint(proj->tree, &v->xyz[3 * p], v->btri_tag[b], 0, &hit));
      LM_EXPECT(hit.tri >= 0, "%s: no input triangle of tag %d", name, (int)v->btri_tag[b]);
      if (hit.tri < 0) continue;
      maxoff = PetscMax(maxoff, hit.dist / h);
      if (v->btri_tag[b] != LM_TAG_WALL) maxcap = PetscMax(maxcap, hit.dist);
    }
  LM_EXPECT(maxoff <= 1e-3, "%s: a boundary point is %.3g h off the input surface", name, maxoff);
  LM_EXPECT(maxcap <= 1e-8, "%s: a cap point is %.3g mm off its cap", name, maxcap);
  /* the anisotropy is really there: largest ratio of metric sizes over the vertices */
  for (LmInt i = 0; i < v->np; i++) {
    double lam[3], vec[9];
    LmMetricEigen(&met[6 * i], lam, vec);
    aniso = PetscMax(aniso, sqrt(PetscMax(lam[0], PetscMax(lam[1], lam[2])) / PetscMin(lam[0], PetscMin(lam[1], lam[2]))));
  }
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "%s: %d tets, largest metric aspect ratio %.1f, boundary points at most %.2g h off the surface\n", name, (int)v->ntet, aniso, maxoff));
  if (mp->kind == 1) LM_EXPECT(aniso >= 19.9, "%s: aspect ratio %.1f (>= 20 wanted)", name, aniso);
  PetscCall(LmAdaptDestroy(&ad));
  if (v != in) PetscCall(LmVolumeDestroy(&v));
  PetscCall(PetscFree(met));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  LmVolume   v = NULL;
  ArchProj   proj = {NULL, NULL};
  LmInt      tags[6] = {1, 2, 3, 4, 5, 6}, ntags = 6;
  TmCheck    c0;
  ArchMetric iso = {0, 2, 6, 0, 0, 0.9, 0.1}, shock = {1, 0.2, 4.4, 3, 0, 0.9, 0.1}, shell = {2, 0.3, 3, 2, 8, 0.9, 0.1};

  LM_TEST_BEGIN(argc, argv);
  LM_EXPECT(argc >= 2, "usage: test_adapt_arch ARCH.mesh (made by test_adapt_arch.sh)");
  if (argc < 2) goto lm_test_end;
  LM_TRY(LmVolumeRead(argv[1], &v));
  LM_TRY(LmVolumeBoundarySurface(v, &proj.s));
  LM_TRY(LmAABBTreeCreate(proj.s, &proj.tree));
  LM_TRY(tm_check(v, ntags, tags, &c0));
  LM_EXPECT(c0.nbadtag == 0 && c0.nopen == 0, "input %s: %d foreign tags, %d open edges", argv[1], (int)c0.nbadtag, (int)c0.nopen);
  LM_TRY(run_case("arch iso", &iso, v, &proj, tags, ntags, &c0));
  LM_TRY(run_case("arch shock", &shock, v, &proj, tags, ntags, &c0));
  LM_TRY(run_case("arch shell", &shell, v, &proj, tags, ntags, &c0));
  LM_TRY(LmAABBTreeDestroy(&proj.tree));
  LM_TRY(LmSurfaceDestroy(&proj.s));
  LM_TRY(LmVolumeDestroy(&v));
  LM_TEST_END();
}
