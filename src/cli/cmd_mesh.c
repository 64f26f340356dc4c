/* lumen mesh IN.stl -o OUT.msh: repair + remesh + volume in one step, with sensible defaults. */
#include "cli.h"
#include "lmio.h"
#include "lmremesh.h"
#include "lmrepair.h"
#include "lmvolume.h"

const char LmCmdMeshUsage[] =
  "usage: lumen mesh IN.stl -o OUT.msh|OUT.vtu [-repair_* -remesh_* -bl_* -volume_* options]\n"
  "  From a raw segmented surface to a simulation-ready volume mesh: `lumen repair` (weld, clean, orient,\n"
  "  close, cap and tag inlet/outlet_k), `lumen remesh` (isotropic surface by harmonic/conformal maps), then\n"
  "  `lumen volume` (5 boundary layers of total thickness 0.1 R by default, TetGen core).  Options of all\n"
  "  stages apply (see `lumen repair -h`, `lumen remesh -h`, `lumen volume -h`).\n"
  "  -mesh_surface FILE        also write the surface given to the volume mesher\n"
  "  -mesh_no_remesh           skip the remeshing (the repaired surface is meshed as it is)\n";

PetscErrorCode LmCmdMesh(int argc, char **argv)
{
  const char    *in;
  char           out[PETSC_MAX_PATH_LEN], surf[PETSC_MAX_PATH_LEN] = "";
  LmSurface      s  = NULL, rs = NULL;
  LmRemesh       rm = NULL;
  PetscBool      no_remesh = PETSC_FALSE;
  LmVolume       v  = NULL;
  LmRepair       r  = NULL;
  LmVolumeMesher vm = NULL;

  PetscFunctionBegin;
  PetscCall(LmRepairCreate(&r));
  PetscCall(LmRepairSetFromOptions(r));
  PetscCall(LmRemeshCreate(PETSC_COMM_SELF, &rm));
  PetscCall(LmRemeshSetFromOptions(rm));
  PetscCall(LmVolumeMesherCreate(&vm));
  PetscCall(LmVolumeMesherSetFromOptions(vm));
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "lumen mesh", "mesh");
  PetscCall(PetscOptionsString("-mesh_surface", "also write the surface given to the volume mesher", "LmCmdMesh", surf, surf, sizeof(surf), NULL));
  PetscCall(PetscOptionsBool("-mesh_no_remesh", "skip the remeshing", "LmCmdMesh", no_remesh, &no_remesh, NULL));
  PetscOptionsEnd();
  if (LmCliWantsHelp()) {
    PetscCall(LmRepairDestroy(&r));
    PetscCall(LmRemeshDestroy(&rm));
    PetscCall(LmVolumeMesherDestroy(&vm));
    PetscFunctionReturn(0);
  }
  PetscCall(LmCliRequireInput(argc, argv, "mesh", &in));
  PetscCall(LmCliRequireOutput("mesh", out, sizeof(out)));
  PetscCall(LmSurfaceRead(in, &s));
  PetscCall(LmRepairApply(r, s));
  PetscCall(LmRepairReportView(r, NULL));
  if (!no_remesh) {
    PetscCall(LmRemeshApply(rm, s, &rs));
    PetscCall(LmRemeshView(rm, PETSC_VIEWER_STDOUT_SELF));
    PetscCall(LmSurfaceDestroy(&s));
    s = rs;
  }
  if (surf[0]) PetscCall(LmSurfaceWrite(s, surf));
  PetscCall(LmVolumeMesherApply(vm, s, &v));
  PetscCall(LmVolumeWrite(v, out));
  PetscCall(LmVolumeMesherReportView(vm));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "wrote %s\n", out));
  PetscCall(LmVolumeDestroy(&v));
  PetscCall(LmSurfaceDestroy(&s));
  PetscCall(LmRepairDestroy(&r));
  PetscCall(LmRemeshDestroy(&rm));
  PetscCall(LmVolumeMesherDestroy(&vm));
  PetscFunctionReturn(0);
}
