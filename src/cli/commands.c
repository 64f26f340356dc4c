/* The command table.  Each command lives in cmd_<name>.c; add one line here per command. */
#include "cli.h"

PetscErrorCode LmCmdInfo(int, char **);
extern const char LmCmdInfoUsage[];

const LmCommand LmCommands[] = {
  {"info", LmCmdInfo, "topology and size of a surface or volume mesh", LmCmdInfoUsage},
  {NULL, NULL, NULL, NULL}
};
