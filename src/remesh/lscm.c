/* Least-squares conformal map (Levy, Petitjean, Ray, Maillot, SIGGRAPH 2002; paper eqs. 3 and 5):
 * minimise int |n x grad u - grad v|^2 / 2, i.e. the system [A -C; -C^T A] (U V)^T = 0 with the
 * cotangent matrix A and the antisymmetric coupling C_kj = int n . (grad phi_k x grad phi_j),
 * two boundary vertices pinned (the two farthest apart, as the paper advises), free boundary.
 * The reduced matrix is symmetric positive definite: solved by Cholesky (or -remesh_ksp_type cg). */
#include "remeshimpl.h"
#include <math.h>

/* the pinned pair, the unknowns and the pinned values: dof (nv), fix (2 nv + 2) */
static PetscErrorCode lscm_dofs(const LmPatch *p, LmInt **dof_out, LmInt *ndof_out, double **fix_out)
{
  LmInt  *dof, ndof = 0, pa, pb, nb;
  double *fix, d = 0;

  PetscFunctionBegin;
  PetscCheck(p->nloops > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "conformal map: patch has no boundary loop");
  nb = p->loopstart[p->nloops];
  /* farthest pair of boundary vertices: two sweeps (exact for a convex loop, close otherwise) */
  pa = p->loopv[0];
  pb = pa;
  for (int sweep = 0; sweep < 3; sweep++) {
    LmInt  far = pa;
    double dm  = -1;
    for (LmInt i = 0; i < nb; i++) {
      double di = LmDist3(p->xyz + 3 * pa, p->xyz + 3 * p->loopv[i]);
      if (di > dm) {
        dm  = di;
        far = p->loopv[i];
      }
    }
    pb = pa;
    pa = far;
    d  = dm;
  }
  PetscCheck(pa != pb && d > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "conformal map: boundary has no two distinct points");
  PetscCall(PetscMalloc1((size_t)p->nv + 1, &dof));
  PetscCall(PetscCalloc1(2 * (size_t)p->nv + 2, &fix));
  for (LmInt v = 0; v < p->nv; v++) dof[v] = (v == pa || v == pb) ? -1 : ndof++;
  fix[2 * pb] = d; /* pa at (0,0), pb at (d,0): uv in the units of the surface */
  *dof_out = dof, *ndof_out = ndof, *fix_out = fix;
  PetscFunctionReturn(0);
}

PetscErrorCode LmLSCMPrepare(const LmPatch *p, LmLSCMSystem *S)
{
  PetscFunctionBegin;
  PetscCall(PetscMemzero(S, sizeof(*S)));
  PetscCall(lscm_dofs(p, &S->dof, &S->ndof, &S->fix));
  PetscCall(PetscMalloc1(2 * (size_t)S->ndof + 1, &S->rhs));
  PetscCall(LmCotmatrixCSR(p, S->dof, S->ndof, PETSC_TRUE, PETSC_FALSE, PETSC_FALSE, 1, S->fix, &S->M, S->rhs));
  PetscFunctionReturn(0);
}

PetscErrorCode LmLSCMSolve(const LmPatch *p, LmLSCMSystem *S, double *uv)
{
  Mat A;
  Vec b, x;

  PetscFunctionBegin;
  PetscCall(LmCotmatrixMat(&S->M, &A));
  PetscCall(LmCotmatrixVec(2 * S->ndof, S->rhs, &b));
  PetscCall(LmCSRFree(&S->M));
  PetscCall(PetscFree(S->rhs));
  PetscCall(VecDuplicate(b, &x));
  PetscCall(LmRemeshSolve(A, 1, &b, &x, PETSC_TRUE));
  {
    const PetscScalar *xa;
    PetscCall(VecGetArrayRead(x, &xa));
    for (LmInt v = 0; v < p->nv; v++)
      if (S->dof[v] >= 0) {
        S->fix[2 * v]     = xa[2 * S->dof[v]];
        S->fix[2 * v + 1] = xa[2 * S->dof[v] + 1];
      }
    PetscCall(VecRestoreArrayRead(x, &xa));
  }
  PetscCall(PetscArraycpy(uv, S->fix, 2 * p->nv));
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&b));
  PetscCall(MatDestroy(&A));
  PetscCall(PetscFree(S->fix));
  PetscCall(PetscFree(S->dof));
  PetscFunctionReturn(0);
}

PetscErrorCode LmLSCMMap(const LmPatch *p, LmMapSolver solver, double *uv)
{
  PetscFunctionBegin;
  if (solver == LM_MAP_SOLVER_CHOLMOD) {
    LmInt     *dof, ndof;
    double    *fix, *rhs, *xs;
    LmTriplets T;
    PetscCall(lscm_dofs(p, &dof, &ndof, &fix));
    PetscCall(PetscMalloc2(2 * (size_t)ndof + 1, &rhs, 2 * (size_t)ndof + 1, &xs));
    PetscCall(LmCotmatrixTriplets(p, dof, ndof, PETSC_TRUE, PETSC_FALSE, PETSC_FALSE, 1, fix, &T, rhs));
    PetscCall(LmSparseCholeskySolve(&T, 1, rhs, xs));
    PetscCall(LmTripletsFree(&T));
    for (LmInt v = 0; v < p->nv; v++)
      if (dof[v] >= 0) {
        fix[2 * v]     = xs[2 * dof[v]];
        fix[2 * v + 1] = xs[2 * dof[v] + 1];
      }
    PetscCall(PetscArraycpy(uv, fix, 2 * p->nv));
    PetscCall(PetscFree2(rhs, xs));
    PetscCall(PetscFree(fix));
    PetscCall(PetscFree(dof));
    PetscFunctionReturn(0);
  }
  {
    LmLSCMSystem S;
    PetscCall(LmLSCMPrepare(p, &S));
    PetscCall(LmLSCMSolve(p, &S, uv));
  }
  PetscFunctionReturn(0);
}
