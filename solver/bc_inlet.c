/* Parabolic inflow on a cap of any shape: the P2 solution w of the Poisson problem -lap w = 1 on the cap
 * (surface gradient on each triangle), w = 0 on its rim, is the fully developed (Poiseuille) profile of a straight
 * duct with that cross-section; u = -alpha w n_cap with alpha set so that the discrete inflow int -u.n dA equals
 * the flow rate Q (given, or from Re = rho U D_h / mu with U = Q / A and D_h = 4 A / P of the cap).
 * With -ns_inlet_profile EXPR the profile is the expression instead (velocity into the fluid, m/s, in x, y, z, r, R),
 * used as given, or scaled to the flow rate when -ns_flow_rate or -ns_re is also given.  On a curved wall
 * (-ns_curved_wall) the cap's rim edges are curved in its plane and the Poisson problem and the flux are
 * integrated on the isoparametric triangles. */
#include "nsimpl.h"
#include <petscksp.h>

/* surface barycentric gradients and area of triangle (A,B,C) */
static double tri_grad(const double *A, const double *B, const double *C, double g[3][3], double nrm[3])
{
  double e1[3], e2[3], G00, G01, G11, det, area;
  LmSub3(B, A, e1);
  LmSub3(C, A, e2);
  LmCross3(e1, e2, nrm);
  area = 0.5 * LmNorm3(nrm);
  for (int d = 0; d < 3; d++) nrm[d] /= 2 * area;
  G00 = LmDot3(e1, e1);
  G01 = LmDot3(e1, e2);
  G11 = LmDot3(e2, e2);
  det = G00 * G11 - G01 * G01;
  for (int d = 0; d < 3; d++) {
    g[1][d] = (G11 * e1[d] - G01 * e2[d]) / det;
    g[2][d] = (-G01 * e1[d] + G00 * e2[d]) / det;
    g[0][d] = -g[1][d] - g[2][d];
  }
  return area;
}

static PetscErrorCode inlet_profile(LmNS ns, LmInt tag, double Qgiven, PetscBool useRe)
{
  LmP2Mesh   *m = &ns->m;
  PetscInt   *loc, nl = 0, nf = 0;
  PetscInt   *gl;
  char       *rim;
  Mat         A;
  Vec         b, w;
  KSP         ksp;
  PC          pc;
  double      ncap[3] = {0, 0, 0}, area = 0, perim = 0, flux = 0, Q, nn;
  const PetscScalar *wv;
  const char *name = LmTagTableName(&m->tags, tag);

  PetscFunctionBegin;
  PetscCall(PetscMalloc1(ns->nnode, &loc));
  PetscCall(PetscCalloc1(ns->nnode, &rim));
  for (PetscInt i = 0; i < ns->nnode; i++) loc[i] = -1;
  for (LmInt f = 0; f < m->nbf; f++) {
    const PetscBool on = m->bftag[f] == tag;
    for (int k = 0; k < 3; k++) {
      const LmInt nd[2] = {m->bf[3 * f + k], m->nv + m->bfe[3 * f + k]};
      for (int j = 0; j < 2; j++) {
        if (!on) rim[nd[j]] = 1;
        else if (loc[nd[j]] < 0) loc[nd[j]] = nl++;
      }
    }
    nf += on;
  }
  PetscCheck(nf > 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "inlet %s has no faces", name);
  PetscCall(PetscMalloc1(nl, &gl));
  for (PetscInt i = 0; i < ns->nnode; i++)
    if (loc[i] >= 0) gl[loc[i]] = i;
  PetscCall(MatCreateSeqAIJ(PETSC_COMM_SELF, nl, nl, 48, NULL, &A));
  PetscCall(MatSetOption(A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE));
  PetscCall(VecCreateSeq(PETSC_COMM_SELF, nl, &b));
  PetscCall(VecDuplicate(b, &w));
  for (LmInt f = 0; f < m->nbf; f++) {
    double   g[3][3], nrm[3], K[36] = {0}, r[6] = {0}, ar;
    PetscInt id[6];
    if (m->bftag[f] != tag) continue;
    double xf[6][3];
    ar = tri_grad(&m->x[3 * m->bf[3 * f]], &m->x[3 * m->bf[3 * f + 1]], &m->x[3 * m->bf[3 * f + 2]], g, nrm);
    for (int d = 0; d < 3; d++) ncap[d] += ar * nrm[d];
    for (int k = 0; k < 3; k++) {
      id[k]     = loc[m->bf[3 * f + k]];
      id[3 + k] = loc[m->nv + m->bfe[3 * f + k]];
    }
    LmP2MeshFaceX(m, f, xf);
    for (int q = 0; q < LM_TRI_NQ; q++) {
      const double *l = LmTriQ6[q];
      double        phi[6], dphi[6][3], nq[3];
      LmP2TriEval(l, phi);
      ar = LmP2TriIsoGrad(xf, l, dphi, nq); /* the cap may have curved rim edges (-ns_curved_wall) */
      area += l[3] * ar;
      for (int i = 0; i < 6; i++) {
        r[i] += l[3] * ar * phi[i];
        for (int j = 0; j < 6; j++) K[6 * i + j] += l[3] * ar * LmDot3(dphi[i], dphi[j]);
      }
    }
    for (int i = 0; i < 6; i++)
      if (rim[gl[id[i]]]) {
        r[i] = 0;
        for (int j = 0; j < 6; j++) K[6 * i + j] = 0;
      }
    PetscCall(MatSetValues(A, 6, id, 6, id, K, ADD_VALUES));
    PetscCall(VecSetValues(b, 6, id, r, ADD_VALUES));
    /* rim length: edges of the cap whose far side is another tag */
    for (int k = 0; k < 3; k++)
      if (rim[m->bf[3 * f + LmTriEdge[k][0]]] && rim[m->bf[3 * f + LmTriEdge[k][1]]] && rim[m->nv + m->bfe[3 * f + k]]) perim += LmDist3(&m->x[3 * m->bf[3 * f + LmTriEdge[k][0]]], &m->x[3 * m->bf[3 * f + LmTriEdge[k][1]]]);
  }
  for (PetscInt i = 0; i < nl; i++)
    if (rim[gl[i]]) PetscCall(MatSetValue(A, i, i, 1.0, ADD_VALUES));
  PetscCall(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
  PetscCall(VecAssemblyBegin(b));
  PetscCall(VecAssemblyEnd(b));
  PetscCall(KSPCreate(PETSC_COMM_SELF, &ksp));
  PetscCall(KSPSetOperators(ksp, A, A));
  PetscCall(KSPSetType(ksp, KSPPREONLY));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCLU));
  PetscCall(PCFactorSetMatOrderingType(pc, MATORDERINGND));
  PetscCall(KSPSolve(ksp, b, w));
  PetscCall(KSPDestroy(&ksp));
  PetscCall(MatDestroy(&A));
  nn = LmNorm3(ncap);
  PetscCheck(nn > 0.5 * area, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "inlet %s: the cap is not roughly planar (|mean normal| = %g of its area)", name, nn / area);
  for (int d = 0; d < 3; d++) ncap[d] /= nn;
  if (ns->inlet_expr) {
    /* -ns_inlet_profile: the expression's value (m/s, into the fluid) at the nodes, in the variables x, y, z (mesh
       units), r (distance to the cap's centroid) and R = sqrt(A / pi) of the cap */
    double       cen[3] = {0, 0, 0}, a0 = 0, Rc;
    PetscScalar *wa;
    for (LmInt f = 0; f < m->nbf; f++) {
      double g[3][3], nrm[3], ar;
      if (m->bftag[f] != tag) continue;
      ar = tri_grad(&m->x[3 * m->bf[3 * f]], &m->x[3 * m->bf[3 * f + 1]], &m->x[3 * m->bf[3 * f + 2]], g, nrm);
      a0 += ar;
      for (int k = 0; k < 3; k++)
        for (int d = 0; d < 3; d++) cen[d] += ar * m->x[3 * m->bf[3 * f + k] + d] / 3;
    }
    for (int d = 0; d < 3; d++) cen[d] /= a0;
    Rc = sqrt(area / PETSC_PI) / ns->unit;
    PetscCall(VecGetArray(w, &wa));
    for (PetscInt i = 0; i < nl; i++) {
      const double *x = &m->x[3 * gl[i]];
      double        var[5] = {x[0] / ns->unit, x[1] / ns->unit, x[2] / ns->unit, LmDist3(x, cen) / ns->unit, Rc};
      wa[i] = rim[gl[i]] ? 0 : LmExprEval(ns->inlet_expr, var);
      PetscCheck(PetscIsNormalReal(wa[i]) || wa[i] == 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-ns_inlet_profile \"%s\": not finite (%g) at (%g, %g, %g) on inlet %s", ns->inlet_expr_src, wa[i], var[0], var[1], var[2], name);
    }
    PetscCall(VecRestoreArray(w, &wa));
  }
  PetscCall(VecGetArrayRead(w, &wv));
  for (LmInt f = 0; f < m->nbf; f++) {
    double wl[6], xf[6][3];
    if (m->bftag[f] != tag) continue;
    LmP2MeshFaceX(m, f, xf);
    for (int k = 0; k < 3; k++) {
      wl[k]     = wv[loc[m->bf[3 * f + k]]];
      wl[3 + k] = wv[loc[m->nv + m->bfe[3 * f + k]]];
    }
    for (int q = 0; q < LM_TRI_NQ; q++) {
      double phi[6], wq = 0, nq[3];
      LmP2TriEval(LmTriQ6[q], phi);
      LmP2TriIsoNormal(xf, LmTriQ6[q], nq);
      for (int i = 0; i < 6; i++) wq += phi[i] * wl[i];
      flux += 0.5 * LmTriQ6[q][3] * wq * PetscAbsReal(LmDot3(ncap, nq));
    }
  }
  PetscCheck(!ns->inlet_expr || flux > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-ns_inlet_profile \"%s\": the inflow through the cap %s is %g m^3/s, not positive (the expression is the velocity into the fluid)", ns->inlet_expr_src, name, flux);
  PetscCheck(flux > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "inlet %s: the Poisson profile has no flux (cap rim covers the cap?)", name);
  PetscCheck(perim > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "inlet %s: the cap has no rim on a wall", name);
  ns->inlet_area = area;
  ns->inlet_dh   = 4 * area / perim;
  Q              = useRe ? ns->re * ns->mu * area / (ns->rho * ns->inlet_dh) : Qgiven;
  if (ns->inlet_expr && !ns->set_q && !ns->set_re) Q = flux; /* the expression as given */
  ns->inlet_q += Q;
  ns->inlet_umean = Q / area;
  for (PetscInt i = 0; i < nl; i++) {
    const PetscInt n = gl[i];
    if (rim[n]) continue;
    for (int d = 0; d < 3; d++) ns->g[3 * n + d] = -(Q / flux) * wv[i] * ncap[d];
  }
  PetscCall(VecRestoreArrayRead(w, &wv));
  PetscCall(VecDestroy(&w));
  PetscCall(VecDestroy(&b));
  PetscCall(PetscFree(gl));
  PetscCall(PetscFree(loc));
  PetscCall(PetscFree(rim));
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSSetUpInlet(LmNS ns)
{
  LmP2Mesh *m = &ns->m;
  PetscInt  ninlet = 0;

  PetscFunctionBegin;
  ns->inlet_q = 0;
  if (ns->bcvel) {
    for (PetscInt n = 0; n < ns->nnode; n++)
      if (ns->isdir[n]) ns->bcvel(&m->x[3 * n], &ns->g[3 * n], ns->bcvel_ctx);
    PetscFunctionReturn(0);
  }
  for (LmInt i = 0; i < m->tags.n; i++) {
    PetscBool used = PETSC_FALSE;
    for (LmInt f = 0; f < m->nbf && !used; f++) used = m->bftag[f] == m->tags.id[i] && m->bfkind[f] == 'i';
    if (!used) continue;
    ninlet++;
    PetscCheck(ns->set_q || ns->set_re || ns->inlet_expr, ns->comm, PETSC_ERR_ARG_WRONG, "inlet %s: give the inflow with -ns_flow_rate Q (m^3/s), -ns_re Re or -ns_inlet_profile EXPR", m->tags.name[i]);
    PetscCall(inlet_profile(ns, m->tags.id[i], ns->flow_rate, ns->set_q ? PETSC_FALSE : PETSC_TRUE));
  }
  {
    PetscBool outlet = PETSC_FALSE;
    for (LmInt f = 0; f < m->nbf; f++) outlet |= m->bfkind[f] == 'o';
    PetscCheck(ninlet == 0 || outlet, ns->comm, PETSC_ERR_ARG_WRONG, "mesh has an inlet but no outlet* face tag: the flow has nowhere to go");
  }
  PetscFunctionReturn(0);
}
