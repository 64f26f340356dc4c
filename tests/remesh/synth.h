/* Synthetic test surfaces for the remesh tests (in memory, no I/O): a hemisphere, a capped tube with
 * tagged caps, a long cylinder strip, a noisy tube and a torus.  Triangles are counter-clockwise seen
 * from outside. */
#ifndef LUMEN_TEST_SYNTH_H
#define LUMEN_TEST_SYNTH_H
#include "lmmesh.h"
#include <math.h>
#include <stdio.h>

/* grid surface x(i,j), i in [0,nu] (periodic when pu), j in [0,nv]; triangles split alternately */
typedef void (*SynthFn)(double u, double v, double x[3], void *ctx);
static PetscErrorCode synth_grid(LmSurface s, LmInt nu, LmInt nv, PetscBool pu, SynthFn f, void *ctx, LmInt tag, LmInt *base_out)
{
  LmInt cols = pu ? nu : nu + 1, base = s->np;
  PetscFunctionBegin;
  for (LmInt j = 0; j <= nv; j++)
    for (LmInt i = 0; i < cols; i++) {
      double x[3];
      f((double)i / nu, (double)j / nv, x, ctx);
      PetscCall(LmSurfaceAddPoint(s, x, NULL));
    }
  for (LmInt j = 0; j < nv; j++)
    for (LmInt i = 0; i < nu; i++) {
      LmInt a = base + j * cols + i, b = base + j * cols + (i + 1) % cols, c = base + (j + 1) * cols + (i + 1) % cols, d = base + (j + 1) * cols + i;
      if ((i + j) % 2) {
        PetscCall(LmSurfaceAddTriangle(s, a, b, c, tag, NULL));
        PetscCall(LmSurfaceAddTriangle(s, a, c, d, tag, NULL));
      } else {
        PetscCall(LmSurfaceAddTriangle(s, a, b, d, tag, NULL));
        PetscCall(LmSurfaceAddTriangle(s, b, c, d, tag, NULL));
      }
    }
  if (base_out) *base_out = base;
  PetscFunctionReturn(0);
}

typedef struct {
  double R, L, noise;
} TubeCtx;

static double synth_hash(double a, double b)
{
  double x = sin(a * 127.1 + b * 311.7) * 43758.5453;
  return x - floor(x) - 0.5;
}

static void tube_fn(double u, double v, double x[3], void *ctx)
{
  TubeCtx *c = (TubeCtx *)ctx;
  double   r = c->R * (1 + c->noise * synth_hash(u, v));
  x[0]       = r * cos(2 * PETSC_PI * u);
  x[1]       = r * sin(2 * PETSC_PI * u);
  x[2]       = c->L * v;
}

static void hemi_fn(double u, double v, double x[3], void *ctx)
{
  double R = *(double *)ctx, th = 0.5 * PETSC_PI * (1 - v) + 1e-3 * 0; /* v = 0 equator, v = 1 pole */
  double rr = R * cos(0.5 * PETSC_PI * v);
  (void)th;
  x[0] = rr * cos(2 * PETSC_PI * u);
  x[1] = rr * sin(2 * PETSC_PI * u);
  x[2] = R * sin(0.5 * PETSC_PI * v);
}

/* hemisphere z >= 0 with the pole row collapsed: grid rows up to just below the pole plus a fan */
PETSC_UNUSED static PetscErrorCode synth_hemisphere(double R, LmInt nu, LmInt nv, LmSurface *s)
{
  LmInt base, pole;
  double p[3] = {0, 0, R};
  PetscFunctionBegin;
  PetscCall(LmSurfaceCreate(s));
  /* rows j = 0..nv-1 of hemi_fn with v scaled so that the last row is below the pole */
  {
    double Rl = R;
    PetscCall(synth_grid(*s, nu, nv - 1, PETSC_TRUE, hemi_fn, &Rl, LM_TAG_WALL, &base));
    /* the grid used v in [0,1] over nv-1 rows: remap z so that the top row is at v = (nv-1)/nv */
    for (LmInt j = 0; j <= nv - 1; j++)
      for (LmInt i = 0; i < nu; i++) {
        double *x = (*s)->xyz + 3 * (base + j * nu + i), v = (double)j / nv, rr = R * cos(0.5 * PETSC_PI * v);
        x[0] = rr * cos(2 * PETSC_PI * i / nu);
        x[1] = rr * sin(2 * PETSC_PI * i / nu);
        x[2] = R * sin(0.5 * PETSC_PI * v);
      }
  }
  PetscCall(LmSurfaceAddPoint(*s, p, &pole));
  for (LmInt i = 0; i < nu; i++) PetscCall(LmSurfaceAddTriangle(*s, base + (nv - 1) * nu + i, base + (nv - 1) * nu + (i + 1) % nu, pole, LM_TAG_WALL, NULL));
  PetscFunctionReturn(0);
}

/* open tube (radius R, length L), nu around, nv along, radial noise (relative) */
static PetscErrorCode synth_tube(double R, double L, double noise, LmInt nu, LmInt nv, LmSurface *s)
{
  TubeCtx c = {R, L, noise};
  PetscFunctionBegin;
  PetscCall(LmSurfaceCreate(s));
  PetscCall(synth_grid(*s, nu, nv, PETSC_TRUE, tube_fn, &c, LM_TAG_WALL, NULL));
  PetscFunctionReturn(0);
}

/* closed tube: caps are fans tagged inlet (z = 0) and outlet_1 (z = L) */
PETSC_UNUSED static PetscErrorCode synth_capped_tube(double R, double L, LmInt nu, LmInt nv, LmInt nrings, LmSurface *s)
{
  PetscFunctionBegin;
  PetscCall(synth_tube(R, L, 0, nu, nv, s));
  for (int end = 0; end < 2; end++) {
    LmInt  row = end ? nv * nu : 0, prev = row, tag = end ? LM_TAG_OUTLET0 + 1 : LM_TAG_INLET, c;
    for (LmInt k = 1; k < nrings; k++) {
      LmInt  b = (*s)->np;
      double rr = R * (1 - (double)k / nrings);
      for (LmInt i = 0; i < nu; i++) {
        double x[3] = {rr * cos(2 * PETSC_PI * i / nu), rr * sin(2 * PETSC_PI * i / nu), end ? L : 0};
        PetscCall(LmSurfaceAddPoint(*s, x, NULL));
      }
      for (LmInt i = 0; i < nu; i++) {
        LmInt a = prev + i, bb = prev + (i + 1) % nu, cc = b + (i + 1) % nu, d = b + i;
        if (end) {
          PetscCall(LmSurfaceAddTriangle(*s, a, bb, cc, tag, NULL));
          PetscCall(LmSurfaceAddTriangle(*s, a, cc, d, tag, NULL));
        } else {
          PetscCall(LmSurfaceAddTriangle(*s, a, cc, bb, tag, NULL));
          PetscCall(LmSurfaceAddTriangle(*s, a, d, cc, tag, NULL));
        }
      }
      prev = b;
    }
    double x[3] = {0, 0, end ? L : 0};
    PetscCall(LmSurfaceAddPoint(*s, x, &c));
    for (LmInt i = 0; i < nu; i++) {
      if (end) PetscCall(LmSurfaceAddTriangle(*s, prev + i, prev + (i + 1) % nu, c, tag, NULL));
      else PetscCall(LmSurfaceAddTriangle(*s, prev + (i + 1) % nu, prev + i, c, tag, NULL));
    }
  }
  PetscCall(LmTagTableSetStandard(&(*s)->tags, LM_TAG_WALL));
  PetscCall(LmTagTableSetStandard(&(*s)->tags, LM_TAG_INLET));
  PetscCall(LmTagTableSetStandard(&(*s)->tags, LM_TAG_OUTLET0 + 1));
  PetscFunctionReturn(0);
}

typedef struct {
  double R, W, L;
} StripCtx;
static void strip_fn(double u, double v, double x[3], void *ctx)
{
  StripCtx *c = (StripCtx *)ctx;
  double    a = c->W / c->R * (u - 0.5);
  x[0]        = c->R * cos(a);
  x[1]        = c->R * sin(a);
  x[2]        = c->L * v;
}
/* a long strip of a cylinder (a disc, one boundary loop): width W along the circumference, length L */
PETSC_UNUSED static PetscErrorCode synth_strip(double R, double W, double L, LmInt nu, LmInt nv, LmSurface *s)
{
  StripCtx c = {R, W, L};
  PetscFunctionBegin;
  PetscCall(LmSurfaceCreate(s));
  PetscCall(synth_grid(*s, nu, nv, PETSC_FALSE, strip_fn, &c, LM_TAG_WALL, NULL));
  PetscFunctionReturn(0);
}

typedef struct {
  double R, r;
} TorusCtx;
static void torus_fn(double u, double v, double x[3], void *ctx)
{
  TorusCtx *c = (TorusCtx *)ctx;
  double    a = 2 * PETSC_PI * u, b = 2 * PETSC_PI * v;
  x[0]        = (c->R + c->r * cos(b)) * cos(a);
  x[1]        = (c->R + c->r * cos(b)) * sin(a);
  x[2]        = c->r * sin(b);
}
PETSC_UNUSED static PetscErrorCode synth_torus(double R, double r, LmInt nu, LmInt nv, LmSurface *s)
{
  TorusCtx c = {R, r};
  LmInt    base;
  PetscFunctionBegin;
  PetscCall(LmSurfaceCreate(s));
  PetscCall(synth_grid(*s, nu, nv, PETSC_TRUE, torus_fn, &c, LM_TAG_WALL, &base));
  /* close in v: the last row duplicates the first; merge */
  for (LmInt t = 0; t < (*s)->ntri; t++)
    for (int k = 0; k < 3; k++)
      if ((*s)->tri[3 * t + k] >= base + nv * nu) (*s)->tri[3 * t + k] -= nv * nu;
  (*s)->np -= nu;
  PetscCall(LmSurfaceInvalidate(*s));
  PetscFunctionReturn(0);
}

/* write OBJ (for meshcheck.py cross-checks); returns 0 */
PETSC_UNUSED static PetscErrorCode synth_write_obj(LmSurface s, const char *path)
{
  FILE *f = fopen(path, "w");
  PetscFunctionBegin;
  PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot write", path);
  for (LmInt v = 0; v < s->np; v++) fprintf(f, "v %.17g %.17g %.17g\n", s->xyz[3 * v], s->xyz[3 * v + 1], s->xyz[3 * v + 2]);
  for (LmInt t = 0; t < s->ntri; t++) fprintf(f, "f %d %d %d\n", (int)s->tri[3 * t] + 1, (int)s->tri[3 * t + 1] + 1, (int)s->tri[3 * t + 2] + 1);
  fclose(f);
  PetscFunctionReturn(0);
}
#endif
