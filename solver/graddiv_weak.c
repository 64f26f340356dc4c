/* The grad-div term in weak (augmented-Lagrangian) form: -ns_graddiv weak.
 *
 * The pointwise term gamma (div u, div v) of the velocity block (-ns_graddiv pointwise, p2p1_kernels.c) penalises
 * the divergence of the P2 velocity on every tetrahedron.  With gamma = rho U D_h (450 mu at Re 450) this locks the
 * P1 coarse space of the p-multigrid (p2mg.c): continuous P1 has next to no fields with div u = 0 on every tet, so a
 * smooth, divergence-free error is seen by neither the coarse correction nor the smoother, and the velocity solve
 * degrades as the mesh is refined (docs/solver.md, session 9).  Here the divergence is measured in the pressure
 * space instead, as in the augmented Lagrangian of Benzi & Olshanskii (SIAM J. Sci. Comput. 28 (2006) 2095, eq. 2.3)
 * with the pressure mass matrix lumped (W_k = |star of vertex k| / 4):
 *
 *   F_u  <-  F_u + gamma B^T W^-1 F_p,        J_uu  <-  J_uu + gamma B^T W^-1 B  =  J_uu + sum_k (gamma / W_k) b_k b_k^T,
 *
 * B = dF_p/du the divergence rows of the Jacobian (constant), b_k its row of pressure vertex k.  This is the Newton
 * system multiplied from the left by [I, gamma B^T W^-1; 0, I] (the pressure-pressure block is zero), so the Newton
 * iterates and the discrete solution are those of plain Taylor-Hood, whatever gamma.  The kernel of B^T W^-1 B
 * (velocities divergence-free against the P1 pressures) is rich on P2 and on P1 (about 2 per vertex), and the
 * Galerkin coarse operator keeps it: P^T B^T W^-1 B P = B1^T W^-1 B1 (B P = B1, P1 velocity against P1 pressure).
 * The price: b_k b_k^T couples all velocity nodes of the star of vertex k, so a velocity row reaches the second
 * ring of nodes (the Jacobian's pattern, assemble.c), about 8x the nonzeros of the velocity block.  The Schur
 * complement approximation is unchanged (-(mu + gamma) M_p^{-1}). */
#include "nsimpl.h"

/*@C
  LmNSWeakGradDivSetUp - the rows b_k of B = dF_p/du owned by this rank (read from the Stokes Jacobian, assembled
  once into a matrix of the narrow pattern) and the weights gamma / W_k.

  Collective on ns.  Input: ns with its layout, Xall and ns->gamma set (before ns->J's first assembly).
  Output: ns->gd_np, gd_off, gd_col, gd_val, gd_w (freed by LmNSWeakGradDivDestroy).
@*/
PetscErrorCode LmNSWeakGradDivSetUp(LmNS ns)
{
  const LmP2Mesh *m = &ns->m;
  char           *isvel;
  double         *wl;
  PetscInt        np, nz = 0;
  Mat             J0;

  PetscFunctionBegin;
  /* the divergence rows do not depend on the iterate: the Stokes Jacobian at zero, in a matrix of the narrow
     pattern (ns->J's first assembly must already carry the stars: in parallel it fixes the pattern) */
  PetscCall(VecZeroEntries(ns->Xall));
  PetscCall(LmNSCreateMatrix(ns, PETSC_FALSE, &J0));
  {
    const PetscScalar *x;
    PetscCall(VecGetArrayRead(ns->Xall, &x));
    PetscCall(LmNSAssembleJacobian(ns, x, 1, J0));
    PetscCall(VecRestoreArrayRead(ns->Xall, &x));
  }
  PetscCall(PetscCalloc1(ns->ndof, &isvel));
  for (PetscInt n = 0; n < ns->nnode; n++)
    for (int c = 0; c < 3; c++) isvel[ns->udof[n] + c] = 1;
  np = ns->gd_np = ns->vrange[ns->rank + 1] - ns->vrange[ns->rank];
  PetscCall(PetscMalloc2(np + 1, &ns->gd_off, np, &ns->gd_w));
  /* lumped P1 mass of the owned vertices: |T| / 4 from every tet at the vertex */
  PetscCall(PetscCalloc1(np, &wl));
  for (PetscInt v = ns->vrange[ns->rank]; v < ns->vrange[ns->rank + 1]; v++)
    for (PetscInt k = m->n2t_off[v]; k < m->n2t_off[v + 1]; k++) {
      const LmInt t = m->n2t[k];
      double      X[4][3], g[4][3];
      for (int a = 0; a < 4; a++)
        for (int c = 0; c < 3; c++) X[a][c] = m->x[3 * m->tv[4 * t + a] + c];
      wl[v - ns->vrange[ns->rank]] += PetscAbsReal(LmTetGeometry(X, g)) / 24;
    }
  for (int pass = 0; pass < 2; pass++) {
    PetscInt i = 0;
    nz         = 0;
    for (PetscInt v = ns->vrange[ns->rank]; v < ns->vrange[ns->rank + 1]; v++, i++) {
      const PetscInt     row = ns->pdof[v];
      PetscInt           nc;
      const PetscInt    *cols;
      const PetscScalar *vals;
      PetscCall(MatGetRow(J0, row, &nc, &cols, &vals));
      if (pass == 0) {
        ns->gd_off[i] = nz;
        ns->gd_w[i]   = ns->gamma / wl[i];
      }
      for (PetscInt k = 0; k < nc; k++) {
        if (!isvel[cols[k]]) continue;
        if (pass == 1) {
          ns->gd_col[nz] = cols[k];
          ns->gd_val[nz] = PetscRealPart(vals[k]);
        }
        nz++;
      }
      PetscCall(MatRestoreRow(J0, row, &nc, &cols, &vals));
    }
    if (pass == 0) {
      ns->gd_off[np] = nz;
      PetscCall(PetscMalloc2(nz, &ns->gd_col, nz, &ns->gd_val));
    }
  }
  PetscCall(MatDestroy(&J0));
  PetscCall(PetscFree(wl));
  PetscCall(PetscFree(isvel));
  PetscFunctionReturn(0);
}

/*@C
  LmNSWeakGradDivDestroy - frees what LmNSWeakGradDivSetUp made.  Not collective.
@*/
PetscErrorCode LmNSWeakGradDivDestroy(LmNS ns)
{
  PetscFunctionBegin;
  PetscCall(PetscFree2(ns->gd_off, ns->gd_w));
  PetscCall(PetscFree2(ns->gd_col, ns->gd_val));
  ns->gd_np = 0;
  PetscFunctionReturn(0);
}

/*@C
  LmNSWeakGradDivResidual - F_u += gamma B^T W^-1 F_p (the residual of the augmented system).

  Collective on ns.  Input/output: F, the assembled residual (full numbering); assembled again on return.
@*/
PetscErrorCode LmNSWeakGradDivResidual(LmNS ns, Vec F)
{
  const PetscScalar *f;
  PetscScalar       *s, *add;
  PetscInt           lo, maxn = 0;

  PetscFunctionBegin;
  PetscCall(VecGetOwnershipRange(F, &lo, NULL));
  PetscCall(PetscMalloc1(ns->gd_np, &s));
  PetscCall(VecGetArrayRead(F, &f));
  for (PetscInt i = 0; i < ns->gd_np; i++) {
    s[i] = ns->gd_w[i] * f[ns->pdof[ns->vrange[ns->rank] + i] - lo];
    maxn = PetscMax(maxn, ns->gd_off[i + 1] - ns->gd_off[i]);
  }
  PetscCall(VecRestoreArrayRead(F, &f));
  PetscCall(PetscMalloc1(maxn, &add));
  for (PetscInt i = 0; i < ns->gd_np; i++) {
    const PetscInt k0 = ns->gd_off[i], n = ns->gd_off[i + 1] - k0;
    for (PetscInt k = 0; k < n; k++) add[k] = s[i] * ns->gd_val[k0 + k];
    PetscCall(VecSetValues(F, n, ns->gd_col + k0, add, ADD_VALUES));
  }
  PetscCall(VecAssemblyBegin(F));
  PetscCall(VecAssemblyEnd(F));
  PetscCall(PetscFree(add));
  PetscCall(PetscFree(s));
  PetscFunctionReturn(0);
}

/*@C
  LmNSWeakGradDivJacobian - A += sum_k (gamma / W_k) b_k b_k^T, before A's final assembly.

  Not collective (adds this rank's pressure stars; off-process rows go through MatSetValues).  Input: csr, the
  serial matrix's CSR arrays for direct insertion (ia, ja, a), or NULL (MatSetValues).
@*/
PetscErrorCode LmNSWeakGradDivJacobian(LmNS ns, Mat A, const PetscInt *ia, const PetscInt *ja, PetscScalar *a)
{
  PetscInt     maxn = 0;
  PetscScalar *blk  = NULL;

  PetscFunctionBegin;
  for (PetscInt i = 0; i < ns->gd_np; i++) maxn = PetscMax(maxn, ns->gd_off[i + 1] - ns->gd_off[i]);
  if (!ia) PetscCall(PetscMalloc1(maxn * maxn, &blk));
  for (PetscInt i = 0; i < ns->gd_np; i++) {
    const PetscInt  k0 = ns->gd_off[i], n = ns->gd_off[i + 1] - k0;
    const PetscInt *c  = ns->gd_col + k0;
    const double   *b  = ns->gd_val + k0, w = ns->gd_w[i];
    if (ia) {
      /* the columns are sorted, so is each CSR row: one forward scan per row */
      for (PetscInt r = 0; r < n; r++) {
        const double wr   = w * b[r];
        PetscInt     k    = ia[c[r]];
        const PetscInt ke = ia[c[r] + 1];
        for (PetscInt q = 0; q < n; q++) {
          while (k < ke && ja[k] < c[q]) k++;
          PetscCheck(k < ke && ja[k] == c[q], PETSC_COMM_SELF, PETSC_ERR_PLIB, "-ns_graddiv weak: entry (%d, %d) is not in the Jacobian's pattern", (int)c[r], (int)c[q]);
          a[k] += wr * b[q];
        }
      }
    } else {
      for (PetscInt r = 0; r < n; r++)
        for (PetscInt q = 0; q < n; q++) blk[n * r + q] = w * b[r] * b[q];
      PetscCall(MatSetValues(A, n, c, n, c, blk, ADD_VALUES));
    }
  }
  PetscCall(PetscFree(blk));
  PetscFunctionReturn(0);
}
