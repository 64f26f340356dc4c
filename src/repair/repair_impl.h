/* Private helpers shared by the repair passes (not part of the public API). */
#ifndef LUMEN_REPAIR_IMPL_H
#define LUMEN_REPAIR_IMPL_H

#include "lmrepair.h"

static inline LmInt LmHeNext(LmInt h) { return h % 3 == 2 ? h - 2 : h + 1; }
static inline LmInt LmHePrev(LmInt h) { return h % 3 == 0 ? h + 2 : h - 1; }
static inline LmInt LmHeFrom(LmSurface s, LmInt h) { return s->tri[h]; }
static inline LmInt LmHeTo(LmSurface s, LmInt h) { return s->tri[LmHeNext(h)]; }

/* twin[h] for every half-edge h = 3t+e: the other half-edge of the edge when exactly two share it
   (whatever their directions), -1 on the boundary, -2 on a non-manifold edge.  nnm: non-manifold edges. */
PetscErrorCode LmRepairHalfEdges(LmSurface s, LmInt **twin, LmInt *nnm);
PetscErrorCode LmRepairSplitEdges(LmSurface s, PetscBool cut_inconsistent, LmInt *nedges, LmInt *nsplit);
/* boundary loops from precomputed twins */
PetscErrorCode LmRepairFindLoopsTwin(LmSurface s, const LmInt *twin, LmRepairLoops *loops);
/* vertex -> corner (half-edge starting there) CSR: corners of v are corner[start[v]..start[v+1]). */
PetscErrorCode LmRepairVertexCorners(LmSurface s, LmInt **start, LmInt **corner);
/* remove triangles with del[t] != 0 (compacting tri and tag). */
PetscErrorCode LmRepairDeleteTriangles(LmSurface s, const char *del);
double         LmRepairTriangleArea(LmSurface s, LmInt t);
typedef struct {
  LmInt  nboundary, nnonmanifold, ninconsistent, nused, ncomponents, euler, genus;
  double area, volume;
} LmRepairTopo;
PetscErrorCode LmRepairTopology(LmSurface s, LmRepairTopo *T);
/* union-find */
static inline LmInt LmUFFind(LmInt *p, LmInt x)
{
  while (p[x] != x) {
    p[x] = p[p[x]];
    x    = p[x];
  }
  return x;
}
/* symmetric 3x3 eigen decomposition (Jacobi): eigenvalues ascending in w, eigenvectors in columns of V */
void LmRepairEigSym3(const double A[9], double w[3], double V[9]);
double LmRepairWallTime(void);
/* close the loops k with which[k] (all when which is NULL), cap tags[k] (wall when NULL); per-loop area,
   triangles, centre and normal outputs may be NULL (caps.c) */
PetscErrorCode LmRepairTriangulateLoops(LmSurface s, const LmRepairLoops *L, const char *which, const LmInt *tags, PetscBool refine, double *areas, LmInt *ntris, double *centers, double *normals);
/* perimeter of loop k */
double LmRepairLoopLength(LmSurface s, const LmRepairLoops *L, LmInt k);

#endif
