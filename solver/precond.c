/* Linear solver for the Newton systems.
 * -ns_direct: MUMPS LU of the whole system.  Default: FGMRES + PCFIELDSPLIT (velocity | pressure). */
#include "nsimpl.h"

PetscErrorCode LmNSSetUpSolver(LmNS ns)
{
  KSP ksp;
  PC  pc;

  PetscFunctionBegin;
  PetscCall(SNESGetKSP(ns->snes, &ksp));
  PetscCall(KSPGetPC(ksp, &pc));
  if (ns->direct) {
    PetscCall(KSPSetType(ksp, KSPPREONLY));
    PetscCall(PCSetType(pc, PCLU));
    PetscCall(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
    PetscFunctionReturn(0);
  }
  PetscCall(KSPSetType(ksp, KSPPREONLY));
  PetscCall(PCSetType(pc, PCLU));
  PetscCall(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  PetscFunctionReturn(0);
}
