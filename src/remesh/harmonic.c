/* Discrete harmonic map of a disc-like patch onto the unit disc (paper eqs. 2, 4, 6): minimise the
 * Dirichlet energy int |grad u|^2 / 2 with the cotangent stiffness matrix, the longest boundary loop
 * mapped by arc length onto the unit circle (eq. 6), other loops free (natural Neumann conditions).
 * With positive weights (each triangle's cotangent floored at LM_POSITIVE_COT_MIN) or uniform
 * ones (Tutte's barycentric map) every interior vertex is a convex combination of its neighbours, so the
 * map is one-to-one for the convex (circle) boundary (Floater, "Parametrization and smooth approximation
 * of surface triangulations", CAGD 1997): the fall-backs used when the cotangent map folds (positive
 * weights first: they equal the cotangent ones away from obtuse angles).  Solved with PETSc KSP,
 * prefix remesh_ (or CHOLMOD directly). */
#include "remeshimpl.h"
#include "predicates.h"
#include <math.h>

PetscErrorCode LmRemeshSolve(Mat A, LmInt nrhs, Vec *b, Vec *x, PetscBool spd)
{
  KSP                ksp;
  PC                 pc;
  KSPConvergedReason reason;

  PetscFunctionBegin;
  PetscCall(KSPCreate(PETSC_COMM_SELF, &ksp));
  PetscCall(KSPSetOptionsPrefix(ksp, "remesh_"));
  PetscCall(KSPSetOperators(ksp, A, A));
  PetscCall(KSPGetPC(ksp, &pc));
  /* default: a sparse direct Cholesky (CHOLMOD) -- the paper's TAUCS choice; -remesh_ksp_type cg
     -remesh_pc_type gamg selects the iterative solve */
  PetscCall(KSPSetType(ksp, KSPPREONLY));
  PetscCall(PCSetType(pc, spd ? PCCHOLESKY : PCLU));
#if defined(PETSC_HAVE_SUITESPARSE)
  PetscCall(PCFactorSetMatSolverType(pc, spd ? MATSOLVERCHOLMOD : MATSOLVERUMFPACK));
  { /* CHOLMOD's simplicial factorisation by default: the patches' planar-graph factors have small
       supernodes, and the supernodal one through the reference BLAS costs 1.5x more (arch phantom,
       57 patches: maps 0.42 -> 0.27 s CPU); -remesh_mat_cholmod_factor AUTO|SUPERNODAL overrides */
    PetscBool set;
    PetscCall(PetscOptionsHasName(NULL, "remesh_", "-mat_cholmod_factor", &set));
    if (!set) PetscCall(PetscOptionsSetValue(NULL, "-remesh_mat_cholmod_factor", "SIMPLICIAL"));
  }
#endif
  PetscCall(KSPSetTolerances(ksp, 1e-10, 1e-14, PETSC_DEFAULT, 2000));
  PetscCall(KSPSetFromOptions(ksp));
  for (LmInt c = 0; c < nrhs; c++) { /* one factorisation for every right-hand side */
    PetscCall(KSPSolve(ksp, b[c], x[c]));
    PetscCall(KSPGetConvergedReason(ksp, &reason));
    if (reason < 0) break;
  }
  PetscCall(KSPDestroy(&ksp));
  PetscCheck(reason >= 0, PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED, "remesh: parametrization solve failed (%s)", KSPConvergedReasons[reason]);
  PetscFunctionReturn(0);
}

PetscErrorCode LmHarmonicMap(const LmPatch *p, LmMapWeights w, LmMapSolver solver, double *uv)
{
  PetscBool uniform = w == LM_WEIGHTS_UNIFORM, positive = w == LM_WEIGHTS_POSITIVE;
  LmInt   *dof, ndof = 0, outer = -1;
  double   best = -1, *fix;
  Mat      A;
  Vec      b[2];

  PetscFunctionBegin;
  PetscCheck(p->nloops > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "harmonic map: patch has no boundary loop");
  for (LmInt l = 0; l < p->nloops; l++) {
    double len = 0;
    for (LmInt i = p->loopstart[l]; i < p->loopstart[l + 1]; i++) {
      LmInt a = p->loopv[i], c = p->loopv[i + 1 < p->loopstart[l + 1] ? i + 1 : p->loopstart[l]];
      len += LmDist3(p->xyz + 3 * a, p->xyz + 3 * c);
    }
    if (len > best) {
      best  = len;
      outer = l;
    }
  }
  PetscCall(PetscMalloc1((size_t)p->nv + 1, &dof));
  PetscCall(PetscCalloc1(2 * (size_t)p->nv + 1, &fix));
  for (LmInt v = 0; v < p->nv; v++) dof[v] = 0;
  {
    double s = 0;
    for (LmInt i = p->loopstart[outer]; i < p->loopstart[outer + 1]; i++) {
      LmInt a = p->loopv[i], c = p->loopv[i + 1 < p->loopstart[outer + 1] ? i + 1 : p->loopstart[outer]];
      double th = 2 * PETSC_PI * s / best; /* eq. (6) */
      dof[a]       = -1;
      fix[2 * a]     = cos(th);
      fix[2 * a + 1] = sin(th);
      s += LmDist3(p->xyz + 3 * a, p->xyz + 3 * c);
    }
  }
  for (LmInt v = 0; v < p->nv; v++)
    if (dof[v] == 0) dof[v] = ndof++;
  if (ndof > 0 && solver == LM_MAP_SOLVER_CHOLMOD) { /* one factorisation, both coordinates */
    LmTriplets T;
    double    *rhs, *xs;
    PetscCall(PetscMalloc2(2 * (size_t)ndof, &rhs, 2 * (size_t)ndof, &xs));
    PetscCall(LmCotmatrixTriplets(p, dof, ndof, PETSC_FALSE, positive, uniform, 2, fix, &T, rhs));
    PetscCall(LmSparseCholeskySolve(&T, 2, rhs, xs));
    PetscCall(LmTripletsFree(&T));
    for (LmInt v = 0; v < p->nv; v++)
      if (dof[v] >= 0)
        for (int c = 0; c < 2; c++) fix[2 * v + c] = xs[c * ndof + dof[v]];
    PetscCall(PetscFree2(rhs, xs));
  } else if (ndof > 0) { /* one matrix and one factorisation, both coordinates */
    Vec xx[2];
    PetscCall(LmCotmatrixAssemble(p, dof, ndof, PETSC_FALSE, positive, uniform, 2, fix, &A, b));
    PetscCall(VecDuplicate(b[0], &xx[0]));
    PetscCall(VecDuplicate(b[0], &xx[1]));
    PetscCall(LmRemeshSolve(A, 2, b, xx, PETSC_TRUE));
    for (int c = 0; c < 2; c++) {
      const PetscScalar *xa;
      PetscCall(VecGetArrayRead(xx[c], &xa));
      for (LmInt v = 0; v < p->nv; v++)
        if (dof[v] >= 0) fix[2 * v + c] = xa[dof[v]];
      PetscCall(VecRestoreArrayRead(xx[c], &xa));
      PetscCall(VecDestroy(&b[c]));
      PetscCall(VecDestroy(&xx[c]));
    }
    PetscCall(MatDestroy(&A));
  }
  PetscCall(PetscArraycpy(uv, fix, 2 * p->nv));
  PetscCall(PetscFree(fix));
  PetscCall(PetscFree(dof));
  PetscFunctionReturn(0);
}

PetscErrorCode LmMapCheck(const LmPatch *p, double *uv, LmInt *nfolded, double *distortion)
{
  double area = 0, rmin = PETSC_MAX_REAL, rmax = 0;
  LmInt  nf   = 0;

  PetscFunctionBegin;
  for (LmInt t = 0; t < p->ntri; t++) {
    const LmInt *v = p->tri + 3 * t;
    double       a = uv[2 * v[0]], b = uv[2 * v[0] + 1];
    area += 0.5 * ((uv[2 * v[1]] - a) * (uv[2 * v[2] + 1] - b) - (uv[2 * v[2]] - a) * (uv[2 * v[1] + 1] - b));
  }
  if (area < 0)
    for (LmInt v = 0; v < p->nv; v++) uv[2 * v + 1] = -uv[2 * v + 1];
  for (LmInt t = 0; t < p->ntri; t++) {
    const LmInt *v = p->tri + 3 * t;
    double       o = LmOrient2d(uv + 2 * v[0], uv + 2 * v[1], uv + 2 * v[2]);
    double       e1[3], e2[3], c[3];
    LmSub3(p->xyz + 3 * v[1], p->xyz + 3 * v[0], e1);
    LmSub3(p->xyz + 3 * v[2], p->xyz + 3 * v[0], e2);
    LmCross3(e1, e2, c);
    double a3 = LmNorm3(c);
    if (!(a3 > 0)) continue; /* degenerate input triangle: no constraint */
    if (o <= 0) {
      nf++;
      continue;
    }
    double r = a3 / o;
    rmin     = PetscMin(rmin, r);
    rmax     = PetscMax(rmax, r);
  }
  *nfolded = nf;
  if (distortion) *distortion = rmax > 0 && rmin < PETSC_MAX_REAL ? rmax / rmin : PETSC_MAX_REAL;
  PetscFunctionReturn(0);
}
