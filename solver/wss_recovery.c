/* Wall traction recovery by a global L2 projection onto the quadratic (P2) wall space: find t_h in the P2 trace
 * space of the wall with
 *     int_W t_h . phi_i dA = b_i   for every wall node i,
 * i.e. M T = B with the consistent wall mass matrix M (6-point degree-4 rule on the, possibly curved, quadratic
 * triangles; solved by CG + Jacobi).  Two right-hand sides:
 *  - "projection": b_i = int_W sigma(u_h) n phi_i dA, the traction of the P2 gradient of each face's tetrahedron
 *    at the quadrature points (a smoothed version of the nodal averaging in wss.c);
 *  - "consistent" (the default): b_i = R_i(u_h), the momentum residual of the discrete solution tested with the
 *    basis function of the Dirichlet node i.  The weak form gives int_D t phi_i dA = R_i(u_h) for the natural
 *    traction t = mu du/dn - p n (+ gamma div u n) on the Dirichlet boundary D (wall and inlets), so solving
 *    M_D T = R over the Dirichlet faces gives the "consistent boundary flux", which converges at the rate of the
 *    interior solution instead of that of the boundary gradient: Carey, Chow and Seager 1985, "Approximate
 *    boundary-flux calculations", CMAME 50; Hughes, Engel, Mazzei and Larson 2000, "The continuous Galerkin method
 *    is locally conservative", J. Comput. Phys. 163, sec. 4; Melbo and Kvamsdal 2003 (CMAME 192) for Stokes.
 *    On a no-slip wall mu du/dn - p n = sigma n (since (grad u)^T n = 0 there), so the tangential part is the WSS.
 *    The pressure part int_D p_h n phi_i dA (P1 pressure, isoparametric normal) is added back to R_i, so the
 *    projected traction is the viscous one only: the pressure (tens to thousands of Pa against a WSS of ~1 Pa)
 *    cannot leak into the shear through the difference between the nodal and the face normals.
 * The outlet is natural: its data (zero, or the manufactured traction) is part of R and needs no unknowns. */
#include "nsimpl.h"

/* the rows of the 6 nodes of face f */
static void face_rows(const LmP2Mesh *m, LmInt f, const PetscInt *loc, PetscInt idx[6])
{
  LmInt nodes[6];
  LmP2FaceNodes(m, f, nodes);
  for (int i = 0; i < 6; i++) idx[i] = loc[nodes[i]];
}

/* M T = B over the faces with sel[b] != 0; loc[node] = row (or -1), n rows; B, T: 3 per row */
static PetscErrorCode mass_solve(LmNS ns, const char *sel, const PetscInt *loc, PetscInt n, const double *B, double *T)
{
  const LmP2Mesh *m = &ns->m;
  PetscInt       *nnz;
  Mat             M;
  KSP             ksp;
  PC              pc;
  Vec             b, x;
  PetscScalar    *a;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1(n, &nnz));
  for (LmInt f = 0; f < m->nbf; f++) {
    PetscInt idx[6];
    if (!sel[f]) continue;
    face_rows(m, f, loc, idx);
    for (int i = 0; i < 6; i++) nnz[idx[i]] += 6;
  }
  for (PetscInt i = 0; i < n; i++) nnz[i] = PetscMin(nnz[i], n);
  PetscCall(MatCreateSeqAIJ(PETSC_COMM_SELF, n, n, 0, nnz, &M));
  PetscCall(PetscFree(nnz));
  for (LmInt f = 0; f < m->nbf; f++) {
    double   xf[6][3], Me[36] = {0};
    PetscInt idx[6];
    if (!sel[f]) continue;
    LmP2MeshFaceX(m, f, xf);
    face_rows(m, f, loc, idx);
    for (int q = 0; q < LM_TRI_NQ; q++) {
      double phi[6], nr[3], dA;
      LmP2TriEval(LmTriQ6[q], phi);
      LmP2TriIsoNormal(xf, LmTriQ6[q], nr);
      dA = 0.5 * LmTriQ6[q][3] * LmNorm3(nr);
      for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) Me[6 * i + j] += dA * phi[i] * phi[j];
    }
    PetscCall(MatSetValues(M, 6, idx, 6, idx, Me, ADD_VALUES));
  }
  PetscCall(MatAssemblyBegin(M, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(M, MAT_FINAL_ASSEMBLY));
  PetscCall(MatCreateVecs(M, &x, &b));
  PetscCall(KSPCreate(PETSC_COMM_SELF, &ksp));
  PetscCall(KSPSetOptionsPrefix(ksp, "ns_wss_"));
  PetscCall(KSPSetOperators(ksp, M, M));
  PetscCall(KSPSetType(ksp, KSPCG));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCJACOBI));
  PetscCall(KSPSetTolerances(ksp, 1e-12, 0, PETSC_DEFAULT, 2000));
  PetscCall(KSPSetFromOptions(ksp));
  for (int c = 0; c < 3; c++) {
    KSPConvergedReason reason;
    PetscInt           its;
    PetscCall(VecGetArray(b, &a));
    for (PetscInt i = 0; i < n; i++) a[i] = B[3 * i + c];
    PetscCall(VecRestoreArray(b, &a));
    PetscCall(KSPSolve(ksp, b, x));
    PetscCall(KSPGetConvergedReason(ksp, &reason));
    PetscCall(KSPGetIterationNumber(ksp, &its));
    PetscCheck(reason > 0 || reason == KSP_CONVERGED_ITS, PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED, "WSS recovery: the wall mass-matrix solve (%d unknowns, component %d) did not converge: %s after %d iterations", (int)n, c, KSPConvergedReasons[reason], (int)its);
    PetscCall(PetscInfo(NULL, "WSS recovery: wall mass matrix %d unknowns, component %d: %d CG iterations\n", (int)n, c, (int)its));
    PetscCall(VecGetArray(x, &a));
    for (PetscInt i = 0; i < n; i++) T[3 * i + c] = a[i];
    PetscCall(VecRestoreArray(x, &a));
  }
  PetscCall(KSPDestroy(&ksp));
  PetscCall(VecDestroy(&b));
  PetscCall(VecDestroy(&x));
  PetscCall(MatDestroy(&M));
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSRecoverWallTraction(LmNS ns, PetscInt method, double *t)
{
  LmP2Mesh *m = &ns->m;
  char     *sel, *mark;
  PetscInt *loc, n = 0;
  double   *B, *T;

  PetscFunctionBegin;
  PetscCheck(method == LM_WSS_PROJECTION || method == LM_WSS_CONSISTENT, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "WSS recovery: unknown method %d", (int)method);
  PetscCall(PetscArrayzero(t, 3 * ns->nnode));
  PetscCall(PetscMalloc1(m->nbf, &sel));
  PetscCall(PetscCalloc1(ns->nnode, &mark));
  PetscCall(PetscMalloc1(ns->nnode, &loc));
  for (PetscInt i = 0; i < ns->nnode; i++) loc[i] = -1;
  /* the projection lives on the wall; the consistent flux on every Dirichlet face (wall and inlets) */
  for (LmInt f = 0; f < m->nbf; f++) {
    LmInt nd[6];
    sel[f] = method == LM_WSS_PROJECTION ? m->bfkind[f] == 'w' : m->bfkind[f] != 'o';
    if (!sel[f]) continue;
    LmP2FaceNodes(m, f, nd);
    for (int j = 0; j < 6; j++)
      if (loc[nd[j]] < 0) {
        loc[nd[j]]  = n++;
        mark[nd[j]] = 1;
      }
  }
  PetscCall(PetscCalloc1(3 * (size_t)n, &B));
  PetscCall(PetscMalloc1(3 * (size_t)n, &T));
  if (method == LM_WSS_CONSISTENT) {
    double *R;
    PetscCall(PetscMalloc1(3 * (size_t)ns->nnode, &R));
    PetscCall(LmNSNodeVelocityResidual(ns, mark, R));
    for (PetscInt i = 0; i < ns->nnode; i++)
      if (loc[i] >= 0)
        for (int c = 0; c < 3; c++) B[3 * loc[i] + c] = R[3 * i + c];
    PetscCall(PetscFree(R));
    /* minus the pressure traction: B_i = R_i + int_D p_h n_out phi_i dA */
    for (LmInt f = 0; f < m->nbf; f++) {
      double   xf[6][3], sgn;
      PetscInt idx[6];
      if (!sel[f]) continue;
      LmP2MeshFaceX(m, f, xf);
      sgn = LmNSFaceOrientation(m, f);
      face_rows(m, f, loc, idx);
      for (int q = 0; q < LM_TRI_NQ; q++) {
        const double *l = LmTriQ6[q];
        double        phi[6], nr[3], pq = 0;
        LmP2TriEval(l, phi);
        LmP2TriIsoNormal(xf, l, nr);
        for (int k = 0; k < 3; k++) pq += l[k] * ns->p[m->bf[3 * f + k]];
        for (int i = 0; i < 6; i++)
          for (int c = 0; c < 3; c++) B[3 * idx[i] + c] += 0.5 * l[3] * sgn * pq * nr[c] * phi[i];
      }
    }
  } else {
    for (LmInt f = 0; f < m->nbf; f++) {
      PetscInt idx[6];
      if (!sel[f]) continue;
      face_rows(m, f, loc, idx);
      for (int q = 0; q < LM_TRI_NQ; q++) {
        double tr[3], dA, phi[6];
        PetscCall(LmNSFaceTraction(ns, f, LmTriQ6[q], PETSC_TRUE, tr, NULL, &dA));
        LmP2TriEval(LmTriQ6[q], phi);
        for (int i = 0; i < 6; i++)
          for (int c = 0; c < 3; c++) B[3 * idx[i] + c] += LmTriQ6[q][3] * dA * phi[i] * tr[c];
      }
    }
  }
  PetscCall(mass_solve(ns, sel, loc, n, B, T));
  for (PetscInt i = 0; i < ns->nnode; i++)
    if (loc[i] >= 0)
      for (int c = 0; c < 3; c++) t[3 * i + c] = T[3 * loc[i] + c];
  PetscCall(PetscFree(B));
  PetscCall(PetscFree(T));
  PetscCall(PetscFree(sel));
  PetscCall(PetscFree(mark));
  PetscCall(PetscFree(loc));
  PetscFunctionReturn(0);
}
