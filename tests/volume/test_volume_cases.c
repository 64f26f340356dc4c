/* Issue 4's acceptance on real anatomy (../shared/cases): each case repaired, remeshed (isotropic,
 * lumen remesh defaults) and meshed with 5 layers of thickness D/sqrt(450): positive cells, conforming,
 * boundary exactly wall + caps, no overlap, planar caps, >= 99 % of the wall with the full stack, core
 * dihedral >= 10 degrees; the first case is cross-checked by meshcheck.py. */
#include "lmio.h"
#include "lmremesh.h"
#include "lmrepair.h"
#include "lmvolume.h"
#include "lmtest.h"
#include "../layers/vcheck.h"
#include "meshcheck.h"

static PetscErrorCode run_case(const char *rel, int check_file)
{
  LmSurface        s, r;
  LmRepair         rp;
  LmRemesh         rm;
  LmVolumeMesher   vm;
  LmLayersOptions *lo;
  LmVolumeReport   rep;
  LmVolume         v;
  VCheck           ck;

  PetscFunctionBegin;
  PetscCall(LmSurfaceRead(LmTestSharedCase(rel), &s));
  PetscCall(LmRepairCreate(&rp));
  PetscCall(LmRepairSetFromOptions(rp));
  PetscCall(LmRepairApply(rp, s));
  PetscCall(LmRepairDestroy(&rp));
  PetscCall(LmRemeshCreate(PETSC_COMM_SELF, &rm));
  PetscCall(LmRemeshSetFromOptions(rm));
  PetscCall(LmRemeshApply(rm, s, &r));
  PetscCall(LmRemeshDestroy(&rm));
  PetscCall(LmVolumeMesherCreate(&vm));
  PetscCall(LmVolumeMesherSetFromOptions(vm));
  PetscCall(LmVolumeMesherGetOptions(vm, NULL, &lo));
  lo->thickness_re = 450;
  PetscCall(LmVolumeMesherApply(vm, r, &v));
  PetscCall(LmVolumeMesherGetReport(vm, &rep));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "--- %s: %d surface triangles\n", rel, (int)r->ntri));
  PetscCall(LmVolumeMesherReportView(vm));
  PetscCall(vcheck(v, r, &ck));
  VCHECK_EXPECT(v, ck, rel);
  LM_EXPECT(rep.layers.full_fraction >= 0.99, "%s: full stack on %.4f of the wall", rel, rep.layers.full_fraction);
  LM_EXPECT(rep.core_min_dihedral >= 10, "%s: core min dihedral %.2f", rel, rep.core_min_dihedral);
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "    caps planar to %.2e relative, cells' volume %.9g = enclosed %.9g\n", ck.cap_planarity, ck.vol_cells, ck.vol_boundary));
  if (check_file) {
    const char *keys[] = {"tet_nonpositive_volume", "tri_faces_overshared", "boundary_faces_not_in_surface", "tetrahedra"};
    double      val[4];
    PetscCall(LmVolumeWrite(v, "test_volume_case.msh"));
    PetscCall(meshcheck("test_volume_case.msh", 4, keys, val));
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "    meshcheck: %g tets, %g non-positive, %g over-shared faces, %g boundary faces not in the surface\n", val[3], val[0], val[1], val[2]));
    LM_EXPECT(val[0] == 0 && val[1] == 0 && val[2] == 0 && val[3] == v->ntet, "%s meshcheck: %g non-positive, %g over-shared, %g untagged, %g tets", rel, val[0], val[1], val[2], val[3]);
  }
  PetscCall(LmVolumeDestroy(&v));
  PetscCall(LmVolumeMesherDestroy(&vm));
  PetscCall(LmSurfaceDestroy(&r));
  PetscCall(LmSurfaceDestroy(&s));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  LM_TEST_BEGIN(argc, argv);
  LM_TRY(run_case("carotid_bifurcation/bifurcation.stl", 1));
  LM_TRY(run_case("aortic_arch/aorta2.stl", 0));
  LM_TRY(run_case("cerebral_aneurysm/aneurysm.stl", 0));
  LM_TRY(run_case("aorta_vmtk_raw/aorta-surface-open-ends.stl", 0));
  LM_TEST_END();
}
