/* Synthetic capped vessels for the layer and volume tests: a tube of star-shaped cross-section r(theta)
 * swept along a straight line or a circular arc (a torus section: tight bend), planar caps triangulated
 * by concentric rings (inlet at the start, outlet_1 at the end), outward oriented. */
#ifndef LUMEN_TEST_SYNTH_H
#define LUMEN_TEST_SYNTH_H

#include "lmmesh.h"
#include <math.h>

typedef double (*SynthSection)(double theta, double s, void *ctx); /* radius at angle theta, path parameter s */

static double synth_circle(double th, double s, void *ctx) { return *(double *)ctx; }

/* centre and frame of the path at s in [0,1]: straight of length L (bend = 0) or arc of radius bend, angle phi */
static void synth_frame(double s, double L, double bend, double phi, double C[3], double T[3], double N[3], double B[3])
{
  if (bend <= 0) {
    C[0] = 0, C[1] = 0, C[2] = L * s;
    T[0] = 0, T[1] = 0, T[2] = 1;
    N[0] = 1, N[1] = 0, N[2] = 0;
  } else {
    double a = phi * s;
    C[0] = bend * (1 - cos(a)), C[1] = 0, C[2] = bend * sin(a);
    T[0] = sin(a), T[1] = 0, T[2] = cos(a);
    N[0] = cos(a), N[1] = 0, N[2] = -sin(a);
  }
  B[0] = 0, B[1] = 1, B[2] = 0;
}

static PetscErrorCode synth_tube(int n, int nseg, double L, double bend, double phi, SynthSection r, void *ctx, LmSurface *out)
{
  LmSurface s;
  LmInt    *ring0, *ring1;

  PetscFunctionBegin;
  PetscCall(LmSurfaceCreate(&s));
  PetscCall(PetscSNPrintf(s->name, sizeof(s->name), "synthetic tube"));
  PetscCall(LmTagTableSetStandard(&s->tags, LM_TAG_WALL));
  PetscCall(LmTagTableSetStandard(&s->tags, LM_TAG_INLET));
  PetscCall(LmTagTableSetStandard(&s->tags, LM_TAG_OUTLET0 + 1));
  for (int j = 0; j <= nseg; j++) {
    double C[3], T[3], N[3], B[3];
    synth_frame((double)j / nseg, L, bend, phi, C, T, N, B);
    for (int i = 0; i < n; i++) {
      double th = 2 * PETSC_PI * (i + 0.5 * (j % 2)) / n, rr = r(th, (double)j / nseg, ctx), x[3];
      for (int k = 0; k < 3; k++) x[k] = C[k] + rr * (cos(th) * N[k] + sin(th) * B[k]);
      PetscCall(LmSurfaceAddPoint(s, x, NULL));
    }
  }
  for (int j = 0; j < nseg; j++)
    for (int i = 0; i < n; i++) {
      LmInt a = j * n + i, b = j * n + (i + 1) % n, c = (j + 1) * n + i, d = (j + 1) * n + (i + 1) % n;
      if (j % 2 == 0) {
        PetscCall(LmSurfaceAddTriangle(s, a, b, c, LM_TAG_WALL, NULL));
        PetscCall(LmSurfaceAddTriangle(s, b, d, c, LM_TAG_WALL, NULL));
      } else {
        PetscCall(LmSurfaceAddTriangle(s, a, d, c, LM_TAG_WALL, NULL));
        PetscCall(LmSurfaceAddTriangle(s, a, b, d, LM_TAG_WALL, NULL));
      }
    }
  /* caps: concentric scaled rings, zipped */
  PetscCall(PetscMalloc1(n, &ring0));
  PetscCall(PetscMalloc1(n, &ring1));
  for (int end = 0; end < 2; end++) {
    int    j0 = end ? nseg : 0, m = PetscMax(2, (int)floor(n / (2 * PETSC_PI) + 0.5)), no = n;
    double C[3], T[3], N[3], B[3], off = 0.5 * (j0 % 2);
    LmInt  tag = end ? LM_TAG_OUTLET0 + 1 : LM_TAG_INLET, t0 = s->ntri;
    double rmin = PETSC_MAX_REAL;
    synth_frame((double)j0 / nseg, L, bend, phi, C, T, N, B);
    for (int i = 0; i < n; i++) ring0[i] = j0 * n + i;
    for (int i = 0; i < 64; i++) rmin = PetscMin(rmin, r(2 * PETSC_PI * i / 64, (double)j0 / nseg, ctx));
    for (int ring = m - 1; ring >= 0; ring--) {
      int    ni  = ring ? PetscMax(5, (int)floor((double)n * ring / m + 0.5)) : 1;
      double fr  = (double)ring / m, offi = ring ? 0.5 * ((m - ring) % 2) : 0;
      for (int k = 0; k < ni; k++) {
        /* inner rings blend towards a circle (rounder, so the angular zipper never folds) */
        double th = 2 * PETSC_PI * (k + offi) / ni, rr = fr * (fr * r(th, (double)j0 / nseg, ctx) + (1 - fr) * rmin), x[3];
        for (int q = 0; q < 3; q++) x[q] = C[q] + rr * (cos(th) * N[q] + sin(th) * B[q]);
        PetscCall(LmSurfaceAddPoint(s, x, &ring1[k]));
      }
      if (ni == 1) {
        for (int i = 0; i < no; i++) PetscCall(LmSurfaceAddTriangle(s, ring0[i], ring0[(i + 1) % no], ring1[0], tag, NULL));
      } else {
        /* zipper: outer vertex i at (i + off)/no, inner k at (k + offi)/ni, unwrapped */
        int i = 0, k = -1;
        while (i < no || k < ni - 1) {
          double a = (i + 1 + off) / no, b = (k + 1 + offi) / ni;
          if (k >= ni - 1 || (i < no && a <= b)) {
            PetscCall(LmSurfaceAddTriangle(s, ring0[i % no], ring0[(i + 1) % no], ring1[(k + ni) % ni], tag, NULL));
            i++;
          } else {
            PetscCall(LmSurfaceAddTriangle(s, ring0[i % no], ring1[(k + 1) % ni], ring1[(k + ni) % ni], tag, NULL));
            k++;
          }
        }
      }
      for (int k2 = 0; k2 < ni; k2++) ring0[k2] = ring1[k2];
      no  = ni;
      off = offi;
    }
    /* orient the cap outward: -T at the start, +T at the end */
    for (LmInt f = t0; f < s->ntri; f++) {
      LmInt  *q = &s->tri[3 * f];
      double  u[3], w[3], nn[3];
      LmSub3(&s->xyz[3 * q[1]], &s->xyz[3 * q[0]], u);
      LmSub3(&s->xyz[3 * q[2]], &s->xyz[3 * q[0]], w);
      LmCross3(u, w, nn);
      if ((end ? 1 : -1) * LmDot3(nn, T) < 0) {
        LmInt x = q[1];
        q[1]    = q[2];
        q[2]    = x;
      }
    }
  }
  PetscCall(PetscFree(ring0));
  PetscCall(PetscFree(ring1));
  /* wall outward: flip all wall triangles if the first one faces the axis */
  {
    double u[3], w[3], nn[3], C[3], T[3], N[3], B[3];
    synth_frame(0, L, bend, phi, C, T, N, B);
    LmSub3(&s->xyz[3 * s->tri[1]], &s->xyz[3 * s->tri[0]], u);
    LmSub3(&s->xyz[3 * s->tri[2]], &s->xyz[3 * s->tri[0]], w);
    LmCross3(u, w, nn);
    LmSub3(&s->xyz[3 * s->tri[0]], C, u);
    if (LmDot3(nn, u) < 0) {
      for (LmInt f = 0; f < s->ntri; f++)
        if (s->tag[f] == LM_TAG_WALL) {
          LmInt x          = s->tri[3 * f + 1];
          s->tri[3 * f + 1] = s->tri[3 * f + 2];
          s->tri[3 * f + 2] = x;
        }
      PetscCall(LmSurfaceInvalidate(s));
    }
  }
  *out = s;
  PetscFunctionReturn(0);
}

#endif
