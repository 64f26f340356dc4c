/* remesh maps: the harmonic map (eq. 2, 6) and the least-squares conformal map (eq. 3, 5) of one long
 * patch (a strip of a cylinder, 8 x 1.5), both one-to-one; the conformal map distorts angles measurably
 * less (per-triangle ratio of the Jacobian's singular values), and remeshing the strip as ONE patch gives
 * the kappa figures per map, as the paper reports for its aorta. */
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
  LM_TRY(LmHarmonicMap(&p, PETSC_FALSE, LM_MAP_SOLVER_CHOLMOD, uvh));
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
  LM_TEST_END();
}
