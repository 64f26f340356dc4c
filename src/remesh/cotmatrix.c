/* Cotangent (P1 finite element) matrices of a surface patch: the stiffness A_kj = int grad phi_k .
 * grad phi_j ds and the conformal coupling C_kj = int n . (grad phi_k x grad phi_j) ds of eq. (5) in
 * the paper (Levy et al. LSCM, Pinkall-Polthier cotangent formula), plus the patch bookkeeping
 * (local numbering, boundary loops, Euler characteristic) the maps need. */
#include "remeshimpl.h"
#include <math.h>

int LmP1Gradients(const double *p0, const double *p1, const double *p2, double g[3][3], double *area, double n[3])
{
  const double *p[3] = {p0, p1, p2};
  double        e1[3], e2[3], c[3], a2;

  LmSub3(p1, p0, e1);
  LmSub3(p2, p0, e2);
  LmCross3(e1, e2, c);
  a2 = LmNorm3(c);
  double l2 = LmDot3(e1, e1) + LmDot3(e2, e2);
  if (!(a2 > 1e-14 * l2) || !(a2 > 0)) {
    *area = 0;
    return 0;
  }
  for (int i = 0; i < 3; i++) n[i] = c[i] / a2;
  *area = 0.5 * a2;
  for (int k = 0; k < 3; k++) {
    double e[3], r[3];
    LmSub3(p[(k + 2) % 3], p[(k + 1) % 3], e); /* edge opposite k, counter-clockwise */
    LmCross3(n, e, r);                          /* n x e points towards vertex k */
    for (int i = 0; i < 3; i++) g[k][i] = r[i] / a2;
  }
  return 1;
}

/* sort helper for edge keys */
typedef struct {
  int64_t key;
  LmInt   h;
} EdgeKey;
static int cmp_key(const void *a, const void *b)
{
  int64_t x = ((const EdgeKey *)a)->key, y = ((const EdgeKey *)b)->key;
  return x < y ? -1 : x > y;
}

PetscErrorCode LmPatchBuild(LmSurface s, LmInt ntri, const LmInt *gtri, LmPatch *p)
{
  LmInt   *l2g, *g2l, *next, nb = 0;
  EdgeKey *ek;
  size_t   nh = 3 * (size_t)ntri;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(p, sizeof(*p)));
  p->ntri = ntri;
  p->tag  = ntri ? s->tag[gtri[0]] : 0;
  PetscCall(PetscMalloc1(3 * (size_t)ntri + 1, &p->tri));
  PetscCall(PetscMalloc1((size_t)ntri + 1, &p->gtri));
  PetscCall(PetscArraycpy(p->gtri, gtri, ntri));
  /* g2l holds local index + 1 (0: not seen): a zeroed allocation of the surface size, whose untouched
     pages cost nothing (a patch of a 2M-triangle surface touches a small part of it) */
  PetscCall(PetscCalloc1((size_t)s->np, &g2l));
  PetscCall(PetscMalloc1(nh + 1, &l2g));
  for (LmInt t = 0; t < ntri; t++)
    for (int k = 0; k < 3; k++) {
      LmInt g = s->tri[3 * gtri[t] + k];
      if (!g2l[g]) {
        g2l[g]        = p->nv + 1;
        l2g[p->nv++] = g;
      }
      p->tri[3 * t + k] = g2l[g] - 1;
    }
  PetscCall(PetscMalloc1((size_t)p->nv + 1, &p->gv));
  PetscCall(PetscArraycpy(p->gv, l2g, p->nv));
  PetscCall(PetscMalloc1(3 * (size_t)p->nv + 1, &p->xyz));
  for (LmInt v = 0; v < p->nv; v++)
    for (int i = 0; i < 3; i++) p->xyz[3 * v + i] = s->xyz[3 * l2g[v] + i];
  PetscCall(PetscFree(g2l));
  PetscCall(PetscFree(l2g));
  /* boundary half-edges: unmatched after sorting by undirected key */
  PetscCall(PetscMalloc1(nh + 1, &ek));
  for (size_t h = 0; h < nh; h++) {
    LmInt a = p->tri[h], b = p->tri[h - h % 3 + (h % 3 + 1) % 3];
    ek[h].key = (int64_t)PetscMin(a, b) * p->nv + PetscMax(a, b);
    ek[h].h   = (LmInt)h;
  }
  qsort(ek, nh, sizeof(EdgeKey), cmp_key);
  PetscCall(PetscMalloc1((size_t)p->nv + 1, &next));
  for (LmInt v = 0; v < p->nv; v++) next[v] = -1;
  LmInt nedges = 0;
  for (size_t i = 0; i < nh;) {
    size_t j = i;
    while (j < nh && ek[j].key == ek[i].key) j++;
    nedges++;
    if (j - i == 1) {
      LmInt h = ek[i].h, a = p->tri[h], b = p->tri[h - h % 3 + (h % 3 + 1) % 3];
      next[a] = b; /* a pinched vertex keeps one; the genus check then rejects the patch */
      nb++;
    }
    i = j;
  }
  PetscCall(PetscFree(ek));
  /* loops */
  PetscCall(PetscMalloc1((size_t)nb + 2, &p->loopv));
  PetscCall(PetscMalloc1((size_t)nb + 2, &p->loopstart));
  {
    unsigned char *seen;
    LmInt          n = 0;
    PetscCall(PetscCalloc1((size_t)p->nv + 1, &seen));
    p->loopstart[0] = 0;
    for (LmInt v = 0; v < p->nv; v++) {
      if (next[v] < 0 || seen[v]) continue;
      LmInt w = v, cnt = 0;
      while (w >= 0 && !seen[w] && cnt <= nb) {
        seen[w]      = 1;
        p->loopv[n++] = w;
        w            = next[w];
        cnt++;
      }
      p->nloops++;
      p->loopstart[p->nloops] = n;
    }
    PetscCall(PetscFree(seen));
  }
  PetscCall(PetscFree(next));
  /* store the edge count in loopstart's spare slot via the genus helper: recompute there */
  p->loopstart[p->nloops + 1] = nedges;
  PetscFunctionReturn(0);
}

void LmPatchGenus(const LmPatch *p, LmInt *chi, LmInt *genus)
{
  LmInt nedges = p->loopstart[p->nloops + 1];
  *chi         = p->nv - nedges + p->ntri;
  *genus       = (2 - *chi - p->nloops) / 2;
  if ((2 - *chi - p->nloops) % 2) *genus = -1;
}

PetscErrorCode LmPatchFree(LmPatch *p)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(p->tri));
  PetscCall(PetscFree(p->gtri));
  PetscCall(PetscFree(p->gv));
  PetscCall(PetscFree(p->xyz));
  PetscCall(PetscFree(p->loopstart));
  PetscCall(PetscFree(p->loopv));
  PetscCall(PetscMemzero(p, sizeof(*p)));
  PetscFunctionReturn(0);
}

PetscErrorCode LmTripletsFree(LmTriplets *T)
{
  PetscFunctionBegin;
  PetscCall(PetscFree3(T->i, T->j, T->v));
  PetscCall(PetscMemzero(T, sizeof(*T)));
  PetscFunctionReturn(0);
}

/* Element loop shared by the PETSc and the direct assembly: entries in the order the old MatSetValues
   calls made them (per triangle, per row k, per column j; LSCM 2x2 blocks row-major), so that PETSc's
   ADD_VALUES sums them in the same order.  Plain C and PetscMalloc only: safe in a worker thread. */
PetscErrorCode LmCotmatrixTriplets(const LmPatch *p, const LmInt *dof, LmInt ndof, PetscBool lscm, PetscBool positive, PetscBool uniform, LmInt nrhs, const double *fixedval, LmTriplets *T, double *rhs)
{
  LmInt  bs = lscm ? 2 : 1, n = ndof * bs;
  size_t cap = (size_t)p->ntri * 9 * bs * bs + 1, nz = 0;

  PetscFunctionBegin;
  PetscCheck(!lscm || nrhs == 1, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "conformal map matrix: one right-hand side (u, v interleaved), not %d", (int)nrhs);
  PetscCall(PetscMemzero(T, sizeof(*T)));
  T->n = n;
  PetscCall(PetscMalloc3(cap, &T->i, cap, &T->j, cap, &T->v));
  if (rhs)
    for (LmInt k = 0; k < n * nrhs; k++) rhs[k] = 0;
  for (LmInt t = 0; t < p->ntri; t++) {
    const LmInt *tv = p->tri + 3 * t;
    double       g[3][3], area, nrm[3], K[3][3], C[3][3] = {{0}};
    if (!LmP1Gradients(p->xyz + 3 * tv[0], p->xyz + 3 * tv[1], p->xyz + 3 * tv[2], g, &area, nrm)) continue;
    for (int k = 0; k < 3; k++)
      for (int j = 0; j < 3; j++) {
        K[k][j] = area * LmDot3(g[k], g[j]);
        if (lscm) {
          double c[3];
          LmCross3(g[k], g[j], c);
          C[k][j] = area * LmDot3(nrm, c);
        }
      }
    if (uniform || positive) {
      for (int k = 0; k < 3; k++) {
        double sum = 0;
        for (int j = 0; j < 3; j++) {
          if (j == k) continue;
          if (uniform) K[k][j] = -0.5;
          else if (K[k][j] > -0.5 * LM_POSITIVE_COT_MIN) K[k][j] = -0.5 * LM_POSITIVE_COT_MIN;
          sum += K[k][j];
        }
        K[k][k] = -sum;
      }
    }
    for (int k = 0; k < 3; k++) {
      LmInt rk = dof[tv[k]];
      if (rk < 0) continue;
      for (int j = 0; j < 3; j++) {
        LmInt cj = dof[tv[j]];
        if (!lscm) {
          if (cj >= 0) {
            T->i[nz] = rk, T->j[nz] = cj, T->v[nz++] = K[k][j];
          } else if (rhs)
            for (LmInt c = 0; c < nrhs; c++) rhs[c * n + rk] -= K[k][j] * fixedval[nrhs * tv[j] + c];
        } else {
          /* rows (u_k, v_k), columns (u_j, v_j): [A -C; C A] (eq. 5) */
          double blk[2][2] = {{K[k][j], -C[k][j]}, {C[k][j], K[k][j]}};
          if (cj >= 0) {
            for (int a = 0; a < 2; a++)
              for (int b = 0; b < 2; b++) T->i[nz] = 2 * rk + a, T->j[nz] = 2 * cj + b, T->v[nz++] = blk[a][b];
          } else if (rhs) {
            const double *fv = fixedval + 2 * tv[j];
            rhs[2 * rk] -= blk[0][0] * fv[0] + blk[0][1] * fv[1];
            rhs[2 * rk + 1] -= blk[1][0] * fv[0] + blk[1][1] * fv[1];
          }
        }
      }
    }
  }
  T->nz = (LmInt)nz;
  PetscFunctionReturn(0);
}

/* Compressed rows of the triplets: duplicates summed in triplet order (as MatSetValues with ADD_VALUES
   sums them), columns sorted in each row; rs: n+1, cj, cv: rs[n] entries (PetscMalloc'ed). */
static PetscErrorCode triplets_csr(const LmTriplets *T, PetscInt **rs_out, PetscInt **cj_out, PetscScalar **cv_out)
{
  LmInt        n = T->n, *rstart, *order, *mark;
  PetscInt    *rs, *cj;
  PetscScalar *cv;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1((size_t)n + 1, &rstart));
  for (LmInt k = 0; k < T->nz; k++) rstart[T->i[k] + 1]++;
  for (LmInt r = 0; r < n; r++) rstart[r + 1] += rstart[r];
  PetscCall(PetscMalloc1((size_t)T->nz + 1, &order));
  {
    LmInt *fill;
    PetscCall(PetscMalloc1((size_t)n + 1, &fill));
    PetscCall(PetscArraycpy(fill, rstart, n));
    for (LmInt k = 0; k < T->nz; k++) order[fill[T->i[k]]++] = k; /* stable: triplet order in a row */
    PetscCall(PetscFree(fill));
  }
  PetscCall(PetscMalloc1((size_t)n + 1, &mark));
  for (LmInt c = 0; c < n; c++) mark[c] = -1;
  PetscCall(PetscMalloc1((size_t)n + 1, &rs));
  PetscCall(PetscMalloc2((size_t)T->nz + 1, &cj, (size_t)T->nz + 1, &cv));
  rs[0] = 0;
  PetscInt m = 0;
  for (LmInt r = 0; r < n; r++) {
    PetscInt r0 = m;
    for (LmInt q = rstart[r]; q < rstart[r + 1]; q++) {
      LmInt k = order[q], c = T->j[k];
      if (mark[c] < r0) {
        mark[c] = (LmInt)m;
        cj[m]   = c;
        cv[m++] = T->v[k];
      } else cv[mark[c]] += T->v[k];
    }
    for (PetscInt a = r0 + 1; a < m; a++) { /* insertion sort of the short row by column */
      PetscInt    c = cj[a];
      PetscScalar v = cv[a];
      PetscInt    b = a - 1;
      while (b >= r0 && cj[b] > c) {
        cj[b + 1] = cj[b];
        cv[b + 1] = cv[b];
        b--;
      }
      cj[b + 1] = c;
      cv[b + 1] = v;
    }
    for (PetscInt a = r0; a < m; a++) mark[cj[a]] = -1;
    rs[r + 1] = m;
  }
  PetscCall(PetscFree(mark));
  PetscCall(PetscFree(order));
  PetscCall(PetscFree(rstart));
  *rs_out = rs, *cj_out = cj, *cv_out = cv;
  PetscFunctionReturn(0);
}

PetscErrorCode LmCotmatrixCSR(const LmPatch *p, const LmInt *dof, LmInt ndof, PetscBool lscm, PetscBool positive, PetscBool uniform, LmInt nrhs, const double *fixedval, LmCSR *M, double *rhs)
{
  LmTriplets T;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(M, sizeof(*M)));
  PetscCall(LmCotmatrixTriplets(p, dof, ndof, lscm, positive, uniform, nrhs, fixedval, &T, rhs));
  M->n = T.n;
  PetscCall(triplets_csr(&T, &M->rs, &M->cj, &M->cv));
  PetscCall(LmTripletsFree(&T));
  PetscFunctionReturn(0);
}

PetscErrorCode LmCSRFree(LmCSR *M)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(M->rs));
  PetscCall(PetscFree2(M->cj, M->cv));
  PetscCall(PetscMemzero(M, sizeof(*M)));
  PetscFunctionReturn(0);
}

PetscErrorCode LmCotmatrixAssemble(const LmPatch *p, const LmInt *dof, LmInt ndof, PetscBool lscm, PetscBool positive, PetscBool uniform, LmInt nrhs, const double *fixedval, Mat *A, Vec *rhs)
{
  LmInt        bs = lscm ? 2 : 1, n = ndof * bs;
  PetscScalar *r = NULL;
  LmCSR        M;

  PetscFunctionBegin;
  if (rhs) PetscCall(PetscMalloc1((size_t)n * nrhs + 1, &r));
  PetscCall(LmCotmatrixCSR(p, dof, ndof, lscm, positive, uniform, nrhs, fixedval, &M, r));
  if (rhs) {
    for (LmInt c = 0; c < nrhs; c++) PetscCall(LmCotmatrixVec(n, r + (size_t)c * n, &rhs[c]));
    PetscCall(PetscFree(r));
  }
  PetscCall(LmCotmatrixMat(&M, A));
  PetscCall(LmCSRFree(&M));
  PetscFunctionReturn(0);
}

PetscErrorCode LmCotmatrixVec(LmInt n, const double *a, Vec *v)
{
  PetscScalar *ra;

  PetscFunctionBegin;
  PetscCall(VecCreateSeq(PETSC_COMM_SELF, n, v));
  PetscCall(VecGetArray(*v, &ra));
  PetscCall(PetscArraycpy(ra, a, n));
  PetscCall(VecRestoreArray(*v, &ra));
  PetscFunctionReturn(0);
}

/* the matrix from compressed rows (the entries MatSetValue(ADD_VALUES) of each triplet would make,
   summed in the same order, so the matrix is bitwise that of the triplet loop, at a fraction of its
   cost) */
PetscErrorCode LmCotmatrixMat(const LmCSR *M, Mat *A)
{
  PetscInt n = M->n;

  PetscFunctionBegin;
  PetscCall(MatCreate(PETSC_COMM_SELF, A));
  PetscCall(MatSetSizes(*A, n, n, n, n));
  PetscCall(MatSetType(*A, MATSEQAIJ));
  PetscCall(MatSeqAIJSetPreallocationCSR(*A, M->rs, M->cj, M->cv));
  PetscCall(MatSetOption(*A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE));
  /* rows with no entry (a vertex only in degenerate triangles): identity keeps the system regular */
  PetscCall(MatAssemblyBegin(*A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(*A, MAT_FINAL_ASSEMBLY));
  {
    Vec d;
    PetscScalar *dd;
    PetscCall(MatCreateVecs(*A, &d, NULL));
    PetscCall(MatGetDiagonal(*A, d));
    PetscCall(VecGetLocalSize(d, &n));
    PetscCall(VecGetArray(d, &dd));
    PetscBool any = PETSC_FALSE;
    for (PetscInt i = 0; i < n; i++)
      if (!(PetscAbsScalar(dd[i]) > 0)) any = PETSC_TRUE;
    if (any) {
      for (PetscInt i = 0; i < n; i++)
        if (!(PetscAbsScalar(dd[i]) > 0)) PetscCall(MatSetValue(*A, i, i, 1.0, INSERT_VALUES));
    }
    PetscCall(VecRestoreArray(d, &dd));
    PetscCall(VecDestroy(&d));
    if (any) {
      PetscCall(MatAssemblyBegin(*A, MAT_FINAL_ASSEMBLY));
      PetscCall(MatAssemblyEnd(*A, MAT_FINAL_ASSEMBLY));
    }
  }
  PetscCall(MatSetOption(*A, MAT_SYMMETRIC, PETSC_TRUE));
  PetscCall(MatSetOption(*A, MAT_SPD, PETSC_TRUE));
  PetscFunctionReturn(0);
}
