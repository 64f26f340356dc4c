/* lumen repair IN [IN2 ...] -o OUT: a closed, outward, tagged 2-manifold from a raw segmented surface. */
#include "cli.h"
#include "lmio.h"
#include "lmrepair.h"

const char LmCmdRepairUsage[] =
  "usage: lumen repair IN [PATCH ...] -o OUT [-repair_* options]\n"
  "  Welds duplicate points, drops degenerate and duplicate triangles, splits non-manifold edges and points,\n"
  "  drops tiny pieces, orients outward, fills small holes, caps the open ends (tagged inlet = the largest or\n"
  "  the one nearest -repair_inlet_point, outlet_1..k, walls wall), optionally removes short handles, and\n"
  "  reports genus and self-intersections.  Further inputs (PATCH) are cap patches of a capped model (e.g.\n"
  "  coronary m1_fluid.stl BC0.stl ... BC6.stl): they are merged and become the caps.\n"
  "  -repair_weld_tol 1e-7        weld distance / bounding-box diagonal\n"
  "  -repair_min_component 0.01   drop pieces below this fraction of the area\n"
  "  -repair_max_hole 0.1         loops below this fraction of the longest loop's perimeter are holes\n"
  "  -repair_cap 1                cap the open ends (0: leave them open)\n"
  "  -repair_cap_refine 1         interior points in the caps\n"
  "  -repair_inlet_point x,y,z    the inlet is the cap nearest this point\n"
  "  -repair_max_handle L         remove handles whose shortest loop is shorter than L (0: off)\n"
  "  -repair_flat_caps 1          closed input: tag flat end faces as caps\n";

PetscErrorCode LmCmdRepair(int argc, char **argv)
{
  const char *in;
  char        out[PETSC_MAX_PATH_LEN];
  LmSurface   s = NULL;
  LmRepair    r = NULL;

  PetscFunctionBegin;
  PetscCall(LmRepairCreate(&r));
  PetscCall(LmRepairSetFromOptions(r));
  if (LmCliWantsHelp()) {
    PetscCall(LmRepairDestroy(&r));
    PetscFunctionReturn(0);
  }
  PetscCall(LmCliRequireInput(argc, argv, "repair", &in));
  PetscCall(LmCliRequireOutput("repair", out, sizeof(out)));
  PetscCall(LmSurfaceRead(in, &s));
  for (int k = 1; LmCliPositional(argc, argv, k); k++) { /* cap patches */
    const char *pin = LmCliPositional(argc, argv, k);
    LmSurface   p;
    LmInt       off = s->np;
    PetscCall(LmSurfaceRead(pin, &p));
    PetscCall(LmSurfaceReserve(s, s->np + p->np, s->ntri + p->ntri));
    for (LmInt i = 0; i < p->np; i++) PetscCall(LmSurfaceAddPoint(s, &p->xyz[3 * (size_t)i], NULL));
    for (LmInt t = 0; t < p->ntri; t++) PetscCall(LmSurfaceAddTriangle(s, off + p->tri[3 * t], off + p->tri[3 * t + 1], off + p->tri[3 * t + 2], 100 + k, NULL));
    PetscCall(LmSurfaceDestroy(&p));
  }
  PetscCall(LmRepairApply(r, s));
  PetscCall(LmSurfaceWrite(s, out));
  PetscCall(LmRepairReportView(r, NULL));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "wrote %s\n", out));
  PetscCall(LmRepairDestroy(&r));
  PetscCall(LmSurfaceDestroy(&s));
  PetscFunctionReturn(0);
}
