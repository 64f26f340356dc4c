/* The straight pipe: diameter D (default 10 mm), length L (default 60 mm), axis along z from z = 0
 * (inlet) to z = L.  Voxelised like the other phantoms, or (-phantom_exact 1) an analytic structured
 * triangulation whose vertices lie exactly on the cylinder of radius D/2: rings of n = ceil(pi D / h)
 * points every ~h*sqrt(3)/2 in z, alternate rings turned by half a step (near-equilateral triangles),
 * open (two boundary loops) or capped by planar discs of concentric rings (caps tagged inlet and
 * outlet_1). */
#include "phantom_impl.h"
#include <math.h>

PetscErrorCode LmPhBuildPipe(const LmPhantomOptions *o, double h, LmPhantomModel m)
{
  const double r = 0.5 * o->pipe_diameter, L = o->pipe_length;
  LmPhCtrl     c[3] = {
    {{0, 0, 0},     r},
    {{0, 0, L / 2}, r},
    {{0, 0, L},     r}
  };

  PetscFunctionBegin;
  PetscCall(LmPhAddScaledVessel(m, o, h, 3, c, 0, LM_PH_END_OPEN, LM_PH_END_OPEN));
  PetscFunctionReturn(0);
}

/* triangles between two closed rings (ids a[0..na), b[0..nb), both counter-clockwise about +z, at
   increasing angle), advancing on the ring whose next point has the smaller angle; up = 1 when the
   ring b lies above a in the outward sense of the strip (orientation) */
static PetscErrorCode strip(LmSurface s, const LmInt *a, const double *tha, LmInt na, const LmInt *b, const double *thb, LmInt nb, int flip, LmInt tag)
{
  LmInt i = 0, j = 0;

  PetscFunctionBegin;
  while (i < na || j < nb) {
    double ta = i < na ? tha[i + 1 > na ? na : i + 1] : PETSC_MAX_REAL;
    double tb = j < nb ? thb[j + 1 > nb ? nb : j + 1] : PETSC_MAX_REAL;
    LmInt  p = a[i % na], q = b[j % nb], r;
    if (ta <= tb) {
      r = a[(i + 1) % na];
      i++;
      if (flip) PetscCall(LmSurfaceAddTriangle(s, p, q, r, tag, NULL));
      else PetscCall(LmSurfaceAddTriangle(s, p, r, q, tag, NULL));
    } else {
      r = b[(j + 1) % nb];
      j++;
      if (flip) PetscCall(LmSurfaceAddTriangle(s, p, q, r, tag, NULL));
      else PetscCall(LmSurfaceAddTriangle(s, p, r, q, tag, NULL));
    }
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmPhExactPipe(const LmPhantomOptions *o, double h, LmSurface s, LmPhantomInfo *info)
{
  const double r = 0.5 * o->pipe_diameter * o->scale, L = o->pipe_length * o->scale;
  LmInt        n = (LmInt)ceil(2 * PETSC_PI * r / h), nz;
  LmInt       *ring = NULL, *ra = NULL, *rb = NULL;
  double      *tha = NULL, *thb = NULL;

  PetscFunctionBegin;
  if (n < 8) n = 8;
  nz = (LmInt)ceil(L / (h * 0.5 * sqrt(3.0)));
  if (nz < 1) nz = 1;
  PetscCheck((double)n * (nz + 1) < 1e9, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "phantom pipe: spacing %g too small", h);
  PetscCall(PetscMalloc1((size_t)n * (nz + 1), &ring));
  PetscCall(PetscMalloc4(n + 1, &ra, n + 1, &rb, n + 1, &tha, n + 1, &thb));
  for (LmInt k = 0; k <= nz; k++)
    for (LmInt i = 0; i < n; i++) {
      double th = 2 * PETSC_PI * (i + 0.5 * (k % 2)) / n, x[3] = {r * cos(th), r * sin(th), L * k / nz};
      PetscCall(LmSurfaceAddPoint(s, x, &ring[k * n + i]));
    }
  /* side: ring k (angles (i + k%2/2) 2pi/n) to ring k+1; outward = counter-clockwise seen from outside */
  for (LmInt k = 0; k < nz; k++) {
    for (LmInt i = 0; i <= n; i++) {
      tha[i] = 2 * PETSC_PI * (i + 0.5 * (k % 2)) / n;
      thb[i] = 2 * PETSC_PI * (i + 0.5 * ((k + 1) % 2)) / n;
    }
    PetscCall(strip(s, &ring[k * n], tha, n, &ring[(k + 1) * n], thb, n, 0, LM_TAG_WALL));
  }
  if (!o->open) {
    /* caps: concentric rings of radius r j / M with ~n j / M points, down to a centre point */
    LmInt M = (LmInt)ceil(r / h);
    if (M < 1) M = 1;
    for (int end = 0; end < 2; end++) {
      LmInt   k = end ? nz : 0, nprev = n, tag = end ? LM_TAG_OUTLET0 + 1 : LM_TAG_INLET;
      double  z = end ? L : 0, ph = 0.5 * (k % 2);
      for (LmInt i = 0; i < n; i++) ra[i] = ring[k * n + i];
      for (LmInt i = 0; i <= n; i++) tha[i] = 2 * PETSC_PI * (i + ph) / n;
      for (LmInt j = M - 1; j >= 0; j--) {
        LmInt  nj = j ? (LmInt)PetscMax(6, (LmInt)ceil((double)n * j / M)) : 1;
        double rj = r * j / M, phj = 0.5 * (j % 2);
        for (LmInt i = 0; i < nj; i++) {
          double th = 2 * PETSC_PI * (i + phj) / nj, x[3] = {rj * cos(th), rj * sin(th), z};
          PetscCall(LmSurfaceAddPoint(s, x, &rb[i]));
        }
        for (LmInt i = 0; i <= nj; i++) thb[i] = nj > 1 ? 2 * PETSC_PI * (i + phj) / nj : 2 * PETSC_PI * i;
        if (nj == 1) {
          for (LmInt i = 0; i < nprev; i++) {
            if (end) PetscCall(LmSurfaceAddTriangle(s, ra[i], ra[(i + 1) % nprev], rb[0], tag, NULL));
            else PetscCall(LmSurfaceAddTriangle(s, ra[(i + 1) % nprev], ra[i], rb[0], tag, NULL));
          }
        } else PetscCall(strip(s, ra, tha, nprev, rb, thb, nj, end ? 0 : 1, tag));
        for (LmInt i = 0; i < nj; i++) ra[i] = rb[i];
        for (LmInt i = 0; i <= nj; i++) tha[i] = thb[i];
        nprev = nj;
      }
    }
    PetscCall(LmTagTableSetStandard(&s->tags, LM_TAG_INLET));
    PetscCall(LmTagTableSetStandard(&s->tags, LM_TAG_OUTLET0 + 1));
  }
  if (info) {
    const double c0[3] = {0, 0, 0}, n0[3] = {0, 0, -1}, c1[3] = {0, 0, L}, n1[3] = {0, 0, 1};
    info->nends = 2;
    for (int d = 0; d < 3; d++) {
      info->end[0].center[d] = c0[d];
      info->end[0].normal[d] = n0[d];
      info->end[1].center[d] = c1[d];
      info->end[1].normal[d] = n1[d];
    }
    info->end[0].radius = info->end[1].radius = r;
    PetscCall(PetscSNPrintf(info->end[0].name, sizeof(info->end[0].name), "inlet"));
    PetscCall(PetscSNPrintf(info->end[1].name, sizeof(info->end[1].name), "outlet_1"));
  }
  PetscCall(PetscFree(ring));
  PetscCall(PetscFree4(ra, rb, tha, thb));
  PetscFunctionReturn(0);
}
