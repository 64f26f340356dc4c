/* The command table.  Each command lives in cmd_<name>.c; add one LM_COMMAND line per command
 * (this file and src/cli/meson.build merge with git's union driver, see .gitattributes). */
#include "cli.h"

#define LM_DECLARE(fn) \
  PetscErrorCode fn(int, char **); \
  extern const char fn##Usage[];
LM_DECLARE(LmCmdInfo)
LM_DECLARE(LmCmdRepair)
LM_DECLARE(LmCmdQuality)
PetscErrorCode LmCmdInfo(int, char **);
extern const char LmCmdInfoUsage[];
PetscErrorCode LmCmdRepair(int, char **);
extern const char LmCmdRepairUsage[];
PetscErrorCode LmCmdConvert(int, char **);
extern const char LmCmdConvertUsage[];
PetscErrorCode LmCmdRemesh(int, char **);
extern const char LmCmdRemeshUsage[];
PetscErrorCode LmCmdVolume(int, char **), LmCmdMesh(int, char **);
extern const char LmCmdVolumeUsage[], LmCmdMeshUsage[];

const LmCommand LmCommands[] = {
  {"info", LmCmdInfo, "topology and size of a surface or volume mesh", LmCmdInfoUsage},
  {"repair", LmCmdRepair, "weld, clean, orient, close and tag a segmented surface", LmCmdRepairUsage},
  {"quality", LmCmdQuality, "element quality and validity of a surface or volume mesh", LmCmdQualityUsage},
  {"convert", LmCmdConvert, "convert meshes between STL, OBJ, PLY, VTP/VTU/VTK, MSH 4.1, medit", LmCmdConvertUsage},
PetscErrorCode LmCmdPhantom(int, char **); extern const char LmCmdPhantomUsage[];

const LmCommand LmCommands[] = {
  {"info", LmCmdInfo, "topology and size of a surface or volume mesh", LmCmdInfoUsage},
  {"phantom", LmCmdPhantom, "synthetic segmentation-like vessel surface (arch, pipe, bifurcation, aneurysm)", LmCmdPhantomUsage},
  {"remesh", LmCmdRemesh, "remesh a surface by harmonic / conformal maps (isotropic or graded)", LmCmdRemeshUsage},
  {"volume", LmCmdVolume, "boundary layers + TetGen core inside a capped surface", LmCmdVolumeUsage},
  {"mesh", LmCmdMesh, "raw STL to volume mesh in one step (repair + volume)", LmCmdMeshUsage},
  {NULL, NULL, NULL, NULL}
};
