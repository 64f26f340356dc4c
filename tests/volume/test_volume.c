/* Volume meshing: the TetGen fill on its own (conformity, exact boundary, quality), unsuitable input
 * caught before TetGen, the full pipeline cross-checked by meshcheck.py through an MSH file, and the
 * command line (real anatomy: test_volume_cases.c). */
#include "lmvolume.h"
#include "lmio.h"
#include "lmtest.h"
#include "../layers/synth.h"
#include "../layers/vcheck.h"
#include "meshcheck.h"

int main(int argc, char **argv)
{
  LmSurface       s = NULL, bad = NULL;
  LmVolume        v = NULL;
  LmVolumeOptions vo;
  VCheck          ck;
  double          R = 1;
  char            path[PETSC_MAX_PATH_LEN];

  LM_TEST_BEGIN(argc, argv);
  PetscCall(PetscMemzero(&vo, sizeof(vo)));
  vo.ratio       = 1.3;
  vo.mindihedral = 12;
  vo.maxdihedral = 150;
  /* 1. TetGen fill on its own: the boundary is exactly the input triangles */
  LM_TRY(synth_tube(40, 30, 4.0, 0, 0, synth_circle, &R, &s));
  LM_TRY(LmVolumeCreate(&v));
  for (LmInt i = 0; i < s->np; i++) LM_TRY(LmVolumeAddPoint(v, &s->xyz[3 * i], NULL));
  for (LmInt f = 0; f < s->ntri; f++) LM_TRY(LmVolumeAddBoundaryTri(v, &s->tri[3 * f], s->tag[f], NULL));
  LM_TRY(LmCoreFill(s, &vo, LM_REGION_FLUID_CORE, v));
  LM_TRY(vcheck(v, s, &ck));
  VCHECK_EXPECT(v, ck, "TetGen fill");
  LM_EXPECT(ck.cf.nfaces_boundary == s->ntri, "fill: %d boundary faces for %d input triangles", (int)ck.cf.nfaces_boundary, (int)s->ntri);
  LM_EXPECT(ck.cf.min_dihedral >= 10, "fill: min dihedral %.2f", ck.cf.min_dihedral);
  {
    LmInt moved = 0;
    for (LmInt i = 0; i < 3 * s->np; i++) moved += v->xyz[i] != s->xyz[i];
    LM_EXPECT(moved == 0, "fill moved %d boundary coordinates", (int)moved);
  }
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "fill: %d tets, dihedral %.2f..%.2f, volume %.6g (enclosed %.6g)\n", (int)v->ntet, ck.cf.min_dihedral, ck.cf.max_dihedral, ck.vol_cells, ck.vol_boundary));
  LM_TRY(LmVolumeDestroy(&v));
  /* with a core size bound: more, smaller tets */
  {
    LmInt n0;
    LM_TRY(LmVolumeCreate(&v));
    for (LmInt i = 0; i < s->np; i++) LM_TRY(LmVolumeAddPoint(v, &s->xyz[3 * i], NULL));
    LM_TRY(LmCoreFill(s, &vo, LM_REGION_FLUID_CORE, v));
    n0 = v->ntet;
    LM_TRY(LmVolumeDestroy(&v));
    vo.size = 0.08;
    LM_TRY(LmVolumeCreate(&v));
    for (LmInt i = 0; i < s->np; i++) LM_TRY(LmVolumeAddPoint(v, &s->xyz[3 * i], NULL));
    LM_TRY(LmCoreFill(s, &vo, LM_REGION_FLUID_CORE, v));
    LM_EXPECT(v->ntet > 2 * n0, "-volume_size 0.08: %d tets vs %d graded", (int)v->ntet, (int)n0);
    vo.size = 0;
    LM_TRY(LmVolumeDestroy(&v));
  }
  /* 1b. the core graded by a size field (-volume_size*, through the mesher): 5 layers in the tube, the
     core target 0.5 (3 x the boundary edge 0.157) reached at the axis, the boundary's size next to the
     front; measured: mean edge of core tets touching the front vs of those around the axis (z in the
     middle third), for a uniform target and for the radius-relative field h = 0.5 r */
  {
    const char *what[2][2] = {{"-volume_size", "0.5"}, {"-volume_size_radius", "0.5"}};
    for (int k = 0; k < 2; k++) {
      LmVolumeMesher  vm;
      LmVolumeReport  rep;
      LmLayersOptions *lo;
      double          near = 0, centre = 0, hb = 0;
      LmInt           nn = 0, nc = 0, nfront = 0, ncore0 = 0;
      for (int pass = 0; pass < 2; pass++) {
        if (pass) {
          LM_TRY(PetscOptionsSetValue(NULL, what[k][0], what[k][1]));
          LM_TRY(PetscOptionsSetValue(NULL, "-volume_grading", "1.5"));
        }
        LM_TRY(LmVolumeMesherCreate(&vm));
        LM_TRY(LmVolumeMesherSetFromOptions(vm));
        LM_TRY(PetscOptionsClearValue(NULL, what[k][0]));
        LM_TRY(PetscOptionsClearValue(NULL, "-volume_grading"));
        LM_TRY(LmVolumeMesherGetOptions(vm, NULL, &lo));
        lo->thickness_re = 450;
        LM_TRY(LmVolumeMesherApply(vm, s, &v));
        LM_TRY(LmVolumeMesherGetReport(vm, &rep));
        if (!pass) {
          ncore0 = rep.ncore;
          LM_TRY(LmVolumeDestroy(&v));
          LM_TRY(LmVolumeMesherDestroy(&vm));
          continue;
        }
        LM_TRY(vcheck(v, s, &ck));
        VCHECK_EXPECT(v, ck, what[k][0]);
        LM_EXPECT(rep.core_min_dihedral >= 10, "%s: core min dihedral %.2f", what[k][0], rep.core_min_dihedral);
        {
          /* the front: points of layer tets that are also core points */
          char *infront, *incore;
          LM_TRY(PetscCalloc1(v->np, &infront));
          LM_TRY(PetscCalloc1(v->np, &incore));
          for (LmInt t = 0; t < v->ntet; t++)
            for (int i = 0; i < 4; i++) {
              if (v->tet_region[t] == LM_REGION_FLUID_CORE) incore[v->tet[4 * t + i]] = 1;
              else infront[v->tet[4 * t + i]] = 1;
            }
          for (LmInt t = 0; t < v->ntet; t++) {
            const LmInt *q = &v->tet[4 * t];
            double       c[3] = {0, 0, 0}, e = 0;
            int          touch = 0;
            if (v->tet_region[t] != LM_REGION_FLUID_CORE) continue;
            for (int i = 0; i < 4; i++) {
              touch |= infront[q[i]];
              for (int d = 0; d < 3; d++) c[d] += 0.25 * v->xyz[3 * q[i] + d];
              for (int j = i + 1; j < 4; j++) e += LmDist3(&v->xyz[3 * q[i]], &v->xyz[3 * q[j]]) / 6;
            }
            if (c[2] < 4.0 / 3 || c[2] > 8.0 / 3) continue;
            if (touch) near += e, nn++;
            else if (sqrt(c[0] * c[0] + c[1] * c[1]) < 0.3 * R) centre += e, nc++;
          }
          for (LmInt f = 0; f < s->ntri; f++)
            for (int i = 0; i < 3; i++) hb += LmDist3(&s->xyz[3 * s->tri[3 * f + i]], &s->xyz[3 * s->tri[3 * f + (i + 1) % 3]]), nfront++;
          hb /= nfront;
          LM_TRY(PetscFree(infront));
          LM_TRY(PetscFree(incore));
        }
        near /= PetscMax(nn, 1);
        centre /= PetscMax(nc, 1);
        PetscCall(PetscPrintf(PETSC_COMM_SELF, "graded core %s %s (grading 1.5): %d core tets (%d without the field); mean edge %.3f next to the front (%d tets), %.3f around the axis (%d tets); boundary edge %.3f\n", what[k][0], what[k][1], (int)rep.ncore, (int)ncore0, near, (int)nn, centre, (int)nc, hb));
        LM_EXPECT(nn > 0 && nc > 0 && centre > 1.8 * near, "%s: axis edge %.3f vs front edge %.3f: not graded", what[k][0], centre, near);
        LM_EXPECT(centre > 0.6 * 0.5 && centre < 1.3 * 0.5, "%s: axis edge %.3f, target 0.5", what[k][0], centre);
        LM_EXPECT(near < 1.5 * hb, "%s: edge next to the front %.3f vs boundary edge %.3f", what[k][0], near, hb);
        if (!k) LM_EXPECT(rep.ncore < ncore0, "%s: %d core tets, %d without the field (the target is coarser than the boundary)", what[k][0], (int)rep.ncore, (int)ncore0);
        LM_TRY(LmVolumeDestroy(&v));
        LM_TRY(LmVolumeMesherDestroy(&vm));
      }
    }
  }
  /* 2. unsuitable input is caught before TetGen: a wall point pushed through the opposite wall */
  {
    PetscErrorCode e;
    LM_TRY(LmSurfaceDuplicate(s, &bad));
    bad->xyz[3 * (15 * 40 + 3)] *= -1.6; /* ring 15, point 3: across the axis, beyond the wall */
    bad->xyz[3 * (15 * 40 + 3) + 1] *= -1.6;
    LM_TRY(LmVolumeCreate(&v));
    for (LmInt i = 0; i < bad->np; i++) LM_TRY(LmVolumeAddPoint(v, &bad->xyz[3 * i], NULL));
    LM_TRY(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    e = LmCoreFill(bad, &vo, LM_REGION_FLUID_CORE, v);
    LM_TRY(PetscPopErrorHandler());
    LM_EXPECT(e == PETSC_ERR_USER_INPUT, "self-intersecting boundary: error %d", (int)e);
    LM_TRY(LmVolumeDestroy(&v));
    bad->ntri -= 1; /* open */
    LM_TRY(LmSurfaceInvalidate(bad));
    LM_TRY(LmVolumeCreate(&v));
    for (LmInt i = 0; i < bad->np; i++) LM_TRY(LmVolumeAddPoint(v, &bad->xyz[3 * i], NULL));
    LM_TRY(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    e = LmCoreFill(bad, &vo, LM_REGION_FLUID_CORE, v);
    LM_TRY(PetscPopErrorHandler());
    LM_EXPECT(e == PETSC_ERR_USER_INPUT, "open boundary: error %d", (int)e);
    LM_TRY(LmVolumeDestroy(&v));
    LM_TRY(LmSurfaceDestroy(&bad));
  }
  /* 2b. the core's dihedral check: a closed wedge (a blade of 3 degrees along z) filled without layers
     must fail with PETSC_ERR_USER_INPUT (every tet at the blade's edge has a dihedral <= 3 degrees, TetGen
     must keep the boundary), and pass with -volume_check_dihedral 0, reporting the small angle */
  {
    LmVolumeMesher    vm;
    LmVolumeOptions  *o;
    LmVolumeReport    rep;
    LmSurfaceTopology topo;
    PetscErrorCode    e;
    const double      a = 1.5 * PETSC_PI / 180;
    const double      P[6][3] = {{0, 0, 0}, {cos(a), sin(a), 0}, {cos(a), -sin(a), 0}, {0, 0, 1}, {cos(a), sin(a), 1}, {cos(a), -sin(a), 1}};
    const LmInt       F[8][3] = {{0, 1, 2}, {3, 5, 4}, {0, 4, 1}, {0, 3, 4}, {1, 5, 2}, {1, 4, 5}, {2, 3, 0}, {2, 5, 3}};
    LM_TRY(LmSurfaceCreate(&bad));
    LM_TRY(PetscSNPrintf(bad->name, sizeof(bad->name), "blade"));
    LM_TRY(LmTagTableSetStandard(&bad->tags, LM_TAG_WALL));
    for (int i = 0; i < 6; i++) LM_TRY(LmSurfaceAddPoint(bad, P[i], NULL));
    for (int f = 0; f < 8; f++) LM_TRY(LmSurfaceAddTriangle(bad, F[f][0], F[f][1], F[f][2], LM_TAG_WALL, NULL));
    LM_TRY(LmSurfaceComputeTopology(bad, &topo));
    LM_EXPECT(topo.nboundary_edges == 0 && topo.volume > 0, "blade: %d open edges, volume %g", (int)topo.nboundary_edges, topo.volume);
    LM_TRY(LmVolumeMesherCreate(&vm));
    LM_TRY(LmVolumeMesherSetFromOptions(vm));
    LM_TRY(LmVolumeMesherGetOptions(vm, &o, NULL));
    o->no_layers = PETSC_TRUE;
    v            = NULL;
    LM_TRY(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    e = LmVolumeMesherApply(vm, bad, &v);
    LM_TRY(PetscPopErrorHandler());
    LM_EXPECT(e == PETSC_ERR_USER_INPUT && v == NULL, "3-degree blade: error %d (want %d, the core's dihedral check)", (int)e, (int)PETSC_ERR_USER_INPUT);
    o->check_dihedral = 0;
    LM_TRY(LmVolumeMesherApply(vm, bad, &v));
    LM_TRY(LmVolumeMesherGetReport(vm, &rep));
    LM_EXPECT(rep.core_min_dihedral > 0 && rep.core_min_dihedral <= 3.0 + 1e-9, "blade, no check: core min dihedral %.3f (the blade is 3 degrees)", rep.core_min_dihedral);
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "blade: refused by the check; with -volume_check_dihedral 0: %d tets, core dihedral %.3f..%.2f\n", (int)rep.ncore, rep.core_min_dihedral, rep.core_max_dihedral));
    LM_TRY(LmVolumeDestroy(&v));
    LM_TRY(LmVolumeMesherDestroy(&vm));
    LM_TRY(LmSurfaceDestroy(&bad));
  }
  /* 3. full pipeline (5 layers, D/sqrt(450)), written as MSH 4.1 and checked by meshcheck.py */
  {
    LmVolumeMesher   vm;
    LmLayersOptions *lo;
    LmVolumeReport   rep;
    const char      *keys[] = {"tet_nonpositive_volume", "tri_faces_overshared", "boundary_faces_not_in_surface", "tetrahedra", "tri_faces_boundary"};
    double           val[5];
    LM_TRY(LmVolumeMesherCreate(&vm));
    LM_TRY(LmVolumeMesherSetFromOptions(vm));
    LM_TRY(LmVolumeMesherGetOptions(vm, NULL, &lo));
    lo->thickness_re = 450;
    LM_TRY(LmVolumeMesherApply(vm, s, &v));
    LM_TRY(LmVolumeMesherGetReport(vm, &rep));
    LM_TRY(PetscSNPrintf(path, sizeof(path), "test_volume_tube.msh"));
    LM_TRY(LmVolumeWrite(v, path));
    LM_TRY(meshcheck(path, 5, keys, val));
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "meshcheck %s: %g tets, %g non-positive, %g over-shared faces, %g boundary faces (%d tagged), %g not in the surface\n", path, val[3], val[0], val[1], val[4], (int)v->nbtri, val[2]));
    LM_EXPECT(val[0] == 0 && val[1] == 0 && val[2] == 0, "meshcheck: %g non-positive, %g over-shared, %g boundary faces not tagged", val[0], val[1], val[2]);
    LM_EXPECT(val[3] == v->ntet && val[4] == v->nbtri, "meshcheck read %g tets and %g boundary faces, wrote %d and %d", val[3], val[4], (int)v->ntet, (int)v->nbtri);
    LM_TRY(LmVolumeDestroy(&v));
    /* prisms kept: meshcheck's prism Jacobians */
    lo->keep_prisms = PETSC_TRUE;
    LM_TRY(LmVolumeMesherApply(vm, s, &v));
    LM_TRY(LmVolumeWrite(v, "test_volume_tube_prisms.msh"));
    {
      const char *k2[] = {"prism_invalid", "prisms", "quad_faces_overshared", "tri_faces_overshared"};
      double      v2[4];
      LM_TRY(meshcheck("test_volume_tube_prisms.msh", 4, k2, v2));
      LM_EXPECT(v2[0] == 0 && v2[1] == v->nprism && v2[2] == 0 && v2[3] == 0, "meshcheck prisms: %g invalid of %g (wrote %d), %g/%g over-shared", v2[0], v2[1], (int)v->nprism, v2[2], v2[3]);
    }
    LM_TRY(LmVolumeDestroy(&v));
    LM_TRY(LmVolumeMesherDestroy(&vm));
  }
  /* 4. the command line: lumen volume on the tube (MSH in, MSH out), user directions, and a bad option
     that must fail without leaving an output */
  if (getenv("LUMEN_EXE")) {
    char  cmd[4 * PETSC_MAX_PATH_LEN];
    FILE *fp;
    int   rc;
    LM_TRY(LmSurfaceWrite(s, "test_volume_tube_surface.msh"));
    fp = fopen("test_volume_dirs.txt", "w");
    for (LmInt i = 0; i < s->np; i++) {
      double x = s->xyz[3 * i], y = s->xyz[3 * i + 1], r = sqrt(x * x + y * y);
      if (r > 0.999 * R) fprintf(fp, "%.17g %.17g 0\n", -x / r, -y / r); /* exact inward normals on the wall */
      else fprintf(fp, "0 0 1\n");
    }
    fclose(fp);
    remove("test_volume_cli.msh");
    PetscCall(PetscSNPrintf(cmd, sizeof(cmd), "%s volume test_volume_tube_surface.msh -o test_volume_cli.msh -bl_thickness_re 450 -bl_directions test_volume_dirs.txt > test_volume_cli.log 2>&1", getenv("LUMEN_EXE")));
    rc = system(cmd);
    LM_EXPECT(rc == 0 && (fp = fopen("test_volume_cli.msh", "r")) != NULL, "lumen volume with -bl_directions: exit %d", rc);
    if (fp) fclose(fp);
    {
      const char *k3[] = {"tet_nonpositive_volume", "tri_faces_overshared", "boundary_faces_not_in_surface"};
      double      v3[3];
      LM_TRY(meshcheck("test_volume_cli.msh", 3, k3, v3));
      LM_EXPECT(v3[0] == 0 && v3[1] == 0 && v3[2] == 0, "meshcheck cli: %g non-positive, %g over-shared, %g untagged", v3[0], v3[1], v3[2]);
    }
    remove("test_volume_bad.msh");
    PetscCall(PetscSNPrintf(cmd, sizeof(cmd), "%s volume test_volume_tube_surface.msh -o test_volume_bad.msh -bl_layers 0 > test_volume_bad.log 2>&1", getenv("LUMEN_EXE")));
    rc = system(cmd);
    fp = fopen("test_volume_bad.msh", "r");
    LM_EXPECT(rc != 0 && fp == NULL, "-bl_layers 0: exit %d, output %s", rc, fp ? "written" : "absent");
    if (fp) fclose(fp);
    PetscCall(PetscSNPrintf(cmd, sizeof(cmd), "%s volume test_volume_tube_surface.msh -o test_volume_bad.msh -volume_size -1 > test_volume_bad.log 2>&1", getenv("LUMEN_EXE")));
    rc = system(cmd);
    fp = fopen("test_volume_bad.msh", "r");
    LM_EXPECT(rc != 0 && fp == NULL, "-volume_size -1: exit %d, output %s", rc, fp ? "written" : "absent");
    if (fp) fclose(fp);
    /* the graded core from the command line: -volume_size 0.4 */
    remove("test_volume_cli_graded.msh");
    PetscCall(PetscSNPrintf(cmd, sizeof(cmd), "%s volume test_volume_tube_surface.msh -o test_volume_cli_graded.msh -bl_thickness_re 450 -volume_size 0.4 > test_volume_cli_graded.log 2>&1", getenv("LUMEN_EXE")));
    rc = system(cmd);
    {
      const char *k3[] = {"tet_nonpositive_volume", "tri_faces_overshared", "boundary_faces_not_in_surface"};
      double      v3[3];
      LM_EXPECT(rc == 0, "lumen volume -volume_size 0.4: exit %d", rc);
      LM_TRY(meshcheck("test_volume_cli_graded.msh", 3, k3, v3));
      LM_EXPECT(v3[0] == 0 && v3[1] == 0 && v3[2] == 0, "meshcheck graded cli: %g non-positive, %g over-shared, %g untagged", v3[0], v3[1], v3[2]);
    }
  }
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TEST_END();
}
