/* Keeps the largest connected piece of a surface (union-find over the triangles' vertices, Tarjan,
 * JACM 22, 1975): isolated specks that the noise can create near the wall, like the debris of a real
 * threshold segmentation, are dropped. */
#include "phantom_impl.h"

static LmInt find(LmInt *p, LmInt x)
{
  while (p[x] != x) {
    p[x] = p[p[x]];
    x    = p[x];
  }
  return x;
}

PetscErrorCode LmPhKeepLargestComponent(LmSurface s, PetscInt *ndropped)
{
  LmInt *p, *cnt, best = -1, nk = 0;

  PetscFunctionBegin;
  *ndropped = 0;
  if (!s->ntri) PetscFunctionReturn(0);
  PetscCall(PetscMalloc1(s->np, &p));
  PetscCall(PetscCalloc1(s->np, &cnt));
  for (LmInt v = 0; v < s->np; v++) p[v] = v;
  for (LmInt t = 0; t < s->ntri; t++)
    for (int k = 1; k < 3; k++) {
      LmInt a = find(p, s->tri[3 * t]), b = find(p, s->tri[3 * t + k]);
      if (a != b) p[PetscMax(a, b)] = PetscMin(a, b);
    }
  for (LmInt t = 0; t < s->ntri; t++) cnt[find(p, s->tri[3 * t])]++;
  for (LmInt v = 0; v < s->np; v++)
    if (best < 0 || cnt[v] > cnt[best]) best = v;
  for (LmInt t = 0; t < s->ntri; t++)
    if (find(p, s->tri[3 * t]) == best) {
      for (int k = 0; k < 3; k++) s->tri[3 * nk + k] = s->tri[3 * t + k];
      s->tag[nk++] = s->tag[t];
    }
  *ndropped = s->ntri - nk;
  s->ntri   = nk;
  PetscCall(LmSurfaceInvalidate(s));
  PetscCall(LmSurfaceRemoveUnusedPoints(s, NULL));
  PetscCall(PetscFree(p));
  PetscCall(PetscFree(cnt));
  PetscFunctionReturn(0);
}
