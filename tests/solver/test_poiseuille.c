/* Solver: Poiseuille flow in a straight pipe (graded ring mesh, blood, Re = 100, mesh in mm).
 * The mesh is straight-sided: its cross-section is the inscribed polygon, so the references use the discrete
 * (inlet cap) area A_h through R_h = sqrt(A_h / pi):  WSS = 4 mu Q / (pi R_h^3),  dp = 8 mu L Q / (pi R_h^4).
 * Asserts WSS within 1 % at every wall node of the middle third, pressure drop within 1 %, mass balance 1e-8,
 * wall force = dp A_h within 1 %, outputs written and the plane section of the WSS. */
#include "lmsolver.h"
#include "lmtest.h"
#include "meshgen.h"
#include <math.h>
#include <stdlib.h>
#include <unistd.h>

int main(int argc, char **argv)
{
  const double R = 1.5, L = 15.0, mu = 3.5e-3;
  LmVolume     v  = NULL;
  LmNS         ns = NULL;
  LmNSStats    st;
  LmWallField  w = {0};
  double       qin, qout, ain, aout, pin, pout, F[3], Rh, tau, dp, errmax = 0, errmean = 0, errc = 0;
  int          cnt = 0;
  PetscMPIInt  rank;

  LM_TEST_BEGIN(argc, argv);
  {
    PetscBool set; /* MUMPS unless told otherwise: keeps the suite quick */
    LM_TRY(PetscOptionsHasName(NULL, NULL, "-ns_direct", &set));
    if (!set) LM_TRY(PetscOptionsSetValue(NULL, "-ns_direct", "1"));
  }
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  LM_TRY(LmTestPipe(R, L, 5, 64, 3, &v));
  LM_TRY(LmNSCreate(PETSC_COMM_WORLD, &ns));
  LM_TRY(LmNSSetMesh(ns, v));
  LM_TRY(LmNSSetMeshUnit(ns, 1e-3));
  LM_TRY(LmNSSetReynolds(ns, 100));
  LM_TRY(LmNSSetFromOptions(ns));
  LM_TRY(LmNSSolve(ns));
  LM_TRY(LmNSGetStats(ns, &st));
  LM_TRY(LmNSFaceIntegrals(ns, "inlet", &qin, &ain, &pin));
  LM_TRY(LmNSFaceIntegrals(ns, "outlet_1", &qout, &aout, &pout));
  LM_TRY(LmNSForce(ns, "wall", F));
  Rh  = sqrt(ain / PETSC_PI);
  tau = 4 * mu * (-qin) / (PETSC_PI * pow(Rh, 3));
  dp  = 8 * mu * L * 1e-3 * (-qin) / (PETSC_PI * pow(Rh, 4));
  LM_TRY(LmNSComputeWSS(ns, &w));
  for (LmInt i = 0; i < w.nnode; i++) {
    double z = w.xyz[3 * i + 2], e;
    if (z < L / 3 || z > 2 * L / 3) continue;
    e = fabs(LmNorm3(&w.wss[3 * i]) - tau) / tau;
    if (w.wss[3 * i + 2] <= 0.99 * LmNorm3(&w.wss[3 * i])) errmax = 1; /* WSS must point along the flow (+z) */
    errmax = PetscMax(errmax, e);
    errmean += e;
    errc += fabs(LmNorm3(&w.wss[3 * i]) - 4 * mu * (-qin) / (PETSC_PI * pow(R * 1e-3, 3))) / (4 * mu * (-qin) / (PETSC_PI * pow(R * 1e-3, 3)));
    cnt++;
  }
  errmean /= cnt;
  errc /= cnt;
  printf("poiseuille: %d tets, %d unknowns, Q %.4e m^3/s, A_h/(pi R^2) %.5f; WSS ref %.5f Pa: middle third max error %.3f %%, mean %.3f %% (vs the circle's R: mean %.2f %%)\n", (int)v->ntet, (int)st.ndofs, -qin, ain / (PETSC_PI * R * R * 1e-6), tau, 100 * errmax, 100 * errmean, 100 * errc);
  printf("poiseuille: dp %.5f Pa (Hagen-Poiseuille %.5f, error %.3f %%), mass imbalance %.2e, wall force z %.4e N (dp A %.4e), Newton %d, Krylov %d, %.2f s\n", pin - pout, dp, 100 * fabs(pin - pout - dp) / dp, st.mass_imbalance, F[2], (pin - pout) * ain, (int)st.newton_its, (int)st.krylov_its, st.time_solve);
  LM_EXPECT(errmax < 0.01, "WSS max error over the middle third %.3f %% >= 1 %%", 100 * errmax);
  LM_EXPECT(fabs(pin - pout - dp) < 0.01 * dp, "pressure drop %.5f vs Hagen-Poiseuille %.5f", pin - pout, dp);
  LM_EXPECT(fabs(qin + qout) < 1e-8 * fabs(qin) && st.mass_imbalance < 1e-8, "mass balance: in %.10e out %.10e", qin, qout);
  LM_EXPECT(fabs(F[2] - (pin - pout) * ain) < 0.01 * (pin - pout) * ain && fabs(F[0]) < 1e-3 * F[2] && fabs(F[1]) < 1e-3 * F[2], "wall force (%g %g %g) vs dp A %g", F[0], F[1], F[2], (pin - pout) * ain);
  /* outputs and a section at mid-length */
  {
    char   dir[256];
    double x0[3] = {0, 0, L / 2 + 0.01}, n[3] = {0, 0, 1}, ref[3] = {R, 0, L / 2}, *ang = NULL, *xyz = NULL, *ws = NULL, worst = 0;
    LmInt  np = 0;
    snprintf(dir, sizeof(dir), "/tmp/lumen_poiseuille_%d", (int)getpid());
    LM_TRY(LmNSWriteResults(ns, dir));
    if (rank == 0) {
      LmWallField r = {0};
      char        path[300];
      snprintf(path, sizeof(path), "%s/wall.vtp", dir);
      LM_TRY(LmWallFieldReadVTP(path, &r));
      LM_EXPECT(r.nnode == w.nnode && r.ntri == 4 * w.ntri, "wall.vtp read back: %d nodes %d triangles", (int)r.nnode, (int)r.ntri);
      LM_TRY(LmWallSection(&r, x0, n, ref, &np, &ang, &xyz, &ws));
      for (LmInt i = 0; i < np; i++) worst = PetscMax(worst, fabs(LmNorm3(&ws[3 * i]) - tau) / tau);
      LM_EXPECT(np >= 48 && ang[0] >= 0 && ang[0] < 10 && ang[np - 1] > 350 && ang[np - 1] < 360, "section: %d points, angles %g .. %g", (int)np, np ? ang[0] : -1, np ? ang[np - 1] : -1);
      LM_EXPECT(worst < 0.01, "section WSS max error %.3f %%", 100 * worst);
      printf("section at z = L/2: %d points, WSS max error %.3f %%\n", (int)np, 100 * worst);
      PetscFree(ang);
      PetscFree(xyz);
      PetscFree(ws);
      LM_TRY(LmWallFieldDestroy(&r));
      snprintf(path, sizeof(path), "rm -rf %s", dir);
      if (system(path)) printf("could not remove %s\n", dir);
    }
  }
  /* restart from the converged field (LmNSSetInitialGuess): Newton converges at once to the same field */
  {
    LmNS          ns2 = NULL;
    LmNSStats     st2;
    const double *u1, *p1, *u2, *p2;
    LmInt         nv, ne, nv2, ne2;
    double        du = 0, un = 0, dpn = 0, pn = 0;
    LM_TRY(LmNSGetSolution(ns, &nv, &ne, NULL, &u1, &p1));
    LM_TRY(LmNSCreate(PETSC_COMM_WORLD, &ns2));
    LM_TRY(LmNSSetMesh(ns2, v));
    LM_TRY(LmNSGetNodes(ns2, &nv2, &ne2, NULL));
    LM_EXPECT(nv2 == nv && ne2 == ne, "LmNSGetNodes: %d %d vs %d %d", (int)nv2, (int)ne2, (int)nv, (int)ne);
    LM_TRY(LmNSSetMeshUnit(ns2, 1e-3));
    LM_TRY(LmNSSetReynolds(ns2, 100));
    LM_TRY(LmNSSetFromOptions(ns2));
    LM_TRY(LmNSSetInitialGuess(ns2, u1, p1));
    LM_TRY(LmNSSolve(ns2));
    LM_TRY(LmNSGetStats(ns2, &st2));
    LM_TRY(LmNSGetSolution(ns2, NULL, NULL, NULL, &u2, &p2));
    for (LmInt i = 0; i < 3 * (nv + ne); i++) {
      du += PetscSqr(u2[i] - u1[i]);
      un += PetscSqr(u1[i]);
    }
    for (LmInt i = 0; i < nv; i++) {
      dpn += PetscSqr(p2[i] - p1[i]);
      pn += PetscSqr(p1[i]);
    }
    printf("restart from the solution: %d Newton iterations (first solve %d), relative change u %.1e p %.1e\n", (int)st2.newton_its, (int)st.newton_its, sqrt(du / un), sqrt(dpn / pn));
    LM_EXPECT(st2.newton_its <= 1 && st2.nsteps == 1, "restart: %d Newton iterations in %d steps", (int)st2.newton_its, (int)st2.nsteps);
    LM_EXPECT(sqrt(du / un) < 1e-8 && sqrt(dpn / pn) < 1e-8, "restart changed the field: u %.1e p %.1e", sqrt(du / un), sqrt(dpn / pn));
    LM_TRY(LmNSDestroy(&ns2));
  }
  LM_TRY(LmWallFieldDestroy(&w));
  LM_TRY(LmNSDestroy(&ns));
  LM_TRY(LmVolumeDestroy(&v));
  LM_TEST_END();
}
