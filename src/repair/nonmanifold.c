/* Non-manifold edges and vertices: "cutting" in the sense of Gueziec, Taubin, Lazarus and Horn, "Cutting
 * and stitching: converting sets of polygons to manifold surfaces", IEEE TVCG 7(2), 2001.
 *
 * Every edge shared by more than two triangles is cut (no adjacency across it).  Then the corners of each
 * vertex are grouped by union-find across the remaining (manifold) edges; each group is one fan (a disc or
 * a half-disc, since every edge now joins at most two triangles).  The first fan keeps the point, every
 * other fan gets a copy.  Afterwards no edge (as a pair of point indices) has more than two triangles:
 * two triangles on a cut edge can only share both copies if they are the two ends of the same fans, and
 * a fan has two ends.  Each copy is moved by 1% of the way towards the centroid of its fan's other
 * points, so the fans stay apart in formats without point indices (STL readers weld equal points).  O(n). */
#include "repair_impl.h"

/* with cut_inconsistent, edges whose two triangles run the same direction are cut too (used after
   LmRepairOrient on non-orientable pieces: cutting the edges where the orientation conflicts leaves an
   orientable surface) */
PetscErrorCode LmRepairSplitEdges(LmSurface s, PetscBool cut_inconsistent, LmInt *nedges_out, LmInt *nsplit_out)
{
  LmInt *twin, nnm, nh = 3 * s->ntri, *uf, *vstart, *corner, *newv, nsplit = 0, np0 = s->np;

  PetscFunctionBegin;
  PetscCall(LmRepairHalfEdges(s, &twin, &nnm));
  PetscCall(PetscMalloc1((size_t)nh + 1, &uf));
  for (LmInt h = 0; h < nh; h++) uf[h] = h;
  /* corner h = vertex tri[h] of triangle h/3.  A manifold edge h (a->b) with twin g joins the corners at a
     and at b of the two triangles. */
  for (LmInt h = 0; h < nh; h++) {
    LmInt g = twin[h];
    if (g < h) continue;
    if (cut_inconsistent && s->tri[g] == s->tri[h]) {
      nnm++;
      continue;
    }
    LmInt a = LmHeFrom(s, h), b = LmHeTo(s, h);
    LmInt ga = s->tri[g] == a ? g : LmHeNext(g), gb = s->tri[g] == b ? g : LmHeNext(g);
    LmInt x, y;
    x = LmUFFind(uf, h);
    y = LmUFFind(uf, ga);
    if (x != y) uf[x] = y;
    x = LmUFFind(uf, LmHeNext(h));
    y = LmUFFind(uf, gb);
    if (x != y) uf[x] = y;
  }
  PetscCall(LmRepairVertexCorners(s, &vstart, &corner));
  PetscCall(PetscMalloc1((size_t)nh + 1, &newv));
  for (LmInt h = 0; h < nh; h++) newv[h] = -1;
  for (LmInt v = 0; v < np0; v++) {
    LmInt first = -1;
    for (LmInt i = vstart[v]; i < vstart[v + 1]; i++) {
      LmInt r = LmUFFind(uf, corner[i]);
      if (first < 0) first = r;
      if (r == first) continue;
      if (newv[r] < 0) {
        double x[3] = {s->xyz[3 * (size_t)v], s->xyz[3 * (size_t)v + 1], s->xyz[3 * (size_t)v + 2]};
        PetscCall(LmSurfaceAddPoint(s, x, &newv[r]));
        nsplit++;
      }
    }
  }
  {
    double *acc;
    LmInt  *cnt;
    PetscCall(PetscCalloc2(3 * (size_t)nsplit + 3, &acc, (size_t)nsplit + 1, &cnt));
    for (LmInt h = 0; h < nh; h++) {
      LmInt r = LmUFFind(uf, h);
      if (newv[r] < 0) continue;
      LmInt k = newv[r] - np0, p = LmHeTo(s, h), q = s->tri[LmHePrev(h)];
      for (int d = 0; d < 3; d++) acc[3 * k + d] += s->xyz[3 * (size_t)p + d] + s->xyz[3 * (size_t)q + d];
      cnt[k] += 2;
    }
    for (LmInt h = 0; h < nh; h++) {
      LmInt r = LmUFFind(uf, h);
      if (newv[r] >= 0) s->tri[h] = newv[r];
    }
    for (LmInt k = 0; k < nsplit; k++)
      for (int d = 0; d < 3 && cnt[k]; d++) s->xyz[3 * (size_t)(np0 + k) + d] += 0.01 * (acc[3 * k + d] / cnt[k] - s->xyz[3 * (size_t)(np0 + k) + d]);
    PetscCall(PetscFree2(acc, cnt));
  }
  PetscCall(PetscFree(newv));
  PetscCall(PetscFree(vstart));
  PetscCall(PetscFree(corner));
  PetscCall(PetscFree(uf));
  PetscCall(PetscFree(twin));
  PetscCall(LmSurfaceInvalidate(s));
  if (nedges_out) *nedges_out = nnm;
  if (nsplit_out) *nsplit_out = nsplit;
  PetscFunctionReturn(0);
}

PetscErrorCode LmRepairSplitNonManifold(LmSurface s, LmInt *nedges, LmInt *nsplit)
{
  PetscFunctionBegin;
  PetscCall(LmRepairSplitEdges(s, PETSC_FALSE, nedges, nsplit));
  PetscFunctionReturn(0);
}
