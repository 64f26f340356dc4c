/* Run ../shared/tools/meshcheck.py on a mesh file and read numbers from its JSON output. */
#ifndef LUMEN_TEST_MESHCHECK_H
#define LUMEN_TEST_MESHCHECK_H

#include "lmtest.h"
#include <string.h>

/* meshcheck.py on path: the value of "key": N in its JSON output (-1 if absent) */
static inline PetscErrorCode meshcheck(const char *path, int nkeys, const char *keys[], double vals[])
{
  char  cmd[2 * PETSC_MAX_PATH_LEN], buf[1 << 16];
  FILE *p;
  size_t n;

  PetscFunctionBegin;
  PetscCall(PetscSNPrintf(cmd, sizeof(cmd), "/usr/bin/python3 %s/../shared/tools/meshcheck.py %s --json", LmTestSourceRoot(), path));
  p = popen(cmd, "r");
  PetscCheck(p, PETSC_COMM_SELF, PETSC_ERR_SYS, "cannot run %s", cmd);
  n      = fread(buf, 1, sizeof(buf) - 1, p);
  buf[n] = 0;
  pclose(p);
  for (int k = 0; k < nkeys; k++) {
    char  pat[128];
    char *q;
    PetscCall(PetscSNPrintf(pat, sizeof(pat), "\"%s\": ", keys[k]));
    q       = strstr(buf, pat);
    vals[k] = q ? atof(q + strlen(pat)) : -1;
  }
  PetscFunctionReturn(0);
}

#endif
