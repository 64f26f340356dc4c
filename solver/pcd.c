/* Pressure convection-diffusion (PCD) Schur complement approximation, combined with the grad-div (augmented
 * Lagrangian) correction.
 *
 * Kay, Loghin & Wathen, SIAM J. Sci. Comput. 24 (2002) 237-256; Elman, Silvester & Wathen, "Finite Elements and
 * Fast Iterative Solvers" (2nd ed., OUP 2014), sec. 9.2; boundary conditions after Elman & Tuminaro, ETNA 35
 * (2009) 257-280: the Schur complement S = -B F^{-1} B^T of the Oseen/Newton system is approximated by
 *   S^{-1} ~ -M_p^{-1} F_p A_p^{-1},
 * with, on the P1 pressure space, M_p the mass matrix, A_p the Laplacian (stiffness) and
 *   F_p = mu A_p + rho N_p(w),   (N_p)_{ij} = int psi_i (w . grad psi_j)  -  int_inflow (w . n) psi_i psi_j
 * (w the current P2 velocity; the Robin term on the inflow boundary), A_p and F_p with Dirichlet rows on the
 * outflow (traction-free) vertices.  The grad-div term gamma (div u, div v) of the velocity block adds, in the
 * augmented Lagrangian form, exactly -gamma M_p^{-1} to the inverse Schur complement (Benzi & Olshanskii, SIAM J.
 * Sci. Comput. 28 (2006) 2095-2113), so the full approximation is
 *   S^{-1} ~ -M_p^{-1} (F_p A_p^{-1} + gamma I).
 * With rho = 0 (Stokes) F_p = mu A_p and this is -(mu + gamma) M_p^{-1}, the grad-div Schur approximation.
 *
 * It is given to PCFIELDSPLIT as the user Schur matrix, a MATSHELL whose MatMult applies the formula above, used
 * through PCMAT; F_p is re-assembled whenever the Newton iterate (the SNES solution vector) differs from the one it was built at.  A_p^{-1}
 * is one AMG cycle (KSP prefix -ns_pcd_ap_), M_p^{-1} Jacobi (prefix -ns_pcd_mp_; e.g.
 * -ns_pcd_mp_ksp_type chebyshev -ns_pcd_mp_ksp_chebyshev_eigenvalues 0.5,2.5 -ns_pcd_mp_ksp_max_it 3). */
#include "nsimpl.h"

typedef struct {
  LmNS             ns;
  Mat              Ap, Mp, Fp;
  KSP              kap, kmp;
  Vec              z, w;
  Vec              xlast;       /* the Newton iterate F_p was built at */
  PetscInt         nout, *out;  /* outflow vertices owned here (global pressure-space indices) */
  Vec              dap;         /* diagonal of the unmodified A_p (Dirichlet-row scaling) */
  PetscBool        use_pcd;     /* PETSC_FALSE: F_p = mu A_p (the plain grad-div approximation) */
  PetscInt         nbuild;
} PCDCtx;

static PetscInt owner_of_vertex(LmNS ns, PetscInt v)
{
  PetscInt lo = 0, hi = ns->size - 1;
  while (lo < hi) {
    PetscInt mid = (lo + hi + 1) / 2;
    if (ns->vrange[mid] <= v) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

static PetscErrorCode pcd_create_p1(LmNS ns, Mat *A)
{
  const PetscInt nloc = ns->vrange[ns->rank + 1] - ns->vrange[ns->rank];

  PetscFunctionBegin;
  PetscCall(MatCreateAIJ(ns->comm, nloc, nloc, ns->m.nv, ns->m.nv, 40, NULL, 40, NULL, A));
  PetscCall(MatSetOption(*A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE));
  PetscFunctionReturn(0);
}

/* Dirichlet rows and columns on the outflow vertices, the diagonal kept at its unmodified value d */
static PetscErrorCode pcd_dirichlet(PCDCtx *c, Mat A, Vec d)
{
  Vec          diag;
  PetscScalar *a;
  PetscInt     lo;

  PetscFunctionBegin;
  if (!c->nout && c->ns->size == 1) PetscFunctionReturn(0);
  PetscCall(MatCreateVecs(A, &diag, NULL));
  if (d) PetscCall(VecCopy(d, diag));
  else PetscCall(MatGetDiagonal(A, diag));
  PetscCall(MatZeroRowsColumns(A, c->nout, c->out, 1.0, NULL, NULL));
  PetscCall(VecGetOwnershipRange(diag, &lo, NULL));
  {
    Vec          nd;
    PetscScalar *n;
    PetscCall(VecDuplicate(diag, &nd));
    PetscCall(MatGetDiagonal(A, nd));
    PetscCall(VecGetArray(nd, &n));
    PetscCall(VecGetArray(diag, &a));
    for (PetscInt i = 0; i < c->nout; i++) n[c->out[i] - lo] = a[c->out[i] - lo];
    PetscCall(VecRestoreArray(diag, &a));
    PetscCall(VecRestoreArray(nd, &n));
    PetscCall(MatDiagonalSet(A, nd, INSERT_VALUES));
    PetscCall(VecDestroy(&nd));
  }
  PetscCall(VecDestroy(&diag));
  PetscFunctionReturn(0);
}

/* M_p and A_p (constant), the outflow vertex list */
static PetscErrorCode pcd_static(PCDCtx *c)
{
  LmNS      ns = c->ns;
  LmP2Mesh *m  = &ns->m;
  char     *isout;

  PetscFunctionBegin;
  PetscCall(pcd_create_p1(ns, &c->Mp));
  PetscCall(pcd_create_p1(ns, &c->Ap));
  for (PetscInt it = ns->tstart; it < ns->tend; it++) {
    const LmInt t = ns->tperm[it];
    double      X[4][3], g[4][3], vol, M[16], K[16];
    PetscInt    idx[4];
    for (int k = 0; k < 4; k++) {
      idx[k] = m->tv[4 * t + k];
      for (int d = 0; d < 3; d++) X[k][d] = m->x[3 * idx[k] + d];
    }
    vol = PetscAbsReal(LmTetGeometry(X, g)) / 6;
    for (int i = 0; i < 4; i++)
      for (int j = 0; j < 4; j++) {
        M[4 * i + j] = vol / 20 * (i == j ? 2 : 1);
        K[4 * i + j] = vol * (g[i][0] * g[j][0] + g[i][1] * g[j][1] + g[i][2] * g[j][2]);
      }
    PetscCall(MatSetValues(c->Mp, 4, idx, 4, idx, M, ADD_VALUES));
    PetscCall(MatSetValues(c->Ap, 4, idx, 4, idx, K, ADD_VALUES));
  }
  PetscCall(MatAssemblyBegin(c->Mp, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(c->Mp, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyBegin(c->Ap, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(c->Ap, MAT_FINAL_ASSEMBLY));
  /* outflow vertices owned by this rank */
  PetscCall(PetscCalloc1(m->nv, &isout));
  for (LmInt b = 0; b < m->nbf; b++)
    if (m->bfkind[b] == 'o')
      for (int k = 0; k < 3; k++) isout[m->bf[3 * b + k]] = 1;
  c->nout = 0;
  for (PetscInt v = ns->vrange[ns->rank]; v < ns->vrange[ns->rank + 1]; v++) c->nout += isout[v];
  PetscCall(PetscMalloc1(c->nout + 1, &c->out));
  c->nout = 0;
  for (PetscInt v = ns->vrange[ns->rank]; v < ns->vrange[ns->rank + 1]; v++)
    if (isout[v]) c->out[c->nout++] = v;
  PetscCall(PetscFree(isout));
  PetscCall(MatCreateVecs(c->Ap, &c->dap, NULL));
  PetscCall(MatGetDiagonal(c->Ap, c->dap));
  if (c->use_pcd) PetscCall(pcd_dirichlet(c, c->Ap, NULL));
  PetscFunctionReturn(0);
}

/* F_p = mu A_p + rho N_p(w) at the current Newton iterate (the SNES solution ns->X) */
static PetscErrorCode pcd_build_fp(PCDCtx *c)
{
  LmNS               ns  = c->ns;
  LmP2Mesh          *m   = &ns->m;
  const double       rho = ns->rho * ns->conv_scale;
  const PetscScalar *x;

  PetscFunctionBegin;
  if (!c->Fp) PetscCall(MatDuplicate(c->Ap, MAT_DO_NOT_COPY_VALUES, &c->Fp));
  PetscCall(MatZeroEntries(c->Fp));
  PetscCall(VecScatterBegin(ns->toall, ns->X, ns->Xall, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(ns->toall, ns->X, ns->Xall, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecGetArrayRead(ns->Xall, &x));
  for (PetscInt it = ns->tstart; it < ns->tend; it++) {
    const LmInt t = ns->tperm[it];
    double      X[4][3], g[4][3], vol, F[16], ue[30];
    LmInt       nodes[10];
    PetscInt    idx[4];
    LmP2TetNodes(m, t, nodes);
    for (int k = 0; k < 4; k++) {
      idx[k] = nodes[k];
      for (int d = 0; d < 3; d++) X[k][d] = m->x[3 * nodes[k] + d];
    }
    for (int a = 0; a < 10; a++)
      for (int d = 0; d < 3; d++) ue[3 * a + d] = x[ns->udof[nodes[a]] + d];
    vol = PetscAbsReal(LmTetGeometry(X, g)) / 6;
    for (int i = 0; i < 4; i++)
      for (int j = 0; j < 4; j++) F[4 * i + j] = ns->mu * vol * (g[i][0] * g[j][0] + g[i][1] * g[j][1] + g[i][2] * g[j][2]);
    if (rho != 0) {
      /* int psi_i (w . grad psi_j): degree 3, the 14-point rule */
      for (int q = 0; q < LM_TET_NQ; q++) {
        const double *L = LmTetQ14[q];
        double        phi[10], w[3] = {0, 0, 0};
        LmP2Eval(L, phi);
        for (int a = 0; a < 10; a++)
          for (int d = 0; d < 3; d++) w[d] += phi[a] * ue[3 * a + d];
        for (int j = 0; j < 4; j++) {
          const double wg = rho * L[4] * vol * (w[0] * g[j][0] + w[1] * g[j][1] + w[2] * g[j][2]);
          for (int i = 0; i < 4; i++) F[4 * i + j] += L[i] * wg;
        }
      }
    }
    PetscCall(MatSetValues(c->Fp, 4, idx, 4, idx, F, ADD_VALUES));
  }
  /* Robin term on the inflow faces: - rho int (w . n) psi_i psi_j, n the outward normal */
  if (rho != 0)
    for (LmInt b = 0; b < m->nbf; b++) {
      const double *A, *B, *C, *D;
      double        e1[3], e2[3], nr[3], area, F[9] = {0};
      PetscInt      idx[3];
      LmInt         fn[6], t = m->bftet[b], opp = -1;
      if (m->bfkind[b] != 'i' || owner_of_vertex(ns, m->bf[3 * b]) != ns->rank) continue;
      for (int k = 0; k < 3; k++) {
        idx[k]    = fn[k] = m->bf[3 * b + k];
        fn[3 + k] = m->nv + m->bfe[3 * b + k];
      }
      for (int k = 0; k < 4; k++)
        if (m->tv[4 * t + k] != fn[0] && m->tv[4 * t + k] != fn[1] && m->tv[4 * t + k] != fn[2]) opp = m->tv[4 * t + k];
      if (opp < 0) continue;
      A = &m->x[3 * fn[0]];
      B = &m->x[3 * fn[1]];
      C = &m->x[3 * fn[2]];
      D = &m->x[3 * opp];
      LmSub3(B, A, e1);
      LmSub3(C, A, e2);
      LmCross3(e1, e2, nr);
      area = 0.5 * LmNorm3(nr);
      LmSub3(D, A, e1);
      if (LmDot3(nr, e1) > 0)
        for (int d = 0; d < 3; d++) nr[d] = -nr[d];
      for (int d = 0; d < 3; d++) nr[d] /= 2 * area;
      for (int q = 0; q < LM_TRI_NQ; q++) {
        const double *l = LmTriQ6[q];
        double        phi[6], wn = 0;
        LmP2TriEval(l, phi);
        for (int a = 0; a < 6; a++)
          for (int d = 0; d < 3; d++) wn += phi[a] * x[ns->udof[fn[a]] + d] * nr[d];
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++) F[3 * i + j] -= rho * l[3] * area * wn * l[i] * l[j];
      }
      PetscCall(MatSetValues(c->Fp, 3, idx, 3, idx, F, ADD_VALUES));
    }
  PetscCall(VecRestoreArrayRead(ns->Xall, &x));
  PetscCall(MatAssemblyBegin(c->Fp, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(c->Fp, MAT_FINAL_ASSEMBLY));
  {
    Vec d;
    PetscCall(VecDuplicate(c->dap, &d));
    PetscCall(VecCopy(c->dap, d));
    PetscCall(VecScale(d, ns->mu));
    PetscCall(pcd_dirichlet(c, c->Fp, d));
    PetscCall(VecDestroy(&d));
  }
  c->nbuild++;
  PetscFunctionReturn(0);
}

/* y = -M_p^{-1} (F_p A_p^{-1} x + gamma x) */
static PetscErrorCode pcd_mult(Mat S, Vec x, Vec y)
{
  PCDCtx   *c;
  PetscBool same = PETSC_FALSE;

  PetscFunctionBegin;
  PetscCall(MatShellGetContext(S, &c));
  if (c->use_pcd) {
    /* O(n) check against the iterate of the last build: negligible next to one velocity-block cycle */
    if (c->xlast) PetscCall(VecEqual(c->ns->X, c->xlast, &same));
    else PetscCall(VecDuplicate(c->ns->X, &c->xlast));
    if (!c->Fp || !same) {
      PetscCall(pcd_build_fp(c));
      PetscCall(VecCopy(c->ns->X, c->xlast));
    }
    PetscCall(KSPSolve(c->kap, x, c->z));
    PetscCall(MatMult(c->Fp, c->z, c->w));
    PetscCall(VecAXPY(c->w, c->ns->gamma, x));
  } else {
    PetscCall(VecCopy(x, c->w));
    PetscCall(VecScale(c->w, c->ns->mu + c->ns->gamma));
  }
  PetscCall(KSPSolve(c->kmp, c->w, y));
  PetscCall(VecScale(y, -1.0));
  PetscFunctionReturn(0);
}

static PetscErrorCode pcd_destroy(Mat S)
{
  PCDCtx *c;

  PetscFunctionBegin;
  PetscCall(MatShellGetContext(S, &c));
  PetscCall(PetscInfo(S, "PCD Schur approximation: F_p assembled %d times\n", (int)c->nbuild));
  PetscCall(MatDestroy(&c->Ap));
  PetscCall(MatDestroy(&c->Mp));
  PetscCall(MatDestroy(&c->Fp));
  PetscCall(KSPDestroy(&c->kap));
  PetscCall(KSPDestroy(&c->kmp));
  PetscCall(VecDestroy(&c->z));
  PetscCall(VecDestroy(&c->w));
  PetscCall(VecDestroy(&c->dap));
  PetscCall(VecDestroy(&c->xlast));
  PetscCall(PetscFree(c->out));
  PetscCall(PetscFree(c));
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSCreateSchurPCD(LmNS ns, PetscBool use_pcd, Mat *S)
{
  PCDCtx        *c;
  const PetscInt nloc = ns->vrange[ns->rank + 1] - ns->vrange[ns->rank];

  PetscFunctionBegin;
  PetscCall(PetscNew(&c));
  c->ns      = ns;
  c->use_pcd = use_pcd && ns->rho > 0;
  PetscCall(pcd_static(c));
  PetscCall(MatCreateVecs(c->Mp, &c->z, &c->w));
  PetscCall(LmNSDefaultOption("-ns_pcd_mp_ksp_type", "preonly"));
  PetscCall(LmNSDefaultOption("-ns_pcd_mp_pc_type", "jacobi"));
  PetscCall(KSPCreate(ns->comm, &c->kmp));
  PetscCall(KSPSetOptionsPrefix(c->kmp, "ns_pcd_mp_"));
  PetscCall(KSPSetOperators(c->kmp, c->Mp, c->Mp));
  PetscCall(KSPSetFromOptions(c->kmp));
  if (c->use_pcd) {
    PetscCall(LmNSDefaultOption("-ns_pcd_ap_ksp_type", "preonly"));
    PetscCall(LmNSDefaultOption("-ns_pcd_ap_pc_type", "gamg"));
    PetscCall(KSPCreate(ns->comm, &c->kap));
    PetscCall(KSPSetOptionsPrefix(c->kap, "ns_pcd_ap_"));
    PetscCall(KSPSetOperators(c->kap, c->Ap, c->Ap));
    PetscCall(KSPSetFromOptions(c->kap));
    PetscCall(KSPSetUp(c->kap));
  }
  PetscCall(MatCreateShell(ns->comm, nloc, nloc, ns->m.nv, ns->m.nv, c, S));
  PetscCall(MatShellSetOperation(*S, MATOP_MULT, (void (*)(void))pcd_mult));
  PetscCall(MatShellSetOperation(*S, MATOP_DESTROY, (void (*)(void))pcd_destroy));
  PetscFunctionReturn(0);
}
