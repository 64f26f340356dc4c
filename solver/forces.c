/* Flow rates, mean pressures and forces on tagged faces (faces may be curved: isoparametric P2 triangles).
 * Flow rate: int u.n dA with the 6-point rule (exact for P2 u on flat faces, and for the degree-4 integrand
 * u . (t1 x t2) on curved ones, so the discrete mass balance holds to round-off).
 * Force of the fluid on a surface S, two forms:
 *  - surface traction: F = -int_S sigma n dA, sigma = -p I + mu (grad u + grad u^T) from the P2 gradient of each
 *    face's tetrahedron and the P1 pressure;
 *  - volume integral (variationally consistent, the default for a Dirichlet (wall, inlet) tag): with the test
 *    function v = sum of the P2 basis functions of the nodes of S (v = 1 on S), the weak form gives
 *    int_{dOmega} t v = R(u_h; v), the momentum residual of the discrete solution (t = mu du/dn - p n, the
 *    natural traction of the Laplacian form, = sigma n on a no-slip wall), so
 *        F = -sum_{i in S} R_i(u_h) + sum_{i in S} int_{D \ S} t_h phi_i dA,
 *    the second term correcting for the rim nodes, whose basis functions reach into the neighbouring Dirichlet
 *    faces D \ S (an inlet next to the wall; outlets carry their data exactly and need no correction).  The
 *    residual part is exact up to round-off for the discrete solution; only the thin rim strip uses the gradient.
 *    (Brezzi, Hughes, Marini, Masud 2005, "Mixed discontinuous Galerkin methods for Darcy flow" sec. on
 *    consistent fluxes; Melbo and Kvamsdal 2003, CMAME 192, "Goal oriented error estimators for Stokes equations
 *    based on variationally consistent postprocessing".) */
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
    double xf[6][3], sgn;
    LmInt  nodes[6];
    if (m->bftag[b] != id) continue;
    LmP2MeshFaceX(m, b, xf);
    sgn = LmNSFaceOrientation(m, b);
    LmP2FaceNodes(m, b, nodes);
    for (int qq = 0; qq < LM_TRI_NQ; qq++) {
      const double *l = LmTriQ6[qq];
      double        phi[6], un = 0, pq = 0, nr[3];
      LmP2TriEval(l, phi);
      LmP2TriIsoNormal(xf, l, nr); /* |nr| = 2 x area density; the weights sum to 1 over the area-1/2 triangle */
      for (int i = 0; i < 6; i++) un += phi[i] * LmDot3(&ns->u[3 * nodes[i]], nr);
      for (int i = 0; i < 3; i++) pq += l[i] * ns->p[nodes[i]];
      q += 0.5 * sgn * l[3] * un;
      pi += 0.5 * l[3] * LmNorm3(nr) * pq;
      a += 0.5 * l[3] * LmNorm3(nr);
    }
  }
  if (flow) *flow = q;
  if (area) *area = a;
  if (mean_p) *mean_p = a > 0 ? pi / a : 0;
  PetscFunctionReturn(0);
}

double LmNSFaceOrientation(const LmP2Mesh *m, LmInt b)
{
  const double *A = &m->x[3 * m->bf[3 * b]], *B = &m->x[3 * m->bf[3 * b + 1]], *C = &m->x[3 * m->bf[3 * b + 2]], *opp = A;
  double        e1[3], e2[3], nr[3], d[3];
  LmSub3(B, A, e1);
  LmSub3(C, A, e2);
  LmCross3(e1, e2, nr);
  for (int k = 0; k < 4; k++) {
    LmInt v = m->tv[4 * m->bftet[b] + k];
    if (v != m->bf[3 * b] && v != m->bf[3 * b + 1] && v != m->bf[3 * b + 2]) opp = &m->x[3 * v];
  }
  LmSub3(opp, A, d);
  return LmDot3(d, nr) > 0 ? -1.0 : 1.0;
}

PetscErrorCode LmNSFaceTraction(LmNS ns, LmInt b, const double l[3], PetscBool symmetric, double t[3], double nrm[3], double *dA)
{
  const LmP2Mesh *m = &ns->m;
  LmInt           nodes[10], lk[3] = {0, 0, 0};
  double          X[10][3], xf[6][3], g[4][3], L[4] = {0, 0, 0, 0}, dphi[10][3], G[3][3] = {{0}}, pq = 0, nr[3], nn;

  PetscFunctionBegin;
  LmP2TetNodes(m, m->bftet[b], nodes);
  LmP2MeshTetX(m, m->bftet[b], X);
  for (int k = 0; k < 3; k++)
    for (int j = 0; j < 4; j++)
      if (nodes[j] == m->bf[3 * b + k]) lk[k] = j;
  for (int k = 0; k < 3; k++) L[lk[k]] = l[k];
  (void)LmP2IsoGeometry(X, L, g);
  LmP2Grad(L, g, dphi);
  for (int a = 0; a < 10; a++)
    for (int c = 0; c < 3; c++)
      for (int dd = 0; dd < 3; dd++) G[c][dd] += ns->u[3 * nodes[a] + c] * dphi[a][dd];
  for (int k = 0; k < 4; k++) pq += L[k] * ns->p[nodes[k]];
  LmP2MeshFaceX(m, b, xf);
  LmP2TriIsoNormal(xf, l, nr);
  nn = LmNorm3(nr);
  for (int d = 0; d < 3; d++) nr[d] *= LmNSFaceOrientation(m, b) / nn;
  for (int c = 0; c < 3; c++) {
    t[c] = -pq * nr[c];
    for (int dd = 0; dd < 3; dd++) t[c] += ns->mu * (G[c][dd] + (symmetric ? G[dd][c] : 0)) * nr[dd];
  }
  if (nrm)
    for (int d = 0; d < 3; d++) nrm[d] = nr[d];
  if (dA) *dA = 0.5 * nn;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSForceSurface(LmNS ns, const char *tag, double F[3])
{
  LmP2Mesh *m  = &ns->m;
  LmInt     id = tag_id(ns, tag);

  PetscFunctionBegin;
  PetscCheck(ns->u, PETSC_COMM_SELF, PETSC_ERR_ORDER, "LmNSForceSurface: call LmNSSolve first");
  PetscCheck(id > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-ns_forces: no face tag named '%s'", tag);
  F[0] = F[1] = F[2] = 0;
  for (LmInt b = 0; b < m->nbf; b++) {
    if (m->bftag[b] != id) continue;
    for (int q = 0; q < LM_TRI_NQ; q++) {
      double t[3], dA;
      PetscCall(LmNSFaceTraction(ns, b, LmTriQ6[q], PETSC_TRUE, t, NULL, &dA));
      for (int c = 0; c < 3; c++) F[c] -= LmTriQ6[q][3] * dA * t[c];
    }
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSForce(LmNS ns, const char *tag, double F[3])
{
  LmP2Mesh *m  = &ns->m;
  LmInt     id = tag_id(ns, tag);
  char     *mark;
  double   *R;
  PetscBool dirichlet = PETSC_FALSE;

  PetscFunctionBegin;
  PetscCheck(ns->u, PETSC_COMM_SELF, PETSC_ERR_ORDER, "LmNSForce: call LmNSSolve first");
  PetscCheck(id > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-ns_forces: no face tag named '%s'", tag);
  for (LmInt b = 0; b < m->nbf; b++)
    if (m->bftag[b] == id && m->bfkind[b] != 'o') dirichlet = PETSC_TRUE;
  if (!dirichlet || ns->bcvel) {
    /* an outlet (natural boundary) or manufactured data: the residual carries no reaction there */
    PetscCall(LmNSForceSurface(ns, tag, F));
    PetscFunctionReturn(0);
  }
  PetscCall(PetscCalloc1(ns->nnode, &mark));
  PetscCall(PetscMalloc1(3 * ns->nnode, &R));
  for (LmInt b = 0; b < m->nbf; b++) {
    if (m->bftag[b] != id) continue;
    for (int k = 0; k < 3; k++) {
      mark[m->bf[3 * b + k]]          = 1;
      mark[m->nv + m->bfe[3 * b + k]] = 1;
    }
  }
  PetscCall(LmNSFullVelocityResidual(ns, R));
  F[0] = F[1] = F[2] = 0;
  for (PetscInt n = 0; n < ns->nnode; n++)
    if (mark[n])
      for (int c = 0; c < 3; c++) F[c] -= R[3 * n + c];
  /* rim correction over the other Dirichlet faces */
  for (LmInt b = 0; b < m->nbf; b++) {
    LmInt nodes[6];
    int   touch = 0;
    if (m->bftag[b] == id || m->bfkind[b] == 'o') continue;
    LmP2FaceNodes(m, b, nodes);
    for (int k = 0; k < 6; k++) touch |= mark[nodes[k]];
    if (!touch) continue;
    for (int q = 0; q < LM_TRI_NQ; q++) {
      double t[3], dA, phi[6], s = 0;
      LmP2TriEval(LmTriQ6[q], phi);
      for (int k = 0; k < 6; k++)
        if (mark[nodes[k]]) s += phi[k];
      PetscCall(LmNSFaceTraction(ns, b, LmTriQ6[q], PETSC_FALSE, t, NULL, &dA));
      for (int c = 0; c < 3; c++) F[c] += LmTriQ6[q][3] * dA * s * t[c];
    }
  }
  PetscCall(PetscFree(mark));
  PetscCall(PetscFree(R));
  PetscFunctionReturn(0);
}
