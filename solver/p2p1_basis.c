/* Reference P2/P1 basis on the tetrahedron and symmetric quadrature rules.
 *
 * P2 (Lagrange, barycentric L0..L3): vertex i: L_i (2 L_i - 1); edge (a,b): 4 L_a L_b, edges in VTK
 * quadratic-tetra order (0,1),(1,2),(2,0),(0,3),(1,3),(2,3).  P1 = the barycentric coordinates.
 * Quadrature: Keast/Walkington 14-point degree-5 rule and the 4-point degree-2 rule on the tetrahedron,
 * Dunavant's 6-point degree-4 rule on the triangle (weights normalised to sum 1).  tests/solver/test_mms.c
 * checks every rule against exact monomial integrals. */
#include "nsimpl.h"

#define A1 0.3108859192633006
#define B1 (1.0 - 3.0 * A1)
#define W1 0.1126879257180159
#define A2 0.0927352503108912
#define B2 (1.0 - 3.0 * A2)
#define W2 0.0734930431163620
#define C3 0.0455037041256496
#define D3 (0.5 - C3)
#define W3 0.0425460207770815

const double LmTetQ14[LM_TET_NQ][5] = {
  {A1, A1, A1, B1, W1}, {A1, A1, B1, A1, W1}, {A1, B1, A1, A1, W1}, {B1, A1, A1, A1, W1},
  {A2, A2, A2, B2, W2}, {A2, A2, B2, A2, W2}, {A2, B2, A2, A2, W2}, {B2, A2, A2, A2, W2},
  {C3, C3, D3, D3, W3}, {C3, D3, C3, D3, W3}, {C3, D3, D3, C3, W3},
  {D3, C3, C3, D3, W3}, {D3, C3, D3, C3, W3}, {D3, D3, C3, C3, W3},
};

#define QA 0.1381966011250105
#define QB 0.5854101966249685
const double LmTetQ4[LM_TET_NQ2][5] = {
  {QB, QA, QA, QA, 0.25}, {QA, QB, QA, QA, 0.25}, {QA, QA, QB, QA, 0.25}, {QA, QA, QA, QB, 0.25}
};

#define TA 0.445948490915965
#define TB 0.091576213509771
#define TW1 0.223381589678011
#define TW2 0.109951743655322
const double LmTriQ6[LM_TRI_NQ][4] = {
  {TA, TA, 1 - 2 * TA, TW1}, {TA, 1 - 2 * TA, TA, TW1}, {1 - 2 * TA, TA, TA, TW1},
  {TB, TB, 1 - 2 * TB, TW2}, {TB, 1 - 2 * TB, TB, TW2}, {1 - 2 * TB, TB, TB, TW2},
};

const int LmTetEdge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
const int LmTriEdge[3][2] = {{0, 1}, {1, 2}, {2, 0}};

void LmP2Eval(const double L[4], double phi[10])
{
  for (int i = 0; i < 4; i++) phi[i] = L[i] * (2 * L[i] - 1);
  for (int k = 0; k < 6; k++) phi[4 + k] = 4 * L[LmTetEdge[k][0]] * L[LmTetEdge[k][1]];
}

void LmP2Grad(const double L[4], const double g[4][3], double dphi[10][3])
{
  for (int i = 0; i < 4; i++) {
    const double s = 4 * L[i] - 1;
    dphi[i][0] = s * g[i][0];
    dphi[i][1] = s * g[i][1];
    dphi[i][2] = s * g[i][2];
  }
  for (int k = 0; k < 6; k++) {
    const int a = LmTetEdge[k][0], b = LmTetEdge[k][1];
    for (int d = 0; d < 3; d++) dphi[4 + k][d] = 4 * (L[a] * g[b][d] + L[b] * g[a][d]);
  }
}

void LmP2TriEval(const double l[3], double phi[6])
{
  for (int i = 0; i < 3; i++) phi[i] = l[i] * (2 * l[i] - 1);
  for (int k = 0; k < 3; k++) phi[3 + k] = 4 * l[LmTriEdge[k][0]] * l[LmTriEdge[k][1]];
}

double LmBaryGradients(const double J[3][3], double g[4][3])
{
  double inv[3][3], det;

  /* adjugate of J */
  inv[0][0] = J[1][1] * J[2][2] - J[1][2] * J[2][1];
  inv[0][1] = J[0][2] * J[2][1] - J[0][1] * J[2][2];
  inv[0][2] = J[0][1] * J[1][2] - J[0][2] * J[1][1];
  inv[1][0] = J[1][2] * J[2][0] - J[1][0] * J[2][2];
  inv[1][1] = J[0][0] * J[2][2] - J[0][2] * J[2][0];
  inv[1][2] = J[0][2] * J[1][0] - J[0][0] * J[1][2];
  inv[2][0] = J[1][0] * J[2][1] - J[1][1] * J[2][0];
  inv[2][1] = J[0][1] * J[2][0] - J[0][0] * J[2][1];
  inv[2][2] = J[0][0] * J[1][1] - J[0][1] * J[1][0];
  det       = J[0][0] * inv[0][0] + J[0][1] * inv[1][0] + J[0][2] * inv[2][0];
  /* J^{-1} = adj / det; grad L_{k+1} = row k of J^{-1} (xi = (L1, L2, L3)), grad L_0 = -(the sum) */
  for (int k = 0; k < 3; k++)
    for (int d = 0; d < 3; d++) g[k + 1][d] = inv[k][d] / det;
  for (int d = 0; d < 3; d++) g[0][d] = -(g[1][d] + g[2][d] + g[3][d]);
  return det;
}

double LmTetGeometry(const double X[4][3], double g[4][3])
{
  double J[3][3];

  for (int c = 0; c < 3; c++)
    for (int r = 0; r < 3; r++) J[r][c] = X[c + 1][r] - X[0][r];
  return LmBaryGradients(J, g);
}
