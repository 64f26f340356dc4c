/* Small tetrahedral test meshes for the solver tests (in memory). */
#ifndef LUMEN_TEST_MESHGEN_H
#define LUMEN_TEST_MESHGEN_H
#include "lmmesh.h"

/* tag of a boundary face from its centroid */
typedef LmInt (*LmTestTagger)(const double c[3], void *ctx);

/* LmTestBoundaryFromTets - the faces met once become boundary triangles (outward), tagged by tagger;
   tag names from LmTagTableSetStandard. */
PetscErrorCode LmTestBoundaryFromTets(LmVolume v, LmTestTagger tagger, void *ctx);
/* LmTestBox - [0,a]^3 with n^3 cubes, each split into 6 tets (Kuhn); tags by tagger. */
PetscErrorCode LmTestBox(LmInt n, double a, LmTestTagger tagger, void *ctx, LmVolume *v);
/* LmTestPipe - pipe of radius R along z in [0, L]: nr rings graded towards the wall (ring k at
   R*(0.4 s + 0.6 sin(pi s/2)), s = k/nr), nt points per ring, nz layers; prisms split into 3 tets with the
   min-vertex rule.  Tags: inlet (z = 0), outlet_1 (z = L), wall. */
PetscErrorCode LmTestPipe(double R, double L, LmInt nr, LmInt nt, LmInt nz, LmVolume *v);
/* LmTestSplitPrism - 3 positive tets of prism p[6] (min-vertex rule, conforming between neighbours). */
PetscErrorCode LmTestSplitPrism(LmVolume v, const LmInt p[6], LmInt region);
#endif
