/* lumen volume IN -o OUT: boundary layers + TetGen core inside a capped, tagged surface. */
#include "cli.h"
#include "lmio.h"
#include "lmvolume.h"

const char LmCmdVolumeUsage[] =
  "usage: lumen volume IN -o OUT.msh|OUT.vtu [-bl_* -volume_* options]\n"
  "  IN is a closed, outward, capped surface (wall tagged 'wall', planar caps 'inlet', 'outlet_k'), e.g. from\n"
  "  `lumen repair` and `lumen remesh`.  Extrudes a boundary-layer stack inward from the wall (prisms split in\n"
  "  3 tets unless -bl_keep_prisms), shrinking it smoothly where it would collide, then fills the core with\n"
  "  TetGen keeping its boundary.  Regions fluid_layer, fluid_core (and wall_solid with -bl_wall).\n"
  "  -bl_layers 5              number of layers\n"
  "  -bl_growth 1.2            height ratio of successive layers\n"
  "  -bl_first h0              first height (sets the thickness h0 (g^N-1)/(g-1)), or one of:\n"
  "  -bl_thickness t           total thickness, -bl_thickness_radius f (f x local radius, default 0.1),\n"
  "  -bl_thickness_re Re       D/sqrt(Re), D the local diameter\n"
  "  -bl_wall t                also mesh the vessel wall outward with thickness t (-bl_wall_layers M)\n"
  "  -bl_keep_prisms           keep prisms\n"
  "  -bl_directions FILE       extrusion directions, one 'dx dy dz' line per input point\n"
  "  -volume_size s            core target edge length, graded from the last layer's face size (-volume_grading\n"
  "                            1.3: sizes grow by at most 0.3 per unit distance); or -volume_size_radius f\n"
  "                            (f x local radius, the OpenVDB size field of the remesher; -volume_size_match\n"
  "                            scales it to the surface's edges), -volume_size_min/max; default: TetGen's\n"
  "                            interpolation of the boundary sizes\n"
  "  -volume_quality 1.3       TetGen radius-edge bound; -volume_min_dihedral 12, -volume_max_dihedral 150\n"
  "  -volume_no_layers         no layers: tetrahedra only\n";

PetscErrorCode LmCmdVolume(int argc, char **argv)
{
  const char    *in;
  char           out[PETSC_MAX_PATH_LEN];
  LmSurface      s  = NULL;
  LmVolume       v  = NULL;
  LmVolumeMesher vm = NULL;

  PetscFunctionBegin;
  PetscCall(LmVolumeMesherCreate(&vm));
  PetscCall(LmVolumeMesherSetFromOptions(vm));
  if (LmCliWantsHelp()) {
    PetscCall(LmVolumeMesherDestroy(&vm));
    PetscFunctionReturn(0);
  }
  PetscCall(LmCliRequireInput(argc, argv, "volume", &in));
  PetscCall(LmCliRequireOutput("volume", out, sizeof(out)));
  PetscCall(LmSurfaceRead(in, &s));
  PetscCall(LmVolumeMesherApply(vm, s, &v));
  PetscCall(LmVolumeWrite(v, out));
  PetscCall(LmVolumeMesherReportView(vm));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "wrote %s\n", out));
  PetscCall(LmVolumeDestroy(&v));
  PetscCall(LmSurfaceDestroy(&s));
  PetscCall(LmVolumeMesherDestroy(&vm));
  PetscFunctionReturn(0);
}
