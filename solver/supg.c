/* Streamline-upwind Petrov-Galerkin (SUPG) stabilisation of the momentum equation on an affine P2-P1 tetrahedron.
 *
 * Term added to the Galerkin momentum residual (Brooks & Hughes, CMAME 32 (1982) 199, eq. 3.3 with the full
 * strong residual; Tezduyar, Adv. Appl. Mech. 28 (1992) 1, eq. 41, the SUPG part):
 *
 *   R_{ic} += sum_K int_K tau_K rho (u . grad phi_i) r_c,   r = rho (u . grad) u - mu lap u + grad p - f,
 *
 * consistent (r = 0 for the exact solution, so Poiseuille flow stays exact in P2). tau_K from the element metric
 * tensor G = 2 sum_a grad L_a grad L_a^T (the steady part of Bazilevs et al., CMAME 197 (2007) 173, eq. 63, with
 * the barycentric gradients of the four vertices, so that G = (4 / h^2) I on a regular tetrahedron of edge h):
 *
 *   tau_K = s / sqrt(4 rho^2 u_K.G u_K + 3 mu^2 G:G),   u_K the velocity at the centroid, s = -ns_supg,
 *
 * which on a regular tetrahedron is (h/2) / (2 rho |u|) where convection dominates (the 1D optimal h/(2 |u|) with
 * the P2 node spacing h/2) and h^2 / (12 mu) where diffusion does; a stretched (layer) cell gets its length along
 * the flow. On P2, lap phi is constant per tetrahedron: 4 |grad L_a|^2 for vertex a, 8 grad L_a . grad L_b for
 * edge (a, b). Curved (isoparametric) tetrahedra take the term on their straight (vertex) geometry.
 *
 * Jacobian: Newton is exact: it differentiates the residual, the advecting velocity of the test function
 * (tau rho phi_j d_d phi_i r_c), the reaction in r and tau_K itself (the term is linear in tau_K, so this is the
 * rank-one (R_supg / tau) (d tau / d u)^T); the Oseen (Picard) matrix keeps only the convection by the frozen u, at
 * fixed tau_K. The pressure columns get tau rho (u . grad phi_i) d_c psi_k, so the velocity-pressure block is no
 * longer the transpose of the pressure-velocity block. tests/solver/test_supg.c checks the Newton matrix against
 * finite differences and the Oseen matrix by J(u) [u; p] = R(u, p). */
#include "nsimpl.h"
#include <math.h>
#include <string.h>

typedef struct {
  double lap[10], g[4][3], vol, lapu[3], gp[3]; /* lap phi_i, grad L_a, volume, lap u and grad p (constant on K) */
} SUPGTet;

static void supg_setup(const double X[4][3], const double ue[30], const double pe[4], SUPGTet *s)
{
  s->vol = PetscAbsReal(LmTetGeometry(X, s->g)) / 6.0;
  for (int a = 0; a < 4; a++) s->lap[a] = 4 * (s->g[a][0] * s->g[a][0] + s->g[a][1] * s->g[a][1] + s->g[a][2] * s->g[a][2]);
  for (int e = 0; e < 6; e++) {
    const int a = LmTetEdge[e][0], b = LmTetEdge[e][1];
    s->lap[4 + e] = 8 * (s->g[a][0] * s->g[b][0] + s->g[a][1] * s->g[b][1] + s->g[a][2] * s->g[b][2]);
  }
  for (int c = 0; c < 3; c++) s->lapu[c] = s->gp[c] = 0;
  for (int i = 0; i < 10; i++)
    for (int c = 0; c < 3; c++) s->lapu[c] += s->lap[i] * ue[3 * i + c];
  for (int a = 0; a < 4; a++)
    for (int c = 0; c < 3; c++) s->gp[c] += pe[a] * s->g[a][c];
}

/* the metric tensor G = 2 sum_a grad L_a grad L_a^T, the velocity u_K at the centroid and the P2 basis there */
static void centroid_metric(const double X[4][3], const double ue[30], double G[3][3], double uc[3], double phi[10])
{
  const double Lc[4] = {0.25, 0.25, 0.25, 0.25};
  double       g[4][3];

  (void)LmTetGeometry(X, g);
  memset(G, 0, 9 * sizeof(double));
  for (int a = 0; a < 4; a++)
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) G[r][c] += 2 * g[a][r] * g[a][c];
  LmP2Eval(Lc, phi);
  uc[0] = uc[1] = uc[2] = 0;
  for (int i = 0; i < 10; i++)
    for (int c = 0; c < 3; c++) uc[c] += phi[i] * ue[3 * i + c];
}

double LmP2P1SUPGTau(const double X[4][3], const double ue[30], const LmNSKernelParams *k)
{
  double G[3][3], uc[3], phi[10], uGu = 0, GG = 0;

  centroid_metric(X, ue, G, uc, phi);
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++) {
      uGu += uc[r] * G[r][c] * uc[c];
      GG += G[r][c] * G[r][c];
    }
  return k->supg / sqrt(4 * k->rho * k->rho * uGu + 3 * k->mu * k->mu * GG);
}

/* the strong momentum residual r at a point */
static void strong_residual(const LmNSKernelParams *k, const double X[4][3], const double L[4], const double u[3], const double G[3][3], const SUPGTet *s, double r[3])
{
  double f[3] = {0, 0, 0};

  if (k->force) {
    double xq[3] = {0, 0, 0};
    for (int j = 0; j < 4; j++)
      for (int d = 0; d < 3; d++) xq[d] += L[j] * X[j][d];
    k->force(xq, f, k->force_ctx);
  }
  for (int c = 0; c < 3; c++) r[c] = k->rho * (u[0] * G[c][0] + u[1] * G[c][1] + u[2] * G[c][2]) - k->mu * s->lapu[c] + s->gp[c] - f[c];
}

/* adds the SUPG term with the given tau (LmP2P1SUPGTau) to the element residual R (34 entries: 30 velocity, 4 pressure) */
void LmP2P1SUPGResidual(const double X[4][3], const double ue[30], const double pe[4], const LmNSKernelParams *k, double tau, double R[34])
{
  SUPGTet s;

  supg_setup(X, ue, pe, &s);
  for (int q = 0; q < LM_TET_NQ; q++) {
    const double *L = LmTetQ14[q];
    const double  w = L[4] * s.vol * tau * k->rho;
    double        phi[10], dphi[10][3], u[3], G[3][3], r[3];

    LmP2Eval(L, phi);
    LmP2Grad(L, s.g, dphi);
    LmP2EvalVelocity(phi, dphi, ue, u, G);
    strong_residual(k, X, L, u, G, &s, r);
    for (int i = 0; i < 10; i++) {
      const double a = w * (u[0] * dphi[i][0] + u[1] * dphi[i][1] + u[2] * dphi[i][2]);
      for (int c = 0; c < 3; c++) R[3 * i + c] += a * r[c];
    }
  }
}

/* the derivative of tau_K (LmP2P1SUPGTau) with respect to the element velocity dofs: dtau[3 j + d] */
static void supg_dtau(const double X[4][3], const double ue[30], const LmNSKernelParams *k, double tau, double dtau[30])
{
  double G[3][3], uc[3], phi[10], Gu[3] = {0, 0, 0}, f;

  centroid_metric(X, ue, G, uc, phi);
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++) Gu[r] += G[r][c] * uc[c];
  /* tau = s (4 rho^2 u.G u + 3 mu^2 G:G)^(-1/2): d tau / d u_c = -(tau^3 / s^2) 4 rho^2 (G u)_c */
  f = -tau * tau * tau / (k->supg * k->supg) * 4 * k->rho * k->rho;
  for (int j = 0; j < 10; j++)
    for (int d = 0; d < 3; d++) dtau[3 * j + d] = f * Gu[d] * phi[j];
}

/* adds the derivative of LmP2P1SUPGResidual to the element Jacobian K (34 x 34, row-major): k->picard = 0, Newton,
   exact (tau's dependence on u included); k->picard = 1, the Oseen linearisation at fixed tau */
void LmP2P1SUPGJacobian(const double X[4][3], const double ue[30], const double pe[4], const LmNSKernelParams *k, double tau, double K[34 * 34])
{
  SUPGTet s;
  double  Rs[30] = {0}; /* the SUPG residual, for the derivative of tau */

  supg_setup(X, ue, pe, &s);
  for (int q = 0; q < LM_TET_NQ; q++) {
    const double *L = LmTetQ14[q];
    const double  w = L[4] * s.vol * tau * k->rho;
    double        phi[10], dphi[10][3], u[3], G[3][3], r[3], adv[10], lin[10];

    LmP2Eval(L, phi);
    LmP2Grad(L, s.g, dphi);
    LmP2EvalVelocity(phi, dphi, ue, u, G);
    strong_residual(k, X, L, u, G, &s, r);
    for (int j = 0; j < 10; j++) {
      adv[j] = u[0] * dphi[j][0] + u[1] * dphi[j][1] + u[2] * dphi[j][2];
      lin[j] = k->rho * adv[j] - k->mu * s.lap[j]; /* d r_c / d u_jc, the diagonal (convection + viscous) part */
    }
    for (int i = 0; i < 10; i++) {
      const double ti = w * adv[i];
      for (int c = 0; c < 3; c++) {
        double *Kr = &K[(3 * i + c) * 34];
        Rs[3 * i + c] += ti * r[c];
        for (int j = 0; j < 10; j++) {
          Kr[3 * j + c] += ti * lin[j];
          if (!k->picard)
            for (int d = 0; d < 3; d++) Kr[3 * j + d] += ti * k->rho * phi[j] * G[c][d] + w * phi[j] * dphi[i][d] * r[c];
        }
        for (int a = 0; a < 4; a++) Kr[30 + a] += ti * s.g[a][c];
      }
    }
  }
  if (!k->picard) { /* the residual is linear in tau: + (R_supg / tau) (d tau / d u)^T */
    double dtau[30];
    supg_dtau(X, ue, k, tau, dtau);
    for (int i = 0; i < 30; i++)
      for (int j = 0; j < 30; j++) K[i * 34 + j] += Rs[i] / tau * dtau[j];
  }
}
