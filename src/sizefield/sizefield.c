/* Size fields, C front end (see lmsizefield.h): parameters, options, the uniform field, evaluation and
 * integration.  The grid of the radius / curvature / gradation modes is built by the OpenVDB module
 * (vdb_bridge.cxx, liblumen_vdb.so), loaded on first use only (src/io/module.c). */
#include "sizefieldimpl.h"
#include "lmio.h"
#include <math.h>

PetscErrorCode LmSizeFieldCreate(LmSizeField *sf)
{
  PetscFunctionBegin;
  PetscCall(PetscCalloc1(1, sf));
  (*sf)->h     = 1;
  (*sf)->scale = 1;
  (*sf)->hfar  = 1;
  PetscFunctionReturn(0);
}

static void grid_reset(LmSizeField sf)
{
  if (sf->grid && sf->gridfree) sf->gridfree(sf->grid);
  sf->grid     = NULL;
  sf->sample   = NULL;
  sf->gridfree = NULL;
}

PetscErrorCode LmSizeFieldDestroy(LmSizeField *sf)
{
  PetscFunctionBegin;
  if (!*sf) PetscFunctionReturn(0);
  grid_reset(*sf);
  PetscCall(PetscFree(*sf));
  PetscFunctionReturn(0);
}

PetscErrorCode LmSizeFieldSetUniform(LmSizeField sf, double h)
{
  PetscFunctionBegin;
  PetscCheck(h > 0 && isfinite(h), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "size field: uniform size %g must be positive", h);
  sf->h = h;
  PetscFunctionReturn(0);
}

PetscErrorCode LmSizeFieldSetRadius(LmSizeField sf, double f)
{
  PetscFunctionBegin;
  PetscCheck(f >= 0 && isfinite(f), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "size field: radius factor %g must be >= 0", f);
  sf->radius = f;
  PetscFunctionReturn(0);
}

PetscErrorCode LmSizeFieldSetCurvature(LmSizeField sf, double n)
{
  PetscFunctionBegin;
  PetscCheck(n >= 0 && isfinite(n), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "size field: curvature resolution %g must be >= 0", n);
  sf->curvature = n;
  PetscFunctionReturn(0);
}

PetscErrorCode LmSizeFieldSetClamp(LmSizeField sf, double hmin, double hmax)
{
  PetscFunctionBegin;
  PetscCheck(hmin >= 0 && hmax >= 0 && (hmax == 0 || hmin <= hmax), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "size field: bad clamp [%g, %g]", hmin, hmax);
  sf->hmin = hmin;
  sf->hmax = hmax;
  PetscFunctionReturn(0);
}

PetscErrorCode LmSizeFieldSetVoxelSize(LmSizeField sf, double vs)
{
  PetscFunctionBegin;
  PetscCheck(vs >= 0 && isfinite(vs), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "size field: voxel size %g must be >= 0", vs);
  sf->voxel = vs;
  PetscFunctionReturn(0);
}

PetscErrorCode LmSizeFieldSetGradation(LmSizeField sf, double g)
{
  PetscFunctionBegin;
  PetscCheck(g == 0 || g >= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "size field: gradation %g must be >= 1 (or 0 = off)", g);
  sf->gradation = g;
  PetscFunctionReturn(0);
}

PetscErrorCode LmSizeFieldSetFromOptions(LmSizeField sf, const char *prefix)
{
  PetscBool set;
  PetscReal v;

  PetscFunctionBegin;
  PetscOptionsBegin(PETSC_COMM_SELF, prefix, "Size field", "LmSizeField");
  v = sf->h;
  PetscCall(PetscOptionsReal("-size", "uniform target edge length", "LmSizeFieldSetUniform", v, &v, &set));
  if (set) PetscCall(LmSizeFieldSetUniform(sf, v));
  v = sf->radius;
  PetscCall(PetscOptionsReal("-size_radius", "h = f * local lumen radius (0 = off)", "LmSizeFieldSetRadius", v, &v, &set));
  if (set) PetscCall(LmSizeFieldSetRadius(sf, v));
  v = sf->curvature;
  PetscCall(PetscOptionsReal("-size_curvature", "elements per 2 pi of curvature (0 = off)", "LmSizeFieldSetCurvature", v, &v, &set));
  if (set) PetscCall(LmSizeFieldSetCurvature(sf, v));
  PetscReal lo = sf->hmin, hi = sf->hmax;
  PetscCall(PetscOptionsReal("-size_min", "smallest size (0 = none)", "LmSizeFieldSetClamp", lo, &lo, NULL));
  PetscCall(PetscOptionsReal("-size_max", "largest size (0 = none)", "LmSizeFieldSetClamp", hi, &hi, NULL));
  PetscCall(LmSizeFieldSetClamp(sf, lo, hi));
  v = sf->gradation;
  PetscCall(PetscOptionsReal("-gradation", "size ratio bound between neighbours (>= 1, 0 = off)", "LmSizeFieldSetGradation", v, &v, &set));
  if (set) PetscCall(LmSizeFieldSetGradation(sf, v));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

PetscBool LmSizeFieldIsUniform(LmSizeField sf) { return sf->grid ? PETSC_FALSE : PETSC_TRUE; }

PetscErrorCode LmSizeFieldScale(LmSizeField sf, double s)
{
  PetscFunctionBegin;
  PetscCheck(s > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "size field: scale %g must be positive", s);
  sf->scale *= s;
  PetscFunctionReturn(0);
}

double LmSizeFieldEvaluate(LmSizeField sf, const double x[3])
{
  if (!sf->grid) return sf->scale * LmSizeFieldClampValue(sf, sf->h);
  double h = sf->sample(sf->grid, x);
  if (!(h > 0)) h = sf->hfar;
  return sf->scale * h;
}

PetscErrorCode LmSizeFieldBuild(LmSizeField sf, LmSurface s)
{
  LmSizeFieldVdbBuildFn build;

  PetscFunctionBegin;
  grid_reset(sf);
  if (sf->radius <= 0 && sf->curvature <= 0 && sf->gradation <= 0) PetscFunctionReturn(0);
  PetscCheck(s->np > 0 && s->ntri > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: size field of an empty surface", s->name);
  PetscCall(LmModuleSymbol("vdb", "LmSizeFieldVdbBuild", (void **)&build));
  PetscCall(build(sf, s));
  PetscFunctionReturn(0);
}

PetscErrorCode LmSizeFieldIntegrate(LmSizeField sf, LmSurface s, double *ntri)
{
  double n = 0;

  PetscFunctionBegin;
  for (LmInt t = 0; t < s->ntri; t++) {
    const LmInt *v = s->tri + 3 * t;
    double       e1[3], e2[3], c[3], x[3];
    LmSub3(s->xyz + 3 * v[1], s->xyz + 3 * v[0], e1);
    LmSub3(s->xyz + 3 * v[2], s->xyz + 3 * v[0], e2);
    LmCross3(e1, e2, c);
    for (int i = 0; i < 3; i++) x[i] = (s->xyz[3 * v[0] + i] + s->xyz[3 * v[1] + i] + s->xyz[3 * v[2] + i]) / 3;
    double h = LmSizeFieldEvaluate(sf, x);
    n += 0.5 * LmNorm3(c) / (sqrt(3.0) / 4 * h * h);
  }
  *ntri = n;
  PetscFunctionReturn(0);
}
