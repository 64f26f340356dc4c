/* Issue 4's tight-corner case: the bifurcation phantom with a sharp (hard-union) crotch and the two
 * daughters running parallel 0.6 mm apart, repaired, remeshed and meshed with 5 fluid layers of
 * thickness D/sqrt(450) plus a 0.5 mm outward vessel-wall stack (-bl_wall): the two wall stacks cannot
 * both fit in the gap, so the stack MUST be reduced there.  Asserted: the mesh is valid (positive cells,
 * conforming, boundary exactly the tagged faces, no overlap, planar caps; cross-checked by meshcheck.py
 * through an MSH file), the reduced stack is reported (wall fraction strictly between 0 and 1, smallest
 * fraction below 1), the fluid stack full on >= 99 %. */
#include "lmio.h"
#include "lmphantom.h"
#include "lmremesh.h"
#include "lmrepair.h"
#include "lmvolume.h"
#include "lmtest.h"
#include "../layers/vcheck.h"
#include "meshcheck.h"

int main(int argc, char **argv)
{
  LmPhantomOptions po;
  LmPhantomInfo    info;
  LmSurface        s = NULL, r = NULL;
  LmRepair         rp;
  LmRemesh         rm;
  LmVolumeMesher   vm;
  LmLayersOptions *lo;
  LmVolumeReport   rep;
  LmVolume         v = NULL;
  VCheck           ck;

  LM_TEST_BEGIN(argc, argv);
  LM_TRY(LmPhantomOptionsDefault(LM_PHANTOM_BIFURCATION, &po));
  po.crotch_round = PETSC_FALSE;
  po.gap          = 0.6;
  LM_TRY(LmPhantomGenerate(&po, &s, &info));
  LM_TRY(LmRepairCreate(&rp));
  LM_TRY(LmRepairSetFromOptions(rp));
  LM_TRY(LmRepairApply(rp, s));
  LM_TRY(LmRepairDestroy(&rp));
  LM_TRY(LmRemeshCreate(PETSC_COMM_SELF, &rm));
  LM_TRY(LmRemeshSetFromOptions(rm));
  LM_TRY(LmRemeshApply(rm, s, &r));
  LM_TRY(LmRemeshDestroy(&rm));
  LM_TRY(LmVolumeMesherCreate(&vm));
  LM_TRY(LmVolumeMesherSetFromOptions(vm));
  LM_TRY(LmVolumeMesherGetOptions(vm, NULL, &lo));
  lo->nlayers      = 5;
  lo->thickness_re = 450;
  lo->wall         = 0.5;
  LM_TRY(LmVolumeMesherApply(vm, r, &v));
  LM_TRY(LmVolumeMesherGetReport(vm, &rep));
  LM_TRY(PetscPrintf(PETSC_COMM_SELF, "sharp crotch, gap 0.6 mm: %d surface triangles\n", (int)r->ntri));
  LM_TRY(LmVolumeMesherReportView(vm));
  LM_TRY(vcheck(v, r, &ck));
  {
    /* with -bl_wall the wall triangles are the fluid/solid interface (tagged, inside); the outer boundary
       is the rest: the cells' volume must equal the volume it encloses */
    double encl = 0;
    LmInt  nwall = 0;
    for (LmInt f = 0; f < r->ntri; f++) nwall += r->tag[f] == LM_TAG_WALL;
    for (LmInt t = 0; t < v->nbtri + 2 * v->nbquad; t++) {
      LmInt q[3], tr[6];
      if (t < v->nbtri) {
        if (v->btri_tag[t] == LM_TAG_WALL) continue;
        for (int i = 0; i < 3; i++) q[i] = v->btri[3 * t + i];
      } else {
        LmInt k = (t - v->nbtri) / 2;
        LmQuadSplit(&v->bquad[4 * k], tr);
        for (int i = 0; i < 3; i++) q[i] = tr[3 * ((t - v->nbtri) % 2) + i];
      }
      double x[3];
      LmCross3(&v->xyz[3 * q[1]], &v->xyz[3 * q[2]], x);
      encl += LmDot3(&v->xyz[3 * q[0]], x) / 6;
    }
    LM_EXPECT(ck.cf.nnonpositive == 0 && ck.cf.nfaces_overshared == 0 && ck.cf.nboundary_untagged == 0, "%d non-positive cells, %d over-shared faces, %d untagged one-cell faces", (int)ck.cf.nnonpositive, (int)ck.cf.nfaces_overshared, (int)ck.cf.nboundary_untagged);
    LM_EXPECT(ck.cf.ntagged_interior == nwall && ck.cf.nfaces_boundary == v->nbtri + v->nbquad - nwall, "boundary: %d one-cell faces, %d tagged faces, %d tagged interior (the %d interface triangles)", (int)ck.cf.nfaces_boundary, (int)(v->nbtri + v->nbquad), (int)ck.cf.ntagged_interior, (int)nwall);
    LM_EXPECT(PetscAbsReal(ck.vol_cells - encl) <= 1e-9 * encl, "cells' volume %.15g != enclosed %.15g (overlap or hole)", ck.vol_cells, encl);
    LM_EXPECT(ck.crossing < 0, "boundary or interface triangle %d crosses another", (int)ck.crossing);
    LM_EXPECT(ck.cap_planarity <= 1e-9, "caps planar to %.3g", ck.cap_planarity);
    LM_TRY(PetscPrintf(PETSC_COMM_SELF, "cells' volume %.10g = enclosed %.10g; caps planar to %.2e relative\n", ck.vol_cells, encl, ck.cap_planarity));
  }
  LM_EXPECT(rep.nnonpositive == 0, "%d non-positive cells", (int)rep.nnonpositive);
  LM_EXPECT(rep.core_min_dihedral >= 10, "core min dihedral %.2f", rep.core_min_dihedral);
  {
    double wf = rep.layers.nwall ? (double)rep.layers.wall_nfull / rep.layers.nwall : 0;
    LM_TRY(PetscPrintf(PETSC_COMM_SELF, "reported: fluid stack full on %.2f %%, wall stack full on %.2f %% (smallest fraction %.3f)\n", 100 * rep.layers.full_fraction, 100 * wf, rep.layers.wall_min_scale));
    LM_EXPECT(wf > 0 && wf < 1, "wall stack full on %.4f of the wall: must be reduced in the gap, not everywhere", wf);
    LM_EXPECT(rep.layers.wall_min_scale > 0 && rep.layers.wall_min_scale < 0.999, "smallest wall stack fraction %g", rep.layers.wall_min_scale);
    LM_EXPECT(rep.layers.full_fraction >= 0.99 && rep.layers.full_fraction <= 1, "fluid stack full on %.4f", rep.layers.full_fraction);
  }
  {
    const char *keys[] = {"tet_nonpositive_volume", "tri_faces_overshared", "boundary_faces_not_in_surface", "tetrahedra"};
    double      val[4];
    LM_TRY(LmVolumeWrite(v, "test_volume_crotch.msh"));
    LM_TRY(meshcheck("test_volume_crotch.msh", 4, keys, val));
    LM_TRY(PetscPrintf(PETSC_COMM_SELF, "meshcheck: %g tets, %g non-positive, %g over-shared faces, %g one-cell faces not in the boundary\n", val[3], val[0], val[1], val[2]));
    LM_EXPECT(val[0] == 0 && val[1] == 0 && val[2] == 0 && val[3] == v->ntet, "meshcheck: %g non-positive, %g over-shared, %g untagged, %g tets (wrote %d)", val[0], val[1], val[2], val[3], (int)v->ntet);
  }
  LM_TRY(LmVolumeDestroy(&v));
  LM_TRY(LmVolumeMesherDestroy(&vm));
  LM_TRY(LmSurfaceDestroy(&r));
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TEST_END();
}
