/* Solver in parallel: the Re = 100 pipe solved on all ranks of PETSC_COMM_WORLD (run with mpiexec -n 2) and on
 * rank 0 alone must give the same velocity and pressure to 1e-8 relative (max norm), and the same WSS (nodal
 * average and consistent boundary flux) to 1e-8 relative, with MUMPS (default; -ns_direct 0 runs the field-split solver, tightly). */
#include "lmsolver.h"
#include "lmtest.h"
#include "meshgen.h"
#include <math.h>

static PetscErrorCode solve(MPI_Comm comm, LmVolume v, LmNS *ns)
{
  PetscFunctionBegin;
  PetscCall(LmNSCreate(comm, ns));
  PetscCall(LmNSSetMesh(*ns, v));
  PetscCall(LmNSSetMeshUnit(*ns, 1e-3));
  PetscCall(LmNSSetReynolds(*ns, 100));
  PetscCall(LmNSSetFromOptions(*ns));
  PetscCall(LmNSSolve(*ns));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  LmVolume    v = NULL;
  LmNS        par = NULL, ser = NULL;
  PetscMPIInt rank, size;
  LmNSStats   sp, ss;

  LM_TEST_BEGIN(argc, argv);
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  /* MUMPS on both (fast and deterministic on this loaded 2-core machine); add -ns_direct 0 for the field-split */
  {
    PetscBool set;
    LM_TRY(PetscOptionsHasName(NULL, NULL, "-ns_direct", &set));
    if (!set) LM_TRY(PetscOptionsSetValue(NULL, "-ns_direct", "1"));
  }
  LM_TRY(PetscOptionsSetValue(NULL, "-ksp_rtol", "1e-11"));
  LM_TRY(PetscOptionsSetValue(NULL, "-ns_rtol", "1e-12"));
  LM_TRY(LmTestPipe(1.5, 6.0, 4, 24, 4, &v));
  LM_TRY(solve(PETSC_COMM_WORLD, v, &par));
  LM_TRY(LmNSGetStats(par, &sp));
  if (rank == 0) {
    const double *up, *pp, *us, *ps;
    LmInt         nv, ne;
    double        du = 0, dpr = 0, umax = 0, pmax = 0;
    LM_TRY(solve(PETSC_COMM_SELF, v, &ser));
    LM_TRY(LmNSGetStats(ser, &ss));
    LM_TRY(LmNSGetSolution(par, &nv, &ne, NULL, &up, &pp));
    LM_TRY(LmNSGetSolution(ser, NULL, NULL, NULL, &us, &ps));
    for (LmInt i = 0; i < 3 * (nv + ne); i++) {
      du   = PetscMax(du, fabs(up[i] - us[i]));
      umax = PetscMax(umax, fabs(us[i]));
    }
    for (LmInt i = 0; i < nv; i++) {
      dpr  = PetscMax(dpr, fabs(pp[i] - ps[i]));
      pmax = PetscMax(pmax, fabs(ps[i]));
    }
    printf("parallel: %d ranks vs 1: max |du|/|u| %.2e, max |dp|/|p| %.2e; Newton %d/%d, Krylov %d/%d\n", (int)size, du / umax, dpr / pmax, (int)sp.newton_its, (int)ss.newton_its, (int)sp.krylov_its, (int)ss.krylov_its);
    LM_EXPECT(size == 2, "run with mpiexec -n 2 (got %d ranks)", (int)size);
    LM_EXPECT(du <= 1e-8 * umax && dpr <= 1e-8 * pmax, "fields differ: velocity %.2e, pressure %.2e relative", du / umax, dpr / pmax);
    LM_EXPECT(sp.mass_imbalance < 1e-8, "mass imbalance %.2e", sp.mass_imbalance);
    for (int k = 0; k < 2; k++) {
      const char *method = k ? "consistent" : "average";
      LmWallField wp, ws;
      double      dw = 0, wmax = 0;
      LM_TRY(LmNSSetWSSRecovery(par, method));
      LM_TRY(LmNSSetWSSRecovery(ser, method));
      LM_TRY(LmNSComputeWSS(par, &wp));
      LM_TRY(LmNSComputeWSS(ser, &ws));
      LM_EXPECT(wp.nnode == ws.nnode, "WSS (%s): %d wall nodes in parallel, %d serial", method, (int)wp.nnode, (int)ws.nnode);
      for (LmInt i = 0; i < 3 * PetscMin(wp.nnode, ws.nnode); i++) {
        dw   = PetscMax(dw, fabs(wp.wss[i] - ws.wss[i]));
        wmax = PetscMax(wmax, fabs(ws.wss[i]));
      }
      printf("parallel: WSS (%s) max difference %.2e relative\n", method, dw / wmax);
      LM_EXPECT(dw <= 1e-8 * wmax, "WSS (%s) differs by %.2e relative", method, dw / wmax);
      LM_TRY(LmWallFieldDestroy(&wp));
      LM_TRY(LmWallFieldDestroy(&ws));
    }
    LM_TRY(LmNSDestroy(&ser));
  }
  LM_TRY(LmNSDestroy(&par));
  LM_TRY(LmVolumeDestroy(&v));
  LM_TEST_END();
}
