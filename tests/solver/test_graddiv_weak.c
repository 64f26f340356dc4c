/* Solver: the grad-div term in weak (augmented-Lagrangian) form, -ns_graddiv weak (solver/graddiv_weak.c), on the
 * coarse bench pipe (graded rings, 1080 tets, blood, Re = 450, mesh in mm).
 * Asserts:
 *  - the augmented system has the plain Taylor-Hood solution: -ns_graddiv weak -ns_direct gives the solution of
 *    -ns_gamma 0 -ns_direct (no grad-div at all) to 1e-8 relative (velocity and pressure, max norm), and its Newton
 *    iteration takes the same number of steps (the Jacobian is that of the augmented residual);
 *  - the default block preconditioner on the augmented system converges to the same solution (1e-6) and needs at
 *    most 0.75x the outer FGMRES iterations per Newton step of the default pointwise grad-div (measured on this
 *    mesh: 3.3 against 7.6; docs/solver.md, session 9). */
#include "lmsolver.h"
#include "lmtest.h"
#include "meshgen.h"
#include "nsrun.h"

int main(int argc, char **argv)
{
  LmVolume          v = NULL;
  LmTestNSRun       th = {0}, wd = {0}, wi = {0}, pi = {0};
  PetscErrorCode    e_th = 1, e_wd = 1, e_wi = 1, e_pi = 1;
  const char *const o_pi[] = {"-ns_graddiv", "pointwise", NULL};
  const char *const o_wi[] = {"-ns_graddiv", "weak", NULL};
  /* the direct runs last: -ns_direct sets lagging defaults in the options database */
  const char *const o_th[] = {"-ns_gamma", "0", "-ns_direct", "1", "-ns_picard_its", "0", NULL};
  const char *const o_wd[] = {"-ns_graddiv", "weak", "-ns_direct", "1", "-ns_picard_its", "0", NULL};

  LM_TEST_BEGIN(argc, argv);
  LM_TRY(LmTestPipe(1.5, 15, 3, 24, 3, &v));
  LM_TRY(LmTestNSSolve(v, o_pi, &pi, &e_pi));
  LM_TRY(LmTestNSSolve(v, o_wi, &wi, &e_wi));
  LM_TRY(LmTestNSSolve(v, o_th, &th, &e_th));
  LM_TRY(LmTestNSSolve(v, o_wd, &wd, &e_wd));
  LM_EXPECT(!e_th && !e_wd && !e_wi && !e_pi, "solves: Taylor-Hood %d, weak direct %d, weak iterative %d, pointwise %d", (int)e_th, (int)e_wd, (int)e_wi, (int)e_pi);
  if (!e_th && !e_wd) {
    const double du = LmTestMaxRel(wd.u, th.u, th.nu), dp = LmTestMaxRel(wd.p, th.p, th.np);
    printf("graddiv_weak: %d unknowns; -ns_graddiv weak -ns_direct vs -ns_gamma 0 -ns_direct: u %.2e p %.2e (max, relative); Newton its %d vs %d\n", (int)th.st.ndofs, du, dp, (int)wd.st.newton_its, (int)th.st.newton_its);
    LM_EXPECT(du < 1e-8 && dp < 1e-8, "weak grad-div vs plain Taylor-Hood: u %.2e p %.2e", du, dp);
    LM_EXPECT(wd.st.newton_its == th.st.newton_its, "Newton its: weak %d, plain Taylor-Hood %d", (int)wd.st.newton_its, (int)th.st.newton_its);
  }
  if (!e_th && !e_wi && !e_pi) {
    const double du = LmTestMaxRel(wi.u, th.u, th.nu), dp = LmTestMaxRel(wi.p, th.p, th.np);
    printf("graddiv_weak: block preconditioner: weak vs Taylor-Hood u %.2e p %.2e; outer its per Newton step: weak %.1f, pointwise %.1f (ratio %.2f)\n", du, dp, wi.kpn, pi.kpn, wi.kpn / pi.kpn);
    LM_EXPECT(du < 1e-6 && dp < 1e-6, "weak grad-div, iterative, vs plain Taylor-Hood: u %.2e p %.2e", du, dp);
    LM_EXPECT(wi.kpn <= 0.75 * pi.kpn, "outer its per Newton step: weak %.1f vs pointwise %.1f", wi.kpn, pi.kpn);
  }
  {
    LmTestNSRun *all[] = {&th, &wd, &wi, &pi};
    for (int i = 0; i < 4; i++) LM_TRY(LmTestNSRunFree(all[i]));
  }
  LM_TRY(LmVolumeDestroy(&v));
  LM_TEST_END();
}
