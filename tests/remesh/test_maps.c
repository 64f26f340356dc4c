/* remesh maps: the harmonic map (eq. 2, 6) and the least-squares conformal map (eq. 3, 5) of one long
 * patch (a strip of a cylinder, 8 x 1.5), both one-to-one; the conformal map distorts angles measurably
 * less (per-triangle ratio of the Jacobian's singular values), and remeshing the strip as ONE patch gives
 * the kappa figures per map, as the paper reports for its aorta.
 * The fold fall-back: a flat 5 x 5 square grid with its 16 interior vertices moved (every input triangle
 * still positively oriented) has obtuse angles whose negative cotangent weights fold the harmonic map;
 * the positive-weight map (Floater's convex combination) of the same patch is one-to-one, and remeshing
 * the square with the harmonic map uses it (report: positive-weight fall-backs) and gives kappa_min >= 0.5. */
#include "remeshimpl.h"
#include "lmtest.h"
#include "synth.h"

/* mean and max of sigma1/sigma2 of the map uv -> 3D over the patch's triangles */
static void angle_distortion(const LmPatch *p, const double *uv, double *mean, double *max)
{
  double sum = 0, mx = 0;
  for (LmInt t = 0; t < p->ntri; t++) {
    const LmInt *v = p->tri + 3 * t;
    double       a = uv[2 * v[1]] - uv[2 * v[0]], b = uv[2 * v[2]] - uv[2 * v[0]], c = uv[2 * v[1] + 1] - uv[2 * v[0] + 1], d = uv[2 * v[2] + 1] - uv[2 * v[0] + 1];
    double       det = a * d - b * c, e1[3], e2[3], J[3][2], g11 = 0, g12 = 0, g22 = 0;
    LmSub3(p->xyz + 3 * v[1], p->xyz + 3 * v[0], e1);
    LmSub3(p->xyz + 3 * v[2], p->xyz + 3 * v[0], e2);
    for (int i = 0; i < 3; i++) {
      J[i][0] = (e1[i] * d - e2[i] * c) / det;
      J[i][1] = (-e1[i] * b + e2[i] * a) / det;
      g11 += J[i][0] * J[i][0], g12 += J[i][0] * J[i][1], g22 += J[i][1] * J[i][1];
    }
    double tr = g11 + g22, dt = g11 * g22 - g12 * g12, disc = sqrt(PetscMax(tr * tr / 4 - dt, 0));
    double r = sqrt((tr / 2 + disc) / PetscMax(tr / 2 - disc, 1e-300));
    sum += r;
    mx = PetscMax(mx, r);
  }
  *mean = sum / p->ntri;
  *max  = mx;
}

int main(int argc, char **argv)
{
  LmSurface s = NULL, out = NULL;
  LmPatch   p;
  LmInt    *all, nf;
  double   *uvh = NULL, *uvc = NULL, dh, dc, mh, xh, mc, xc;

  LM_TEST_BEGIN(argc, argv);
  LM_TRY(synth_strip(1.0, 1.5, 8.0, 12, 64, &s));
  LM_TRY(LmSurfaceBuildAdjacency(s));
  LM_TRY(PetscMalloc1(s->ntri, &all));
  for (LmInt t = 0; t < s->ntri; t++) all[t] = t;
  LM_TRY(LmPatchBuild(s, s->ntri, all, &p));
  {
    LmInt chi, genus;
    LmPatchGenus(&p, &chi, &genus);
    LM_EXPECT(genus == 0 && p.nloops == 1 && chi == 1, "strip: genus %d, loops %d, chi %d", (int)genus, (int)p.nloops, (int)chi);
  }
  LM_TRY(PetscMalloc2(2 * p.nv, &uvh, 2 * p.nv, &uvc));
  LM_TRY(LmHarmonicMap(&p, LM_WEIGHTS_COTAN, LM_MAP_SOLVER_CHOLMOD, uvh));
  LM_TRY(LmMapCheck(&p, uvh, &nf, &dh));
  LM_EXPECT(nf == 0, "harmonic map of the strip folds %d triangles", (int)nf);
  LM_TRY(LmLSCMMap(&p, LM_MAP_SOLVER_CHOLMOD, uvc));
  LM_TRY(LmMapCheck(&p, uvc, &nf, &dc));
  LM_EXPECT(nf == 0, "conformal map of the strip folds %d triangles", (int)nf);
  angle_distortion(&p, uvh, &mh, &xh);
  angle_distortion(&p, uvc, &mc, &xc);
  printf("long strip 8 x 1.5: harmonic angle distortion mean %.3f max %.3f, area distortion %.3g; conformal mean %.3f max %.3f, area distortion %.3g\n", mh, xh, dh, mc, xc, dc);
  LM_EXPECT(mc < 1.1 && mc < 0.8 * mh, "conformal angle distortion %.3f not below harmonic %.3f", mc, mh);
  /* the boundary of the harmonic map is the unit circle (eq. 6) */
  {
    double err = 0;
    for (LmInt i = 0; i < p.loopstart[1]; i++) {
      LmInt v = p.loopv[i];
      err     = PetscMax(err, PetscAbsReal(sqrt(uvh[2 * v] * uvh[2 * v] + uvh[2 * v + 1] * uvh[2 * v + 1]) - 1));
    }
    LM_EXPECT(err < 1e-12, "harmonic boundary off the unit circle by %g", err);
  }
  /* remesh the strip as one patch with each map */
  for (int m = 0; m < 2; m++) {
    LmRemesh       r;
    LmRemeshReport rep;
    LM_TRY(PetscOptionsSetValue(NULL, "-remesh_map", m ? "harmonic" : "conformal"));
    LM_TRY(PetscOptionsSetValue(NULL, "-remesh_aspect", "1000"));
    LM_TRY(PetscOptionsSetValue(NULL, "-remesh_max_distortion", "1e300"));
    LM_TRY(PetscOptionsSetValue(NULL, "-remesh_triangles", "2000"));
    LM_TRY(LmRemeshCreate(PETSC_COMM_SELF, &r));
    LM_TRY(LmRemeshSetFromOptions(r));
    LM_TRY(LmRemeshApply(r, s, &out));
    LM_TRY(LmRemeshGetReport(r, &rep));
    printf("long strip as one patch, %s map: %d triangles, kappa min %.3f mean %.3f, area distortion %.3g\n", m ? "harmonic" : "conformal", (int)out->ntri, rep.kappa_min, rep.kappa_mean, rep.distortion_max);
    LM_EXPECT(rep.npatches == 1 && rep.nfolded_final == 0, "%d patches, %d folded", (int)rep.npatches, (int)rep.nfolded_final);
    if (!m) LM_EXPECT(rep.kappa_min >= 0.5 && rep.kappa_mean >= 0.95, "conformal strip: kappa min %.3f mean %.3f", rep.kappa_min, rep.kappa_mean);
    LM_TRY(LmRemeshDestroy(&r));
    LM_TRY(LmSurfaceDestroy(&out));
  }
  LM_TRY(PetscFree2(uvh, uvc));
  LM_TRY(PetscFree(all));
  LM_TRY(LmPatchFree(&p));
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TRY(PetscOptionsClearValue(NULL, "-remesh_aspect"));
  LM_TRY(PetscOptionsClearValue(NULL, "-remesh_max_distortion"));
  /* the folding square (interior vertices found by a random search and hill climb over perturbed grids: the cotangent map
     folds 2 triangles by ~8 % of the mean parameter-triangle area, not a rounding-level fold) */
  {
    static const double inner[16][2] = {
    {2.4, 1.912},
    {3.378, 0.829},
    {3.433, 0.843},
    {3.475, 0.507},
    {1.081, 2.562},
    {3.388, 1.448},
    {3.69, 1.329},
    {4.401, 2.547},
    {1.494, 2.799},
    {1.506, 2.366},
    {2.317, 1.983},
    {3.12, 1.616},
    {1.958, 4.961},
    {1.735, 3.877},
    {4.86, 4.837},
    {4.916, 4.859}};
    LmInt  k = 0, nf0, nf1;
    double d0, d1, *uv;
    LM_TRY(LmSurfaceCreate(&s));
    for (LmInt j = 0; j < 6; j++)
      for (LmInt i = 0; i < 6; i++) {
        double x[3] = {(double)i, (double)j, 0};
        if (i > 0 && i < 5 && j > 0 && j < 5) x[0] = inner[k][0], x[1] = inner[k][1], k++;
        LM_TRY(LmSurfaceAddPoint(s, x, NULL));
      }
    for (LmInt j = 0; j < 5; j++)
      for (LmInt i = 0; i < 5; i++) {
        LmInt a = 6 * j + i;
        LM_TRY(LmSurfaceAddTriangle(s, a, a + 1, a + 7, 1, NULL));
        LM_TRY(LmSurfaceAddTriangle(s, a, a + 7, a + 6, 1, NULL));
      }
    LM_TRY(LmSurfaceBuildAdjacency(s));
    LM_TRY(PetscMalloc1(s->ntri, &all));
    for (LmInt t = 0; t < s->ntri; t++) all[t] = t;
    LM_TRY(LmPatchBuild(s, s->ntri, all, &p));
    LM_TRY(PetscMalloc1(2 * p.nv, &uv));
    LM_TRY(LmHarmonicMap(&p, LM_WEIGHTS_COTAN, LM_MAP_SOLVER_CHOLMOD, uv));
    LM_TRY(LmMapCheck(&p, uv, &nf0, &d0));
    LM_TRY(LmHarmonicMap(&p, LM_WEIGHTS_POSITIVE, LM_MAP_SOLVER_CHOLMOD, uv));
    LM_TRY(LmMapCheck(&p, uv, &nf1, &d1));
    printf("folding square: cotangent harmonic map folds %d triangles, positive-weight map %d (area distortion %.3g)\n", (int)nf0, (int)nf1, d1);
    LM_EXPECT(nf0 > 0, "the cotangent harmonic map of the square should fold (%d folded)", (int)nf0);
    LM_EXPECT(nf1 == 0, "the positive-weight map folds %d triangles", (int)nf1);
    LM_TRY(PetscFree(uv));
    LM_TRY(LmPatchFree(&p));
    LM_TRY(PetscFree(all));
    {
      LmRemesh       r;
      LmRemeshReport rep;
      LM_TRY(PetscOptionsSetValue(NULL, "-remesh_map", "harmonic"));
      LM_TRY(PetscOptionsSetValue(NULL, "-remesh_triangles", "400"));
      LM_TRY(LmRemeshCreate(PETSC_COMM_SELF, &r));
      LM_TRY(LmRemeshSetFromOptions(r));
      LM_TRY(LmRemeshApply(r, s, &out));
      LM_TRY(LmRemeshGetReport(r, &rep));
      printf("folding square, harmonic map: %d patches, %d positive-weight fall-backs, %d Tutte fall-backs, %d fold splits, %d folded left; %d triangles, kappa min %.3f mean %.3f\n", (int)rep.npatches, (int)rep.npositive, (int)rep.nfallback, (int)rep.nfold_splits, (int)rep.nfolded_final, (int)out->ntri, rep.kappa_min, rep.kappa_mean);
      LM_EXPECT(rep.npositive >= 1, "the fold fall-back was not used (%d positive-weight fall-backs)", (int)rep.npositive);
      LM_EXPECT(rep.nfolded_final == 0, "%d folded parameter triangles left", (int)rep.nfolded_final);
      LM_EXPECT(rep.kappa_min >= 0.5, "folding square: kappa_min %.3f < 0.5", rep.kappa_min);
      LM_TRY(LmRemeshDestroy(&r));
      LM_TRY(LmSurfaceDestroy(&out));
    }
    LM_TRY(LmSurfaceDestroy(&s));
  }
  LM_TEST_END();
}
