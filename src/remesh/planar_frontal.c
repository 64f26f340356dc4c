/* Frontal-Delaunay point placement (Rebay, "Efficient unstructured mesh generation by means of
 * Delaunay triangulation and Bowyer-Watson algorithm", J. Comput. Phys. 106, 1993), as used by Gmsh's
 * frontal mesher: the new point of an active triangle lies on the perpendicular bisector of its front
 * edge, at the distance that makes the new triangle equilateral of the target size in 3D, but inside
 * the triangle's circumcircle.  The construction is done in the 3D plane of the mapped triangle and
 * carried to the parameter plane through the triangle's barycentric coordinates (the affine part of
 * the metric the map induces).  The refinement loop itself is LmPlanarRefine (planar_delaunay.c). */
#include "remeshimpl.h"
#include <math.h>

#define TV(d_, t_, i_) ((d_)->t[3 * (t_) + (i_)])

/* barycentric coordinates of X in the plane of the 3D triangle (A,B,C) */
static void bary3(const double *A, const double *B, const double *C, const double *X, double l[3])
{
  double e1[3], e2[3], r[3];
  LmSub3(B, A, e1);
  LmSub3(C, A, e2);
  LmSub3(X, A, r);
  double a = LmDot3(e1, e1), b = LmDot3(e1, e2), c = LmDot3(e2, e2), p = LmDot3(r, e1), q = LmDot3(r, e2);
  double det = a * c - b * b;
  if (!(PetscAbsReal(det) > 0)) {
    l[0] = l[1] = l[2] = 1.0 / 3;
    return;
  }
  l[1] = (c * p - b * q) / det;
  l[2] = (a * q - b * p) / det;
  l[0] = 1 - l[1] - l[2];
}

PetscErrorCode LmPlanarFrontalPoint(const LmDel2 *d, LmInt t, LmInt e, double h, double uv[2])
{
  LmInt         ia = TV(d, t, (e + 1) % 3), ib = TV(d, t, (e + 2) % 3), ic = TV(d, t, e);
  const double *A = d->xyz + 3 * ia, *B = d->xyz + 3 * ib, *C = d->xyz + 3 * ic;
  double        M[3], ab[3], ac[3], nrm[3], w[3], X[3], l[3];

  PetscFunctionBegin;
  for (int i = 0; i < 3; i++) M[i] = 0.5 * (A[i] + B[i]);
  LmSub3(B, A, ab);
  LmSub3(C, A, ac);
  LmCross3(ab, ac, nrm);
  LmCross3(nrm, ab, w); /* in-plane, perpendicular to AB, towards C */
  double wn = LmNorm3(w), p = 0.5 * LmNorm3(ab);
  if (!(wn > 0)) {
    LmDel2CircumcentreUV(d, t, uv);
    PetscFunctionReturn(0);
  }
  for (int i = 0; i < 3; i++) w[i] /= wn;
  /* Rebay (1993): distance from the edge midpoint along the bisector */
  double R = LmDel2Radius3(d, t), q;
  q = sqrt(PetscMax(R * R - p * p, 0)); /* midpoint to circumcentre (towards C when angle at C acute) */
  {
    double o[3];
    LmSub3(C, M, o);
    double lc2 = LmDot3(ab, ab) * 0; (void)lc2;
    /* obtuse angle at C: circumcentre on the far side */
    double ca[3], cb[3];
    LmSub3(A, C, ca);
    LmSub3(B, C, cb);
    if (LmDot3(ca, cb) < 0) q = -q;
  }
  double rho_m = h / sqrt(3.0), rho;
  rho = PetscMax(rho_m, p);
  if (q > 0) rho = PetscMin(rho, (p * p + q * q) / (2 * q));
  double dist = rho + sqrt(PetscMax(rho * rho - p * p, 0));
  for (int i = 0; i < 3; i++) X[i] = M[i] + dist * w[i];
  bary3(A, B, C, X, l);
  uv[0] = l[0] * d->uv[2 * ia] + l[1] * d->uv[2 * ib] + l[2] * d->uv[2 * ic];
  uv[1] = l[0] * d->uv[2 * ia + 1] + l[1] * d->uv[2 * ib + 1] + l[2] * d->uv[2 * ic + 1];
  PetscFunctionReturn(0);
}

