/* lumen size fields: the target edge length h(x) in 3D, for the remesher, boundary layers and the
 * volume mesher.  Stored in an OpenVDB grid (sparse, narrow band around the surface) behind this C
 * interface (vdb_bridge.cxx).
 *
 *   LmSizeFieldCreate(&sf);
 *   LmSizeFieldSetFromOptions(sf, "remesh_");  // -remesh_size, -remesh_size_radius, ... (see below)
 *   LmSizeFieldBuild(sf, surface);             // builds the grid (no-op for a uniform field)
 *   h = LmSizeFieldEvaluate(sf, x);
 *   LmSizeFieldDestroy(&sf);
 * Not collective; Evaluate is thread-safe after Build. */
#ifndef LUMEN_SIZEFIELD_H
#define LUMEN_SIZEFIELD_H

#include "lmmesh.h"

typedef struct _p_LmSizeField *LmSizeField;

/* LmSizeFieldCreate - a uniform field h = 1 until set.  Output: sf. */
PETSC_EXTERN PetscErrorCode LmSizeFieldCreate(LmSizeField *sf);
PETSC_EXTERN PetscErrorCode LmSizeFieldDestroy(LmSizeField *sf);
/* LmSizeFieldSetUniform - h(x) = h everywhere (h > 0). */
PETSC_EXTERN PetscErrorCode LmSizeFieldSetUniform(LmSizeField sf, double h);
/* LmSizeFieldSetRadius - h(x) = f * r(x), r the local lumen radius (from an unsigned distance field of
   the surface: the distance to the medial surface along the inward normal).  f > 0. */
PETSC_EXTERN PetscErrorCode LmSizeFieldSetRadius(LmSizeField sf, double f);
/* LmSizeFieldSetCurvature - h(x) <= 2 pi / (n kappa(x)): n elements per full turn of the largest
   principal curvature (0 = off). */
PETSC_EXTERN PetscErrorCode LmSizeFieldSetCurvature(LmSizeField sf, double n);
/* LmSizeFieldSetClamp - hmin <= h <= hmax (0 = no bound). */
PETSC_EXTERN PetscErrorCode LmSizeFieldSetClamp(LmSizeField sf, double hmin, double hmax);
/* LmSizeFieldSetGradation - |grad h| bounded so that neighbouring sizes differ by at most a factor
   g per edge length (g >= 1; 0 = off). */
PETSC_EXTERN PetscErrorCode LmSizeFieldSetGradation(LmSizeField sf, double g);
/* LmSizeFieldSetVoxelSize - grid spacing used by LmSizeFieldBuild (0, the default: max(diag/400, half
   the mean edge length)); a coarser grid is cheaper (the volume mesher's core sizes use the mean edge). */
PETSC_EXTERN PetscErrorCode LmSizeFieldSetVoxelSize(LmSizeField sf, double vs);
/* LmSizeFieldSetFromOptions - reads -<prefix>size h, -<prefix>size_radius f,
   -<prefix>size_curvature n, -<prefix>size_min, -<prefix>size_max, -<prefix>gradation g. */
PETSC_EXTERN PetscErrorCode LmSizeFieldSetFromOptions(LmSizeField sf, const char *prefix);
/* LmSizeFieldBuild - samples the field on a grid around surface s (needed for the radius and
   curvature modes; a uniform field needs no grid).  The grid spacing is set from s. */
PETSC_EXTERN PetscErrorCode LmSizeFieldBuild(LmSizeField sf, LmSurface s);
/* LmSizeFieldEvaluate - h at x (trilinear in the grid; the nearest stored value off the band). */
PETSC_EXTERN double LmSizeFieldEvaluate(LmSizeField sf, const double x[3]);
/* LmSizeFieldIsUniform - true when no grid is used (then h = uniform value). */
PETSC_EXTERN PetscBool LmSizeFieldIsUniform(LmSizeField sf);
/* LmSizeFieldScale - multiply every size by s (used to hit a triangle-count target). */
PETSC_EXTERN PetscErrorCode LmSizeFieldScale(LmSizeField sf, double s);
/* LmSizeFieldIntegrate - estimated number of equilateral triangles of size h(x) to cover s:
   sum over triangles of area / (sqrt(3)/4 h^2). */
PETSC_EXTERN PetscErrorCode LmSizeFieldIntegrate(LmSizeField sf, LmSurface s, double *ntri);

#endif
