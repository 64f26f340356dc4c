/* Flow rates, mean pressures and forces on tagged faces.
 * Flow rate: int u.n dA with the 6-point rule (exact for P2 u on flat faces).  Force on a surface: the
 * volume-integral ("consistent" or residual) form F_c = -sum_{n on TAG} R_{n,c}(u, p), where R is the momentum
 * residual without boundary conditions; by the weak form it equals -int (mu du/dn - p n) . sum_n phi_n e_c dA,
 * i.e. minus the traction on the fluid, the force of the fluid on the surface (superconvergent compared with
 * integrating the discrete gradient on the faces). */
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
  double   *R;
  char     *on;

  PetscFunctionBegin;
  PetscCheck(ns->u, PETSC_COMM_SELF, PETSC_ERR_ORDER, "LmNSForce: call LmNSSolve first");
  PetscCheck(id > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-ns_forces: no face tag named '%s'", tag);
  PetscCall(PetscMalloc1(3 * ns->nnode, &R));
  PetscCall(PetscCalloc1(ns->nnode, &on));
  PetscCall(LmNSFullVelocityResidual(ns, R));
  for (LmInt b = 0; b < m->nbf; b++)
    if (m->bftag[b] == id)
      for (int k = 0; k < 3; k++) {
        on[m->bf[3 * b + k]]          = 1;
        on[m->nv + m->bfe[3 * b + k]] = 1;
      }
  F[0] = F[1] = F[2] = 0;
  for (PetscInt n = 0; n < ns->nnode; n++)
    if (on[n])
      for (int c = 0; c < 3; c++) F[c] -= R[3 * n + c];
  PetscCall(PetscFree(R));
  PetscCall(PetscFree(on));
  PetscFunctionReturn(0);
}
