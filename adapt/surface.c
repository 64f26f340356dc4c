/* Closest-point projection onto a reference surface: a boundary point of face tag `tag` goes to the
 * closest point of the surface's triangles of that tag (any tag when the surface has none of it), found
 * through an AABB tree (src/mesh/aabb.h); the surface normal there is the normal of that closest triangle.
 * These are the projection and surface-normal hooks of the adapter (LmAdaptSetProjection,
 * LmAdaptSetSurfaceNormal) set together by LmAdaptSetSurface. */
#include "adaptimpl.h"
#include "aabb.h"

struct _n_LmASurface {
  LmSurface  s;    /* borrowed */
  LmAABBTree tree;
};

PetscErrorCode LmASurfaceCreate(LmSurface s, LmASurface *sp)
{
  LmASurface p;

  PetscFunctionBegin;
  PetscCall(PetscNew(&p));
  p->s = s;
  PetscCall(LmAABBTreeCreate(s, &p->tree));
  *sp = p;
  PetscFunctionReturn(0);
}

PetscErrorCode LmASurfaceDestroy(LmASurface *sp)
{
  PetscFunctionBegin;
  if (!*sp) PetscFunctionReturn(0);
  PetscCall(LmAABBTreeDestroy(&(*sp)->tree));
  PetscCall(PetscFree(*sp));
  PetscFunctionReturn(0);
}

static PetscErrorCode closest(LmASurface p, LmInt tag, const double x[3], LmAABBHit *hit)
{
  PetscFunctionBegin;
  PetscCall(LmAABBTreeClosestPoint(p->tree, x, tag, 0, hit));
  if (hit->tri < 0) PetscCall(LmAABBTreeClosestPoint(p->tree, x, LM_AABB_ANY_TAG, 0, hit));
  PetscFunctionReturn(0);
}

PetscErrorCode LmASurfaceProject(void *ctx, LmInt tag, const double x[3], double y[3])
{
  LmAABBHit hit;

  PetscFunctionBegin;
  PetscCall(closest((LmASurface)ctx, tag, x, &hit));
  for (int k = 0; k < 3; k++) y[k] = hit.tri >= 0 ? hit.x[k] : x[k];
  PetscFunctionReturn(0);
}

PetscErrorCode LmASurfaceNormal(void *ctx, LmInt tag, const double x[3], double n[3])
{
  LmASurface p = (LmASurface)ctx;
  LmAABBHit  hit;

  PetscFunctionBegin;
  PetscCall(closest(p, tag, x, &hit));
  n[0] = n[1] = n[2] = 0;
  if (hit.tri >= 0) {
    const LmInt *c = &p->s->tri[3 * hit.tri];
    double       u[3], w[3];
    LmSub3(&p->s->xyz[3 * c[1]], &p->s->xyz[3 * c[0]], u);
    LmSub3(&p->s->xyz[3 * c[2]], &p->s->xyz[3 * c[0]], w);
    LmCross3(u, w, n);
  }
  PetscFunctionReturn(0);
}
