/* Private to src/sizefield: the size field object, shared by the C front end (sizefield.c: options,
 * uniform fields, evaluation, integration) and the OpenVDB grid builder in the lazily loaded module
 * liblumen_vdb.so (vdb_bridge.cxx), so that a uniform field never loads OpenVDB. */
#ifndef LUMEN_SIZEFIELD_IMPL_H
#define LUMEN_SIZEFIELD_IMPL_H
#include "lmsizefield.h"

#ifdef __cplusplus
extern "C" {
#endif

struct _p_LmSizeField {
  double h, radius, curvature, hmin, hmax, gradation, scale, voxel;
  double hfar;                                     /* value off the stamped band */
  void  *grid;                                     /* the module's grid, NULL for a uniform field */
  double (*sample)(void *grid, const double x[3]); /* trilinear sample of grid (module code) */
  void (*gridfree)(void *grid);
};

static inline double LmSizeFieldClampValue(const struct _p_LmSizeField *sf, double h)
{
  if (sf->hmin > 0 && h < sf->hmin) h = sf->hmin;
  if (sf->hmax > 0 && h > sf->hmax) h = sf->hmax;
  return h;
}

/* LmSizeFieldVdbBuild - (module liblumen_vdb.so) builds sf->grid, sample, gridfree and hfar from s for
   the radius / curvature / gradation modes.  Not collective. */
typedef PetscErrorCode (*LmSizeFieldVdbBuildFn)(LmSizeField sf, LmSurface s);

#ifdef __cplusplus
}
#endif
#endif
