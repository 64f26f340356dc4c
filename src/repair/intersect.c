/* Self-intersections: pairs of triangles that intersect other than through shared points/edges, found
 * with the mesh core's AABB tree and exact triangle-triangle tests (src/mesh/aabb.h,
 * LmSurfaceFindSelfIntersections); repair reports them with their location (it does not resolve them). */
#include "repair_impl.h"
#include "aabb.h"

PetscErrorCode LmRepairFindSelfIntersections(LmSurface s, LmInt nskip, const LmInt *skip, LmInt nthreads, LmInt maxlist, LmInt *count, LmRepairIntersection *list)
{
  LmInt  *pairs = NULL, n = 0;
  double *loc   = NULL;

  PetscFunctionBegin;
  if (maxlist < 0 || !list) maxlist = 0;
  if (maxlist) PetscCall(PetscMalloc2(2 * (size_t)maxlist, &pairs, 3 * (size_t)maxlist, &loc));
  PetscCall(LmSurfaceFindSelfIntersectionsThreads(s, nskip, skip, nthreads, maxlist, &n, pairs, loc));
  for (LmInt k = 0; k < PetscMin(n, maxlist); k++) {
    list[k].ta = pairs[2 * k];
    list[k].tb = pairs[2 * k + 1];
    for (int d = 0; d < 3; d++) list[k].x[d] = loc[3 * k + d];
  }
  if (maxlist) PetscCall(PetscFree2(pairs, loc));
  *count = n;
  PetscFunctionReturn(0);
}
