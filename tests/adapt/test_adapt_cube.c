/* Adaptation of a unit cube to analytic metrics (issue 6 acceptance): isotropic graded size, a planar
 * tanh shock layer with aspect ratio 20, a cylindrical shell layer.  Each case adapts, re-samples the
 * analytic metric on the new mesh and adapts again (up to 4 passes), then checks >= 90% of edges with
 * metric length in [1/sqrt2, sqrt2], no metric radius ratio below 0.1, all volumes positive, boundary
 * points on the cube faces, tags and the closed boundary intact. */
#include "adapt_testmesh.h"

static PetscErrorCode run_case(const char *name, TmMetric *mp, LmInt n0, int *fails)
{
  LmVolume          v = NULL, w = NULL;
  double           *met = NULL, *mo = NULL;
  LmAdapt           ad;
  LmAdaptReport     rep;
  LmMeshMetricStats st;
  const LmInt       tags[6] = {11, 12, 13, 14, 15, 16};
  TmCheck           c;
  int               pass;
  double            maxoff = 0, hmin = 1e300;

  PetscFunctionBegin;
  PetscCall(tm_cube(n0, &v));
  PetscCall(LmAdaptCreate(&ad));
  PetscCall(LmAdaptSetFromOptions(ad));
  for (pass = 0; pass < 4; pass++) {
    PetscCall(tm_sample(v, mp, &met));
    PetscCall(LmAdaptApply(ad, v, met, &w, &mo));
    PetscCall(LmAdaptGetReport(ad, &rep));
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "%s pass %d: %d -> %d tets in %.2f s (%.0f tets/s), %d splits %d collapses %d swaps %d smooths\n", name, pass, (int)rep.ntet_in, (int)rep.ntet_out, rep.seconds, rep.ntet_out / rep.seconds, (int)rep.nsplit, (int)rep.ncollapse, (int)(rep.nswap23 + rep.nswap32 + rep.nswapedge), (int)rep.nsmooth));
    PetscCall(LmVolumeDestroy(&v));
    PetscCall(PetscFree(mo));
    v = w;
    w = NULL;
    PetscCall(tm_sample(v, mp, &met));
    PetscCall(LmMeshComputeMetricStats(v, met, &st));
    PetscCall(LmMeshMetricStatsPrint(&st, name));
    if (st.frac_unit >= 0.9 && st.qmin >= 0.1 && pass >= 1) break;
  }
  if (getenv("TM_DIAG")) {
    for (LmInt t = 0; t < v->ntet; t++) {
      const LmInt *q = &v->tet[4 * t];
      double m[6] = {0}, qq;
      for (int k = 0; k < 4; k++) for (int j = 0; j < 6; j++) m[j] += 0.25 * met[6 * q[k] + j];
      qq = LmMetricRadiusRatio(&v->xyz[3*q[0]], &v->xyz[3*q[1]], &v->xyz[3*q[2]], &v->xyz[3*q[3]], m);
      if (qq < 0.1) {
        printf("bad tet %d q %g:", (int)t, qq);
        for (int k = 0; k < 4; k++) printf(" (%.4f %.4f %.4f)", v->xyz[3*q[k]], v->xyz[3*q[k]+1], v->xyz[3*q[k]+2]);
        for (int e = 0; e < 6; e++) printf(" L%d=%.2f", e, LmMetricEdgeLength(&v->xyz[3*q[LmAEdge[e][0]]], &v->xyz[3*q[LmAEdge[e][1]]], &met[6*q[LmAEdge[e][0]]], &met[6*q[LmAEdge[e][1]]]));
        printf("\n");
      }
    }
  }
  LM_EXPECT(st.frac_unit >= 0.9, "%s: %.1f%% of edges in [1/sqrt2, sqrt2]", name, 100 * st.frac_unit);
  LM_EXPECT(st.qmin >= 0.1, "%s: worst metric radius ratio %.3g (%d below 0.1)", name, st.qmin, (int)st.nbad);
  LM_EXPECT(st.ninverted == 0, "%s: %d tets not positive", name, (int)st.ninverted);
  PetscCall(tm_check(v, 6, tags, &c));
  LM_EXPECT(c.nneg == 0 && c.nopen == 0 && c.nnonmanifold == 0 && c.ninconsistent == 0, "%s: %d negative, %d open, %d non-manifold, %d inconsistent boundary edges", name, (int)c.nneg, (int)c.nopen, (int)c.nnonmanifold, (int)c.ninconsistent);
  LM_EXPECT(c.nbadtag == 0 && fabs(c.volume - 1) < 1e-10, "%s: %d triangles with a foreign tag, volume %.15g", name, (int)c.nbadtag, c.volume);
  for (int k = 0; k < 6; k++) LM_EXPECT(fabs(c.tagarea[k] - 1) < 1e-10, "%s: tag %d area %.15g (1 expected)", name, (int)tags[k], c.tagarea[k]);
  /* boundary points on their face planes (distance relative to the local size) */
  for (LmInt b = 0; b < v->nbtri; b++) {
    int    ax = (v->btri_tag[b] - 11) / 2;
    double val = (v->btri_tag[b] - 11) % 2 ? 1.0 : 0.0;
    for (int j = 0; j < 3; j++) {
      LmInt  p = v->btri[3 * b + j];
      double lam[3], vec[9], h;
      LmMetricEigen(&met[6 * p], lam, vec);
      h      = 1.0 / sqrt(PetscMax(lam[0], PetscMax(lam[1], lam[2])));
      hmin   = PetscMin(h, hmin);
      maxoff = PetscMax(maxoff, fabs(v->xyz[3 * p + ax] - val) / h);
    }
  }
  LM_EXPECT(maxoff <= 1e-3, "%s: a boundary point is %.3g h off its face", name, maxoff);
  *fails += lm_test_failed;
  PetscCall(LmAdaptDestroy(&ad));
  PetscCall(LmVolumeDestroy(&v));
  PetscCall(PetscFree(met));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  int      fails = 0;
  TmMetric iso   = {TM_ISO, 0.04, 0.2, 0, 0, 0};
  TmMetric shock = {TM_SHOCK, 0.005, 0.1, 0.05, 0.1, 0};
  TmMetric shell = {TM_SHELL, 0.01, 0.1, 0.05, 0.1, 0.3};

  LM_TEST_BEGIN(argc, argv);
  LM_TRY(run_case("iso", &iso, 6, &fails));
  LM_TRY(run_case("shock", &shock, 6, &fails));
  LM_TRY(run_case("shell", &shell, 6, &fails));
  LM_TEST_END();
}
