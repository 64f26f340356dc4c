/* Linear solver for the Newton systems.
 *
 * -ns_direct: MUMPS LU of the whole system.
 * Default: FGMRES + PCFIELDSPLIT Schur (upper factorisation) over the velocity | pressure fields, with the
 * augmented-Lagrangian (grad-div) Schur approximation of deal.II step-57 / Benzi-Olshanskii:
 *   S = -B A^{-1} B^T  ~  -(mu + gamma)^{-1} M_p        (M_p the P1 pressure mass matrix),
 * given to PETSc as the user Schur preconditioning matrix; the velocity block is solved by 5 GMRES iterations
 * preconditioned by smoothed-aggregation AMG (PCGAMG, block size 3: the three translations are the near-null
 * space of the Laplacian-form viscous operator; measured on the arch phantom it applies 2.5x faster than hypre
 * BoomerAMG at the same iteration counts).  Newton is inexact (Eisenstat-Walker forcing, -snes_ksp_ew), so the
 * early steps far from the solution take few Krylov iterations.  Defaults go into the options database only where the user set nothing, so
 * -fieldsplit_0_pc_type gamg, -ksp_monitor, ... still work. */
#include "nsimpl.h"

static PetscErrorCode default_option(const char *name, const char *value)
{
  PetscBool set;
  PetscFunctionBegin;
  PetscCall(PetscOptionsHasName(NULL, NULL, name, &set));
  if (!set) PetscCall(PetscOptionsSetValue(NULL, name, value));
  PetscFunctionReturn(0);
}

/* -(mu + gamma)^{-1} M_p on the pressure unknowns (numbered by vertex) */
static PetscErrorCode schur_pre(LmNS ns, Mat *Sp)
{
  LmP2Mesh *m    = &ns->m;
  PetscInt  nloc = ns->vrange[ns->rank + 1] - ns->vrange[ns->rank];
  double    s    = -1.0 / (ns->mu + ns->gamma);

  PetscFunctionBegin;
  PetscCall(MatCreateAIJ(ns->comm, nloc, nloc, m->nv, m->nv, 40, NULL, 40, NULL, Sp));
  PetscCall(MatSetOption(*Sp, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE));
  for (PetscInt it = ns->tstart; it < ns->tend; it++) {
    const LmInt t = ns->tperm[it];
    double      X[4][3], g[4][3], vol, M[16];
    PetscInt    idx[4];
    for (int k = 0; k < 4; k++) {
      idx[k] = m->tv[4 * t + k];
      for (int d = 0; d < 3; d++) X[k][d] = m->x[3 * idx[k] + d];
    }
    vol = PetscAbsReal(LmTetGeometry(X, g)) / 6;
    for (int i = 0; i < 4; i++)
      for (int j = 0; j < 4; j++) M[4 * i + j] = s * vol / 20 * (i == j ? 2 : 1);
    PetscCall(MatSetValues(*Sp, 4, idx, 4, idx, M, ADD_VALUES));
  }
  PetscCall(MatAssemblyBegin(*Sp, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(*Sp, MAT_FINAL_ASSEMBLY));
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSSetUpSolver(LmNS ns)
{
  KSP ksp;
  PC  pc;
  IS  isu, isp;
  Mat Sp;

  PetscFunctionBegin;
  PetscCall(SNESGetKSP(ns->snes, &ksp));
  PetscCall(KSPGetPC(ksp, &pc));
  if (ns->direct) {
    PetscCall(KSPSetType(ksp, KSPPREONLY));
    PetscCall(PCSetType(pc, PCLU));
    PetscCall(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
    PetscFunctionReturn(0);
  }
  {
    const PetscInt nu = 3 * ((ns->vrange[ns->rank + 1] - ns->vrange[ns->rank]) + (ns->erange[ns->rank + 1] - ns->erange[ns->rank]));
    PetscCall(ISCreateStride(ns->comm, nu, ns->rstart, 1, &isu));
    PetscCall(ISCreateStride(ns->comm, ns->rend - ns->rstart - nu, ns->rstart + nu, 1, &isp));
    PetscCall(ISSetBlockSize(isu, 3));
  }
  PetscCall(KSPSetType(ksp, KSPFGMRES));
  PetscCall(KSPGMRESSetRestart(ksp, 200));
  PetscCall(KSPSetTolerances(ksp, 1e-8, PETSC_DEFAULT, PETSC_DEFAULT, 1000));
  PetscCall(PCSetType(pc, PCFIELDSPLIT));
  PetscCall(PCFieldSplitSetIS(pc, "0", isu));
  PetscCall(PCFieldSplitSetIS(pc, "1", isp));
  PetscCall(PCFieldSplitSetType(pc, PC_COMPOSITE_SCHUR));
  PetscCall(PCFieldSplitSetSchurFactType(pc, PC_FIELDSPLIT_SCHUR_FACT_UPPER));
  PetscCall(schur_pre(ns, &Sp));
  PetscCall(PCFieldSplitSetSchurPre(pc, PC_FIELDSPLIT_SCHUR_PRE_USER, Sp));
  PetscCall(MatDestroy(&Sp));
  PetscCall(ISDestroy(&isu));
  PetscCall(ISDestroy(&isp));
  PetscCall(default_option("-fieldsplit_0_ksp_type", "gmres"));
  PetscCall(default_option("-fieldsplit_0_ksp_max_it", "5"));
  PetscCall(default_option("-fieldsplit_0_ksp_rtol", "1e-2"));
  PetscCall(default_option("-fieldsplit_0_pc_type", "gamg"));
  PetscCall(default_option("-snes_ksp_ew", "1"));
  PetscCall(default_option("-fieldsplit_1_ksp_type", "preonly"));
  PetscCall(default_option("-fieldsplit_1_pc_type", "jacobi"));
  PetscFunctionReturn(0);
}
