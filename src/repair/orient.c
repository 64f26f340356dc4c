/* Orientation: consistent by breadth-first search over the manifold adjacency (a neighbour sharing an
 * edge in the same direction is flipped relative to its parent), then outward: the signed enclosed volume
 * (1/6) sum a.(b x c) of each component must be positive.  An open component is closed virtually by the
 * cone from the centroid of each boundary loop over the loop's reversed edges before the volume is taken.
 * O(n). */
#include "repair_impl.h"

static inline double tet6(const double *a, const double *b, const double *c)
{
  double n[3];
  LmCross3(b, c, n);
  return LmDot3(a, n);
}

PetscErrorCode LmRepairOrient(LmSurface s, LmInt *nflipped_out, LmInt *ncomp_out, LmInt *nbad_out)
{
  LmInt  *twin, *flip, *comp, *queue, nc = 0, nflip = 0, nbad = 0, ncflip = 0;
  double *vol;

  PetscFunctionBegin;
  PetscCall(LmRepairHalfEdges(s, &twin, NULL));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &flip));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &comp));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &queue));
  for (LmInt t = 0; t < s->ntri; t++) comp[t] = -1;
  for (LmInt t0 = 0; t0 < s->ntri; t0++) {
    if (comp[t0] >= 0) continue;
    LmInt qh = 0, qt = 0;
    comp[t0] = nc;
    flip[t0] = 0;
    queue[qt++] = t0;
    while (qh < qt) {
      LmInt t = queue[qh++];
      for (int e = 0; e < 3; e++) {
        LmInt h = 3 * t + e, g = twin[h];
        if (g < 0) continue;
        LmInt u = g / 3, same = (s->tri[g] == s->tri[h]), want = flip[t] ^ same;
        if (comp[u] < 0) {
          comp[u]     = nc;
          flip[u]     = want;
          queue[qt++] = u;
        } else if (flip[u] != want && h < g) nbad++;
      }
    }
    nc++;
  }
  for (LmInt t = 0; t < s->ntri; t++)
    if (flip[t]) {
      LmInt tmp        = s->tri[3 * t + 1];
      s->tri[3 * t + 1] = s->tri[3 * t + 2];
      s->tri[3 * t + 2] = tmp;
      nflip++;
    }
  PetscCall(LmSurfaceInvalidate(s));
  if (nflip) PetscCall(PetscFree(twin)); /* flipping renumbers half-edges */
  /* outward */
  PetscCall(PetscCalloc1((size_t)nc + 1, &vol));
  for (LmInt t = 0; t < s->ntri; t++) {
    const LmInt *v = &s->tri[3 * t];
    vol[comp[t]] += tet6(&s->xyz[3 * (size_t)v[0]], &s->xyz[3 * (size_t)v[1]], &s->xyz[3 * (size_t)v[2]]);
  }
  {
    LmRepairLoops L;
    LmInt        *vcomp;
    if (twin) PetscCall(LmRepairFindLoopsTwin(s, twin, &L));
    else PetscCall(LmRepairFindLoops(s, &L));
    PetscCall(PetscFree(twin));
    PetscCall(PetscMalloc1((size_t)s->np + 1, &vcomp));
    for (LmInt t = 0; t < s->ntri; t++)
      for (int i = 0; i < 3; i++) vcomp[s->tri[3 * t + i]] = comp[t];
    for (LmInt k = 0; k < L.n; k++) {
      double c[3] = {0, 0, 0};
      LmInt  n = L.start[k + 1] - L.start[k], *lv = &L.vert[L.start[k]];
      for (LmInt i = 0; i < n; i++)
        for (int d = 0; d < 3; d++) c[d] += s->xyz[3 * (size_t)lv[i] + d] / n;
      for (LmInt i = 0; i < n; i++) { /* boundary edge a->b is closed by the cone triangle (b, a, c) */
        const double *a = &s->xyz[3 * (size_t)lv[i]], *b = &s->xyz[3 * (size_t)lv[(i + 1) % n]];
        vol[vcomp[lv[i]]] += tet6(b, a, c);
      }
    }
    PetscCall(PetscFree(vcomp));
    PetscCall(LmRepairLoopsDestroy(&L));
  }
  for (LmInt c = 0; c < nc; c++) ncflip += vol[c] < 0;
  for (LmInt t = 0; t < s->ntri; t++)
    if (vol[comp[t]] < 0) {
      LmInt tmp        = s->tri[3 * t + 1];
      s->tri[3 * t + 1] = s->tri[3 * t + 2];
      s->tri[3 * t + 2] = tmp;
      flip[t] ^= 1;
    }
  nflip = 0;
  for (LmInt t = 0; t < s->ntri; t++) nflip += flip[t];
  PetscCall(PetscFree(vol));
  PetscCall(PetscFree(flip));
  PetscCall(PetscFree(comp));
  PetscCall(PetscFree(queue));
  PetscCall(LmSurfaceInvalidate(s));
  if (nflipped_out) *nflipped_out = nflip;
  if (ncomp_out) *ncomp_out = ncflip;
  if (nbad_out) *nbad_out = nbad;
  PetscFunctionReturn(0);
}
