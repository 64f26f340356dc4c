/* Two-level P2 -> P1 p-multigrid for the velocity block of the Navier-Stokes (Newton / Oseen) Jacobian, and the
 * near null space of that block.
 *
 * The velocity space is continuous P2 (3 components per vertex and per edge midpoint); the coarse space is
 * continuous P1 on the same tetrahedra (3 components per vertex).  The prolongation P is the natural embedding of
 * P1 into P2: a vertex dof is the coarse vertex value, an edge-midpoint dof the mean of the coarse values at the
 * edge's two end vertices, per component; the coarse space has the non-Dirichlet vertices only (P1 with homogeneous
 * wall / inlet values: an isolated identity row of a Dirichlet vertex would be a singleton aggregate that GAMG's
 * rigid-body tentative prolongator cannot handle), and rows of Dirichlet fine dofs are zero.  The coarse
 * operator is Galerkin, A_c = P^T A P (MatPtAP), solved by one AMG cycle (PCGAMG; with -ns_vel_nearnull the
 * rigid-body modes of the vertices as its near null space: measured, GAMG's SOR smoother then meets zero diagonals
 * of coarse levels where an aggregate is too small for the 3 rotations, so Jacobi/Chebyshev smoothing is needed); the fine level is smoothed by Richardson/SOR (default) or by an additive Schwarz
 * smoother whose subdomains are vertex stars (the dofs of a vertex and of the edges incident to it; Schoeberl's
 * patch smoother for grad-div-dominated operators: J. Schoeberl, Numer. Math. 84 (1999) 97-119; Farrell, Mitchell &
 * Wechsung, SIAM J. Sci. Comput. 41 (2019) A3073), chosen with -fieldsplit_0_p2mg_mg_levels_pc_type lmstar
 * (multiplicative, star_smoother.c) or asm (PETSc's additive or multiplicative Schwarz on the same subdomains).
 * This is the p-multigrid of Helenbrook, Mavriplis & Atkins (AIAA J. 41 (2003)) with an algebraic coarse solve.
 *
 * Use: -fieldsplit_0_pc_type lmp2mg (the PC type is registered by LmNSRegisterP2MG).  The PC finds its mesh data
 * (P, the coarse near null space, the vertex stars) composed on the near null space of its matrix, which
 * LmNSVelocityNearNullSpace builds and PCFIELDSPLIT attaches to the velocity block; options prefix of the inner
 * PCMG: -fieldsplit_0_p2mg_ (levels: -fieldsplit_0_p2mg_mg_levels_*, coarse: -fieldsplit_0_p2mg_mg_coarse_*). */
#include "nsimpl.h"
#include <petsc/private/pcimpl.h>
#include <stdlib.h>

typedef struct {
  Mat            P;    /* prolongation P1 -> P2 (velocity split numbering) */
  MatNullSpace   cnsp; /* rigid-body modes of the coarse (vertex) space */
  LmStarPatches *star; /* the vertex stars (owned by their own container, "lumen_stars") */
} P2MGData;

static PetscErrorCode p2mg_data_destroy(void *ctx)
{
  P2MGData *d = (P2MGData *)ctx;

  PetscFunctionBegin;
  PetscCall(MatDestroy(&d->P));
  PetscCall(MatNullSpaceDestroy(&d->cnsp));
  PetscCall(PetscFree(d));
  PetscFunctionReturn(0);
}

static PetscErrorCode star_data_destroy(void *ctx)
{
  LmStarPatches *sp = (LmStarPatches *)ctx;

  PetscFunctionBegin;
  PetscCall(PetscFree(sp->off));
  PetscCall(PetscFree(sp->idx));
  PetscCall(PetscFree(sp));
  PetscFunctionReturn(0);
}

/* the rigid-body modes (3 translations, 3 rotations) of n points with coordinates xyz (owned, 3 per point) as a
   near null space on a vector of local size 3n (block size 3) */
static PetscErrorCode rigid_nsp(MPI_Comm comm, PetscInt n, const double *xyz, MatNullSpace *nsp)
{
  Vec          c;
  PetscScalar *a;

  PetscFunctionBegin;
  PetscCall(VecCreate(comm, &c));
  PetscCall(VecSetSizes(c, 3 * n, PETSC_DECIDE));
  PetscCall(VecSetBlockSize(c, 3));
  PetscCall(VecSetFromOptions(c));
  PetscCall(VecGetArray(c, &a));
  for (PetscInt i = 0; i < 3 * n; i++) a[i] = xyz[i];
  PetscCall(VecRestoreArray(c, &a));
  PetscCall(MatNullSpaceCreateRigidBody(c, nsp));
  PetscCall(VecDestroy(&c));
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSVelocityNearNullSpace(LmNS ns, MatNullSpace *nsp)
{
  const LmP2Mesh  *m   = &ns->m;
  const PetscMPIInt r  = ns->rank;
  const PetscInt   v0 = ns->vrange[r], v1 = ns->vrange[r + 1], e0 = ns->erange[r], e1 = ns->erange[r + 1];
  const PetscInt   nvr = v1 - v0, ner = e1 - e0, nu = 3 * (nvr + ner);
  PetscInt         vstart = 0; /* first velocity-split index of this rank */
  double          *xyz;
  PetscInt        *cnum, nc = 0, cstart = 0, ncl;
  P2MGData        *d;
  PetscContainer   cont;

  PetscFunctionBegin;
  for (PetscMPIInt q = 0; q < r; q++) vstart += 3 * ((ns->vrange[q + 1] - ns->vrange[q]) + (ns->erange[q + 1] - ns->erange[q]));
  /* fine near null space: the rigid-body modes of the owned P2 nodes, in split order (vertices, then edges) */
  PetscCall(PetscMalloc1(nu, &xyz));
  for (PetscInt v = v0; v < v1; v++)
    for (int c = 0; c < 3; c++) xyz[3 * (v - v0) + c] = m->x[3 * v + c];
  for (PetscInt e = e0; e < e1; e++)
    for (int c = 0; c < 3; c++) xyz[3 * nvr + 3 * (e - e0) + c] = m->x[3 * (m->nv + e) + c];
  PetscCall(rigid_nsp(ns->comm, nvr + ner, xyz, nsp));
  PetscCall(PetscNew(&d));
  /* coarse space: the non-Dirichlet vertices (numbered in vertex order, so each rank's are contiguous) */
  PetscCall(PetscMalloc1(m->nv, &cnum));
  for (PetscInt v = 0; v < m->nv; v++) {
    if (v == v0) cstart = nc;
    cnum[v] = ns->isdir[v] ? -1 : nc++;
    if (v >= v0 && v < v1 && cnum[v] >= 0)
      for (int c = 0; c < 3; c++) xyz[3 * (cnum[v] - cstart) + c] = m->x[3 * v + c];
  }
  ncl = 0;
  for (PetscInt v = v0; v < v1; v++) ncl += cnum[v] >= 0;
  if (ns->vel_nearnull) PetscCall(rigid_nsp(ns->comm, ncl, xyz, &d->cnsp));
  PetscCall(PetscFree(xyz));
  /* prolongation: vertex rows identity, edge-midpoint rows 1/2 at both end vertices (zero rows / entries at
     Dirichlet dofs, see the file comment) */
  PetscCall(MatCreateAIJ(ns->comm, nu, 3 * ncl, PETSC_DETERMINE, 3 * nc, 2, NULL, 2, NULL, &d->P));
  PetscCall(MatSetBlockSizes(d->P, 3, 3));
  for (PetscInt v = v0; v < v1; v++)
    for (int c = 0; c < 3; c++) {
      const PetscInt    row = vstart + 3 * (v - v0) + c, col = 3 * cnum[v] + c;
      if (cnum[v] < 0) continue;
      const PetscScalar one = 1;
      PetscCall(MatSetValues(d->P, 1, &row, 1, &col, &one, INSERT_VALUES));
    }
  for (PetscInt e = e0; e < e1; e++) {
    if (ns->isdir[m->nv + e]) continue;
    for (int k = 0; k < 2; k++) {
      const PetscInt a = m->ev[2 * e + k];
      if (cnum[a] < 0) continue;
      for (int c = 0; c < 3; c++) {
        const PetscInt    row = vstart + 3 * nvr + 3 * (e - e0) + c, col = 3 * cnum[a] + c;
        const PetscScalar half = 0.5;
        PetscCall(MatSetValues(d->P, 1, &row, 1, &col, &half, INSERT_VALUES));
      }
    }
  }
  PetscCall(MatAssemblyBegin(d->P, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(d->P, MAT_FINAL_ASSEMBLY));
  PetscCall(PetscFree(cnum));
  /* vertex stars, restricted to the owned dofs: the vertex (if owned) and its owned incident edges, 3 dofs each, for
     every vertex whose star has an owned dof (in parallel an owned edge may have both end vertices on other ranks) */
  {
    LmStarPatches *sp;
    PetscInt      *cnt, *fill, ns_ = 0;
    PetscCall(PetscNew(&sp));
    PetscCall(PetscCalloc1(m->nv, &cnt));
    for (PetscInt v = v0; v < v1; v++) cnt[v] = 1;
    for (PetscInt e = e0; e < e1; e++)
      for (int k = 0; k < 2; k++) cnt[m->ev[2 * e + k]]++;
    for (PetscInt v = 0; v < m->nv; v++) ns_ += cnt[v] > 0;
    PetscCall(PetscMalloc1(ns_ + 1, &sp->off));
    PetscCall(PetscMalloc1(m->nv, &fill)); /* vertex -> its star (-1: none), then the fill position */
    sp->off[0] = 0;
    sp->n      = 0;
    for (PetscInt v = 0; v < m->nv; v++) {
      fill[v] = -1;
      if (!cnt[v]) continue;
      fill[v]            = sp->n;
      sp->off[sp->n + 1] = sp->off[sp->n] + 3 * cnt[v];
      sp->n++;
    }
    PetscCall(PetscMalloc1(sp->off[sp->n], &sp->idx));
    for (PetscInt v = 0; v < m->nv; v++)
      if (fill[v] >= 0) cnt[v] = sp->off[fill[v]];
    for (PetscInt v = v0; v < v1; v++)
      for (int c = 0; c < 3; c++) sp->idx[cnt[v]++] = vstart + 3 * (v - v0) + c;
    for (PetscInt e = e0; e < e1; e++)
      for (int k = 0; k < 2; k++) {
        const PetscInt a = m->ev[2 * e + k];
        for (int c = 0; c < 3; c++) sp->idx[cnt[a]++] = vstart + 3 * nvr + 3 * (e - e0) + c;
      }
    for (PetscInt i = 0; i < sp->n; i++) PetscCall(PetscSortInt(sp->off[i + 1] - sp->off[i], sp->idx + sp->off[i]));
    PetscCall(PetscFree(fill));
    PetscCall(PetscFree(cnt));
    d->star = sp;
    PetscCall(PetscContainerCreate(PETSC_COMM_SELF, &cont));
    PetscCall(PetscContainerSetPointer(cont, sp));
    PetscCall(PetscContainerSetUserDestroy(cont, star_data_destroy));
    PetscCall(PetscObjectCompose((PetscObject)*nsp, "lumen_stars", (PetscObject)cont));
    PetscCall(PetscContainerDestroy(&cont));
  }
  PetscCall(PetscContainerCreate(PETSC_COMM_SELF, &cont));
  PetscCall(PetscContainerSetPointer(cont, d));
  PetscCall(PetscContainerSetUserDestroy(cont, p2mg_data_destroy));
  PetscCall(PetscObjectCompose((PetscObject)*nsp, "lumen_p2mg", (PetscObject)cont));
  PetscCall(PetscContainerDestroy(&cont));
  PetscFunctionReturn(0);
}

/* ---- the PC ---- */
typedef struct {
  PC        mg;  /* the inner two-level PCMG */
  Mat       Ac;  /* Galerkin coarse operator */
  P2MGData *d;
} PC_P2MG;

static PetscErrorCode PCSetUp_P2MG(PC pc)
{
  PC_P2MG *s = (PC_P2MG *)pc->data;
  Mat      A = pc->pmat;

  PetscFunctionBegin;
  if (!s->d) {
    MatNullSpace   nsp;
    PetscContainer cont = NULL;
    PetscCall(MatGetNearNullSpace(A, &nsp));
    if (nsp) PetscCall(PetscObjectQuery((PetscObject)nsp, "lumen_p2mg", (PetscObject *)&cont));
    PetscCheck(cont, PetscObjectComm((PetscObject)pc), PETSC_ERR_ARG_WRONG, "PC lmp2mg: the matrix has no lumen P2 -> P1 data (use it only on lumen's velocity split, -fieldsplit_0_pc_type lmp2mg)");
    PetscCall(PetscContainerGetPointer(cont, (void **)&s->d));
  }
  if (!s->Ac) {
    PetscCall(MatPtAP(A, s->d->P, MAT_INITIAL_MATRIX, 2.0, &s->Ac));
    if (s->d->cnsp) PetscCall(MatSetNearNullSpace(s->Ac, s->d->cnsp));
  } else PetscCall(MatPtAP(A, s->d->P, MAT_REUSE_MATRIX, 2.0, &s->Ac));
  PetscCall(MatSetBlockSize(s->Ac, 3));
  if (!s->mg) {
    const char *prefix;
    KSP         kc, ks;
    PC          spc;
    PetscBool   asm_;
    PetscCall(PCCreate(PetscObjectComm((PetscObject)pc), &s->mg));
    PetscCall(PCGetOptionsPrefix(pc, &prefix));
    PetscCall(PCSetOptionsPrefix(s->mg, prefix));
    PetscCall(PCAppendOptionsPrefix(s->mg, "p2mg_"));
    PetscCall(PCSetType(s->mg, PCMG));
    PetscCall(PCMGSetLevels(s->mg, 2, NULL));
    PetscCall(PCMGSetType(s->mg, PC_MG_MULTIPLICATIVE));
    PetscCall(PCMGSetGalerkin(s->mg, PC_MG_GALERKIN_NONE));
    PetscCall(PCMGSetInterpolation(s->mg, 1, s->d->P));
    PetscCall(PCSetOperators(s->mg, pc->mat, A));
    PetscCall(PCMGGetCoarseSolve(s->mg, &kc));
    PetscCall(KSPSetOperators(kc, s->Ac, s->Ac));
    PetscCall(PCMGGetSmoother(s->mg, 1, &ks));
    PetscCall(KSPSetOperators(ks, pc->mat, A));
    PetscCall(PCSetFromOptions(s->mg));
    PetscCall(KSPSetFromOptions(kc));
    PetscCall(KSPSetFromOptions(ks));
    PetscCall(KSPGetPC(ks, &spc));
    PetscCall(PetscObjectTypeCompare((PetscObject)spc, PCASM, &asm_));
    if (asm_) {
      /* vertex-star subdomains (owned dofs), one per owned vertex */
      IS *is;
      const LmStarPatches *sp = s->d->star;
      PetscCall(PetscMalloc1(sp->n, &is));
      for (PetscInt i = 0; i < sp->n; i++) PetscCall(ISCreateGeneral(PETSC_COMM_SELF, sp->off[i + 1] - sp->off[i], sp->idx + sp->off[i], PETSC_COPY_VALUES, &is[i]));
      PetscCall(PCASMSetLocalSubdomains(spc, sp->n, is, NULL));
      PetscCall(PCASMSetOverlap(spc, 0));
      for (PetscInt i = 0; i < sp->n; i++) PetscCall(ISDestroy(&is[i]));
      PetscCall(PetscFree(is));
    }
  } else PetscCall(PCSetOperators(s->mg, pc->mat, A));
  PetscCall(PCSetUp(s->mg));
  PetscFunctionReturn(0);
}

static PetscErrorCode PCApply_P2MG(PC pc, Vec x, Vec y)
{
  PC_P2MG *s = (PC_P2MG *)pc->data;

  PetscFunctionBegin;
  PetscCall(PCApply(s->mg, x, y));
  PetscFunctionReturn(0);
}

static PetscErrorCode PCReset_P2MG(PC pc)
{
  PC_P2MG *s = (PC_P2MG *)pc->data;

  PetscFunctionBegin;
  PetscCall(PCDestroy(&s->mg));
  PetscCall(MatDestroy(&s->Ac));
  s->d = NULL;
  PetscFunctionReturn(0);
}

static PetscErrorCode PCDestroy_P2MG(PC pc)
{
  PetscFunctionBegin;
  PetscCall(PCReset_P2MG(pc));
  PetscCall(PetscFree(pc->data));
  PetscFunctionReturn(0);
}

static PetscErrorCode PCView_P2MG(PC pc, PetscViewer viewer)
{
  PC_P2MG *s = (PC_P2MG *)pc->data;

  PetscFunctionBegin;
  PetscCall(PetscViewerASCIIPrintf(viewer, "lumen P2 -> P1 two-level p-multigrid (Galerkin coarse operator)\n"));
  if (s->mg) {
    PetscCall(PetscViewerASCIIPushTab(viewer));
    PetscCall(PCView(s->mg, viewer));
    PetscCall(PetscViewerASCIIPopTab(viewer));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode PCCreate_P2MG(PC pc)
{
  PC_P2MG *s;

  PetscFunctionBegin;
  PetscCall(PetscNew(&s));
  pc->data         = s;
  pc->ops->setup   = PCSetUp_P2MG;
  pc->ops->apply   = PCApply_P2MG;
  pc->ops->reset   = PCReset_P2MG;
  pc->ops->destroy = PCDestroy_P2MG;
  pc->ops->view    = PCView_P2MG;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSRegisterP2MG(void)
{
  PetscFunctionBegin;
  PetscCall(PCRegister("lmp2mg", PCCreate_P2MG));
  PetscCall(LmNSRegisterStarSmoother());
  PetscFunctionReturn(0);
}
