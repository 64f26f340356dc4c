/* The command table.  Each command lives in cmd_<name>.c; add one LM_DECLARE line and one table line
 * per command (keep one line each: several branches add lines here). */
#include "cli.h"

#define LM_DECLARE(fn) \
  PetscErrorCode fn(int, char **); \
  extern const char fn##Usage[];
LM_DECLARE(LmCmdInfo)
LM_DECLARE(LmCmdRepair)
LM_DECLARE(LmCmdQuality)
LM_DECLARE(LmCmdConvert)
LM_DECLARE(LmCmdPhantom)
LM_DECLARE(LmCmdRemesh)
LM_DECLARE(LmCmdVolume)
LM_DECLARE(LmCmdMesh)
LM_DECLARE(LmCmdAdapt)
LM_DECLARE(LmCmdSolve)
LM_DECLARE(LmCmdSection)

const LmCommand LmCommands[] = {
  {"phantom", LmCmdPhantom, "synthetic segmentation-like vessel surface (arch, pipe, bifurcation, aneurysm)", LmCmdPhantomUsage},
  {"repair", LmCmdRepair, "weld, clean, orient, close and tag a segmented surface", LmCmdRepairUsage},
  {"remesh", LmCmdRemesh, "remesh a surface by harmonic / conformal maps (isotropic or graded)", LmCmdRemeshUsage},
  {"volume", LmCmdVolume, "boundary layers + TetGen core inside a capped surface", LmCmdVolumeUsage},
  {"mesh", LmCmdMesh, "raw STL to volume mesh in one step (repair + remesh + volume)", LmCmdMeshUsage},
  {"solve", LmCmdSolve, "steady Navier-Stokes (P2-P1) with wall shear stress", LmCmdSolveUsage},
  {"section", LmCmdSection, "WSS along the wall cut by a plane, against azimuthal angle (CSV)", LmCmdSectionUsage},
  {"adapt", LmCmdAdapt, "anisotropic adaptation of a tet mesh to a metric (.sol)", LmCmdAdaptUsage},
  {"quality", LmCmdQuality, "element quality and validity of a surface or volume mesh", LmCmdQualityUsage},
  {"info", LmCmdInfo, "topology and size of a surface or volume mesh", LmCmdInfoUsage},
  {"convert", LmCmdConvert, "convert meshes between STL, OBJ, PLY, VTP/VTU/VTK, MSH 4.1, medit", LmCmdConvertUsage},
  {NULL, NULL, NULL, NULL}
};
