/* Metric tools (intersection, interpolation, clamps, L^p normalisation, gradation), Hessian recovery
 * (exact on quadratics in the structured interior, second order on smooth fields), wall distance and
 * boundary-layer metric, and P1/P2 solution transfer (exact for P1/P2 fields). */
#include "adapt_testmesh.h"

static double sizes_along(const double m[6], const double e[3]) { return 1.0 / sqrt(LmMetricLength2(m, e)); }

static PetscErrorCode test_metric_ops(void)
{
  double iso[6], an[6], r[6], ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};
  double h[3] = {0.1, 1, 1}, dir[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};

  PetscFunctionBegin;
  LmMetricIsotropic(0.5, iso);
  LmMetricFromSizes(h, dir, an);
  LmMetricIntersect(iso, an, r);
  LM_EXPECT(fabs(sizes_along(r, ex) - 0.1) < 1e-12 && fabs(sizes_along(r, ey) - 0.5) < 1e-12 && fabs(sizes_along(r, ez) - 0.5) < 1e-12, "intersection sizes %g %g %g", sizes_along(r, ex), sizes_along(r, ey), sizes_along(r, ez));
  LmMetricIntersect(an, an, r);
  {
    double d = 0;
    for (int k = 0; k < 6; k++) d += fabs(r[k] - an[k]);
    LM_EXPECT(d < 1e-9 * an[0], "M intersect M = M (diff %g)", d);
  }
  {
    /* a rotated anisotropic metric intersected with itself scaled: the larger one wins */
    double lam[3] = {4, 9, 100}, vec[9], c = cos(0.3), s = sin(0.3), m1[6], m2[6], d = 0;
    double R[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
    for (int k = 0; k < 9; k++) vec[k] = R[k];
    LmMetricFromEigen(lam, vec, m1);
    for (int k = 0; k < 6; k++) m2[k] = 2 * m1[k];
    LmMetricIntersect(m1, m2, r);
    for (int k = 0; k < 6; k++) d += fabs(r[k] - m2[k]);
    LM_EXPECT(d < 1e-9 * 200, "M intersect 2M = 2M (diff %g)", d);
  }
  {
    double ms[12], w[2] = {0.5, 0.5};
    LmMetricIsotropic(0.1, ms);
    LmMetricIsotropic(0.4, ms + 6);
    LmMetricInterpolate(LM_METRIC_INTERP_LOG, 2, w, ms, r);
    LM_EXPECT(fabs(sizes_along(r, ex) - 0.2) < 1e-12 && fabs(r[1]) < 1e-12, "log-Euclidean midpoint of sizes 0.1 and 0.4 is 0.2 (got %g)", sizes_along(r, ex));
    LmMetricInterpolate(LM_METRIC_INTERP_LINEAR, 2, w, ms, r);
    LM_EXPECT(fabs(r[0] - 0.5 * (100 + 6.25)) < 1e-9, "linear midpoint %g", r[0]);
  }
  {
    double m[6];
    double hh[3] = {1e-4, 0.5, 50};
    LmMetricFromSizes(hh, dir, m);
    LmMetricClampSizes(1, m, 1e-3, 10, 100);
    LM_EXPECT(fabs(sizes_along(m, ex) - 1e-3) < 1e-12 && fabs(sizes_along(m, ey) - 0.1) < 1e-12 && fabs(sizes_along(m, ez) - 0.1) < 1e-12, "clamps: sizes %g %g %g (1e-3, 0.1, 0.1 expected)", sizes_along(m, ex), sizes_along(m, ey), sizes_along(m, ez));
  }
  PetscFunctionReturn(0);
}

/* depth of each vertex from the boundary of the cube (in cells) */
static LmInt depth(const double *x, LmInt n)
{
  LmInt d = n;
  for (int k = 0; k < 3; k++) {
    LmInt i = (LmInt)floor(x[k] * n + 0.5);
    d = PetscMin(d, PetscMin(i, n - i));
  }
  return d;
}

static double smooth_f(const double *x) { return sin(2 * x[0]) * exp(x[1]) + x[2] * x[2] * x[0]; }
static void   smooth_h(const double *x, double h[6])
{
  double s = sin(2 * x[0]), c = cos(2 * x[0]), e = exp(x[1]);
  h[0] = -4 * s * e, h[1] = 2 * c * e, h[2] = s * e, h[3] = 2 * x[2], h[4] = 0, h[5] = 2 * x[0];
}

static PetscErrorCode test_hessian(void)
{
  double errs[2];

  PetscFunctionBegin;
  {
    LmVolume v;
    double  *f, *H, err = 0;
    const double ex[6] = {2, 2, 0, -1, 1.5, 6}; /* f = x^2 + 2xy - xz + 1.5 yz + 3 z^2 + x */
    PetscCall(tm_cube(6, &v));
    PetscCall(PetscMalloc2(v->np, &f, 6 * (size_t)v->np, &H));
    for (LmInt i = 0; i < v->np; i++) {
      const double *x = &v->xyz[3 * i];
      f[i] = x[0] * x[0] + 2 * x[0] * x[1] - x[0] * x[2] + 1.5 * x[1] * x[2] + 3 * x[2] * x[2] + x[0];
    }
    PetscCall(LmRecoverHessian(v, f, H));
    for (LmInt i = 0; i < v->np; i++)
      if (depth(&v->xyz[3 * i], 6) >= 2)
        for (int k = 0; k < 6; k++) err = PetscMax(err, fabs(H[6 * i + k] - ex[k]));
    LM_EXPECT(err < 1e-10, "Hessian of a quadratic exact in the structured interior (error %g)", err);
    PetscCall(PetscFree2(f, H));
    PetscCall(LmVolumeDestroy(&v));
  }
  for (int lev = 0; lev < 2; lev++) {
    LmInt    n = lev ? 16 : 8;
    LmVolume v;
    double  *f, *H, err = 0;
    PetscCall(tm_cube(n, &v));
    PetscCall(PetscMalloc2(v->np, &f, 6 * (size_t)v->np, &H));
    for (LmInt i = 0; i < v->np; i++) f[i] = smooth_f(&v->xyz[3 * i]);
    PetscCall(LmRecoverHessian(v, f, H));
    for (LmInt i = 0; i < v->np; i++) {
      const double *x = &v->xyz[3 * i];
      double        ex[6];
      if (x[0] < 0.25 - 1e-9 || x[0] > 0.75 + 1e-9 || x[1] < 0.25 - 1e-9 || x[1] > 0.75 + 1e-9 || x[2] < 0.25 - 1e-9 || x[2] > 0.75 + 1e-9) continue;
      smooth_h(x, ex);
      for (int k = 0; k < 6; k++) err = PetscMax(err, fabs(H[6 * i + k] - ex[k]));
    }
    errs[lev] = err;
    PetscCall(PetscFree2(f, H));
    PetscCall(LmVolumeDestroy(&v));
  }
  LM_EXPECT(errs[0] / errs[1] > 3.0, "Hessian recovery second order on a smooth field: errors %g (h=1/8), %g (h=1/16), ratio %.2f", errs[0], errs[1], errs[0] / errs[1]);
  PetscFunctionReturn(0);
}

static PetscErrorCode test_normalize_gradation_bl(void)
{
  LmVolume v;
  double  *H, c, *dist, *nrm, *met;
  LmInt    ne, *edges;

  PetscFunctionBegin;
  PetscCall(tm_cube(6, &v));
  PetscCall(PetscMalloc4(6 * (size_t)v->np, &H, (size_t)v->np, &dist, 3 * (size_t)v->np, &nrm, 6 * (size_t)v->np, &met));
  for (LmInt i = 0; i < v->np; i++) {
    const double *x = &v->xyz[3 * i];
    double        h[6] = {2 + 40 * x[0] * x[0], 0.5, 1, 0, 0, 3};
    PetscCall(PetscArraycpy(&H[6 * i], h, 6));
  }
  PetscCall(LmMetricNormalizeLp(v, H, 2.0, 5000, 0, 0, 0));
  PetscCall(LmMetricComplexity(v, H, &c));
  LM_EXPECT(fabs(c - 5000) < 1e-6 * 5000, "L^2 normalisation reaches the complexity: %g (5000 asked)", c);
  /* gradation of a size jump */
  for (LmInt i = 0; i < v->np; i++) LmMetricIsotropic(v->xyz[3 * i] < 1e-9 && v->xyz[3 * i + 1] < 1e-9 && v->xyz[3 * i + 2] < 1e-9 ? 0.001 : 1.0, &met[6 * i]);
  PetscCall(LmMetricGradation(v, met, 1.3));
  PetscCall(LmVolumeEdges(v, &ne, &edges));
  {
    double worst = 0;
    for (LmInt e = 0; e < ne; e++) {
      LmInt  a = edges[2 * e], b = edges[2 * e + 1];
      double ha = 1 / sqrt(met[6 * a]), hb = 1 / sqrt(met[6 * b]), l = LmDist3(&v->xyz[3 * a], &v->xyz[3 * b]);
      /* the size may grow at most by 1 + l/h ln(beta) along an edge */
      worst = PetscMax(worst, PetscMax(hb / ha / (1 + l / ha * log(1.3)), ha / hb / (1 + l / hb * log(1.3))));
    }
    LM_EXPECT(worst <= 1 + 1e-6, "graded sizes grow at most by the gradation (worst ratio %g)", worst);
    LM_EXPECT(1 / sqrt(met[6 * 1]) < 0.1, "the small size spreads to the neighbours (h = %g)", 1 / sqrt(met[6 * 1]));
  }
  PetscCall(PetscFree(edges));
  /* wall distance to the face x = 0 (tag 11) and the layer metric */
  {
    const LmInt      wt[1] = {11};
    LmBLMetricParams p     = {0.01, 0.2, 3, 0.3};
    double           derr = 0, nerr = 0, herr = 0;
    PetscCall(LmWallDistance(v, 1, wt, dist, nrm));
    for (LmInt i = 0; i < v->np; i++) {
      derr = PetscMax(derr, fabs(dist[i] - v->xyz[3 * i]));
      nerr = PetscMax(nerr, fabs(nrm[3 * i] - 1) + fabs(nrm[3 * i + 1]) + fabs(nrm[3 * i + 2]));
    }
    LM_EXPECT(derr < 1e-12 && nerr < 1e-12, "distance to x = 0: error %g, normal error %g", derr, nerr);
    for (LmInt i = 0; i < v->np; i++) LmMetricIsotropic(1.0, &met[6 * i]);
    PetscCall(LmBLMetricFromDistance(&p, v->np, dist, nrm, PETSC_TRUE, met));
    for (LmInt i = 0; i < v->np; i++) {
      double x = v->xyz[3 * i], ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, hn = 0.01 + 0.2 * x;
      if (x > 0.3) continue;
      herr = PetscMax(herr, fabs(sizes_along(&met[6 * i], ex) - hn) / hn + fabs(sizes_along(&met[6 * i], ey) - PetscMin(3 * hn, 1.0)) / hn);
    }
    LM_EXPECT(herr < 1e-9, "layer metric sizes h_n = first + growth d, h_t = aspect h_n (error %g)", herr);
  }
  PetscCall(PetscFree4(H, dist, nrm, met));
  PetscCall(LmVolumeDestroy(&v));
  PetscFunctionReturn(0);
}

static double p1f(const double *x) { return 1 + 2 * x[0] - x[1] + 3 * x[2]; }
static double p2f(const double *x) { return 1 + x[0] * x[0] - 2 * x[0] * x[1] + 0.5 * x[2] * x[2] + x[1] * x[2] + x[2] - 3 * x[1]; }

static PetscErrorCode transfer_case(LmVolume vo, LmVolume vn, const char *what)
{
  double *fo, *fn, e1 = 0, e2 = 0;
  LmInt   neo, nen, *eo, *en;

  PetscFunctionBegin;
  PetscCall(LmVolumeEdges(vo, &neo, &eo));
  PetscCall(LmVolumeEdges(vn, &nen, &en));
  PetscCall(PetscMalloc2(2 * ((size_t)vo->np + neo), &fo, 2 * ((size_t)vn->np + nen), &fn));
  /* P1, two components */
  for (LmInt i = 0; i < vo->np; i++) fo[2 * i] = p1f(&vo->xyz[3 * i]), fo[2 * i + 1] = -p1f(&vo->xyz[3 * i]);
  PetscCall(LmTransferP1(vo, 2, fo, vn, fn));
  for (LmInt i = 0; i < vn->np; i++) e1 = PetscMax(e1, fabs(fn[2 * i] - p1f(&vn->xyz[3 * i])) + fabs(fn[2 * i + 1] + p1f(&vn->xyz[3 * i])));
  /* P2 */
  for (LmInt i = 0; i < vo->np + neo; i++) {
    double x[3];
    if (i < vo->np) PetscCall(PetscArraycpy(x, &vo->xyz[3 * i], 3));
    else
      for (int k = 0; k < 3; k++) x[k] = 0.5 * (vo->xyz[3 * eo[2 * (i - vo->np)] + k] + vo->xyz[3 * eo[2 * (i - vo->np) + 1] + k]);
    fo[i] = p2f(x);
  }
  PetscCall(LmTransferP2(vo, neo, eo, 1, fo, vn, nen, en, fn));
  for (LmInt i = 0; i < vn->np + nen; i++) {
    double x[3];
    if (i < vn->np) PetscCall(PetscArraycpy(x, &vn->xyz[3 * i], 3));
    else
      for (int k = 0; k < 3; k++) x[k] = 0.5 * (vn->xyz[3 * en[2 * (i - vn->np)] + k] + vn->xyz[3 * en[2 * (i - vn->np) + 1] + k]);
    e2 = PetscMax(e2, fabs(fn[i] - p2f(x)));
  }
  LM_EXPECT(e1 < 1e-12 && e2 < 1e-12, "%s: P1 transfer error %g, P2 transfer error %g", what, e1, e2);
  PetscCall(PetscFree2(fo, fn));
  PetscCall(PetscFree(eo));
  PetscCall(PetscFree(en));
  PetscFunctionReturn(0);
}

static PetscErrorCode test_transfer(void)
{
  LmVolume a, b, c, d;

  PetscFunctionBegin;
  PetscCall(tm_cube(3, &a));
  PetscCall(tm_cube(7, &b));
  PetscCall(transfer_case(a, b, "cube 3 -> 7"));
  PetscCall(transfer_case(b, a, "cube 7 -> 3"));
  /* cylinders: the finer polygonal wall lies partly outside the coarser mesh (extrapolation) */
  PetscCall(tm_cylinder(4, 3, &c));
  PetscCall(tm_cylinder(7, 5, &d));
  PetscCall(transfer_case(c, d, "cylinder 4 -> 7"));
  PetscCall(LmVolumeDestroy(&a));
  PetscCall(LmVolumeDestroy(&b));
  PetscCall(LmVolumeDestroy(&c));
  PetscCall(LmVolumeDestroy(&d));
  PetscFunctionReturn(0);
}

/* the surface Hessian on the face x = 0 of the structured cube (tag 11) is exact for quadratics at face vertices
   two rings inside the face (point-symmetric stars), and sees only the tangential part; the loop metric with
   -adapt_bl_fixed keeps the layer's wall-normal size and reaches the complexity by scaling the flow part */
static PetscErrorCode test_surface_hessian_bl_fixed(void)
{
  LmVolume          v;
  double           *f, *H, *nrm, err = 0, *u, *met, C0, C, nerr = 0, nerr_scaled = 0;
  const LmInt       wt[1] = {11};
  const double      ex[6] = {0, 0, 2, 0, 3, -4}; /* f(0,y,z) = y^2 + 3yz - 2z^2 */
  LmInt             nin = 0;
  LmAdaptLoopParams lp;

  PetscFunctionBegin;
  PetscCall(tm_cube(6, &v));
  PetscCall(PetscMalloc5(v->np, &f, 6 * (size_t)v->np, &H, 3 * (size_t)v->np, &nrm, 3 * (size_t)v->np, &u, 6 * (size_t)v->np, &met));
  for (LmInt i = 0; i < v->np; i++) {
    const double *x = &v->xyz[3 * i];
    f[i] = x[1] * x[1] + 3 * x[1] * x[2] - 2 * x[2] * x[2] + 5 * x[0] * x[1] + 7 * x[0] * x[0];
  }
  PetscCall(LmRecoverSurfaceHessian(v, 1, wt, f, H, nrm));
  for (LmInt i = 0; i < v->np; i++) {
    const double *x = &v->xyz[3 * i];
    LmInt         iy = (LmInt)floor(6 * x[1] + 0.5), iz = (LmInt)floor(6 * x[2] + 0.5);
    if (x[0] > 1e-9 || iy < 2 || iy > 4 || iz < 2 || iz > 4) continue;
    nin++;
    for (int k = 0; k < 6; k++) err = PetscMax(err, fabs(H[6 * i + k] - ex[k]));
    err = PetscMax(err, fabs(fabs(nrm[3 * i]) - 1));
  }
  LM_EXPECT(nin == 9 && err < 1e-10, "surface Hessian of a quadratic on x = 0 exact at the %d inner face vertices (error %g)", (int)nin, err);
  /* the loop metric: a flow u = (sin(3y) + z^2, 0, 0), the layer at x = 0 */
  PetscCall(LmAdaptLoopParamsSetFromOptions(&lp));
  lp.use_bl   = PETSC_TRUE;
  lp.bl       = (LmBLMetricParams){0.02, 0.2, 4, 0.15};
  lp.nwall    = 1;
  lp.wall[0]  = 11;
  lp.hmax     = 1;
  lp.bl_fixed = PETSC_TRUE;
  for (LmInt i = 0; i < v->np; i++) {
    const double *x = &v->xyz[3 * i];
    u[3 * i] = sin(3 * x[1]) + x[2] * x[2], u[3 * i + 1] = u[3 * i + 2] = 0;
  }
  lp.complexity = 1e-3; /* below the layer's own complexity: the layer alone */
  PetscCall(LmAdaptLoopMetric(&lp, v, u, NULL, met));
  PetscCall(LmMetricComplexity(v, met, &C0));
  lp.complexity = 4 * C0;
  PetscCall(LmAdaptLoopMetric(&lp, v, u, NULL, met));
  PetscCall(LmMetricComplexity(v, met, &C));
  for (LmInt i = 0; i < v->np; i++) {
    const double e[3] = {1, 0, 0};
    if (v->xyz[3 * i] < 1e-9) nerr = PetscMax(nerr, fabs(sizes_along(&met[6 * i], e) - 0.02) / 0.02);
  }
  lp.bl_fixed = PETSC_FALSE;
  PetscCall(LmAdaptLoopMetric(&lp, v, u, NULL, met));
  for (LmInt i = 0; i < v->np; i++) {
    const double e[3] = {1, 0, 0};
    if (v->xyz[3 * i] < 1e-9) nerr_scaled = PetscMax(nerr_scaled, fabs(sizes_along(&met[6 * i], e) - 0.02) / 0.02);
  }
  LM_EXPECT(fabs(C - 4 * C0) < 0.02 * 4 * C0, "bl_fixed: complexity %g for %g asked", C, 4 * C0);
  LM_EXPECT(nerr < 1e-3, "bl_fixed: wall-normal size at the wall is -adapt_bl_first (relative error %g)", nerr);
  LM_EXPECT(nerr_scaled > 0.1, "without bl_fixed the whole metric is scaled, the wall-normal size too (relative change %g)", nerr_scaled);
  PetscCall(PetscFree5(f, H, nrm, u, met));
  PetscCall(LmVolumeDestroy(&v));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  LM_TEST_BEGIN(argc, argv);
  LM_TRY(test_metric_ops());
  LM_TRY(test_hessian());
  LM_TRY(test_normalize_gradation_bl());
  LM_TRY(test_transfer());
  LM_TRY(test_surface_hessian_bl_fixed());
  LM_TEST_END();
}
