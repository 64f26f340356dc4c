/* Writes a test pipe mesh (tests/solver/meshgen.c) for bench/solver_bench.sh:
 *   solver_bench_mesh OUT R L rings points_per_ring layers   (OUT .msh, .mesh, .vtu) */
#include "lmio.h"
#include "meshgen.h"
#include <stdlib.h>

int main(int argc, char **argv)
{
  LmVolume v;
  if (argc < 7) {
    fprintf(stderr, "usage: %s OUT R L rings points_per_ring layers\n", argv[0]);
    return 1;
  }
  if (PetscInitialize(&argc, &argv, NULL, NULL)) return 2;
  PetscCall(LmTestPipe(atof(argv[2]), atof(argv[3]), atoi(argv[4]), atoi(argv[5]), atoi(argv[6]), &v));
  PetscCall(LmVolumeWrite(v, argv[1]));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "%s: %d points, %d tetrahedra\n", argv[1], (int)v->np, (int)v->ntet));
  PetscCall(LmVolumeDestroy(&v));
  PetscCall(PetscFinalize());
  return 0;
}
