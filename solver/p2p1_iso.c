/* P2-P1 Navier-Stokes element kernels on isoparametric (curved) tetrahedra: the same residual and Newton Jacobian
 * as p2p1_kernels.c (see there for the formulas), with the Jacobian of the quadratic map evaluated at each of the
 * 14 quadrature points (isogeom.c); LmNSKernelParams.picard gives the Oseen matrix instead of the Newton one.
 * The integrands are rational on a curved element; the degree-5 rule
 * integrates them to O(h^6) relative accuracy, and div u det J (mass conservation) exactly. */
#include "nsimpl.h"
#include <string.h>

/* at quadrature point L: the weight w_q |det J| / 6, the basis values and physical gradients, u and grad u */
static double qpoint(const double X[10][3], const double L[5], const double ue[30], double phi[10], double dphi[10][3], double u[3], double G[3][3])
{
  double       g[4][3];
  const double w = L[4] * PetscAbsReal(LmP2IsoGeometry(X, L, g)) / 6.0;
  LmP2Eval(L, phi);
  LmP2Grad(L, g, dphi);
  for (int c = 0; c < 3; c++) {
    u[c] = 0;
    for (int d = 0; d < 3; d++) G[c][d] = 0;
  }
  for (int i = 0; i < 10; i++)
    for (int c = 0; c < 3; c++) {
      u[c] += phi[i] * ue[3 * i + c];
      for (int d = 0; d < 3; d++) G[c][d] += ue[3 * i + c] * dphi[i][d];
    }
  return w;
}

void LmP2P1ResidualIso(const double X[10][3], const double ue[30], const double pe[4], const LmNSKernelParams *k, double R[34])
{
  memset(R, 0, 34 * sizeof(double));
  for (int q = 0; q < LM_TET_NQ; q++) {
    const double *L = LmTetQ14[q];
    double        phi[10], dphi[10][3], u[3], G[3][3], p = 0, divu, conv[3], f[3] = {0, 0, 0};
    const double  w = qpoint(X, L, ue, phi, dphi, u, G);

    for (int j = 0; j < 4; j++) p += L[j] * pe[j];
    divu = G[0][0] + G[1][1] + G[2][2];
    for (int c = 0; c < 3; c++) conv[c] = k->rho * (u[0] * G[c][0] + u[1] * G[c][1] + u[2] * G[c][2]);
    if (k->force) {
      double xq[3];
      LmP2IsoPoint(X, L, xq);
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

void LmP2P1JacobianIso(const double X[10][3], const double ue[30], const LmNSKernelParams *k, double K[34 * 34])
{
  memset(K, 0, 34 * 34 * sizeof(double));
  for (int q = 0; q < LM_TET_NQ; q++) {
    const double *L = LmTetQ14[q];
    double        phi[10], dphi[10][3], u[3], G[3][3], a[10];
    const double  w = qpoint(X, L, ue, phi, dphi, u, G);

    if (k->picard) memset(G, 0, sizeof(G)); /* Oseen (Picard) matrix: no reaction term */
    for (int j = 0; j < 10; j++) a[j] = u[0] * dphi[j][0] + u[1] * dphi[j][1] + u[2] * dphi[j][2];
    for (int i = 0; i < 10; i++)
      for (int j = 0; j < 10; j++) {
        const double lap = w * k->mu * (dphi[i][0] * dphi[j][0] + dphi[i][1] * dphi[j][1] + dphi[i][2] * dphi[j][2]);
        const double cv  = w * k->rho * phi[i] * a[j], mm = w * k->rho * phi[i] * phi[j];
        for (int c = 0; c < 3; c++)
          for (int d = 0; d < 3; d++) K[(3 * i + c) * 34 + 3 * j + d] += (c == d ? lap + cv : 0) + mm * G[c][d] + w * k->gamma * dphi[i][c] * dphi[j][d];
      }
    for (int i = 0; i < 10; i++)
      for (int c = 0; c < 3; c++)
        for (int kk = 0; kk < 4; kk++) {
          const double b = -w * L[kk] * dphi[i][c];
          K[(3 * i + c) * 34 + 30 + kk] += b;
          K[(30 + kk) * 34 + 3 * i + c] += b;
        }
  }
}
