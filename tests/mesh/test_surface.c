/* Mesh core: surface construction, adjacency and topology of closed, open and non-manifold meshes. */
#include "lmmesh.h"
#include "lmtest.h"

/* an octahedron: 6 points, 8 outward triangles */
static PetscErrorCode octahedron(LmSurface *s)
{
  const double p[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const LmInt  t[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};

  PetscFunctionBegin;
  PetscCall(LmSurfaceCreate(s));
  for (int i = 0; i < 6; i++) PetscCall(LmSurfaceAddPoint(*s, p[i], NULL));
  for (int i = 0; i < 8; i++) PetscCall(LmSurfaceAddTriangle(*s, t[i][0], t[i][1], t[i][2], LM_TAG_WALL, NULL));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  LmSurface         s = NULL, c = NULL;
  LmSurfaceTopology t;

  LM_TEST_BEGIN(argc, argv);
  LM_TRY(octahedron(&s));
  LM_TRY(LmSurfaceCheck(s));
  LM_TRY(LmSurfaceComputeTopology(s, &t));
  LM_EXPECT(t.nboundary_edges == 0 && t.nnonmanifold_edges == 0, "closed octahedron: %d boundary, %d non-manifold", (int)t.nboundary_edges, (int)t.nnonmanifold_edges);
  LM_EXPECT(t.nedges == 12 && t.euler == 2 && t.genus == 0 && t.ncomponents == 1, "E=%d chi=%d g=%d", (int)t.nedges, (int)t.euler, (int)t.genus);
  LM_EXPECT(PetscAbsReal(t.volume - 4.0 / 3.0) < 1e-12, "volume %g", t.volume);
  LM_TRY(LmSurfaceBuildAdjacency(s));
  {
    int ok = 1;
    for (LmInt k = 0; k < 3 * s->ntri; k++) ok &= s->nbr[k] >= 0;
    LM_EXPECT(ok, "every edge of a closed surface has a neighbour");
    LM_EXPECT(s->nbr[0] == 4, "triangle 0 edge (0,2) borders triangle 4, got %d", (int)s->nbr[0]);
  }
  /* open it: drop the last triangle -> one boundary loop of 3 edges, a disc (genus 0) */
  LM_TRY(LmSurfaceDuplicate(s, &c));
  c->ntri--;
  LM_TRY(LmSurfaceInvalidate(c));
  LM_TRY(LmSurfaceComputeTopology(c, &t));
  LM_EXPECT(t.nboundary_edges == 3 && t.nboundary_loops == 1 && t.genus == 0, "open: %d boundary edges, %d loops, genus %d", (int)t.nboundary_edges, (int)t.nboundary_loops, (int)t.genus);
  /* flip one triangle: one inconsistent edge per edge of it */
  {
    LmInt tmp = s->tri[1];
    s->tri[1] = s->tri[2];
    s->tri[2] = tmp;
    LM_TRY(LmSurfaceInvalidate(s));
    LM_TRY(LmSurfaceComputeTopology(s, &t));
    LM_EXPECT(t.ninconsistent_edges == 3, "flipped triangle: %d inconsistent edges", (int)t.ninconsistent_edges);
  }
  /* a fin: a third triangle on edge (0,2) makes it non-manifold */
  {
    double q[3] = {0.5, 0.5, -3};
    LmInt  id;
    LM_TRY(LmSurfaceAddPoint(s, q, &id));
    LM_TRY(LmSurfaceAddTriangle(s, 0, 2, id, LM_TAG_WALL, NULL));
    LM_TRY(LmSurfaceComputeTopology(s, &t));
    LM_EXPECT(t.nnonmanifold_edges == 1 && t.genus == -1, "fin: %d non-manifold edges", (int)t.nnonmanifold_edges);
    LM_TRY(LmSurfaceBuildAdjacency(s));
    LM_EXPECT(s->nbr[2] == -2, "non-manifold edge (2,0) of the flipped triangle 0 marked -2, got %d", (int)s->nbr[2]);
  }
  {
    LmTagTable tt = {0};
    LM_TRY(LmTagTableSetStandard(&tt, LM_TAG_OUTLET0 + 3));
    LM_TRY(LmTagTableSetStandard(&tt, LM_TAG_WALL));
    LM_EXPECT(LmTagTableFind(&tt, "outlet_3") == 5 && !strcmp(LmTagTableName(&tt, 1), "wall"), "tag names");
    LM_TRY(LmTagTableClear(&tt));
  }
  LM_TEST_END();
}
