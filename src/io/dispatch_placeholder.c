/* TEMPORARY until the I/O module lands: replace this file with the real readers/writers. */
#include "lmio.h"
PetscErrorCode LmSurfaceRead(const char *path, LmSurface *s)
{
  PetscFunctionBegin;
  *s = NULL;
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: reading is not built yet", path);
}
