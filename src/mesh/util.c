/* Small numeric helpers shared by the mesh core. */
#include "lmmesh.h"
#include <math.h>
#include <stdlib.h>

double LmNorm3(const double *a) { return sqrt(LmDot3(a, a)); }

double LmDist3(const double *a, const double *b)
{
  double d[3];
  LmSub3(a, b, d);
  return LmNorm3(d);
}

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
