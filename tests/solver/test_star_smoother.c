/* Solver: the multiplicative vertex-star smoother (PC type lmstar, solver/star_smoother.c) on the P2 level of the
 * velocity p-multigrid, and the pointwise grad-div term added to the weak one (-ns_graddiv_pointwise), on the
 * coarse bench pipe (graded rings, 1080 tets, blood, Re = 450, mesh in mm).
 * Asserts:
 *  - lmstar computes what PETSc's PCASM computes with the same vertex-star subdomains and
 *    -pc_asm_local_type multiplicative: the same Newton and FGMRES iteration counts (within 2 in all) and the
 *    same solution (1e-8 relative, max norm), with -ns_graddiv weak (docs/solver.md, session 10);
 *  - that solution is the plain Taylor-Hood one (-ns_gamma 0 -ns_direct) to 1e-6;
 *  - -ns_graddiv weak -ns_graddiv_pointwise 0.3 has the discrete solution of the pointwise term alone with
 *    -ns_gamma 0.3 (both -ns_direct, 1e-8): the weak term changes the preconditioner, not the solution;
 *  - -ns_graddiv_pointwise without -ns_graddiv weak is an error (PETSC_ERR_ARG_INCOMP). */
#include "lmsolver.h"
#include "lmtest.h"
#include "meshgen.h"
#include "nsrun.h"

int main(int argc, char **argv)
{
  LmVolume          v = NULL;
  LmTestNSRun       st = {0}, as = {0}, th = {0}, wp = {0}, pp = {0}, bad = {0};
  PetscErrorCode    e_st = 1, e_as = 1, e_th = 1, e_wp = 1, e_pp = 1, e_bad = 0;
  const char *const o_st[] = {"-ns_graddiv", "weak", "-fieldsplit_0_p2mg_mg_levels_pc_type", "lmstar", NULL};
  const char *const o_as[] = {"-ns_graddiv", "weak", "-fieldsplit_0_p2mg_mg_levels_pc_type", "asm", "-fieldsplit_0_p2mg_mg_levels_pc_asm_local_type", "multiplicative", NULL};
  const char *const o_bad[] = {"-ns_graddiv_pointwise", "0.3", NULL};
  /* the direct runs last: -ns_direct sets lagging defaults in the options database */
  const char *const o_th[] = {"-ns_gamma", "0", "-ns_direct", "1", "-ns_picard_its", "0", NULL};
  const char *const o_wp[] = {"-ns_graddiv", "weak", "-ns_graddiv_pointwise", "0.3", "-ns_direct", "1", "-ns_picard_its", "0", NULL};
  const char *const o_pp[] = {"-ns_gamma", "0.3", "-ns_direct", "1", "-ns_picard_its", "0", NULL};

  LM_TEST_BEGIN(argc, argv);
  LM_TRY(LmTestPipe(1.5, 15, 3, 24, 3, &v));
  LM_TRY(LmTestNSSolve(v, o_st, &st, &e_st));
  LM_TRY(LmTestNSSolve(v, o_as, &as, &e_as));
  LM_TRY(LmTestNSSolve(v, o_bad, &bad, &e_bad));
  LM_TRY(LmTestNSSolve(v, o_th, &th, &e_th));
  LM_TRY(LmTestNSSolve(v, o_wp, &wp, &e_wp));
  LM_TRY(LmTestNSSolve(v, o_pp, &pp, &e_pp));
  LM_EXPECT(!e_st && !e_as && !e_th && !e_wp && !e_pp, "solves: lmstar %d, asm %d, Taylor-Hood %d, weak + pointwise %d, pointwise %d", (int)e_st, (int)e_as, (int)e_th, (int)e_wp, (int)e_pp);
  LM_EXPECT(e_bad == PETSC_ERR_ARG_INCOMP, "-ns_graddiv_pointwise without -ns_graddiv weak: error %d (want %d)", (int)e_bad, (int)PETSC_ERR_ARG_INCOMP);
  if (!e_st && !e_as) {
    const double du = LmTestMaxRel(st.u, as.u, as.nu), dp = LmTestMaxRel(st.p, as.p, as.np);
    printf("star_smoother: %d unknowns; lmstar: %d Newton, %d FGMRES its (%.1f per Newton step); PCASM multiplicative: %d Newton, %d FGMRES its (%.1f); u %.2e p %.2e apart\n", (int)st.st.ndofs, (int)st.st.newton_its,
           (int)st.st.krylov_its, st.kpn, (int)as.st.newton_its, (int)as.st.krylov_its, as.kpn, du, dp);
    LM_EXPECT(st.st.newton_its == as.st.newton_its, "Newton its: lmstar %d, asm %d", (int)st.st.newton_its, (int)as.st.newton_its);
    LM_EXPECT(PetscAbsInt(st.st.krylov_its - as.st.krylov_its) <= 2, "FGMRES its: lmstar %d, asm %d", (int)st.st.krylov_its, (int)as.st.krylov_its);
    LM_EXPECT(du < 1e-8 && dp < 1e-8, "lmstar vs asm: u %.2e p %.2e", du, dp);
  }
  if (!e_st && !e_th) {
    const double du = LmTestMaxRel(st.u, th.u, th.nu), dp = LmTestMaxRel(st.p, th.p, th.np);
    printf("star_smoother: lmstar vs plain Taylor-Hood (direct): u %.2e p %.2e\n", du, dp);
    LM_EXPECT(du < 1e-6 && dp < 1e-6, "lmstar vs Taylor-Hood: u %.2e p %.2e", du, dp);
  }
  if (!e_wp && !e_pp) {
    const double du = LmTestMaxRel(wp.u, pp.u, pp.nu), dp = LmTestMaxRel(wp.p, pp.p, pp.np);
    printf("star_smoother: -ns_graddiv weak -ns_graddiv_pointwise 0.3 vs -ns_gamma 0.3 (direct): u %.2e p %.2e; Newton its %d vs %d\n", du, dp, (int)wp.st.newton_its, (int)pp.st.newton_its);
    LM_EXPECT(du < 1e-8 && dp < 1e-8, "weak + pointwise vs pointwise: u %.2e p %.2e", du, dp);
  }
  {
    LmTestNSRun *all[] = {&st, &as, &th, &wp, &pp, &bad};
    for (int i = 0; i < 6; i++) LM_TRY(LmTestNSRunFree(all[i]));
  }
  LM_TRY(LmVolumeDestroy(&v));
  LM_TEST_END();
}
