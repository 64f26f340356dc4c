/* The command table.  Each command lives in cmd_<name>.c; add one LM_COMMAND line per command
 * (this file and src/cli/meson.build merge with git's union driver, see .gitattributes). */
#include "cli.h"

#define LM_DECLARE(fn) \
  PetscErrorCode fn(int, char **); \
  extern const char fn##Usage[];
LM_DECLARE(LmCmdInfo)
LM_DECLARE(LmCmdRepair)
LM_DECLARE(LmCmdQuality)
LM_DECLARE(LmCmdConvert)
LM_DECLARE(LmCmdRemesh)
LM_DECLARE(LmCmdVolume)
LM_DECLARE(LmCmdMesh)
LM_DECLARE(LmCmdPhantom)
LM_DECLARE(LmCmdSolve)
LM_DECLARE(LmCmdSection)

const LmCommand LmCommands[] = {
  {"info", LmCmdInfo, "topology and size of a surface or volume mesh", LmCmdInfoUsage},
  {"repair", LmCmdRepair, "weld, clean, orient, close and tag a segmented surface", LmCmdRepairUsage},
  {"quality", LmCmdQuality, "element quality and validity of a surface or volume mesh", LmCmdQualityUsage},
  {"convert", LmCmdConvert, "convert meshes between STL, OBJ, PLY, VTP/VTU/VTK, MSH 4.1, medit", LmCmdConvertUsage},
  {"phantom", LmCmdPhantom, "synthetic segmentation-like vessel surface (arch, pipe, bifurcation, aneurysm)", LmCmdPhantomUsage},
  {"remesh", LmCmdRemesh, "remesh a surface by harmonic / conformal maps (isotropic or graded)", LmCmdRemeshUsage},
  {"volume", LmCmdVolume, "boundary layers + TetGen core inside a capped surface", LmCmdVolumeUsage},
  {"mesh", LmCmdMesh, "raw STL to volume mesh in one step (repair + volume)", LmCmdMeshUsage},
  {"solve", LmCmdSolve, "steady Navier-Stokes (P2-P1) with wall shear stress", LmCmdSolveUsage},
  {"section", LmCmdSection, "WSS along the wall cut by a plane, against azimuthal angle (CSV)", LmCmdSectionUsage},
  {NULL, NULL, NULL, NULL}
};
