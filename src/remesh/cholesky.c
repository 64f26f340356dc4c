/* Direct sparse Cholesky solve of the map systems with CHOLMOD (Chen, Davis, Hager, Rajamanickam,
 * "Algorithm 887: CHOLMOD, supernodal sparse Cholesky factorization and update/downdate", ACM TOMS
 * 35(3), 2008), called directly rather than through PETSc's MATSOLVERCHOLMOD: the same library (PETSc is
 * linked against it), the same simplicial LDL^T factorisation and AMD ordering as the PETSc path's
 * defaults, but with a private cholmod_common per call and no PETSc object, so that patches can be
 * mapped in worker threads (this PETSc is built without PETSC_HAVE_THREADSAFETY).  The PETSc KSP path
 * stays available (-remesh_map_solver ksp, LmRemeshSolve) and is run on the main thread only. */
#include "remeshimpl.h"
#include <cholmod.h>

PetscErrorCode LmSparseCholeskySolve(const LmTriplets *T, LmInt nrhs, const double *b, double *x)
{
  cholmod_common  c;
  cholmod_triplet *ct = NULL;
  cholmod_sparse  *A  = NULL;
  cholmod_factor  *L  = NULL;
  cholmod_dense   *B  = NULL, *X = NULL;
  double          *diag;
  LmInt            n = T->n, nz = 0, nfix = 0;
  int              status;

  PetscFunctionBegin;
  if (n == 0) PetscFunctionReturn(0);
  PetscCall(PetscCalloc1((size_t)n, &diag));
  for (LmInt k = 0; k < T->nz; k++) {
    if (T->i[k] == T->j[k]) diag[T->i[k]] += T->v[k];
    nz += T->i[k] <= T->j[k];
  }
  for (LmInt k = 0; k < n; k++) nfix += !(PetscAbsReal(diag[k]) > 0);
  cholmod_start(&c);
  c.print             = 0; /* errors are reported through the status below */
  c.error_handler     = NULL;
  c.nmethods          = 1; /* AMD only: METIS's random generator is a global state */
  c.method[0].ordering = CHOLMOD_AMD;
  c.postorder         = 1;
  c.supernodal        = CHOLMOD_SIMPLICIAL; /* small supernodes of planar graphs (see LmRemeshSolve) */
  ct = cholmod_allocate_triplet((size_t)n, (size_t)n, (size_t)(nz + nfix) + 1, 1 /* upper part */, CHOLMOD_REAL, &c);
  if (ct) {
    int    *ti = (int *)ct->i, *tj = (int *)ct->j;
    double *tv = (double *)ct->x;
    size_t  m  = 0;
    for (LmInt k = 0; k < T->nz; k++)
      if (T->i[k] <= T->j[k]) ti[m] = (int)T->i[k], tj[m] = (int)T->j[k], tv[m++] = T->v[k];
    for (LmInt k = 0; k < n; k++) /* a row with no entry (degenerate triangles only): identity */
      if (!(PetscAbsReal(diag[k]) > 0)) ti[m] = tj[m] = (int)k, tv[m++] = 1.0;
    ct->nnz = m;
    A       = cholmod_triplet_to_sparse(ct, m, &c);
  }
  if (A) L = cholmod_analyze(A, &c);
  if (L) cholmod_factorize(A, L, &c);
  status = c.status;
  if (L && status == CHOLMOD_OK) {
    B = cholmod_allocate_dense((size_t)n, (size_t)nrhs, (size_t)n, CHOLMOD_REAL, &c);
    if (B) {
      double *bx = (double *)B->x;
      for (LmInt k = 0; k < n * nrhs; k++) bx[k] = b[k];
      X = cholmod_solve(CHOLMOD_A, L, B, &c);
    }
    if (X) {
      const double *xx = (const double *)X->x;
      for (LmInt k = 0; k < n * nrhs; k++) x[k] = xx[k];
    }
    status = c.status;
  }
  PetscBool ok = X && (status == CHOLMOD_OK) ? PETSC_TRUE : PETSC_FALSE;
  cholmod_free_dense(&X, &c);
  cholmod_free_dense(&B, &c);
  cholmod_free_factor(&L, &c);
  cholmod_free_sparse(&A, &c);
  cholmod_free_triplet(&ct, &c);
  cholmod_finish(&c);
  PetscCall(PetscFree(diag));
  PetscCheck(ok, PETSC_COMM_SELF, PETSC_ERR_LIB, "remesh: CHOLMOD factorisation of a %d x %d map matrix failed (status %d%s)", (int)n, (int)n, status, status == CHOLMOD_NOT_POSDEF ? ": not positive definite" : (status == CHOLMOD_OUT_OF_MEMORY ? ": out of memory" : ""));
  PetscFunctionReturn(0);
}
