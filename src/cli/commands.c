/* The command table.  Each command lives in cmd_<name>.c; add one line here per command. */
#include "cli.h"

PetscErrorCode LmCmdInfo(int, char **);
extern const char LmCmdInfoUsage[];
PetscErrorCode LmCmdRepair(int, char **);
extern const char LmCmdRepairUsage[];
PetscErrorCode LmCmdAdapt(int, char **);
extern const char LmCmdAdaptUsage[];

const LmCommand LmCommands[] = {
  {"info", LmCmdInfo, "topology and size of a surface or volume mesh", LmCmdInfoUsage},
  {"repair", LmCmdRepair, "weld, clean, orient, close and tag a segmented surface", LmCmdRepairUsage},
  {"adapt", LmCmdAdapt, "anisotropic adaptation of a tet mesh to a metric (.sol)", LmCmdAdaptUsage},
  {NULL, NULL, NULL, NULL}
};
