/* Self-intersections: pairs of triangles that share no point and intersect.  Broad phase and exact
 * triangle-triangle test come from the mesh core's AABB tree (src/mesh/aabb.h, LmSurfaceFindSelfIntersections)
 * once it is available; until then the check reports "not checked" (count -1). */
#include "repair_impl.h"

PetscErrorCode LmRepairFindSelfIntersections(LmSurface s, LmInt maxlist, LmInt *count, LmRepairIntersection *list)
{
  PetscFunctionBegin;
  *count = -1;
  PetscFunctionReturn(0);
}
