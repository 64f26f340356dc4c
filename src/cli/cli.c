/* Argument helpers shared by the commands. */
#include "cli.h"
#include <string.h>
#include <unistd.h>

/* An argument that starts with '-' followed by a letter is an option name; its value (if any) is
   the next argument unless that is itself an option.  "-1.5" is a value, not an option. */
static int is_option(const char *a) { return a[0] == '-' && ((a[1] >= 'a' && a[1] <= 'z') || (a[1] >= 'A' && a[1] <= 'Z') || a[1] == '-'); }

const char *LmCliPositional(int argc, char **argv, int k)
{
  int n = 0;
  for (int i = 2; i < argc; i++) {
    if (is_option(argv[i])) {
      if (i + 1 < argc && !is_option(argv[i + 1])) i++;
      continue;
    }
    if (n++ == k) return argv[i];
  }
  return NULL;
}

PetscErrorCode LmCliRequireInput(int argc, char **argv, const char *cmd, const char **path)
{
  PetscFunctionBegin;
  *path = LmCliPositional(argc, argv, 0);
  PetscCheck(*path, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: no input file given (see `lumen %s -h`)", cmd, cmd);
  PetscCheck(access(*path, R_OK) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot read input file '%s'", cmd, *path);
  PetscFunctionReturn(0);
}

PetscErrorCode LmCliRequireOutput(const char *cmd, char *out, size_t len)
{
  PetscBool set;

  PetscFunctionBegin;
  PetscCall(PetscOptionsGetString(NULL, NULL, "-o", out, len, &set));
  PetscCheck(set && out[0], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: no output given: use -o OUT (see `lumen %s -h`)", cmd, cmd);
  PetscFunctionReturn(0);
}

PetscBool LmCliWantsHelp(void)
{
  PetscBool h = PETSC_FALSE;
  PetscOptionsHasName(NULL, NULL, "-help", &h);
  return h;
}
