/* Degenerate and duplicate triangles.
 *
 * A triangle with a repeated vertex is dropped (its neighbours then share the edge directly).  A triangle
 * with three distinct but exactly collinear vertices (LmOrient2d of its three coordinate-plane projections
 * all zero, an exact test) is removed by the edge flip of its longest edge p-q with the neighbour (q,p,d):
 * (p,q,m) + (q,p,d) -> (q,m,d) + (m,p,d), which splits the neighbour at the middle vertex m and keeps the
 * surface closed (the classical "cap" removal, e.g. Botsch et al., Polygon Mesh Processing, 2010, ch. 7).
 * Duplicate triangles (same vertex set) are found with a hash table on the sorted triple. */
#include "repair_impl.h"
#include "predicates.h"

static PetscBool collinear(LmSurface s, LmInt t)
{
  const double *a = &s->xyz[3 * (size_t)s->tri[3 * t]], *b = &s->xyz[3 * (size_t)s->tri[3 * t + 1]], *c = &s->xyz[3 * (size_t)s->tri[3 * t + 2]];
  for (int d = 0; d < 3; d++) {
    int    e = (d + 1) % 3;
    double pa[2] = {a[d], a[e]}, pb[2] = {b[d], b[e]}, pc[2] = {c[d], c[e]};
    if (LmOrient2d(pa, pb, pc) != 0) return PETSC_FALSE;
  }
  return PETSC_TRUE;
}

static inline uint64_t hash_tri(LmInt a, LmInt b, LmInt c)
{
  uint64_t x = (uint64_t)(uint32_t)a * 0x9E3779B97F4A7C15ull + (uint64_t)(uint32_t)b * 0xC2B2AE3D27D4EB4Full + (uint64_t)(uint32_t)c * 0x165667B19E3779F9ull;
  x ^= x >> 31;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 29;
  return x;
}

static void sort3(LmInt *v)
{
  LmInt t;
  if (v[0] > v[1]) { t = v[0]; v[0] = v[1]; v[1] = t; }
  if (v[1] > v[2]) { t = v[1]; v[1] = v[2]; v[2] = t; }
  if (v[0] > v[1]) { t = v[0]; v[0] = v[1]; v[1] = t; }
}

PetscErrorCode LmRepairRemoveDegenerate(LmSurface s, LmInt *nrepeated, LmInt *nfixed, LmInt *ndropped, LmInt *ndup)
{
  char  *del;
  LmInt  nrep = 0, nfix = 0, ndrop = 0, nd = 0;

  PetscFunctionBegin;
  LmPredicatesInit();
  PetscCall(PetscCalloc1((size_t)s->ntri + 1, &del));
  for (LmInt t = 0; t < s->ntri; t++) {
    const LmInt *v = &s->tri[3 * t];
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) {
      del[t] = 1;
      nrep++;
    }
  }
  PetscCall(LmRepairDeleteTriangles(s, del));
  /* collinear triangles: flip passes */
  for (int pass = 0; pass < 20; pass++) {
    LmInt *twin, *cand = NULL, ncand = 0, nchanged = 0;
    char  *touched;
    for (LmInt t = 0; t < s->ntri; t++) ncand += collinear(s, t);
    if (!ncand) break;
    PetscCall(PetscMalloc1((size_t)ncand, &cand));
    ncand = 0;
    for (LmInt t = 0; t < s->ntri; t++)
      if (collinear(s, t)) cand[ncand++] = t;
    PetscCall(LmRepairHalfEdges(s, &twin, NULL));
    PetscCall(PetscCalloc1((size_t)s->ntri + 1, &touched));
    PetscCall(PetscArrayzero(del, (size_t)s->ntri));
    for (LmInt k = 0; k < ncand; k++) touched[cand[k]] = 2; /* collinear */
    for (LmInt k = 0; k < ncand; k++) {
      LmInt  t = cand[k], h = 3 * t;
      double best = -1;
      for (int e = 0; e < 3; e++) {
        double l = LmDist3(&s->xyz[3 * (size_t)s->tri[3 * t + e]], &s->xyz[3 * (size_t)s->tri[3 * t + (e + 1) % 3]]);
        if (l > best) {
          best = l;
          h    = 3 * t + e;
        }
      }
      LmInt g = twin[h];
      if (g < 0) { /* boundary or non-manifold longest edge: the triangle only hides a crack; drop it */
        del[t] = 1;
        ndrop++;
        nchanged++;
        continue;
      }
      LmInt u = g / 3;
      if (touched[u] || touched[t] == 3 || LmHeFrom(s, g) != LmHeTo(s, h)) {
        if (pass == 19) {
          del[t] = 1;
          ndrop++;
        }
        continue;
      }
      LmInt p = LmHeFrom(s, h), q = LmHeTo(s, h), m = s->tri[LmHeNext(LmHeNext(h))], d = s->tri[LmHeNext(LmHeNext(g))];
      s->tri[3 * u] = q;
      s->tri[3 * u + 1] = m;
      s->tri[3 * u + 2] = d;
      s->tri[3 * t] = m;
      s->tri[3 * t + 1] = p;
      s->tri[3 * t + 2] = d;
      s->tag[t]         = s->tag[u];
      touched[u] = touched[t] = 3;
      nfix++;
      nchanged++;
    }
    PetscCall(LmRepairDeleteTriangles(s, del));
    PetscCall(PetscFree(touched));
    PetscCall(PetscFree(twin));
    PetscCall(PetscFree(cand));
    if (!nchanged) {
      /* only blocked cases are left: drop them */
      PetscCall(PetscArrayzero(del, (size_t)s->ntri));
      for (LmInt t = 0; t < s->ntri; t++)
        if (collinear(s, t)) {
          del[t] = 1;
          ndrop++;
        }
      PetscCall(LmRepairDeleteTriangles(s, del));
      break;
    }
  }
  /* duplicates */
  {
    size_t nslot = 16;
    LmInt *table;
    while (nslot < 2 * (size_t)s->ntri) nslot *= 2;
    PetscCall(PetscMalloc1(nslot, &table));
    for (size_t i = 0; i < nslot; i++) table[i] = -1;
    PetscCall(PetscArrayzero(del, (size_t)s->ntri));
    for (LmInt t = 0; t < s->ntri; t++) {
      LmInt v[3] = {s->tri[3 * t], s->tri[3 * t + 1], s->tri[3 * t + 2]};
      sort3(v);
      size_t sl = hash_tri(v[0], v[1], v[2]) & (nslot - 1);
      for (;; sl = (sl + 1) & (nslot - 1)) {
        LmInt o = table[sl];
        if (o < 0) {
          table[sl] = t;
          break;
        }
        LmInt w[3] = {s->tri[3 * o], s->tri[3 * o + 1], s->tri[3 * o + 2]};
        sort3(w);
        if (w[0] == v[0] && w[1] == v[1] && w[2] == v[2]) {
          del[t] = 1;
          if (s->tag[t] > s->tag[o]) s->tag[o] = s->tag[t];
          nd++;
          break;
        }
      }
    }
    PetscCall(PetscFree(table));
    PetscCall(LmRepairDeleteTriangles(s, del));
  }
  PetscCall(PetscFree(del));
  PetscCall(LmSurfaceRemoveUnusedPoints(s, NULL));
  if (nrepeated) *nrepeated = nrep;
  if (nfixed) *nfixed = nfix;
  if (ndropped) *ndropped = ndrop;
  if (ndup) *ndup = nd;
  PetscFunctionReturn(0);
}
