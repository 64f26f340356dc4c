/* lumen info FILE: what a mesh file holds (counts, tags, topology). */
#include "cli.h"
#include "lmio.h"

const char LmCmdInfoUsage[] = "usage: lumen info FILE\n"
                              "  Prints points, cells, tags and (for surfaces) the topology: boundary and non-manifold\n"
                              "  edges, components, boundary loops, Euler characteristic, genus, area and enclosed volume.\n";

PetscErrorCode LmCmdInfo(int argc, char **argv)
{
  const char       *in;
  LmSurface         s;
  LmSurfaceTopology t;

  PetscFunctionBegin;
  if (LmCliWantsHelp()) PetscFunctionReturn(0);
  PetscCall(LmCliRequireInput(argc, argv, "info", &in));
  PetscCall(LmSurfaceRead(in, &s));
  PetscCall(LmSurfaceComputeTopology(s, &t));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "%s: %d points, %d triangles\n", in, (int)s->np, (int)s->ntri));
  for (LmInt i = 0; i < s->tags.n; i++) {
    LmInt cnt = 0;
    for (LmInt k = 0; k < s->ntri; k++) cnt += s->tag[k] == s->tags.id[i];
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "  tag %d %s: %d triangles\n", (int)s->tags.id[i], s->tags.name[i], (int)cnt));
  }
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "  edges %d, boundary edges %d, non-manifold edges %d, inconsistently oriented edges %d\n", (int)t.nedges, (int)t.nboundary_edges, (int)t.nnonmanifold_edges, (int)t.ninconsistent_edges));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "  components %d, boundary loops %d, Euler characteristic %d, genus %d\n", (int)t.ncomponents, (int)t.nboundary_loops, (int)t.euler, (int)t.genus));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "  area %.6g, enclosed volume %.6g, bbox [%g %g %g] - [%g %g %g]\n", t.area, t.volume, t.bbox[0], t.bbox[1], t.bbox[2], t.bbox[3], t.bbox[4], t.bbox[5]));
  PetscCall(LmSurfaceDestroy(&s));
  PetscFunctionReturn(0);
}
