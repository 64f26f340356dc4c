/* Solver: SUPG stabilisation of the momentum equation (solver/supg.c).
 * Asserts, on single tetrahedra:
 *  - tau_K on a regular tetrahedron of edge h: (h/2) / (2 rho |u|) when convection dominates, h^2 / (12 mu) when
 *    diffusion does (to 1e-3 relative);
 *  - the Newton element Jacobian is the derivative of the element residual, tau's dependence on u included:
 *    central finite differences to 1e-7 relative, on a skewed tetrahedron with random data and a body force;
 *  - the Oseen (Picard) element matrix is the frozen-coefficient operator: without a body force, applied to the
 *    state (u, p) itself it gives the residual (to 1e-12 relative);
 *  - consistency: the SUPG residual of an exact Poiseuille field (quadratic velocity, linear pressure) vanishes;
 * and on the coarse bench pipe at Re 450 (blood, mesh in mm), -ns_supg 1 -ns_gamma 0.1:
 *  - -ns_direct converges in at most 6 Newton iterations (the assembled Jacobian is exact);
 *  - the default block preconditioner converges to the -ns_direct solution (1e-6);
 *  - SUPG changes the solution of this laminar flow by less than 2 % (velocity, max norm) against -ns_supg 0. */
#include "lmsolver.h"
#include "lmtest.h"
#include "meshgen.h"
#include "nsimpl.h"
#include "nsrun.h"
#include <math.h>
#include <stdlib.h>

static void force(const double x[3], double f[3], void *c)
{
  (void)c;
  f[0] = sin(x[1]);
  f[1] = x[0] * x[2];
  f[2] = 1;
}

/* max |J - FD(R)| over the element Jacobian (Newton), *kmax = max |J| */
static double jacobian_fd_error(const double X[4][3], double ue[30], double pe[4], const LmNSKernelParams *k, double *kmax)
{
  double K[34 * 34] = {0}, err = 0;

  *kmax = 0;
  LmP2P1SUPGJacobian(X, ue, pe, k, LmP2P1SUPGTau(X, ue, k), K);
  for (int j = 0; j < 34; j++) {
    double h = 1e-6, *v = j < 30 ? &ue[j] : &pe[j - 30], s = *v, R0[34] = {0}, R1[34] = {0};
    *v = s + h;
    LmP2P1SUPGResidual(X, ue, pe, k, LmP2P1SUPGTau(X, ue, k), R1);
    *v = s - h;
    LmP2P1SUPGResidual(X, ue, pe, k, LmP2P1SUPGTau(X, ue, k), R0);
    *v = s;
    for (int i = 0; i < 34; i++) {
      err   = PetscMax(err, PetscAbsReal((R1[i] - R0[i]) / (2 * h) - K[i * 34 + j]));
      *kmax = PetscMax(*kmax, PetscAbsReal(K[i * 34 + j]));
    }
  }
  return err;
}

/* nodes of the P2 tetrahedron: vertices, then edge midpoints in LmTetEdge order */
static void p2_nodes(const double X[4][3], double N[10][3])
{
  for (int a = 0; a < 4; a++)
    for (int d = 0; d < 3; d++) N[a][d] = X[a][d];
  for (int e = 0; e < 6; e++)
    for (int d = 0; d < 3; d++) N[4 + e][d] = 0.5 * (X[LmTetEdge[e][0]][d] + X[LmTetEdge[e][1]][d]);
}

static void element_checks(void)
{
  const double     Xs[4][3] = {{0, 0, 0}, {1.1, 0.1, 0}, {0.2, 0.9, 0.1}, {0.1, 0.2, 1.3}};
  double           Xr[4][3] = {{1, 0, -1 / sqrt(2)}, {-1, 0, -1 / sqrt(2)}, {0, 1, 1 / sqrt(2)}, {0, -1, 1 / sqrt(2)}};
  const double     h = 2; /* edge of Xr */
  double           ue[30], pe[4], kmax, err;
  LmNSKernelParams k = {0};

  /* tau limits on the regular tetrahedron */
  k.rho  = 1;
  k.supg = 1;
  for (int i = 0; i < 10; i++) ue[3 * i] = 1e3, ue[3 * i + 1] = ue[3 * i + 2] = 0;
  k.mu = 1e-9;
  {
    const double t = LmP2P1SUPGTau(Xr, ue, &k), ref = (h / 2) / (2 * k.rho * 1e3);
    printf("supg: tau convective %.6e (reference %.6e)\n", t, ref);
    LM_EXPECT(PetscAbsReal(t / ref - 1) < 1e-3, "convective tau %g, expected %g", t, ref);
  }
  for (int i = 0; i < 30; i++) ue[i] = 0;
  k.mu = 2;
  {
    const double t = LmP2P1SUPGTau(Xr, ue, &k), ref = h * h / (12 * k.mu);
    printf("supg: tau diffusive %.6e (reference %.6e)\n", t, ref);
    LM_EXPECT(PetscAbsReal(t / ref - 1) < 1e-3, "diffusive tau %g, expected %g", t, ref);
  }
  /* Newton Jacobian against finite differences */
  k.rho   = 2.0;
  k.mu    = 0.05;
  k.force = force;
  srand(3);
  for (int i = 0; i < 30; i++) ue[i] = rand() / (double)RAND_MAX - 0.3;
  for (int i = 0; i < 4; i++) pe[i] = rand() / (double)RAND_MAX;
  err = jacobian_fd_error(Xs, ue, pe, &k, &kmax);
  printf("supg: Newton element Jacobian vs central differences: max error %.2e of max entry %.2e\n", err, kmax);
  LM_EXPECT(err < 1e-7 * kmax, "Newton Jacobian error %g (max entry %g)", err, kmax);
  /* Oseen matrix: J_picard(u) [u; p] = R(u, p) without a body force */
  {
    double K[34 * 34] = {0}, R[34] = {0}, Ju[34] = {0}, st[34], e = 0, rmax = 0;
    k.force  = NULL;
    k.picard = 1;
    const double tau = LmP2P1SUPGTau(Xs, ue, &k);
    LmP2P1SUPGJacobian(Xs, ue, pe, &k, tau, K);
    LmP2P1SUPGResidual(Xs, ue, pe, &k, tau, R);
    for (int i = 0; i < 30; i++) st[i] = ue[i];
    for (int i = 0; i < 4; i++) st[30 + i] = pe[i];
    for (int i = 0; i < 34; i++)
      for (int j = 0; j < 34; j++) Ju[i] += K[i * 34 + j] * st[j];
    for (int i = 0; i < 34; i++) {
      e    = PetscMax(e, PetscAbsReal(Ju[i] - R[i]));
      rmax = PetscMax(rmax, PetscAbsReal(R[i]));
    }
    printf("supg: Oseen matrix applied to the state vs residual: %.2e of %.2e\n", e, rmax);
    LM_EXPECT(rmax > 0 && e < 1e-12 * rmax, "Oseen matrix: |J u - R| %g, |R| %g", e, rmax);
    k.picard = 0;
  }
  /* consistency: Poiseuille u_z = c (R^2 - x^2 - y^2), p = -4 mu c z: r = 0 */
  {
    double N[10][3], R[34] = {0}, rmax = 0;
    const double c = 3.0;
    p2_nodes(Xs, N);
    for (int i = 0; i < 10; i++) {
      ue[3 * i] = ue[3 * i + 1] = 0;
      ue[3 * i + 2] = c * (4 - N[i][0] * N[i][0] - N[i][1] * N[i][1]);
    }
    for (int a = 0; a < 4; a++) pe[a] = -4 * k.mu * c * Xs[a][2];
    LmP2P1SUPGResidual(Xs, ue, pe, &k, LmP2P1SUPGTau(Xs, ue, &k), R);
    for (int i = 0; i < 34; i++) rmax = PetscMax(rmax, PetscAbsReal(R[i]));
    printf("supg: residual of an exact Poiseuille field %.2e\n", rmax);
    LM_EXPECT(rmax < 1e-13, "SUPG residual of Poiseuille flow %g", rmax);
  }
}

int main(int argc, char **argv)
{
  LmVolume          v = NULL;
  LmTestNSRun       it = {0}, di = {0}, s0 = {0};
  PetscErrorCode    e_it = 1, e_di = 1, e_s0 = 1;
  const char *const o_it[] = {"-ns_supg", "1", "-ns_gamma", "0.1", NULL};
  /* the direct runs last: -ns_direct sets lagging defaults in the options database */
  const char *const o_di[] = {"-ns_supg", "1", "-ns_gamma", "0.1", "-ns_direct", "1", "-ns_picard_its", "0", NULL};
  const char *const o_s0[] = {"-ns_supg", "0", "-ns_gamma", "0.1", "-ns_direct", "1", "-ns_picard_its", "0", NULL};

  LM_TEST_BEGIN(argc, argv);
  element_checks();
  LM_TRY(LmTestPipe(1.5, 15, 3, 24, 3, &v));
  LM_TRY(LmTestNSSolve(v, o_it, &it, &e_it));
  LM_TRY(LmTestNSSolve(v, o_di, &di, &e_di));
  LM_TRY(LmTestNSSolve(v, o_s0, &s0, &e_s0));
  LM_EXPECT(!e_it && !e_di && !e_s0, "solves: iterative %d, direct %d, direct without SUPG %d", (int)e_it, (int)e_di, (int)e_s0);
  if (!e_it && !e_di && !e_s0) {
    const double du = LmTestMaxRel(it.u, di.u, di.nu), dp = LmTestMaxRel(it.p, di.p, di.np), ds = LmTestMaxRel(s0.u, di.u, di.nu);
    printf("supg: coarse pipe, Re 450: direct %d Newton its; iterative vs direct u %.2e p %.2e (%.1f outer its per Newton step); SUPG vs -ns_supg 0: u %.2e\n", (int)di.st.newton_its, du, dp, it.kpn, ds);
    LM_EXPECT(di.st.newton_its <= 6, "direct Newton its %d", (int)di.st.newton_its);
    LM_EXPECT(du < 1e-6 && dp < 1e-6, "iterative vs direct: u %.2e p %.2e", du, dp);
    LM_EXPECT(ds < 0.02, "SUPG vs none: u %.2e", ds);
  }
  {
    LmTestNSRun *all[] = {&it, &di, &s0};
    for (int i = 0; i < 3; i++) LM_TRY(LmTestNSRunFree(all[i]));
  }
  LM_TRY(LmVolumeDestroy(&v));
  LM_TEST_END();
}
