/* lumen mesh IN.stl -o OUT.msh: repair + remesh + volume in one step, with sensible defaults. */
#include "cli.h"
#include "lmio.h"
#include "lmlayers.h"
#include "lmremesh.h"
#include "lmrepair.h"
#include "lmvolume.h"

const char LmCmdMeshUsage[] =
  "usage: lumen mesh IN.stl -o OUT.msh|OUT.vtu [-repair_* -remesh_* -bl_* -volume_* options]\n"
  "  From a raw segmented surface to a simulation-ready volume mesh: `lumen repair` (weld, clean, orient,\n"
  "  close, cap and tag inlet/outlet_k), `lumen remesh` (harmonic/conformal maps; sizes 0.4 x the local\n"
  "  radius scaled to -remesh_triangles unless a -remesh_size* option is given), then\n"
  "  `lumen volume` (5 boundary layers of total thickness 0.1 R by default, TetGen core graded from the last\n"
  "  layer's face size to the surface's radius-relative size field: -volume_size_radius f -volume_size_match).  Options of all\n"
  "  stages apply (see `lumen repair -h`, `lumen remesh -h`, `lumen volume -h`).\n"
  "  -remesh_triangles N sets the wall+cap triangle count (default 5000); the radius field only grades the\n"
  "  sizes (h proportional to the local radius, scaled so that the count is N within 4 %), and the core's\n"
  "  sizes follow the same field, matched to the surface's edges at the wall.\n"
  "  -mesh_surface FILE        also write the surface given to the volume mesher\n"
  "  -mesh_no_remesh           skip the remeshing (the repaired surface is meshed as it is)\n"
  "  -mesh_retries K           when the remeshed surface self-intersects or the volume mesher refuses it\n"
  "                            (a fold, no valid layer direction), remesh again with 1.4 x the triangles,\n"
  "                            up to K times (default 2; 0: stop with the error)\n";

PetscErrorCode LmCmdMesh(int argc, char **argv)
{
  const char    *in;
  char           out[PETSC_MAX_PATH_LEN], surf[PETSC_MAX_PATH_LEN] = "";
  LmSurface      s  = NULL, rs = NULL;
  LmRemesh       rm = NULL;
  PetscBool      no_remesh = PETSC_FALSE, uniform;
  PetscInt       retries   = 2;
  LmVolume       v  = NULL;
  LmRepair       r  = NULL;
  LmVolumeMesher vm = NULL;

  PetscFunctionBegin;
  PetscCall(LmRepairCreate(&r));
  PetscCall(LmRepairSetFromOptions(r));
  { /* default surface sizing for vessel trees: relative to the local radius, so small branches keep
       enough points around (the user's -remesh_size* options win) */
    PetscBool a, b, c;
    PetscCall(PetscOptionsHasName(NULL, NULL, "-remesh_size", &a));
    uniform = a;
    PetscCall(PetscOptionsHasName(NULL, NULL, "-remesh_size_radius", &b));
    PetscCall(PetscOptionsHasName(NULL, NULL, "-remesh_size_curvature", &c));
    if (!a && !b && !c) PetscCall(PetscOptionsSetValue(NULL, "-remesh_size_radius", "0.4"));
    /* the core takes its sizes from the same field as the surface (radius-relative, scaled like the
       surface's; or the same uniform size), unless a -volume_size* option is given */
    PetscCall(PetscOptionsHasName(NULL, NULL, "-volume_size", &a));
    PetscCall(PetscOptionsHasName(NULL, NULL, "-volume_size_radius", &c));
    if (!a && !c) {
      char      f[64];
      PetscBool rset, hset;
      PetscCall(PetscOptionsGetString(NULL, NULL, "-remesh_size_radius", f, sizeof(f), &rset));
      if (rset) {
        PetscCall(PetscOptionsSetValue(NULL, "-volume_size_radius", f));
        PetscCall(PetscOptionsSetValue(NULL, "-volume_size_match", "1"));
      } else {
        PetscCall(PetscOptionsGetString(NULL, NULL, "-remesh_size", f, sizeof(f), &hset));
        if (hset) PetscCall(PetscOptionsSetValue(NULL, "-volume_size", f));
      }
    }
  }
  PetscCall(LmRemeshCreate(PETSC_COMM_SELF, &rm));
  PetscCall(LmRemeshSetFromOptions(rm));
  PetscCall(LmVolumeMesherCreate(&vm));
  PetscCall(LmVolumeMesherSetFromOptions(vm));
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "lumen mesh", "mesh");
  PetscCall(PetscOptionsString("-mesh_surface", "also write the surface given to the volume mesher", "LmCmdMesh", surf, surf, sizeof(surf), NULL));
  PetscCall(PetscOptionsBool("-mesh_no_remesh", "skip the remeshing", "LmCmdMesh", no_remesh, &no_remesh, NULL));
  PetscCall(PetscOptionsInt("-mesh_retries", "remesh again with 1.4 x the triangles when the remeshed surface self-intersects or cannot be meshed, up to this many times", "LmCmdMesh", retries, &retries, NULL));
  PetscOptionsEnd();
  PetscCheck(retries >= 0 && retries <= 10, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-mesh_retries %d: must be in [0, 10]", (int)retries);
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
  /* the remesher can return a coarse surface that folds through itself or so sharply that no layer
     direction exists (the staircased thoracic aorta at 10000 triangles, the airways at 5000, the arch
     phantom at 2000): the volume mesher stops on those with PETSC_ERR_USER_INPUT, so remesh finer, with
     1.4 x the triangles, and try again (quietly; the last try reports its error as usual).  A uniform
     -remesh_size has no count to raise. */
  if (no_remesh || uniform) retries = 0;
  for (PetscInt k = 0;; k++) {
    PetscErrorCode ierr = 0;
    LmInt          t1 = -1, t2;
    double         where[3];
    char           why[1024] = "";
    if (!no_remesh) {
      PetscCall(LmRemeshApply(rm, s, &rs));
      PetscCall(LmRemeshView(rm, PETSC_VIEWER_STDOUT_SELF));
    } else PetscCall(LmSurfaceDuplicate(s, &rs));
    if (k < retries) {
      PetscCall(LmSurfaceFindIntersection(rs, NULL, &t1, &t2, where));
      if (t1 >= 0) PetscCall(PetscSNPrintf(why, sizeof(why), "self-intersects near (%g %g %g)", where[0], where[1], where[2]));
      else {
        PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
        ierr = LmVolumeMesherApply(vm, rs, &v);
        PetscCall(PetscPopErrorHandler());
        if (ierr && ierr != PETSC_ERR_USER_INPUT) PetscCall(LmVolumeMesherApply(vm, rs, &v)); /* again, loudly */
        if (ierr) {
          const char *text;
          char       *spec = NULL;
          PetscCall(PetscErrorMessage(ierr, &text, &spec));
          PetscCall(PetscSNPrintf(why, sizeof(why), "cannot be meshed (%s)", spec ? spec : text));
          for (char *c = why; *c; c++)
            if (*c == '\n') *c = ' ';
        }
      }
    }
    if (why[0]) {
      LmRemeshReport rep;
      PetscCall(LmRemeshGetReport(rm, &rep));
      PetscCall(PetscPrintf(PETSC_COMM_SELF, "mesh: the remeshed surface (%d triangles) %s: remeshing with %d triangles\n", (int)rep.ntri_out, why, (int)(1.4 * rep.ntri_out)));
      PetscCall(LmRemeshSetTargetTriangles(rm, (LmInt)(1.4 * rep.ntri_out)));
      PetscCall(LmSurfaceDestroy(&rs));
      continue;
    }
    PetscCall(LmSurfaceDestroy(&s));
    s = rs;
    if (surf[0]) PetscCall(LmSurfaceWrite(s, surf));
    if (k >= retries) PetscCall(LmVolumeMesherApply(vm, s, &v));
    break;
  }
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
