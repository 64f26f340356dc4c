/* The command table.  Each command lives in cmd_<name>.c; add one line here per command. */
#include "cli.h"

PetscErrorCode LmCmdInfo(int, char **);
extern const char LmCmdInfoUsage[];
PetscErrorCode LmCmdRepair(int, char **);
extern const char LmCmdRepairUsage[];
PetscErrorCode LmCmdQuality(int, char **);
extern const char LmCmdQualityUsage[];

const LmCommand LmCommands[] = {
  {"info", LmCmdInfo, "topology and size of a surface or volume mesh", LmCmdInfoUsage},
  {"repair", LmCmdRepair, "weld, clean, orient, close and tag a segmented surface", LmCmdRepairUsage},
  {"quality", LmCmdQuality, "element quality and validity of a surface or volume mesh", LmCmdQualityUsage},
  {NULL, NULL, NULL, NULL}
};
