/* Multiplicative vertex-star Schwarz smoother (PC type "lmstar") for the P2 velocity block.
 *
 * A patch is the star of a vertex v: the 3 velocity dofs of v and of every edge incident to v, i.e. the dofs whose
 * basis functions vanish outside the tets around v (Schoeberl, Numer. Math. 84 (1999) 97-119; Farrell, Mitchell &
 * Wechsung, SIAM J. Sci. Comput. 41 (2019) A3073, "star" relaxation).  Such a patch holds the locally supported
 * fields in the kernel of a grad-div term, which a point smoother cannot correct.  One application is a sweep of
 * the successive subspace corrections
 *
 *     x_I <- x_I + A_II^-1 (b - A x)_I,    I = the dofs of patch i, i = 1, 2, ...,
 *
 * from x = 0, with A_II the dense principal block of the patch, LU-factorised (LAPACK getrf) at set-up, the patches
 * in vertex order (-PREFIX_pc_lmstar_sweep forward, the default), reversed (backward) or both (symmetric).  Measured
 * on the coarse pipe with -ns_graddiv weak (docs/solver.md, session 10): forward 3.4 FGMRES iterations per Newton
 * step, symmetric 6.1; a sweep ordered by the distance from the inlet along mesh edges (downwind, as for a
 * convection-dominated Gauss-Seidel) was worse too (7.4), and did not help on the aortic arch, so it was dropped.
 *
 * In parallel each rank sweeps over the stars that hold one of its dofs, restricted to its own dofs, with its
 * diagonal block (couplings to other ranks ignored): multiplicative within a rank, additive across ranks.
 *
 * This is what PCASM with -pc_asm_local_type multiplicative and one subdomain per vertex computes, without one
 * KSP, one sub-matrix and two scatters per vertex: the sweep reads the rows of the patch straight from the CSR
 * arrays of the matrix (session 9 measured PCASM at about 40 CPU s per velocity solve on the 353k-unknown pipe).
 *
 * Use: -fieldsplit_0_p2mg_mg_levels_pc_type lmstar (the PC finds the patches on the near null space of its
 * matrix, as lmp2mg does); options -fieldsplit_0_p2mg_mg_levels_pc_lmstar_sweep forward|backward|symmetric. */
#include "nsimpl.h"
#include <petsc/private/pcimpl.h>
#include <petscblaslapack.h>

typedef enum { STAR_FORWARD, STAR_BACKWARD, STAR_SYMMETRIC } StarSweep;
static const char *const StarSweeps[] = {"forward", "backward", "symmetric", "StarSweep", "STAR_", NULL};

typedef struct {
  const LmStarPatches *sp;
  PetscInt      n;      /* patches kept (non-empty after dropping other ranks' dofs) */
  PetscInt     *pid;    /* patch -> its index in sp (for the error message) */
  PetscInt     *off;    /* n+1: offsets of the local dofs (local row numbers) */
  PetscInt     *dof;
  PetscInt     *luoff;  /* n+1: offsets of the LU factors (k^2 each) */
  PetscScalar  *lu;
  PetscBLASInt *piv;
  PetscScalar  *work;
  PetscInt      kmax;
  PetscInt      nnz;    /* matrix entries in the rows of all patches (one sweep reads them once) */
  StarSweep     sweep;
  Mat           Ad;     /* the local diagonal block (a reference) */
} PC_Star;

/* the local (diagonal-block) CSR matrix of A */
static PetscErrorCode star_local_matrix(Mat A, Mat *Ad)
{
  PetscBool mpi;

  PetscFunctionBegin;
  PetscCall(PetscObjectBaseTypeCompare((PetscObject)A, MATMPIAIJ, &mpi));
  if (mpi) PetscCall(MatMPIAIJGetSeqAIJ(A, Ad, NULL, NULL));
  else {
    PetscBool seq;
    PetscCall(PetscObjectBaseTypeCompare((PetscObject)A, MATSEQAIJ, &seq));
    PetscCheck(seq, PetscObjectComm((PetscObject)A), PETSC_ERR_SUP, "PC lmstar: the matrix must be AIJ (it is %s)", ((PetscObject)A)->type_name);
    *Ad = A;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode PCSetUp_Star(PC pc)
{
  PC_Star           *s = (PC_Star *)pc->data;
  Mat                A = pc->pmat, Ad;
  PetscInt           rstart, rend, nloc, nrow;
  const PetscInt    *ia, *ja;
  const PetscScalar *aa;
  PetscBool          done;
  PetscInt          *pos;

  PetscFunctionBegin;
  if (!s->sp) {
    MatNullSpace   nsp;
    PetscContainer cont = NULL;
    PetscCall(MatGetNearNullSpace(A, &nsp));
    if (nsp) PetscCall(PetscObjectQuery((PetscObject)nsp, "lumen_stars", (PetscObject *)&cont));
    PetscCheck(cont, PetscObjectComm((PetscObject)pc), PETSC_ERR_ARG_WRONG, "PC lmstar: the matrix has no lumen vertex-star data (use it only on lumen's velocity split, e.g. -fieldsplit_0_p2mg_mg_levels_pc_type lmstar)");
    PetscCall(PetscContainerGetPointer(cont, (void **)&s->sp));
  }
  PetscCall(MatGetOwnershipRange(A, &rstart, &rend));
  nloc = rend - rstart;
  PetscCall(star_local_matrix(A, &Ad));
  if (!s->off) {
    const LmStarPatches *sp = s->sp;
    PetscInt             nd = 0, nlu = 0;
    PetscCall(PetscMalloc1(sp->n + 1, &s->off));
    PetscCall(PetscMalloc1(sp->n, &s->pid));
    PetscCall(PetscMalloc1(sp->off[sp->n], &s->dof));
    PetscCall(PetscMalloc1(sp->n + 1, &s->luoff));
    s->off[0] = s->luoff[0] = 0;
    s->n = 0;
    s->kmax = 0;
    for (PetscInt i = 0; i < sp->n; i++) {
      PetscInt k = 0;
      for (PetscInt j = sp->off[i]; j < sp->off[i + 1]; j++)
        if (sp->idx[j] >= rstart && sp->idx[j] < rend) s->dof[nd + k++] = sp->idx[j] - rstart;
      if (!k) continue;
      s->pid[s->n] = i;
      nd += k;
      nlu += k * k;
      s->kmax = PetscMax(s->kmax, k);
      s->off[++s->n] = nd;
      s->luoff[s->n] = nlu;
    }
    PetscCall(PetscMalloc1(nlu, &s->lu));
    PetscCall(PetscMalloc1(nd, &s->piv));
    PetscCall(PetscMalloc1(s->kmax, &s->work));
  }
  /* factorise every patch block */
  PetscCall(MatGetRowIJ(Ad, 0, PETSC_FALSE, PETSC_FALSE, &nrow, &ia, &ja, &done));
  PetscCheck(done && nrow == nloc, PETSC_COMM_SELF, PETSC_ERR_PLIB, "PC lmstar: no CSR access to the local matrix");
  PetscCall(MatSeqAIJGetArrayRead(Ad, &aa));
  PetscCall(PetscMalloc1(nloc, &pos));
  for (PetscInt r = 0; r < nloc; r++) pos[r] = -1;
  s->nnz = 0;
  for (PetscInt q = 0; q < s->n; q++) {
    const PetscInt *d = s->dof + s->off[q];
    const PetscInt  k = s->off[q + 1] - s->off[q];
    PetscScalar    *B = s->lu + s->luoff[q];
    PetscBLASInt    bk, info;
    for (PetscInt a = 0; a < k; a++) {
      pos[d[a]] = a;
      s->nnz += ia[d[a] + 1] - ia[d[a]];
    }
    PetscCall(PetscArrayzero(B, k * k));
    for (PetscInt a = 0; a < k; a++) /* row a of the patch, column-major storage */
      for (PetscInt j = ia[d[a]]; j < ia[d[a] + 1]; j++)
        if (pos[ja[j]] >= 0) B[a + k * pos[ja[j]]] = aa[j];
    for (PetscInt a = 0; a < k; a++) pos[d[a]] = -1;
    PetscCall(PetscBLASIntCast(k, &bk));
    PetscCallBLAS("LAPACKgetrf", LAPACKgetrf_(&bk, &bk, B, &bk, s->piv + s->off[q], &info));
    PetscCheck(info == 0, PETSC_COMM_SELF, PETSC_ERR_MAT_LU_ZRPVT, "PC lmstar: the block of vertex star %" PetscInt_FMT " is singular (LAPACK getrf info %d)", s->pid[q], (int)info);
  }
  PetscCall(PetscFree(pos));
  PetscCall(MatSeqAIJRestoreArrayRead(Ad, &aa));
  PetscCall(MatRestoreRowIJ(Ad, 0, PETSC_FALSE, PETSC_FALSE, &nrow, &ia, &ja, &done));
  s->Ad = Ad;
  PetscCall(PetscLogFlops(0.67 * (double)s->luoff[s->n] * s->kmax));
  PetscFunctionReturn(0);
}

/* one patch correction: x_I += A_II^-1 (b - A x)_I */
static inline PetscErrorCode star_correct(PC_Star *s, PetscInt q, const PetscInt *ia, const PetscInt *ja, const PetscScalar *aa, const PetscScalar *b, PetscScalar *x)
{
  const PetscInt *d = s->dof + s->off[q];
  const PetscInt  k = s->off[q + 1] - s->off[q];
  PetscScalar    *r = s->work;
  PetscBLASInt    bk, one = 1, info;

  PetscFunctionBegin;
  for (PetscInt a = 0; a < k; a++) {
    PetscScalar v = b[d[a]];
    for (PetscInt j = ia[d[a]]; j < ia[d[a] + 1]; j++) v -= aa[j] * x[ja[j]];
    r[a] = v;
  }
  PetscCall(PetscBLASIntCast(k, &bk));
  PetscCallBLAS("LAPACKgetrs", LAPACKgetrs_("N", &bk, &one, s->lu + s->luoff[q], &bk, s->piv + s->off[q], r, &bk, &info));
  for (PetscInt a = 0; a < k; a++) x[d[a]] += r[a];
  PetscFunctionReturn(0);
}

static PetscErrorCode PCApply_Star(PC pc, Vec bv, Vec xv)
{
  PC_Star           *s = (PC_Star *)pc->data;
  const PetscInt    *ia, *ja;
  const PetscScalar *aa, *b;
  PetscScalar       *x;
  PetscInt           nrow;
  PetscBool          done;

  PetscFunctionBegin;
  PetscCall(VecSet(xv, 0));
  PetscCall(MatGetRowIJ(s->Ad, 0, PETSC_FALSE, PETSC_FALSE, &nrow, &ia, &ja, &done));
  PetscCall(MatSeqAIJGetArrayRead(s->Ad, &aa));
  PetscCall(VecGetArrayRead(bv, &b));
  PetscCall(VecGetArray(xv, &x));
  if (s->sweep != STAR_BACKWARD)
    for (PetscInt q = 0; q < s->n; q++) PetscCall(star_correct(s, q, ia, ja, aa, b, x));
  if (s->sweep != STAR_FORWARD)
    for (PetscInt q = s->n - 1; q >= 0; q--) PetscCall(star_correct(s, q, ia, ja, aa, b, x));
  PetscCall(PetscLogFlops((s->sweep == STAR_SYMMETRIC ? 2.0 : 1.0) * (2.0 * s->nnz + 2.0 * (double)s->luoff[s->n])));
  PetscCall(VecRestoreArray(xv, &x));
  PetscCall(VecRestoreArrayRead(bv, &b));
  PetscCall(MatSeqAIJRestoreArrayRead(s->Ad, &aa));
  PetscCall(MatRestoreRowIJ(s->Ad, 0, PETSC_FALSE, PETSC_FALSE, &nrow, &ia, &ja, &done));
  PetscFunctionReturn(0);
}

static PetscErrorCode PCReset_Star(PC pc)
{
  PC_Star *s = (PC_Star *)pc->data;

  PetscFunctionBegin;
  PetscCall(PetscFree(s->pid));
  PetscCall(PetscFree(s->off));
  PetscCall(PetscFree(s->dof));
  PetscCall(PetscFree(s->luoff));
  PetscCall(PetscFree(s->lu));
  PetscCall(PetscFree(s->piv));
  PetscCall(PetscFree(s->work));
  s->sp = NULL;
  s->Ad = NULL;
  PetscFunctionReturn(0);
}

static PetscErrorCode PCDestroy_Star(PC pc)
{
  PetscFunctionBegin;
  PetscCall(PCReset_Star(pc));
  PetscCall(PetscFree(pc->data));
  PetscFunctionReturn(0);
}

static PetscErrorCode PCSetFromOptions_Star(PC pc, PetscOptionItems *PetscOptionsObject)
{
  PC_Star *s = (PC_Star *)pc->data;

  PetscFunctionBegin;
  PetscOptionsHeadBegin(PetscOptionsObject, "lumen vertex-star smoother");
  PetscCall(PetscOptionsEnum("-pc_lmstar_sweep", "order of the patch corrections: vertex order, reversed, or both", "PCLMSTAR", StarSweeps, (PetscEnum)s->sweep, (PetscEnum *)&s->sweep, NULL));
  PetscOptionsHeadEnd();
  PetscFunctionReturn(0);
}

static PetscErrorCode PCView_Star(PC pc, PetscViewer viewer)
{
  PC_Star *s = (PC_Star *)pc->data;

  PetscFunctionBegin;
  PetscCall(PetscViewerASCIIPrintf(viewer, "lumen multiplicative vertex-star smoother: %" PetscInt_FMT " local patches (at most %" PetscInt_FMT " dofs), sweep %s\n", s->n, s->kmax, StarSweeps[s->sweep]));
  PetscFunctionReturn(0);
}

static PetscErrorCode PCCreate_Star(PC pc)
{
  PC_Star *s;

  PetscFunctionBegin;
  PetscCall(PetscNew(&s));
  s->sweep                = STAR_FORWARD;
  pc->data                = s;
  pc->ops->setup          = PCSetUp_Star;
  pc->ops->apply          = PCApply_Star;
  pc->ops->reset          = PCReset_Star;
  pc->ops->destroy        = PCDestroy_Star;
  pc->ops->setfromoptions = PCSetFromOptions_Star;
  pc->ops->view           = PCView_Star;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSRegisterStarSmoother(void)
{
  PetscFunctionBegin;
  PetscCall(PCRegister("lmstar", PCCreate_Star));
  PetscFunctionReturn(0);
}
