/* size fields (OpenVDB bridge): uniform, radius-based (h = f r with r from the unsigned distance field),
 * clamps, gradation bound, scaling and the triangle-count integral, on in-memory tubes; sizes across
 * large cap triangles. */
#include "lmsizefield.h"
#include "lmtest.h"
#include "../remesh/synth.h"

int main(int argc, char **argv)
{
  LmSizeField sf = NULL;
  LmSurface   s  = NULL;
  double      x[3] = {0.3, -2, 5}, n;

  LM_TEST_BEGIN(argc, argv);
  LM_TRY(LmSizeFieldCreate(&sf));
  LM_TRY(LmSizeFieldSetUniform(sf, 0.25));
  LM_EXPECT(LmSizeFieldIsUniform(sf) && LmSizeFieldEvaluate(sf, x) == 0.25, "uniform h = %g", LmSizeFieldEvaluate(sf, x));
  LM_TRY(LmSizeFieldSetClamp(sf, 0.3, 1.0));
  LM_EXPECT(LmSizeFieldEvaluate(sf, x) == 0.3, "clamped to 0.3: %g", LmSizeFieldEvaluate(sf, x));
  LM_TRY(PetscPushErrorHandler(PetscReturnErrorHandler, NULL)); /* expected errors, quietly */
  LM_EXPECT(LmSizeFieldSetUniform(sf, -1) != 0, "negative size refused");
  LM_EXPECT(LmSizeFieldSetGradation(sf, 0.5) != 0, "gradation 0.5 refused");
  LM_TRY(PetscPopErrorHandler());
  LM_TRY(LmSizeFieldSetClamp(sf, 0, 0));
  /* the integral: a tube of radius 2, length 20 -> area 80 pi; h = 0.5 -> 80 pi / (sqrt(3)/4 0.25) */
  LM_TRY(synth_tube(2.0, 20.0, 0, 128, 160, &s));
  LM_TRY(LmSizeFieldSetUniform(sf, 0.5));
  LM_TRY(LmSizeFieldIntegrate(sf, s, &n));
  {
    double expect = 80 * PETSC_PI / (sqrt(3.0) / 4 * 0.25);
    LM_EXPECT(PetscAbsReal(n / expect - 1) < 0.01, "integral %g vs %g", n, expect);
  }
  LM_TRY(LmSizeFieldDestroy(&sf));
  LM_TRY(LmSurfaceDestroy(&s));
  /* radius: a tube whose radius goes from 1 to 3 along z (a cone frustum), h = 0.5 r */
  LM_TRY(synth_tube(1.0, 20.0, 0, 96, 120, &s));
  for (LmInt v = 0; v < s->np; v++) {
    double z = s->xyz[3 * v + 2], r = 1 + 2 * z / 20;
    s->xyz[3 * v] *= r, s->xyz[3 * v + 1] *= r;
  }
  LM_TRY(LmSizeFieldCreate(&sf));
  LM_TRY(LmSizeFieldSetRadius(sf, 0.5));
  LM_TRY(LmSizeFieldBuild(sf, s));
  LM_EXPECT(!LmSizeFieldIsUniform(sf), "radius field uses a grid");
  {
    double err = 0;
    for (LmInt v = 0; v < s->np; v++) {
      double z = s->xyz[3 * v + 2];
      if (z < 2 || z > 18) continue; /* away from the open ends */
      double r = 1 + 2 * z / 20, h = LmSizeFieldEvaluate(sf, s->xyz + 3 * v);
      err      = PetscMax(err, PetscAbsReal(h / (0.5 * r) - 1));
    }
    printf("radius field on a 1..3 frustum: largest relative error of h = 0.5 r: %.3f\n", err);
    LM_EXPECT(err < 0.2, "radius-based size off by %.3f", err);
  }
  /* gradation 1.2 on top of a small clamp region: neighbouring sizes differ by <= 0.2 |dx| */
  LM_TRY(LmSizeFieldSetClamp(sf, 0, 1.0));
  LM_TRY(LmSizeFieldSetCurvature(sf, 40));
  LM_TRY(LmSizeFieldSetGradation(sf, 1.2));
  LM_TRY(LmSizeFieldBuild(sf, s));
  {
    double worst = 0, hmax = 0;
    for (LmInt t = 0; t < s->ntri; t++)
      for (int k = 0; k < 3; k++) {
        const double *a = s->xyz + 3 * s->tri[3 * t + k], *b = s->xyz + 3 * s->tri[3 * t + (k + 1) % 3];
        if (a[2] < 2 || a[2] > 18 || b[2] < 2 || b[2] > 18) continue;
        double ha = LmSizeFieldEvaluate(sf, a), hb = LmSizeFieldEvaluate(sf, b);
        worst     = PetscMax(worst, PetscAbsReal(ha - hb) / LmDist3(a, b));
        hmax      = PetscMax(hmax, PetscMax(ha, hb));
      }
    printf("curvature (40 per turn) + clamp 1 + gradation 1.2: largest |dh|/|dx| %.3f, largest h %.3f\n", worst, hmax);
    LM_EXPECT(worst < 0.2 * 1.5 && hmax <= 1.0 + 1e-6, "gradation %.3f, hmax %g", worst, hmax);
  }
  LM_TRY(LmSizeFieldDestroy(&sf));
  LM_TRY(LmSurfaceDestroy(&s));
  /* a capped tube whose caps are single fans (triangles 15 voxels long, as the flat caps of a smoothed
     segmentation keep): the radius field sampled across a cap must stay near the rim's values, not blend
     in the grid's empty background (sizes tending to 0 made 10^5 triangles per cap on aorta2_smoothed) */
  LM_TRY(synth_capped_tube(2.0, 20.0, 48, 60, 1, &s));
  LM_TRY(LmSizeFieldCreate(&sf));
  LM_TRY(LmSizeFieldSetRadius(sf, 0.5));
  LM_TRY(LmSizeFieldBuild(sf, s));
  {
    double hv = PETSC_MAX_REAL, hvmax = 0, hc = PETSC_MAX_REAL, hcmax = 0;
    for (LmInt v = 0; v < s->np; v++) hv = PetscMin(hv, LmSizeFieldEvaluate(sf, s->xyz + 3 * v)), hvmax = PetscMax(hvmax, LmSizeFieldEvaluate(sf, s->xyz + 3 * v));
    for (int i = 0; i < 400; i++)
      for (int j = 1; j < 40; j++) {
        double rr = 2.0 * j / 40, th = 2 * PETSC_PI * (i + 0.37 * j) / 400, x[3] = {rr * cos(th), rr * sin(th), (i % 2) ? 20.0 : 0.0};
        double h = LmSizeFieldEvaluate(sf, x);
        hc = PetscMin(hc, h), hcmax = PetscMax(hcmax, h);
      }
    printf("radius field across single-fan caps: h in [%.3f, %.3f] (at the vertices [%.3f, %.3f])\n", hc, hcmax, hv, hvmax);
    LM_EXPECT(hc >= 0.99 * hv && hcmax <= 1.01 * hvmax, "cap sizes [%g, %g] against vertex sizes [%g, %g]", hc, hcmax, hv, hvmax);
  }
  LM_TRY(LmSizeFieldDestroy(&sf));
  LM_TRY(LmSurfaceDestroy(&s));
  /* the radius next to a cap: the caps are cuts, not walls, so h = 0.5 r must hold up to the rims and on the
     caps (before the flow extensions of vdb_bridge.cxx the distance to the cap plane cut the radius walk,
     and h fell to the voxel size within r of every rim: 6x too many triangles on the arch phantom) */
  LM_TRY(synth_capped_tube(2.0, 20.0, 64, 80, 8, &s));
  LM_TRY(LmSizeFieldCreate(&sf));
  LM_TRY(LmSizeFieldSetRadius(sf, 0.5));
  LM_TRY(LmSizeFieldBuild(sf, s));
  {
    double err_rim = 0, err_cap = 0, err_mid = 0;
    for (LmInt v = 0; v < s->np; v++) {
      const double *x = s->xyz + 3 * v;
      double        rho = sqrt(x[0] * x[0] + x[1] * x[1]), zc = PetscMin(x[2], 20 - x[2]), e = PetscAbsReal(LmSizeFieldEvaluate(sf, x) / 1.0 - 1);
      if (rho > 1.99 && zc < 2.0) err_rim = PetscMax(err_rim, e);      /* wall within r of a cap */
      else if (rho > 1.99) err_mid = PetscMax(err_mid, e);             /* wall farther away */
      else err_cap = PetscMax(err_cap, e);                            /* cap points */
    }
    printf("radius field of a capped tube (h = 0.5 r = 1): largest relative error near the rims %.3f, elsewhere on the wall %.3f, on the caps %.3f\n", err_rim, err_mid, err_cap);
    LM_EXPECT(err_rim < 0.2 && err_mid < 0.2 && err_cap < 0.2, "capped tube sizes off by %.3f (rims) %.3f (wall) %.3f (caps)", err_rim, err_mid, err_cap);
  }
  LM_TRY(LmSizeFieldDestroy(&sf));
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TEST_END();
}
