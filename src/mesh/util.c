/* Small numeric helpers shared by the mesh core. */
#include "lmmesh.h"
#include <math.h>
#include <stdlib.h>

/* LmNorm3 and LmDist3 are static inline in lmmesh.h */

static int cmp_int(const void *a, const void *b)
{
  LmInt x = *(const LmInt *)a, y = *(const LmInt *)b;
  return (x > y) - (x < y);
}

PetscErrorCode LmSortInt(LmInt n, LmInt *a)
{
  PetscFunctionBegin;
  if (n > 1) qsort(a, (size_t)n, sizeof(LmInt), cmp_int);
  PetscFunctionReturn(0);
}
