/* Hand-written Taylor-Hood P2-P1 element kernels for steady Navier-Stokes (see lmsolver.h for the weak form).
 *
 * Local unknowns: 10 P2 nodes x 3 velocity components (index 3*i + c), then 4 P1 pressures (30 + k).
 * Residual:  R_{ic} = int mu grad u_c . grad phi_i + rho (u.grad u_c) phi_i - p d_c phi_i + gamma div u d_c phi_i
 *                     - f_c phi_i,         R_{30+k} = -int psi_k div u.
 * Jacobian (Newton):  d R_{ic} / d u_{jd} = int mu grad phi_i.grad phi_j delta_cd + rho phi_i (u.grad phi_j) delta_cd
 *                     + rho phi_i phi_j d_d u_c + gamma d_c phi_i d_d phi_j,
 *                     d R_{ic} / d p_k = -int psi_k d_c phi_i  (and its transpose in the pressure rows).
 * Oseen (Picard) matrix (LmNSKernelParams.picard): the same without the reaction term rho phi_i phi_j d_d u_c, i.e.
 * the convection by the frozen velocity u only (Elman, Silvester & Wathen, Finite Elements and Fast Iterative
 * Solvers, 2nd ed., sec. 8.3: the Picard/Oseen linearisation, whose matrix is a convection-diffusion operator). 
 * Affine elements: the degree-2 terms (viscous, grad-div, pressure coupling) use the 4-point rule, the degree-5
 * convection terms the 14-point rule; both are exact for these integrands. */
#include "nsimpl.h"
#include <string.h>

void LmP2P1Residual(const double X[4][3], const double ue[30], const double pe[4], const LmNSKernelParams *k, double R[34])
{
  double g[4][3], vol;

  memset(R, 0, 34 * sizeof(double));
  vol = PetscAbsReal(LmTetGeometry(X, g)) / 6.0;
  for (int q = 0; q < LM_TET_NQ; q++) {
    const double *L = LmTetQ14[q];
    const double  w = L[4] * vol;
    double        phi[10], dphi[10][3], u[3], G[3][3], p = 0, divu, conv[3], f[3] = {0, 0, 0};

    LmP2Eval(L, phi);
    LmP2Grad(L, g, dphi);
    LmP2EvalVelocity(phi, dphi, ue, u, G);
    for (int j = 0; j < 4; j++) p += L[j] * pe[j];
    divu = G[0][0] + G[1][1] + G[2][2];
    for (int c = 0; c < 3; c++) conv[c] = k->rho * (u[0] * G[c][0] + u[1] * G[c][1] + u[2] * G[c][2]);
    if (k->force) {
      double xq[3] = {0, 0, 0};
      for (int j = 0; j < 4; j++)
        for (int d = 0; d < 3; d++) xq[d] += L[j] * X[j][d];
      k->force(xq, f, k->force_ctx);
    }
    {
      const double sp = -p + k->gamma * divu;
      for (int i = 0; i < 10; i++)
        for (int c = 0; c < 3; c++) R[3 * i + c] += w * (k->mu * (G[c][0] * dphi[i][0] + G[c][1] * dphi[i][1] + G[c][2] * dphi[i][2]) + (conv[c] - f[c]) * phi[i] + sp * dphi[i][c]);
    }
    for (int j = 0; j < 4; j++) R[30 + j] -= w * L[j] * divu;
  }
}

void LmP2P1Jacobian(const double X[4][3], const double ue[30], const LmNSKernelParams *k, double K[34 * 34])
{
  double g[4][3], vol;

  memset(K, 0, 34 * 34 * sizeof(double));
  vol = PetscAbsReal(LmTetGeometry(X, g)) / 6.0;
  /* degree-2 terms */
  for (int q = 0; q < LM_TET_NQ2; q++) {
    const double *L = LmTetQ4[q];
    const double  w = L[4] * vol, wm = w * k->mu, wg = w * k->gamma;
    double        dphi[10][3];

    LmP2Grad(L, g, dphi);
    for (int i = 0; i < 10; i++) {
      double *Ki0 = &K[(3 * i + 0) * 34], *Ki1 = &K[(3 * i + 1) * 34], *Ki2 = &K[(3 * i + 2) * 34];
      for (int j = 0; j < 10; j++) {
        const double a = wm * (dphi[i][0] * dphi[j][0] + dphi[i][1] * dphi[j][1] + dphi[i][2] * dphi[j][2]);
        const double gi0 = wg * dphi[i][0], gi1 = wg * dphi[i][1], gi2 = wg * dphi[i][2];
        double      *a0 = &Ki0[3 * j], *a1 = &Ki1[3 * j], *a2 = &Ki2[3 * j];
        a0[0] += a + gi0 * dphi[j][0];
        a0[1] += gi0 * dphi[j][1];
        a0[2] += gi0 * dphi[j][2];
        a1[0] += gi1 * dphi[j][0];
        a1[1] += a + gi1 * dphi[j][1];
        a1[2] += gi1 * dphi[j][2];
        a2[0] += gi2 * dphi[j][0];
        a2[1] += gi2 * dphi[j][1];
        a2[2] += a + gi2 * dphi[j][2];
      }
      for (int c = 0; c < 3; c++)
        for (int kk = 0; kk < 4; kk++) {
          const double b = -w * L[kk] * dphi[i][c];
          K[(3 * i + c) * 34 + 30 + kk] += b;
          K[(30 + kk) * 34 + 3 * i + c] += b;
        }
    }
  }
  /* degree-5 convection terms */
  if (k->rho != 0) {
    for (int q = 0; q < LM_TET_NQ; q++) {
      const double *L = LmTetQ14[q];
      const double  w = L[4] * vol * k->rho;
      double        phi[10], dphi[10][3], u[3], G[3][3], a[10];

      LmP2Eval(L, phi);
      LmP2Grad(L, g, dphi);
      LmP2EvalVelocity(phi, dphi, ue, u, G);
      if (k->picard) memset(G, 0, sizeof(G)); /* Oseen: no reaction term */
      for (int j = 0; j < 10; j++) a[j] = u[0] * dphi[j][0] + u[1] * dphi[j][1] + u[2] * dphi[j][2];
      for (int i = 0; i < 10; i++) {
        const double s = w * phi[i];
        double      *Ki0 = &K[(3 * i + 0) * 34], *Ki1 = &K[(3 * i + 1) * 34], *Ki2 = &K[(3 * i + 2) * 34];
        for (int j = 0; j < 10; j++) {
          const double cv = s * a[j], mm = s * phi[j];
          double      *a0 = &Ki0[3 * j], *a1 = &Ki1[3 * j], *a2 = &Ki2[3 * j];
          a0[0] += cv + mm * G[0][0];
          a0[1] += mm * G[0][1];
          a0[2] += mm * G[0][2];
          a1[0] += mm * G[1][0];
          a1[1] += cv + mm * G[1][1];
          a1[2] += mm * G[1][2];
          a2[0] += mm * G[2][0];
          a2[1] += mm * G[2][1];
          a2[2] += cv + mm * G[2][2];
        }
      }
    }
  }
}
