/* The command table.  Each command lives in cmd_<name>.c; add one line here per command. */
#include "cli.h"

PetscErrorCode LmCmdInfo(int, char **);
extern const char LmCmdInfoUsage[];
PetscErrorCode LmCmdRepair(int, char **);
extern const char LmCmdRepairUsage[];

const LmCommand LmCommands[] = {
  {"info", LmCmdInfo, "topology and size of a surface or volume mesh", LmCmdInfoUsage},
  {"repair", LmCmdRepair, "weld, clean, orient, close and tag a segmented surface", LmCmdRepairUsage},
  {NULL, NULL, NULL, NULL}
};
