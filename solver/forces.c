/* Flow rates, mean pressures and forces on tagged faces.
 * Flow rate: int u.n dA with the 6-point rule (exact for P2 u on flat faces).  Force of the fluid on a surface:
 * F = -int sigma n dA, sigma = -p I + mu (grad u + grad u^T) from the P2 gradient of each face's tetrahedron and
 * the P1 pressure (exact quadrature).  (The residual / volume-integral form -sum_{TAG nodes} R was tried: on a wall
 * next to an inlet its rim test functions pick up the inlet pressure, 3 % off the force balance of a pipe.) */
#include "nsimpl.h"
#include <string.h>

static LmInt tag_id(LmNS ns, const char *tag)
{
  return LmTagTableFind(&ns->m.tags, tag);
}

PetscErrorCode LmNSFaceIntegrals(LmNS ns, const char *tag, double *flow, double *area, double *mean_p)
{
  LmP2Mesh *m = &ns->m;
  LmInt     id = tag_id(ns, tag);
  double    q = 0, a = 0, pi = 0;

  PetscFunctionBegin;
  PetscCheck(ns->u, PETSC_COMM_SELF, PETSC_ERR_ORDER, "LmNSFaceIntegrals: call LmNSSolve first");
  PetscCheck(id > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "no face tag named '%s'", tag);
  for (LmInt b = 0; b < m->nbf; b++) {
    const double *A, *B, *C, *opp = NULL;
    double        e1[3], e2[3], nr[3], ar, d[3];
    LmInt         nodes[6];
    if (m->bftag[b] != id) continue;
    A = &m->x[3 * m->bf[3 * b]];
    B = &m->x[3 * m->bf[3 * b + 1]];
    C = &m->x[3 * m->bf[3 * b + 2]];
    LmSub3(B, A, e1);
    LmSub3(C, A, e2);
    LmCross3(e1, e2, nr);
    ar = 0.5 * LmNorm3(nr);
    /* outward: away from the opposite vertex of the face's tet */
    for (int k = 0; k < 4; k++) {
      LmInt v = m->tv[4 * m->bftet[b] + k];
      if (v != m->bf[3 * b] && v != m->bf[3 * b + 1] && v != m->bf[3 * b + 2]) opp = &m->x[3 * v];
    }
    LmSub3(opp, A, d);
    if (LmDot3(d, nr) > 0)
      for (int k = 0; k < 3; k++) nr[k] = -nr[k];
    for (int k = 0; k < 3; k++) nr[k] /= 2 * ar;
    for (int k = 0; k < 3; k++) {
      nodes[k]     = m->bf[3 * b + k];
      nodes[3 + k] = m->nv + m->bfe[3 * b + k];
    }
    for (int qq = 0; qq < LM_TRI_NQ; qq++) {
      const double *l = LmTriQ6[qq];
      double        phi[6], un = 0, pq = 0;
      LmP2TriEval(l, phi);
      for (int i = 0; i < 6; i++) un += phi[i] * LmDot3(&ns->u[3 * nodes[i]], nr);
      for (int i = 0; i < 3; i++) pq += l[i] * ns->p[nodes[i]];
      q += l[3] * ar * un;
      pi += l[3] * ar * pq;
    }
    a += ar;
  }
  if (flow) *flow = q;
  if (area) *area = a;
  if (mean_p) *mean_p = a > 0 ? pi / a : 0;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSForce(LmNS ns, const char *tag, double F[3])
{
  LmP2Mesh *m  = &ns->m;
  LmInt     id = tag_id(ns, tag);

  PetscFunctionBegin;
  PetscCheck(ns->u, PETSC_COMM_SELF, PETSC_ERR_ORDER, "LmNSForce: call LmNSSolve first");
  PetscCheck(id > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-ns_forces: no face tag named '%s'", tag);
  F[0] = F[1] = F[2] = 0;
  for (LmInt b = 0; b < m->nbf; b++) {
    LmInt  nodes[10], lk[3] = {0, 0, 0};
    double X[4][3], g[4][3], e1[3], e2[3], nr[3], ar, d[3];
    int    opp = 0;
    if (m->bftag[b] != id) continue;
    LmP2TetNodes(m, m->bftet[b], nodes);
    for (int k = 0; k < 4; k++)
      for (int dd = 0; dd < 3; dd++) X[k][dd] = m->x[3 * nodes[k] + dd];
    (void)LmTetGeometry(X, g);
    for (int k = 0; k < 3; k++)
      for (int j = 0; j < 4; j++)
        if (nodes[j] == m->bf[3 * b + k]) lk[k] = j;
    for (int j = 0; j < 4; j++)
      if (j != lk[0] && j != lk[1] && j != lk[2]) opp = j;
    LmSub3(X[lk[1]], X[lk[0]], e1);
    LmSub3(X[lk[2]], X[lk[0]], e2);
    LmCross3(e1, e2, nr);
    ar = 0.5 * LmNorm3(nr);
    LmSub3(X[opp], X[lk[0]], d);
    {
      const double sc = LmDot3(d, nr) > 0 ? -2 * ar : 2 * ar;
      for (int k = 0; k < 3; k++) nr[k] /= sc;
    }
    for (int q = 0; q < LM_TRI_NQ; q++) {
      double L[4] = {0, 0, 0, 0}, dphi[10][3], G[3][3] = {{0}}, pq = 0;
      for (int k = 0; k < 3; k++) L[lk[k]] = LmTriQ6[q][k];
      LmP2Grad(L, g, dphi);
      for (int a = 0; a < 10; a++)
        for (int c = 0; c < 3; c++)
          for (int dd = 0; dd < 3; dd++) G[c][dd] += ns->u[3 * nodes[a] + c] * dphi[a][dd];
      for (int k = 0; k < 4; k++) pq += L[k] * ns->p[nodes[k]];
      for (int c = 0; c < 3; c++) {
        double t = -pq * nr[c];
        for (int dd = 0; dd < 3; dd++) t += ns->mu * (G[c][dd] + G[dd][c]) * nr[dd];
        F[c] -= LmTriQ6[q][3] * ar * t;
      }
    }
  }
  PetscFunctionReturn(0);
}
