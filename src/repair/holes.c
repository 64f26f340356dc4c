/* Holes: boundary loops much shorter than the open ends (perimeter below max_hole times the longest
 * loop's perimeter), loops of fewer than 6 edges (no vessel end is that coarse), and loops lying in the
 * wall around them (the rim triangles' normals are on average within 45 degrees of the loop's Newell
 * normal, whereas the wall at a cut vessel end is perpendicular to the cut plane) are closed by ear clipping in their least-squares plane followed by Delaunay flips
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
  LmInt *twin, *out;
  double *tang;
  PetscCall(LmRepairHalfEdges(s, &twin, NULL));
  PetscCall(LmRepairFindLoopsTwin(s, twin, &L));
  PetscCall(PetscMalloc1((size_t)s->np + 1, &out));
  PetscCall(PetscCalloc1((size_t)L.n + 1, &tang));
  for (LmInt h = 0; h < 3 * s->ntri; h++)
    if (twin[h] == -1) out[s->tri[h]] = h;
  for (LmInt k = 0; k < L.n; k++) { /* mean |cos| between the rim triangles and the loop's plane normal */
    LmInt  n = L.start[k + 1] - L.start[k], *lv = &L.vert[L.start[k]];
    double nw[3] = {0, 0, 0}, l;
    for (LmInt i = 0; i < n; i++) {
      const double *a = &s->xyz[3 * (size_t)lv[i]], *b = &s->xyz[3 * (size_t)lv[(i + 1) % n]];
      nw[0] += (a[1] - b[1]) * (a[2] + b[2]);
      nw[1] += (a[2] - b[2]) * (a[0] + b[0]);
      nw[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    l = LmNorm3(nw);
    for (LmInt i = 0; i < n && l > 0; i++) {
      LmInt         t = out[lv[i]] / 3;
      const double *a = &s->xyz[3 * (size_t)s->tri[3 * t]], *b = &s->xyz[3 * (size_t)s->tri[3 * t + 1]], *c = &s->xyz[3 * (size_t)s->tri[3 * t + 2]];
      double        u[3], w[3], nt[3], lt;
      LmSub3(b, a, u);
      LmSub3(c, a, w);
      LmCross3(u, w, nt);
      lt = LmNorm3(nt);
      if (lt > 0) tang[k] += PetscAbsReal(LmDot3(nt, nw)) / (lt * l * n);
    }
  }
  PetscCall(PetscFree(out));
  PetscCall(PetscFree(twin));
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
      which[k] = fill_all || len[k] < max_hole * lmax || L.start[k + 1] - L.start[k] < 6 || tang[k] > 0.7071;
      PetscCall(PetscInfo(NULL, "loop %d: %d edges, perimeter %g (%.3g of the longest), rim tangency %.3f: %s\n", (int)k, (int)(L.start[k + 1] - L.start[k]), len[k], len[k] / lmax, tang[k], which[k] ? "hole" : "open end"));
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
  PetscCall(PetscFree(tang));
  PetscCall(LmRepairLoopsDestroy(&L));
  PetscCall(LmSurfaceInvalidate(s));
  if (nholes) *nholes = nh;
  if (ntri) *ntri = ntot;
  PetscFunctionReturn(0);
}
