/* Least-squares conformal map (Levy, Petitjean, Ray, Maillot, SIGGRAPH 2002; paper eqs. 3 and 5):
 * minimise int |n x grad u - grad v|^2 / 2, i.e. the system [A -C; -C^T A] (U V)^T = 0 with the
 * cotangent matrix A and the antisymmetric coupling C_kj = int n . (grad phi_k x grad phi_j),
 * two boundary vertices pinned (the two farthest apart, as the paper advises), free boundary.
 * The reduced matrix is symmetric positive definite: solved by Cholesky (or -remesh_ksp_type cg). */
#include "remeshimpl.h"
#include <math.h>

PetscErrorCode LmLSCMMap(const LmPatch *p, LmMapSolver solver, double *uv)
{
  LmInt  *dof, ndof = 0, pa, pb, nb;
  double *fix, d = 0;
  Mat     A;
  Vec     b, x;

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
  if (solver == LM_MAP_SOLVER_CHOLMOD) {
    LmTriplets T;
    double    *rhs, *xs;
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
  PetscCall(LmCotmatrixAssemble(p, dof, ndof, PETSC_TRUE, PETSC_FALSE, PETSC_FALSE, fix, &A, &b));
  PetscCall(VecDuplicate(b, &x));
  PetscCall(LmRemeshSolve(A, b, x, PETSC_TRUE));
  {
    const PetscScalar *xa;
    PetscCall(VecGetArrayRead(x, &xa));
    for (LmInt v = 0; v < p->nv; v++)
      if (dof[v] >= 0) {
        fix[2 * v]     = xa[2 * dof[v]];
        fix[2 * v + 1] = xa[2 * dof[v] + 1];
      }
    PetscCall(VecRestoreArrayRead(x, &xa));
  }
  PetscCall(PetscArraycpy(uv, fix, 2 * p->nv));
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&b));
  PetscCall(MatDestroy(&A));
  PetscCall(PetscFree(fix));
  PetscCall(PetscFree(dof));
  PetscFunctionReturn(0);
}
