/* Small disconnected pieces: edge-connected components by union-find over the manifold half-edge twins;
 * a piece whose area is below frac times the total area is dropped.  O(n alpha(n)). */
#include "repair_impl.h"

PetscErrorCode LmRepairRemoveSmallComponents(LmSurface s, double frac, LmInt *ncomp_out, LmInt *ntri_out)
{
  LmInt  *twin, *uf, ncomp = 0, ntri = 0;
  double *area, total = 0;
  char   *del;

  PetscFunctionBegin;
  PetscCheck(frac >= 0 && frac < 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "minimum component fraction %g must be in [0,1)", frac);
  PetscCall(LmRepairHalfEdges(s, &twin, NULL));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &uf));
  for (LmInt t = 0; t < s->ntri; t++) uf[t] = t;
  for (LmInt h = 0; h < 3 * s->ntri; h++)
    if (twin[h] >= 0) {
      LmInt a = LmUFFind(uf, h / 3), b = LmUFFind(uf, twin[h] / 3);
      if (a != b) uf[a] = b;
    }
  /* shared vertices also join pieces (a bow-tie is one piece here) */
  {
    LmInt *first;
    PetscCall(PetscMalloc1((size_t)s->np + 1, &first));
    for (LmInt v = 0; v < s->np; v++) first[v] = -1;
    for (LmInt h = 0; h < 3 * s->ntri; h++) {
      LmInt v = s->tri[h];
      if (first[v] < 0) first[v] = h / 3;
      else {
        LmInt a = LmUFFind(uf, h / 3), b = LmUFFind(uf, first[v]);
        if (a != b) uf[a] = b;
      }
    }
    PetscCall(PetscFree(first));
  }
  PetscCall(PetscCalloc1((size_t)s->ntri + 1, &area));
  for (LmInt t = 0; t < s->ntri; t++) {
    double a = LmRepairTriangleArea(s, t);
    area[LmUFFind(uf, t)] += a;
    total += a;
  }
  PetscCall(PetscCalloc1((size_t)s->ntri + 1, &del));
  for (LmInt t = 0; t < s->ntri; t++) {
    LmInt r = LmUFFind(uf, t);
    if (r == t && area[t] < frac * total) ncomp++;
    if (area[r] < frac * total) {
      del[t] = 1;
      ntri++;
    }
  }
  PetscCall(LmRepairDeleteTriangles(s, del));
  PetscCall(LmSurfaceRemoveUnusedPoints(s, NULL));
  PetscCall(PetscFree(del));
  PetscCall(PetscFree(area));
  PetscCall(PetscFree(uf));
  PetscCall(PetscFree(twin));
  if (ncomp_out) *ncomp_out = ncomp;
  if (ntri_out) *ntri_out = ntri;
  PetscFunctionReturn(0);
}
