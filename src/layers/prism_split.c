/* Prism -> three tetrahedra by the global-vertex-index rule (Dompierre, Labbe, Vallet and Camarero,
 * "How to subdivide pyramids, prisms and hexahedra into tetrahedra", 8th Int. Meshing Roundtable, 1999).
 * Each quad face is cut along the diagonal through its smallest vertex index; since that choice depends
 * only on the four indices of the face, two prisms sharing a quad cut it alike, and the rule never
 * produces the one non-decomposable (cyclic) pattern.  The prism is first renumbered (rotation, or a
 * flip of top and bottom with a reflection, both orientation-preserving) so that its smallest vertex
 * is the first; then
 *   min(b,f) < min(c,e): (a,b,c,f) (a,b,f,e) (a,e,f,d)
 *   otherwise:           (a,b,c,e) (a,e,c,f) (a,e,f,d).
 */
#include "lmlayers.h"

static const int perm6[6][6] = {
  {0, 1, 2, 3, 4, 5},
  {1, 2, 0, 4, 5, 3},
  {2, 0, 1, 5, 3, 4},
  {3, 5, 4, 0, 2, 1},
  {4, 3, 5, 1, 0, 2},
  {5, 4, 3, 2, 1, 0},
};

void LmPrismSplit(const LmInt p[6], LmInt tets[12])
{
  int   m = 0;
  LmInt q[6];

  for (int i = 1; i < 6; i++)
    if (p[i] < p[m]) m = i;
  for (int i = 0; i < 6; i++) q[i] = p[perm6[m][i]];
  const LmInt a = q[0], b = q[1], c = q[2], d = q[3], e = q[4], f = q[5];
  if (PetscMin(b, f) < PetscMin(c, e)) {
    const LmInt t[12] = {a, b, c, f, a, b, f, e, a, e, f, d};
    for (int i = 0; i < 12; i++) tets[i] = t[i];
  } else {
    const LmInt t[12] = {a, b, c, e, a, e, c, f, a, e, f, d};
    for (int i = 0; i < 12; i++) tets[i] = t[i];
  }
}

void LmQuadSplit(const LmInt q[4], LmInt tris[6])
{
  int m = 0;
  for (int i = 1; i < 4; i++)
    if (q[i] < q[m]) m = i;
  tris[0] = q[m];
  tris[1] = q[(m + 1) % 4];
  tris[2] = q[(m + 2) % 4];
  tris[3] = q[m];
  tris[4] = q[(m + 2) % 4];
  tris[5] = q[(m + 3) % 4];
}

PetscErrorCode LmVolumeSplitPrisms(LmVolume v)
{
  LmInt np = v->nprism, nq = v->nbquad;

  PetscFunctionBegin;
  PetscCall(LmVolumeReserve(v, v->np, v->ntet + 3 * np, 0, v->nbtri + 2 * nq, 0));
  for (LmInt i = 0; i < np; i++) {
    LmInt t[12];
    LmPrismSplit(&v->prism[6 * i], t);
    for (int k = 0; k < 3; k++) PetscCall(LmVolumeAddTet(v, &t[4 * k], v->prism_region[i], NULL));
  }
  for (LmInt i = 0; i < nq; i++) {
    LmInt t[6];
    LmQuadSplit(&v->bquad[4 * i], t);
    PetscCall(LmVolumeAddBoundaryTri(v, &t[0], v->bquad_tag[i], NULL));
    PetscCall(LmVolumeAddBoundaryTri(v, &t[3], v->bquad_tag[i], NULL));
  }
  v->nprism = 0;
  v->nbquad = 0;
  PetscFunctionReturn(0);
}
