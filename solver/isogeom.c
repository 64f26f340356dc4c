/* Isoparametric P2 geometry: the map x(L) = sum_a x_a phi_a(L) of a quadratic tetrahedron (10 nodes, VTK order)
 * and of a quadratic triangle (6 nodes).  The physical gradients of the barycentric coordinates at a point are
 * g = gref J^{-1} with J = dx/dxi (xi = (L1, L2, L3)); since the P2 gradients are linear in g, LmP2Grad(L, g, .)
 * then gives the physical gradients of the P2 basis on the curved element (Ciarlet and Raviart 1972, "The
 * combined effect of curved boundaries and numerical integration in isoparametric finite element methods"). */
#include "nsimpl.h"

static const double gref[4][3] = {{-1, -1, -1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

double LmP2IsoGeometry(const double X[10][3], const double L[4], double g[4][3])
{
  double dphi[10][3], J[3][3] = {{0}};

  LmP2Grad(L, gref, dphi);
  for (int a = 0; a < 10; a++)
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) J[r][c] += X[a][r] * dphi[a][c];
  return LmBaryGradients(J, g);
}

void LmP2IsoPoint(const double X[10][3], const double L[4], double x[3])
{
  double phi[10];
  LmP2Eval(L, phi);
  x[0] = x[1] = x[2] = 0;
  for (int a = 0; a < 10; a++)
    for (int d = 0; d < 3; d++) x[d] += phi[a] * X[a][d];
}

/* derivatives of the 6 quadratic-triangle basis functions along l1 and l2 (l0 = 1 - l1 - l2; phi_i = l_i (2 l_i -
   1), phi_{3+k} = 4 l_a l_b) and the tangents t_a = dx/dl_a */
static void tri_tangents(const double xf[6][3], const double l[3], double d1[6], double d2[6], double t1[3], double t2[3])
{
  const double l0 = l[0], l1 = l[1], l2 = l[2];
  d1[0] = d2[0] = -(4 * l0 - 1);
  d1[1]         = 4 * l1 - 1;
  d2[1]         = 0;
  d1[2]         = 0;
  d2[2]         = 4 * l2 - 1;
  d1[3]         = 4 * (l0 - l1); /* 4 l0 l1 */
  d2[3]         = -4 * l1;
  d1[4]         = 4 * l2; /* 4 l1 l2 */
  d2[4]         = 4 * l1;
  d1[5]         = -4 * l2; /* 4 l2 l0 */
  d2[5]         = 4 * (l0 - l2);
  for (int d = 0; d < 3; d++) t1[d] = t2[d] = 0;
  for (int i = 0; i < 6; i++)
    for (int d = 0; d < 3; d++) {
      t1[d] += d1[i] * xf[i][d];
      t2[d] += d2[i] * xf[i][d];
    }
}

void LmP2TriIsoNormal(const double xf[6][3], const double l[3], double nr[3])
{
  double d1[6], d2[6], t1[3], t2[3];
  tri_tangents(xf, l, d1, d2, t1, t2);
  LmCross3(t1, t2, nr);
}

void LmP2MeshTetX(const LmP2Mesh *m, LmInt t, double X[10][3])
{
  LmInt nodes[10];
  LmP2TetNodes(m, t, nodes);
  for (int a = 0; a < 10; a++)
    for (int d = 0; d < 3; d++) X[a][d] = m->x[3 * nodes[a] + d];
}

void LmP2MeshFaceX(const LmP2Mesh *m, LmInt b, double xf[6][3])
{
  for (int k = 0; k < 3; k++)
    for (int d = 0; d < 3; d++) {
      xf[k][d]     = m->x[3 * m->bf[3 * b + k] + d];
      xf[3 + k][d] = m->x[3 * (m->nv + m->bfe[3 * b + k]) + d];
    }
}

double LmP2TriIsoGrad(const double xf[6][3], const double l[3], double dphi[6][3], double nr[3])
{
  /* metric G = t^T t; the surface gradient of phi is sum_ab G^{-1}_ab (d phi/dl_a) t_b */
  double d1[6], d2[6], t1[3], t2[3], G11, G12, G22, det;
  tri_tangents(xf, l, d1, d2, t1, t2);
  LmCross3(t1, t2, nr);
  G11 = LmDot3(t1, t1);
  G12 = LmDot3(t1, t2);
  G22 = LmDot3(t2, t2);
  det = G11 * G22 - G12 * G12;
  for (int i = 0; i < 6; i++) {
    const double a = (G22 * d1[i] - G12 * d2[i]) / det, b = (-G12 * d1[i] + G11 * d2[i]) / det;
    for (int d = 0; d < 3; d++) dphi[i][d] = a * t1[d] + b * t2[d];
  }
  return 0.5 * LmNorm3(nr);
}
