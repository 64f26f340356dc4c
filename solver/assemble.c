/* Global assembly of the P2-P1 Navier-Stokes residual and Newton Jacobian.
 *
 * Dof layout: vertices and edges are split into contiguous blocks, one per rank.  Rank r numbers its
 * unknowns contiguously: 3 velocity dofs per owned vertex, 3 per owned edge, then 1 pressure per owned vertex
 * (so the velocity and pressure fields of a rank are two contiguous index ranges).  An element belongs to the
 * rank owning its smallest vertex.  Dirichlet velocity dofs are eliminated symmetrically: their rows and
 * columns are dropped from the element matrices, the row gets 1 on the diagonal and the residual x - g
 * (the iterate satisfies the Dirichlet values, so dropping the columns is exact for Newton). */
#include "nsimpl.h"
#include <time.h>

static double cpu_seconds(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static PetscInt owner_of(const PetscInt *range, PetscMPIInt size, PetscInt i)
{
  PetscInt lo = 0, hi = size - 1;
  while (lo < hi) {
    PetscInt mid = (lo + hi + 1) / 2;
    if (range[mid] <= i) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

PetscErrorCode LmNSSetUpLayout(LmNS ns)
{
  LmP2Mesh *m = &ns->m;
  PetscInt  off = 0, *cnt;

  PetscFunctionBegin;
  ns->nnode = m->nv + m->ne;
  PetscCall(PetscMalloc1(ns->size + 1, &ns->vrange));
  PetscCall(PetscMalloc1(ns->size + 1, &ns->erange));
  for (PetscMPIInt r = 0; r <= ns->size; r++) {
    ns->vrange[r] = (PetscInt)(((int64_t)m->nv * r) / ns->size);
    ns->erange[r] = (PetscInt)(((int64_t)m->ne * r) / ns->size);
  }
  PetscCall(PetscMalloc1(ns->nnode, &ns->udof));
  PetscCall(PetscMalloc1(m->nv, &ns->pdof));
  for (PetscMPIInt r = 0; r < ns->size; r++) {
    const PetscInt nvr = ns->vrange[r + 1] - ns->vrange[r], ner = ns->erange[r + 1] - ns->erange[r];
    if (r == ns->rank) ns->rstart = off;
    for (PetscInt v = ns->vrange[r]; v < ns->vrange[r + 1]; v++) {
      ns->udof[v] = off + 3 * (v - ns->vrange[r]);
      ns->pdof[v] = off + 3 * (nvr + ner) + (v - ns->vrange[r]);
    }
    for (PetscInt e = ns->erange[r]; e < ns->erange[r + 1]; e++) ns->udof[m->nv + e] = off + 3 * nvr + 3 * (e - ns->erange[r]);
    off += 4 * nvr + 3 * ner;
    if (r == ns->rank) ns->rend = off;
  }
  ns->ndof = off;
  /* elements by owner */
  PetscCall(PetscCalloc1(ns->size + 1, &cnt));
  PetscCall(PetscMalloc1(m->ntet, &ns->tperm));
  {
    PetscInt *own;
    PetscCall(PetscMalloc1(m->ntet, &own));
    for (LmInt t = 0; t < m->ntet; t++) {
      LmInt vmin = m->tv[4 * t];
      for (int k = 1; k < 4; k++) vmin = PetscMin(vmin, m->tv[4 * t + k]);
      own[t] = owner_of(ns->vrange, ns->size, vmin);
      cnt[own[t] + 1]++;
    }
    for (PetscMPIInt r = 0; r < ns->size; r++) cnt[r + 1] += cnt[r];
    ns->tstart = cnt[ns->rank];
    ns->tend   = cnt[ns->rank + 1];
    for (LmInt t = 0; t < m->ntet; t++) ns->tperm[cnt[own[t]]++] = t;
    PetscCall(PetscFree(own));
  }
  PetscCall(PetscFree(cnt));
  /* Dirichlet nodes: on any wall or inlet face */
  PetscCall(PetscCalloc1(ns->nnode, &ns->isdir));
  PetscCall(PetscCalloc1(3 * ns->nnode, &ns->g));
  for (LmInt b = 0; b < m->nbf; b++) {
    if (m->bfkind[b] == 'o') continue;
    for (int k = 0; k < 3; k++) {
      ns->isdir[m->bf[3 * b + k]]          = 1;
      ns->isdir[m->nv + m->bfe[3 * b + k]] = 1;
    }
  }
  PetscFunctionReturn(0);
}

/* the distinct nodes of the tets around node n into list[0..*nl) (mark: a node -> the last n that listed it, -1
   initially) */
static void node_neighbours(const LmP2Mesh *m, PetscInt n, PetscInt *mark, PetscInt *list, PetscInt *nl)
{
  *nl = 0;
  for (PetscInt k = m->n2t_off[n]; k < m->n2t_off[n + 1]; k++) {
    LmInt nodes[10];
    LmP2TetNodes(m, m->n2t[k], nodes);
    for (int a = 0; a < 10; a++)
      if (mark[nodes[a]] != n) {
        mark[nodes[a]] = n;
        list[(*nl)++]  = nodes[a];
      }
  }
}

/* -ns_graddiv weak: the velocity couplings of node n's rows, wide: the nodes of the tets at the vertices that
   share a tet with n (the pressure stars through n: graddiv_weak.c); list (nl) the narrow neighbours of n, as from
   node_neighbours; mark2 / list2 (nl2) the wide ones */
static void node_neighbours_wide(const LmP2Mesh *m, PetscInt n, const PetscInt *list, PetscInt nl, PetscInt *mark2, PetscInt *list2, PetscInt *nl2)
{
  *nl2 = 0;
  for (PetscInt a = 0; a < nl; a++) {
    const PetscInt k = list[a];
    if (k >= m->nv) continue;
    for (PetscInt q = m->n2t_off[k]; q < m->n2t_off[k + 1]; q++) {
      LmInt nodes[10];
      LmP2TetNodes(m, m->n2t[q], nodes);
      for (int b = 0; b < 10; b++)
        if (mark2[nodes[b]] != n) {
          mark2[nodes[b]] = n;
          list2[(*nl2)++] = nodes[b];
        }
    }
  }
}

/* serial: the exact CSR pattern of the Jacobian (what the element insertion with Dirichlet elimination produces:
   a Dirichlet velocity row holds its diagonal only; every other row the velocity dofs of the non-Dirichlet nodes and
   the pressures of the vertices of its node's tets), set with MatSeqAIJSetPreallocationCSR, so that the first
   Jacobian already takes the direct CSR insertion (LmNSFormJacobian) */
static PetscErrorCode create_seq_pattern(LmNS ns, PetscBool wide, Mat J)
{
  LmP2Mesh *m = &ns->m;
  PetscInt *ia, *ja, *mark, *list, *mark2 = NULL, *list2 = NULL, *cols, *colu, nz = 0;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1(ns->ndof + 1, &ia));
  PetscCall(PetscMalloc1(ns->nnode, &mark));
  PetscCall(PetscMalloc1(ns->nnode, &list));
  PetscCall(PetscMalloc1(4 * ns->nnode, &cols));
  colu = cols;
  if (wide) {
    PetscCall(PetscMalloc1(ns->nnode, &mark2));
    PetscCall(PetscMalloc1(ns->nnode, &list2));
    PetscCall(PetscMalloc1(4 * ns->nnode, &colu));
  }
  for (int pass = 0; pass < 2; pass++) {
    for (PetscInt i = 0; i < ns->nnode; i++) mark[i] = -1;
    if (mark2)
      for (PetscInt i = 0; i < ns->nnode; i++) mark2[i] = -1;
    for (PetscInt n = 0; n < ns->nnode; n++) {
      PetscInt nl, nc = 0, ncu;
      node_neighbours(m, n, mark, list, &nl);
      for (PetscInt a = 0; a < nl; a++) {
        const PetscInt j = list[a];
        if (!ns->isdir[j])
          for (int c = 0; c < 3; c++) cols[nc++] = ns->udof[j] + c;
        if (j < m->nv) cols[nc++] = ns->pdof[j];
      }
      ncu = nc;
      if (mark2) {
        /* velocity rows: the wide velocity couplings, the narrow pressures; pressure rows stay narrow */
        PetscInt nl2;
        node_neighbours_wide(m, n, list, nl, mark2, list2, &nl2);
        ncu = 0;
        for (PetscInt a = 0; a < nl2; a++)
          if (!ns->isdir[list2[a]])
            for (int c = 0; c < 3; c++) colu[ncu++] = ns->udof[list2[a]] + c;
        for (PetscInt a = 0; a < nl; a++)
          if (list[a] < m->nv) colu[ncu++] = ns->pdof[list[a]];
      }
      if (pass == 0) {
        for (int c = 0; c < 3; c++) ia[ns->udof[n] + c + 1] = ns->isdir[n] ? 1 : ncu;
        if (n < m->nv) ia[ns->pdof[n] + 1] = nc;
        continue;
      }
      PetscCall(PetscSortInt(nc, cols));
      if (colu != cols) PetscCall(PetscSortInt(ncu, colu));
      for (int c = 0; c < 3; c++) {
        PetscInt *row = &ja[ia[ns->udof[n] + c]];
        if (ns->isdir[n]) row[0] = ns->udof[n] + c;
        else PetscCall(PetscArraycpy(row, colu, ncu));
      }
      if (n < m->nv) PetscCall(PetscArraycpy(&ja[ia[ns->pdof[n]]], cols, nc));
    }
    if (pass == 0) {
      for (PetscInt r = 0; r < ns->ndof; r++) ia[r + 1] += ia[r];
      nz = ia[ns->ndof];
      PetscCall(PetscMalloc1(nz, &ja));
    }
  }
  PetscCall(MatSeqAIJSetPreallocationCSR(J, ia, ja, NULL));
  PetscCall(PetscFree(ia));
  PetscCall(PetscFree(ja));
  PetscCall(PetscFree(mark));
  PetscCall(PetscFree(list));
  if (colu != cols) PetscCall(PetscFree(colu));
  PetscCall(PetscFree(cols));
  PetscCall(PetscFree(mark2));
  PetscCall(PetscFree(list2));
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSCreateMatrix(LmNS ns, PetscBool wide, Mat *J)
{
  LmP2Mesh *m = &ns->m;
  PetscInt  nloc = ns->rend - ns->rstart, *dnz, *onz, *mark, *list, *mark2 = NULL, *list2 = NULL;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1(nloc, &dnz));
  PetscCall(PetscCalloc1(nloc, &onz));
  PetscCall(PetscMalloc1(ns->nnode, &mark));
  PetscCall(PetscMalloc1(ns->nnode, &list));
  for (PetscInt i = 0; i < ns->nnode; i++) mark[i] = -1;
  if (wide && ns->size > 1) {
    PetscCall(PetscMalloc1(ns->nnode, &mark2));
    PetscCall(PetscMalloc1(ns->nnode, &list2));
    for (PetscInt i = 0; i < ns->nnode; i++) mark2[i] = -1;
  }
  for (PetscInt n = 0; n < ns->nnode; n++) {
    const PetscBool isv  = n < m->nv;
    const PetscBool mine = isv ? (n >= ns->vrange[ns->rank] && n < ns->vrange[ns->rank + 1]) : (n - m->nv >= ns->erange[ns->rank] && n - m->nv < ns->erange[ns->rank + 1]);
    PetscInt        nl, d = 0, o = 0;
    if (!mine) continue;
    node_neighbours(m, n, mark, list, &nl);
    for (PetscInt a = 0; a < nl; a++) {
      const PetscInt j = list[a];
      const PetscInt ud = ns->udof[j];
      if (ud >= ns->rstart && ud < ns->rend) d += 3;
      else o += 3;
      if (j < m->nv) {
        const PetscInt pd = ns->pdof[j];
        if (pd >= ns->rstart && pd < ns->rend) d++;
        else o++;
      }
    }
    if (mark2) {
      /* -ns_graddiv weak: the velocity rows' wide velocity couplings (an upper bound: Dirichlet nodes counted) */
      PetscInt nl2, du = 0, ou = 0;
      node_neighbours_wide(m, n, list, nl, mark2, list2, &nl2);
      for (PetscInt a = 0; a < nl2; a++) {
        const PetscInt ud = ns->udof[list2[a]];
        if (ud >= ns->rstart && ud < ns->rend) du += 3;
        else ou += 3;
      }
      for (PetscInt a = 0; a < nl; a++) {
        if (list[a] >= m->nv) continue;
        if (ns->pdof[list[a]] >= ns->rstart && ns->pdof[list[a]] < ns->rend) du++;
        else ou++;
      }
      for (int c = 0; c < 3; c++) {
        dnz[ns->udof[n] + c - ns->rstart] = du;
        onz[ns->udof[n] + c - ns->rstart] = ou;
      }
    } else
      for (int c = 0; c < 3; c++) {
        dnz[ns->udof[n] + c - ns->rstart] = d;
        onz[ns->udof[n] + c - ns->rstart] = o;
      }
    if (isv) {
      dnz[ns->pdof[n] - ns->rstart] = d;
      onz[ns->pdof[n] - ns->rstart] = o;
    }
  }
  PetscCall(PetscFree(mark));
  PetscCall(PetscFree(list));
  PetscCall(PetscFree(mark2));
  PetscCall(PetscFree(list2));
  PetscCall(MatCreate(ns->comm, J));
  PetscCall(MatSetSizes(*J, nloc, nloc, ns->ndof, ns->ndof));
  PetscCall(MatSetType(*J, MATAIJ));
  if (ns->size == 1) PetscCall(create_seq_pattern(ns, wide, *J));
  else PetscCall(MatMPIAIJSetPreallocation(*J, 0, dnz, 0, onz));
  PetscCall(MatSetOption(*J, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  PetscCall(PetscFree(dnz));
  PetscCall(PetscFree(onz));
  PetscFunctionReturn(0);
}

/* gather element data from a full dof array */
static inline void gather(LmNS ns, const PetscScalar *x, LmInt t, double X[4][3], double ue[30], double pe[4], PetscInt idx[34], PetscBool elim)
{
  const LmP2Mesh *m = &ns->m;
  LmInt           nodes[10];
  LmP2TetNodes(m, t, nodes);
  for (int k = 0; k < 4; k++)
    for (int d = 0; d < 3; d++) X[k][d] = m->x[3 * nodes[k] + d];
  for (int a = 0; a < 10; a++) {
    const PetscInt u0 = ns->udof[nodes[a]];
    const int      dir = elim && ns->isdir[nodes[a]];
    for (int c = 0; c < 3; c++) {
      ue[3 * a + c]  = x[u0 + c];
      idx[3 * a + c] = dir ? -1 : u0 + c;
    }
  }
  for (int k = 0; k < 4; k++) {
    pe[k]       = x[ns->pdof[nodes[k]]];
    idx[30 + k] = ns->pdof[nodes[k]];
  }
}

/* - int_face h . phi_i over outlet faces for the outlet traction data h (manufactured solutions) */
static void outlet_face_residual(LmNS ns, LmInt b, double Rf[18], PetscInt nodes[6])
{
  const LmP2Mesh *m = &ns->m;
  double          xf[6][3];
  LmP2MeshFaceX(m, b, xf);
  for (int k = 0; k < 3; k++) {
    nodes[k]     = m->bf[3 * b + k];
    nodes[3 + k] = m->nv + m->bfe[3 * b + k];
  }
  for (int i = 0; i < 18; i++) Rf[i] = 0;
  for (int q = 0; q < LM_TRI_NQ; q++) {
    const double *l = LmTriQ6[q];
    double        phi[6], xq[3] = {0, 0, 0}, h[3], nr[3], area;
    LmP2TriEval(l, phi);
    LmP2TriIsoNormal(xf, l, nr);
    area = 0.5 * LmNorm3(nr); /* area density: the reference triangle has area 1/2, the weights sum to 1 */
    for (int i = 0; i < 6; i++)
      for (int d = 0; d < 3; d++) xq[d] += phi[i] * xf[i][d];
    ns->traction(xq, h, ns->traction_ctx);
    for (int i = 0; i < 6; i++)
      for (int c = 0; c < 3; c++) Rf[3 * i + c] -= l[3] * area * h[c] * phi[i];
  }
}

/* VecSetValues of this (non-debug) PETSc does not skip negative indices: compact them away */
static PetscErrorCode vec_add(Vec F, PetscInt n, const PetscInt *idx, const double *v)
{
  PetscInt ci[34];
  double   cv[34];
  PetscInt k = 0;

  PetscFunctionBegin;
  for (PetscInt i = 0; i < n; i++)
    if (idx[i] >= 0) {
      ci[k]   = idx[i];
      cv[k++] = v[i];
    }
  PetscCall(VecSetValues(F, k, ci, cv, ADD_VALUES));
  PetscFunctionReturn(0);
}

/* adds the 34 x 34 element matrix K (rows/columns with idx < 0 dropped) with its indices sorted: MatSetValues of
   SeqAIJ then finds each row's entries by one forward scan instead of a search per entry (the element order of
   the nodes is arbitrary); the Jacobian assembly went from 10 % to ~3 % of a -ns_direct run */
typedef struct {
  const PetscInt *ia, *ja; /* CSR pattern of an assembled SeqAIJ matrix (NULL: insert with MatSetValues) */
  PetscScalar    *a;
} LmCSR;

static PetscErrorCode mat_add_sorted(Mat P, const LmCSR *csr, const PetscInt idx[34], const double K[34 * 34])
{
  PetscInt si[34], perm[34], n = 0;
  double   Ks[34 * 34];

  PetscFunctionBegin;
  for (int i = 0; i < 34; i++)
    if (idx[i] >= 0) {
      PetscInt j = n++;
      /* insertion sort of the kept indices, perm[] their local positions */
      while (j > 0 && si[j - 1] > idx[i]) {
        si[j]   = si[j - 1];
        perm[j] = perm[j - 1];
        j--;
      }
      si[j]   = idx[i];
      perm[j] = i;
    }
  for (PetscInt a = 0; a < n; a++) {
    const double *Kr = &K[34 * perm[a]];
    for (PetscInt b = 0; b < n; b++) Ks[n * a + b] = Kr[perm[b]];
  }
  if (csr) {
    /* the pattern is fixed after the first assembly (every Jacobian inserts the same 34 x 34 blocks): add into the
       value array directly, one forward scan of each sorted row */
    for (PetscInt r = 0; r < n; r++) {
      PetscInt k = csr->ia[si[r]];
      const PetscInt kend = csr->ia[si[r] + 1];
      for (PetscInt b = 0; b < n; b++) {
        while (k < kend && csr->ja[k] < si[b]) k++;
        PetscCheck(k < kend && csr->ja[k] == si[b], PETSC_COMM_SELF, PETSC_ERR_PLIB, "Jacobian: entry (%d, %d) is not in the matrix pattern", (int)si[r], (int)si[b]);
        csr->a[k] += Ks[n * r + b];
      }
    }
  } else PetscCall(MatSetValues(P, n, si, n, si, Ks, ADD_VALUES));
  PetscFunctionReturn(0);
}

static void kernel_params(LmNS ns, LmNSKernelParams *k)
{
  k->rho       = ns->rho * ns->conv_scale;
  k->mu        = ns->mu;
  k->gamma     = ns->gamma_pointwise; /* -ns_graddiv weak: the weak term is added in graddiv_weak.c */
  k->supg      = ns->supg;
  k->force     = ns->force;
  k->force_ctx = ns->force_ctx;
  k->picard    = 0;
}

PetscErrorCode LmNSFormFunction(SNES snes, Vec X, Vec F, void *ctx)
{
  LmNS               ns = (LmNS)ctx;
  LmP2Mesh          *m  = &ns->m;
  const PetscScalar *x;
  PetscScalar       *f;
  const PetscScalar *xl;
  LmNSKernelParams   kp;

  PetscFunctionBegin;
  kernel_params(ns, &kp);
  PetscCall(VecScatterBegin(ns->toall, X, ns->Xall, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(ns->toall, X, ns->Xall, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecZeroEntries(F));
  PetscCall(VecGetArrayRead(ns->Xall, &x));
  for (PetscInt it = ns->tstart; it < ns->tend; it++) {
    const LmInt t = ns->tperm[it];
    double      X4[4][3], ue[30], pe[4], R[34];
    PetscInt    idx[34];
    gather(ns, x, t, X4, ue, pe, idx, PETSC_TRUE);
    if (m->curved && m->curved[t]) {
      double X10[10][3];
      LmP2MeshTetX(m, t, X10);
      LmP2P1ResidualIso(X10, ue, pe, &kp, R);
    } else LmP2P1Residual(X4, ue, pe, &kp, R);
    if (kp.supg > 0 && kp.rho > 0) LmP2P1SUPGResidual(X4, ue, pe, &kp, LmP2P1SUPGTau(X4, ue, &kp), R);
    PetscCall(vec_add(F, 34, idx, R));
  }
  if (ns->traction) {
    for (LmInt b = 0; b < m->nbf; b++) {
      double   Rf[18];
      PetscInt nodes[6], idx[18];
      if (m->bfkind[b] != 'o') continue;
      if (owner_of(ns->vrange, ns->size, m->bf[3 * b]) != ns->rank) continue;
      outlet_face_residual(ns, b, Rf, nodes);
      for (int i = 0; i < 6; i++)
        for (int c = 0; c < 3; c++) idx[3 * i + c] = ns->isdir[nodes[i]] ? -1 : ns->udof[nodes[i]] + c;
      PetscCall(vec_add(F, 18, idx, Rf));
    }
  }
  PetscCall(VecRestoreArrayRead(ns->Xall, &x));
  PetscCall(VecAssemblyBegin(F));
  PetscCall(VecAssemblyEnd(F));
  /* Dirichlet rows: x - s g */
  PetscCall(VecGetArray(F, &f));
  PetscCall(VecGetArrayRead(X, &xl));
  for (PetscInt n = 0; n < ns->nnode; n++) {
    const PetscInt u0 = ns->udof[n];
    if (!ns->isdir[n] || u0 < ns->rstart || u0 >= ns->rend) continue;
    for (int c = 0; c < 3; c++) f[u0 + c - ns->rstart] = xl[u0 + c - ns->rstart] - ns->inflow_scale * ns->g[3 * n + c];
  }
  PetscCall(VecRestoreArrayRead(X, &xl));
  PetscCall(VecRestoreArray(F, &f));
  if (ns->gd_off) PetscCall(LmNSWeakGradDivResidual(ns, F));
  PetscFunctionReturn(0);
}

/* assembles the Newton Jacobian (picard = 0) or the Oseen matrix (picard = 1) at the gathered iterate x into A */
PetscErrorCode LmNSAssembleJacobian(LmNS ns, const PetscScalar *x, int picard, Mat A)
{
  LmNSKernelParams kp;
  LmCSR            csr = {NULL, NULL, NULL}, *pcsr = NULL;
  PetscBool        seq;

  PetscFunctionBegin;
  kernel_params(ns, &kp);
  kp.picard = picard;
  PetscCall(MatZeroEntries(A));
  /* serial and assembled before: direct insertion into the CSR arrays (PetscObjectStateIncrease through
     MatSeqAIJRestoreArray, so the preconditioner sees the new values) */
  PetscCall(PetscObjectTypeCompare((PetscObject)A, MATSEQAIJ, &seq));
  if (seq) PetscCall(MatAssembled(A, &seq));
  if (seq) {
    PetscInt  nr;
    PetscBool done;
    PetscCall(MatGetRowIJ(A, 0, PETSC_FALSE, PETSC_FALSE, &nr, &csr.ia, &csr.ja, &done));
    PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Jacobian: MatGetRowIJ failed");
    PetscCall(MatSeqAIJGetArray(A, &csr.a));
    pcsr = &csr;
  }
  for (PetscInt it = ns->tstart; it < ns->tend; it++) {
    const LmInt t = ns->tperm[it];
    double      X4[4][3], ue[30], pe[4], K[34 * 34];
    PetscInt    idx[34];
    gather(ns, x, t, X4, ue, pe, idx, PETSC_TRUE);
    if (ns->m.curved && ns->m.curved[t]) {
      double X10[10][3];
      LmP2MeshTetX(&ns->m, t, X10);
      LmP2P1JacobianIso(X10, ue, &kp, K);
    } else LmP2P1Jacobian(X4, ue, &kp, K);
    if (kp.supg > 0 && kp.rho > 0) LmP2P1SUPGJacobian(X4, ue, pe, &kp, LmP2P1SUPGTau(X4, ue, &kp), K);
    PetscCall(mat_add_sorted(A, pcsr, idx, K));
  }
  if (ns->gd_off) PetscCall(LmNSWeakGradDivJacobian(ns, A, pcsr ? pcsr->ia : NULL, pcsr ? pcsr->ja : NULL, pcsr ? pcsr->a : NULL));
  if (pcsr) {
    PetscInt  nr;
    PetscBool done;
    PetscCall(MatSeqAIJRestoreArray(A, &csr.a));
    PetscCall(MatRestoreRowIJ(A, 0, PETSC_FALSE, PETSC_FALSE, &nr, &csr.ia, &csr.ja, &done));
  }
  for (PetscInt n = 0; n < ns->nnode; n++) {
    const PetscInt u0 = ns->udof[n];
    if (!ns->isdir[n] || u0 < ns->rstart || u0 >= ns->rend) continue;
    for (int c = 0; c < 3; c++) PetscCall(MatSetValue(A, u0 + c, u0 + c, 1.0, ADD_VALUES));
  }
  PetscCall(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
  ns->njac++;
  PetscFunctionReturn(0);
}

/* -ns_picard_its N, -ns_picard_rtol r: *picard = this Navier-Stokes iteration takes the Oseen matrix as its Jacobian
   (a Picard / defect-correction step): one of the first N iterations of the solve, and (r > 0) the residual not yet
   below r times the first residual of the solve */
static PetscErrorCode picard_step(LmNS ns, SNES snes, PetscBool *picard)
{
  PetscInt  it;
  PetscReal fn;

  PetscFunctionBegin;
  *picard = PETSC_FALSE;
  if (ns->conv_scale <= 0 || ns->picard_n <= 0) PetscFunctionReturn(0);
  PetscCall(SNESGetIterationNumber(snes, &it));
  if (it >= ns->picard_n) PetscFunctionReturn(0);
  PetscCall(SNESGetFunctionNorm(snes, &fn));
  if (ns->picard_rtol > 0 && it > 0 && fn <= ns->picard_rtol * ns->step_fnorm0) PetscFunctionReturn(0);
  *picard = PETSC_TRUE;
  PetscFunctionReturn(0);
}

/* the SNES Jacobian callback.  J == P: the Newton Jacobian (or, in a Picard step, the Oseen matrix) into P.
   J = ns->J, P = ns->P (-ns_pmat oseen): the Newton Jacobian into J (the operator of the Krylov solve) and the
   Oseen matrix into P (what the block preconditioner is built from); in a Picard step both are the Oseen matrix.
   Any other J (matrix-free): P only. */
PetscErrorCode LmNSFormJacobian(SNES snes, Vec X, Mat J, Mat P, void *ctx)
{
  LmNS               ns = (LmNS)ctx;
  const PetscScalar *x;
  double             t0, t1;
  PetscBool          picard;

  PetscFunctionBegin;
  PetscCall(picard_step(ns, snes, &picard));
  PetscCall(LmNSSolverSetIteration(ns, picard));
  PetscCall(VecScatterBegin(ns->toall, X, ns->Xall, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(ns->toall, X, ns->Xall, INSERT_VALUES, SCATTER_FORWARD));
  t0 = cpu_seconds(); /* CPU time: the rate per core, independent of other load on the machine */
  PetscCall(VecGetArrayRead(ns->Xall, &x));
  if (picard) ns->stats.picard_its++;
  if (J != P && J == ns->J && P == ns->P) {
    PetscCall(LmNSAssembleJacobian(ns, x, picard, J));
    if (picard) PetscCall(MatCopy(J, P, SAME_NONZERO_PATTERN));
    else PetscCall(LmNSAssembleJacobian(ns, x, 1, P));
  } else PetscCall(LmNSAssembleJacobian(ns, x, picard, P));
  PetscCall(VecRestoreArrayRead(ns->Xall, &x));
  t1 = cpu_seconds();
  ns->time_jac_total += t1 - t0;
  if (J != P && !(J == ns->J && P == ns->P)) {
    PetscCall(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSFullVelocityResidual(LmNS ns, double *R)
{
  PetscFunctionBegin;
  PetscCall(LmNSNodeVelocityResidual(ns, NULL, R));
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSNodeVelocityResidual(LmNS ns, const char *mark, double *R)
{
  LmP2Mesh        *m = &ns->m;
  LmNSKernelParams kp;

  PetscFunctionBegin;
  kernel_params(ns, &kp);
  kp.rho = ns->rho;
  PetscCall(PetscArrayzero(R, 3 * ns->nnode));
  for (LmInt t = 0; t < m->ntet; t++) {
    double X4[4][3], ue[30], pe[4], Re[34];
    LmInt  nodes[10];
    int    touch = !mark;
    LmP2TetNodes(m, t, nodes);
    for (int a = 0; a < 10 && !touch; a++) touch = mark[nodes[a]];
    if (!touch) continue;
    for (int k = 0; k < 4; k++) {
      for (int d = 0; d < 3; d++) X4[k][d] = m->x[3 * nodes[k] + d];
      pe[k] = ns->p[nodes[k]];
    }
    for (int a = 0; a < 10; a++)
      for (int c = 0; c < 3; c++) ue[3 * a + c] = ns->u[3 * nodes[a] + c];
    if (m->curved && m->curved[t]) {
      double X10[10][3];
      LmP2MeshTetX(m, t, X10);
      LmP2P1ResidualIso(X10, ue, pe, &kp, Re);
    } else LmP2P1Residual(X4, ue, pe, &kp, Re);
    for (int a = 0; a < 10; a++)
      for (int c = 0; c < 3; c++) R[3 * nodes[a] + c] += Re[3 * a + c];
  }
  if (ns->traction)
    for (LmInt b = 0; b < m->nbf; b++) {
      double   Rf[18];
      PetscInt nodes[6];
      if (m->bfkind[b] != 'o') continue;
      outlet_face_residual(ns, b, Rf, nodes);
      for (int i = 0; i < 6; i++)
        for (int c = 0; c < 3; c++) R[3 * nodes[i] + c] += Rf[3 * i + c];
    }
  PetscFunctionReturn(0);
}
