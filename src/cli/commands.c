/* The command table.  Each command lives in cmd_<name>.c; add one line here per command. */
#include "cli.h"

PetscErrorCode LmCmdInfo(int, char **);
extern const char LmCmdInfoUsage[];
PetscErrorCode LmCmdConvert(int, char **);
extern const char LmCmdConvertUsage[];

const LmCommand LmCommands[] = {
  {"info", LmCmdInfo, "topology and size of a surface or volume mesh", LmCmdInfoUsage},
  {"convert", LmCmdConvert, "convert meshes between STL, OBJ, PLY, VTP/VTU/VTK, MSH 4.1, medit", LmCmdConvertUsage},
  {NULL, NULL, NULL, NULL}
};
