/* Solver: the pressure convection-diffusion Schur approximation (-ns_schur pcd, solver/pcd.c) and the adaptive Re
 * continuation, on a coarse straight pipe (graded rings, 1080 tets, blood, Re = 450, mesh in mm).
 * Asserts:
 *  - the default iterative solver with -ns_schur pcd converges and gives the -ns_direct (MUMPS) solution to 1e-6
 *    relative (velocity and pressure, max norm);
 *  - with an exact velocity-block solve (LU) and no grad-div term (-ns_gamma 0), where the Schur approximation
 *    alone decides the outer FGMRES count, PCD needs fewer (at most 0.95x; measured 0.79-0.88) outer iterations per Newton step of the
 *    plain -mu M_p^-1 approximation (the convection part of the Schur complement is in F_p);
 *  - a Newton solve that cannot converge (-ns_max_it 1), retried by the adaptive continuation with halved Re
 *    increments (-ns_re_halvings 2), ends in an error (PETSC_ERR_NOT_CONVERGED), never a silent result.  (A
 *    failure that the continuation repairs is exercised on the aortic-arch phantom, solver_arch_iterative.) */
#include "lmsolver.h"
#include "lmtest.h"
#include "meshgen.h"
#include "nsrun.h"

int main(int argc, char **argv)
{
  LmVolume          v = NULL;
  LmTestNSRun       pcd = {0}, ref = {0}, gd0 = {0}, pcd0 = {0}, none = {0};
  PetscErrorCode    e_pcd = 1, e_ref = 1, e_gd0 = 1, e_pcd0 = 1, e_none = 0;
  const char *const o_pcd[]  = {"-ns_schur", "pcd", NULL};
  const char *const o_ref[]  = {"-ns_direct", "1", NULL};
  const char *const o_gd0[]  = {"-ns_gamma", "0", "-fieldsplit_0_ksp_type", "preonly", "-fieldsplit_0_pc_type", "lu", NULL};
  const char *const o_pcd0[] = {"-ns_schur", "pcd", "-ns_gamma", "0", "-fieldsplit_0_ksp_type", "preonly", "-fieldsplit_0_pc_type", "lu", NULL};
  const char *const o_none[] = {"-ns_max_it", "1", "-ns_re_halvings", "2", NULL};

  LM_TEST_BEGIN(argc, argv);
  LM_TRY(LmTestPipe(1.5, 15, 3, 24, 3, &v));
  LM_TRY(LmTestNSSolve(v, o_pcd, &pcd, &e_pcd));
  LM_TRY(LmTestNSSolve(v, o_gd0, &gd0, &e_gd0));
  LM_TRY(LmTestNSSolve(v, o_pcd0, &pcd0, &e_pcd0));
  LM_TRY(LmTestNSSolve(v, o_none, &none, &e_none));
  LM_TRY(LmTestNSSolve(v, o_ref, &ref, &e_ref)); /* last: -ns_direct sets lagging defaults in the options database */
  LM_EXPECT(!e_ref && !e_pcd, "solves: -ns_direct error %d, -ns_schur pcd error %d", (int)e_ref, (int)e_pcd);
  if (!e_ref && !e_pcd) {
    const double du = LmTestMaxRel(pcd.u, ref.u, ref.nu), dp = LmTestMaxRel(pcd.p, ref.p, ref.np);
    printf("pcd: %d unknowns, -ns_schur pcd: %d Newton its, %.1f outer Krylov its per Newton step; vs -ns_direct: u %.2e p %.2e (max, relative)\n", (int)ref.st.ndofs, (int)pcd.st.newton_its, pcd.kpn, du, dp);
    LM_EXPECT(du < 1e-6 && dp < 1e-6, "-ns_schur pcd vs -ns_direct: u %.2e p %.2e", du, dp);
  }
  LM_EXPECT(!e_gd0 && !e_pcd0, "exact velocity solve, gamma 0: graddiv error %d, pcd error %d", (int)e_gd0, (int)e_pcd0);
  if (!e_gd0 && !e_pcd0) {
    printf("pcd: exact velocity solve, gamma 0: outer its per Newton step: -mu M_p^-1 %.1f, PCD %.1f (ratio %.2f)\n", gd0.kpn, pcd0.kpn, pcd0.kpn / gd0.kpn);
    LM_EXPECT(pcd0.kpn <= 0.95 * gd0.kpn, "PCD %.1f outer its per Newton step vs -mu M_p^-1 %.1f", pcd0.kpn, gd0.kpn);
  }
  printf("pcd: -ns_max_it 1 -ns_re_halvings 2: LmNSSolve error %d (PETSC_ERR_NOT_CONVERGED = %d)\n", (int)e_none, (int)PETSC_ERR_NOT_CONVERGED);
  LM_EXPECT(e_none == PETSC_ERR_NOT_CONVERGED, "a solve that cannot converge: error %d, expected PETSC_ERR_NOT_CONVERGED", (int)e_none);
  {
    LmTestNSRun *all[] = {&pcd, &ref, &gd0, &pcd0, &none};
    for (int i = 0; i < 5; i++) LM_TRY(LmTestNSRunFree(all[i]));
  }
  LM_TRY(LmVolumeDestroy(&v));
  LM_TEST_END();
}
