/* The command table.  Each command lives in cmd_<name>.c; add one line here per command. */
#include "cli.h"

PetscErrorCode LmCmdInfo(int, char **);
extern const char LmCmdInfoUsage[];
PetscErrorCode LmCmdPhantom(int, char **); extern const char LmCmdPhantomUsage[];

const LmCommand LmCommands[] = {
  {"info", LmCmdInfo, "topology and size of a surface or volume mesh", LmCmdInfoUsage},
  {"phantom", LmCmdPhantom, "synthetic segmentation-like vessel surface (arch, pipe, bifurcation, aneurysm)", LmCmdPhantomUsage},
  {NULL, NULL, NULL, NULL}
};
