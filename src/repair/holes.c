/* Small holes: boundary loops much shorter than the open ends (perimeter below max_hole times the longest
 * loop's perimeter), and loops of fewer than 6 edges (no vessel end is that coarse), are closed by ear clipping in their least-squares plane followed by Delaunay flips
 * (LmRepairTriangulateLoop without interior points, see caps.c), tagged like the wall around them. */
#include "repair_impl.h"

double LmRepairLoopLength(LmSurface s, const LmRepairLoops *L, LmInt k)
{
  LmInt  n = L->start[k + 1] - L->start[k];
  double l = 0;
  for (LmInt i = 0; i < n; i++) l += LmDist3(&s->xyz[3 * (size_t)L->vert[L->start[k] + i]], &s->xyz[3 * (size_t)L->vert[L->start[k] + (i + 1) % n]]);
  return l;
}

PetscErrorCode LmRepairFillHoles(LmSurface s, double max_hole, PetscBool fill_all, LmInt *nholes, LmInt *ntri)
{
  LmRepairLoops L;
  double        lmax = 0, *len;
  char         *which;
  LmInt        *tags, *nt, nh = 0, ntot = 0;

  PetscFunctionBegin;
  PetscCheck(max_hole >= 0 && max_hole <= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "maximum hole fraction %g must be in [0,1]", max_hole);
  PetscCall(LmRepairFindLoops(s, &L));
  PetscCall(PetscMalloc4(L.n + 1, &len, L.n + 1, &which, L.n + 1, &tags, L.n + 1, &nt));
  for (LmInt k = 0; k < L.n; k++) {
    len[k] = LmRepairLoopLength(s, &L, k);
    lmax   = PetscMax(lmax, len[k]);
  }
  {
    /* tag of the wall next to each loop: a triangle using the loop's first point */
    LmInt *vt;
    PetscCall(PetscMalloc1((size_t)s->np + 1, &vt));
    for (LmInt t = 0; t < s->ntri; t++)
      for (int i = 0; i < 3; i++) vt[s->tri[3 * t + i]] = t;
    for (LmInt k = 0; k < L.n; k++) {
      which[k] = fill_all || len[k] < max_hole * lmax || L.start[k + 1] - L.start[k] < 6;
      tags[k]  = s->tag[vt[L.vert[L.start[k]]]];
      if (tags[k] <= 0) tags[k] = LM_TAG_WALL;
      nh += which[k];
    }
    PetscCall(PetscFree(vt));
  }
  if (nh) PetscCall(LmRepairTriangulateLoops(s, &L, which, tags, PETSC_FALSE, NULL, nt, NULL, NULL));
  for (LmInt k = 0; k < L.n; k++)
    if (which[k]) ntot += nt[k];
  PetscCall(PetscFree4(len, which, tags, nt));
  PetscCall(LmRepairLoopsDestroy(&L));
  PetscCall(LmSurfaceInvalidate(s));
  if (nholes) *nholes = nh;
  if (ntri) *ntri = ntot;
  PetscFunctionReturn(0);
}
