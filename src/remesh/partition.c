/* Patch partition for the parametrization (paper, "Results": max-cut partitioner on a multiscale
 * Laplacian map, after Marchandise et al.): the surface is first cut along tag boundaries (caps and
 * tagged regions are patch boundaries) and into edge-connected components; a patch that is not a disc
 * (genus 0 from its Euler characteristic, one boundary loop) or whose geometric aspect ratio
 * pi D^2/(4A) (D its geodesic diameter) exceeds the bound is bisected recursively.  A bisection solves
 * the Laplace equation with u = 0 and u = 1 at the two (geodesically) farthest vertices -- the
 * Laplacian map, whose level sets are smooth cross-sections -- and cuts at the area median; the cut
 * curve is then smoothed by relabelling triangles that have two or more neighbours across it.
 * Pieces that are disconnected become separate patches. */
#include "remeshimpl.h"
#include <math.h>

/* vertex adjacency (CSR) of a patch */
static PetscErrorCode patch_graph(const LmPatch *p, LmInt **start, LmInt **adj)
{
  LmInt *s, *a, *fill;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1((size_t)p->nv + 1, &s));
  for (LmInt t = 0; t < p->ntri; t++)
    for (int k = 0; k < 3; k++) s[p->tri[3 * t + k] + 1] += 2;
  for (LmInt v = 0; v < p->nv; v++) s[v + 1] += s[v];
  PetscCall(PetscMalloc1((size_t)s[p->nv] + 1, &a));
  PetscCall(PetscMalloc1((size_t)p->nv + 1, &fill));
  PetscCall(PetscArraycpy(fill, s, p->nv));
  for (LmInt t = 0; t < p->ntri; t++)
    for (int k = 0; k < 3; k++) {
      LmInt v = p->tri[3 * t + k];
      a[fill[v]++] = p->tri[3 * t + (k + 1) % 3];
      a[fill[v]++] = p->tri[3 * t + (k + 2) % 3];
    }
  PetscCall(PetscFree(fill));
  *start = s;
  *adj   = a;
  PetscFunctionReturn(0);
}

/* Dijkstra over edge lengths from src; d: nv output; returns the farthest vertex */
static PetscErrorCode dijkstra(const LmPatch *p, const LmInt *gs, const LmInt *ga, LmInt src, double *d, LmInt *far)
{
  LmInt *heap, *pos, n = 0;

  PetscFunctionBegin;
  PetscCall(PetscMalloc2(p->nv, &heap, p->nv, &pos));
  for (LmInt v = 0; v < p->nv; v++) {
    d[v]   = PETSC_MAX_REAL;
    pos[v] = -1;
  }
  d[src]  = 0;
  heap[0] = src;
  pos[src] = 0;
  n        = 1;
  *far     = src;
  while (n > 0) {
    LmInt u = heap[0];
    heap[0]  = heap[--n];
    pos[heap[0]] = 0;
    pos[u]   = -2; /* done */
    { /* sift down */
      LmInt i = 0;
      for (;;) {
        LmInt l = 2 * i + 1, r = l + 1, m = i;
        if (l < n && d[heap[l]] < d[heap[m]]) m = l;
        if (r < n && d[heap[r]] < d[heap[m]]) m = r;
        if (m == i) break;
        LmInt tmp = heap[i];
        heap[i]   = heap[m];
        heap[m]   = tmp;
        pos[heap[i]] = i;
        pos[heap[m]] = m;
        i = m;
      }
    }
    if (d[u] > d[*far]) *far = u;
    for (LmInt j = gs[u]; j < gs[u + 1]; j++) {
      LmInt  w  = ga[j];
      if (pos[w] == -2) continue;
      double nd = d[u] + LmDist3(p->xyz + 3 * u, p->xyz + 3 * w);
      if (nd >= d[w]) continue;
      d[w] = nd;
      LmInt i = pos[w];
      if (i < 0) {
        i = n++;
        heap[i] = w;
      }
      while (i > 0 && d[heap[(i - 1) / 2]] > nd) { /* sift up */
        heap[i]      = heap[(i - 1) / 2];
        pos[heap[i]] = i;
        i            = (i - 1) / 2;
      }
      heap[i] = w;
      pos[w]  = i;
    }
  }
  PetscCall(PetscFree2(heap, pos));
  PetscFunctionReturn(0);
}

static double patch_area(const LmPatch *p)
{
  double a = 0;
  for (LmInt t = 0; t < p->ntri; t++) {
    double e1[3], e2[3], c[3];
    LmSub3(p->xyz + 3 * p->tri[3 * t + 1], p->xyz + 3 * p->tri[3 * t], e1);
    LmSub3(p->xyz + 3 * p->tri[3 * t + 2], p->xyz + 3 * p->tri[3 * t], e2);
    LmCross3(e1, e2, c);
    a += 0.5 * LmNorm3(c);
  }
  return a;
}

/* farthest pair (two Dijkstra sweeps) and the aspect ratio */
static PetscErrorCode far_pair(const LmPatch *p, const LmInt *gs, const LmInt *ga, LmInt *A, LmInt *B, double *D, double *dA)
{
  LmInt f1, f2;

  PetscFunctionBegin;
  PetscCall(dijkstra(p, gs, ga, p->tri[0], dA, &f1));
  PetscCall(dijkstra(p, gs, ga, f1, dA, &f2));
  *A = f1;
  *B = f2;
  *D = dA[f2];
  PetscFunctionReturn(0);
}

PetscErrorCode LmPartitionAspect(LmSurface s, LmInt ntri, const LmInt *gtri, double *aspect)
{
  LmPatch p;
  LmInt  *gs, *ga, A, B;
  double *d, D;

  PetscFunctionBegin;
  PetscCall(LmPatchBuild(s, ntri, gtri, &p));
  PetscCall(patch_graph(&p, &gs, &ga));
  PetscCall(PetscMalloc1((size_t)p.nv + 1, &d));
  PetscCall(far_pair(&p, gs, ga, &A, &B, &D, d));
  *aspect = PETSC_PI * D * D / (4 * PetscMax(patch_area(&p), PETSC_SMALL * D * D));
  PetscCall(PetscFree(d));
  PetscCall(PetscFree(gs));
  PetscCall(PetscFree(ga));
  PetscCall(LmPatchFree(&p));
  PetscFunctionReturn(0);
}

/* triangle components of `part` restricted to triangles with part == which, via s->nbr; labels the
   second and later components with new part ids */
static PetscErrorCode split_components(LmSurface s, LmInt *part, LmInt ntri, const LmInt *gtri, LmInt *npart, LmInt *nnew)
{
  LmInt         *stack;
  unsigned char *seen;
  PetscBool      first = PETSC_TRUE;

  PetscFunctionBegin;
  *nnew = 0;
  PetscCall(PetscMalloc1((size_t)ntri + 1, &stack));
  PetscCall(PetscCalloc1((size_t)s->ntri, &seen));
  for (LmInt i = 0; i < ntri; i++) {
    LmInt t0 = gtri[i];
    if (seen[t0]) continue;
    LmInt old = part[t0], id = first ? old : (*npart)++, n = 0;
    if (!first) (*nnew)++;
    first = PETSC_FALSE;
    stack[n++] = t0;
    seen[t0]   = 1;
    while (n) {
      LmInt t = stack[--n];
      part[t] = id;
      for (int e = 0; e < 3; e++) {
        LmInt u = s->nbr[3 * t + e];
        if (u < 0 || seen[u] || part[u] != old) continue;
        seen[u]    = 1;
        stack[n++] = u;
      }
    }
  }
  PetscCall(PetscFree(seen));
  PetscCall(PetscFree(stack));
  PetscFunctionReturn(0);
}

/* bisect the triangles gtri (all of part `which`) */
static PetscErrorCode bisect(LmSurface s, LmInt *part, LmInt ntri, const LmInt *gtri, LmInt *npart)
{
  LmPatch  p;
  LmInt   *gs, *ga, A, B, *dof, ndof = 0, newid, which = part[gtri[0]], *lt;
  double  *d, D, *fix, *f, *key, cut_value = 0.5, *dB;
  Mat      M;
  Vec      b, x;

  PetscFunctionBegin;
  PetscCall(LmPatchBuild(s, ntri, gtri, &p));
  PetscCall(patch_graph(&p, &gs, &ga));
  PetscCall(PetscMalloc1((size_t)p.nv + 1, &d));
  PetscCall(far_pair(&p, gs, ga, &A, &B, &D, d));
  PetscCall(PetscMalloc3(p.nv, &dof, p.nv, &fix, p.nv, &f));
  for (LmInt v = 0; v < p.nv; v++) {
    dof[v] = (v == A || v == B) ? -1 : ndof++;
    fix[v] = v == B ? 1.0 : 0.0;
  }
  PetscCall(PetscMalloc1((size_t)p.nv + 1, &dB));
  {
    LmInt fB;
    PetscCall(dijkstra(&p, gs, ga, B, dB, &fB));
  }
  if (ndof > 0) {
    const PetscScalar *xa;
    PetscScalar       *xw;
    KSP                ksp;
    PC                 pc;
    /* the Laplacian map: non-negative weights keep the maximum principle (no spurious extrema);
       only its median level set is needed, so a few preconditioned CG iterations from the
       geodesic guess dA/(dA+dB) suffice (multiscale: the guess carries the large scales) */
    PetscCall(LmCotmatrixAssemble(&p, dof, ndof, PETSC_FALSE, PETSC_TRUE, PETSC_FALSE, fix, &M, &b));
    PetscCall(VecDuplicate(b, &x));
    PetscCall(VecGetArray(x, &xw));
    for (LmInt v = 0; v < p.nv; v++)
      if (dof[v] >= 0) xw[dof[v]] = d[v] / PetscMax(d[v] + dB[v], PETSC_SMALL);
    PetscCall(VecRestoreArray(x, &xw));
    PetscCall(KSPCreate(PETSC_COMM_SELF, &ksp));
    PetscCall(KSPSetOptionsPrefix(ksp, "remesh_partition_"));
    PetscCall(KSPSetOperators(ksp, M, M));
    PetscCall(KSPSetType(ksp, KSPCG));
    PetscCall(KSPGetPC(ksp, &pc));
    PetscCall(PCSetType(pc, PCICC));
    PetscCall(KSPSetInitialGuessNonzero(ksp, PETSC_TRUE));
    PetscCall(KSPSetTolerances(ksp, 1e-4, 1e-12, PETSC_DEFAULT, 300));
    PetscCall(KSPSetFromOptions(ksp));
    PetscCall(KSPSolve(ksp, b, x)); /* not converging within 300 iterations is fine: a smooth field */
    PetscCall(KSPDestroy(&ksp));
    PetscCall(VecGetArrayRead(x, &xa));
    for (LmInt v = 0; v < p.nv; v++) f[v] = dof[v] >= 0 ? xa[dof[v]] : fix[v];
    PetscCall(VecRestoreArrayRead(x, &xa));
    PetscCall(VecDestroy(&x));
    PetscCall(VecDestroy(&b));
    PetscCall(MatDestroy(&M));
  } else
    for (LmInt v = 0; v < p.nv; v++) f[v] = fix[v];
  /* area median of the triangle values */
  PetscCall(PetscMalloc2(ntri, &key, ntri, &lt));
  {
    double *area, tot = 0, acc = 0, cut = 0.5;
    cut_value = 0.5;
    PetscCall(PetscMalloc1(ntri, &area));
    for (LmInt t = 0; t < ntri; t++) {
      const LmInt *v = p.tri + 3 * t;
      double       e1[3], e2[3], c[3];
      key[t] = (f[v[0]] + f[v[1]] + f[v[2]]) / 3;
      LmSub3(p.xyz + 3 * v[1], p.xyz + 3 * v[0], e1);
      LmSub3(p.xyz + 3 * v[2], p.xyz + 3 * v[0], e2);
      LmCross3(e1, e2, c);
      area[t] = 0.5 * LmNorm3(c);
      tot += area[t];
      lt[t] = t;
    }
    /* sort triangle indices by key */
    {
      PetscReal *kr;
      PetscInt  *idx;
      PetscCall(PetscMalloc2(ntri, &kr, ntri, &idx));
      for (LmInt t = 0; t < ntri; t++) {
        kr[t]  = key[t];
        idx[t] = t;
      }
      PetscCall(PetscSortRealWithPermutation(ntri, kr, idx));
      for (LmInt i = 0; i < ntri; i++) {
        acc += area[idx[i]];
        if (acc >= 0.5 * tot) {
          cut       = key[idx[i]];
          cut_value = cut;
          break;
        }
      }
      PetscCall(PetscFree2(kr, idx));
    }
    PetscCall(PetscFree(area));
    newid = (*npart)++;
    LmInt nhi = 0;
    for (LmInt t = 0; t < ntri; t++) {
      lt[t] = key[t] > cut ? 1 : 0;
      nhi += lt[t];
    }
    if (nhi == 0 || nhi == ntri) /* degenerate field: split by index halves */
      for (LmInt t = 0; t < ntri; t++) lt[t] = t >= ntri / 2;
  }
  /* smooth the cut: a triangle with >= 2 neighbours on the other side changes side */
  for (int pass = 0; pass < 4; pass++) {
    LmInt changed = 0;
    for (LmInt t = 0; t < ntri; t++) part[gtri[t]] = lt[t] ? newid : which;
    for (LmInt t = 0; t < ntri; t++) {
      LmInt g = gtri[t], other = 0, same = 0;
      for (int e = 0; e < 3; e++) {
        LmInt u = s->nbr[3 * g + e];
        if (u < 0 || (part[u] != which && part[u] != newid)) continue;
        if (part[u] == part[g]) same++;
        else other++;
      }
      if (other >= 2 && same <= 1) {
        lt[t] = !lt[t];
        changed++;
      }
    }
    if (!changed) break;
  }
  {
    LmInt nhi = 0;
    for (LmInt t = 0; t < ntri; t++) nhi += lt[t];
    if (nhi == 0 || nhi == ntri) /* the smoothing emptied a side: split by halves of the field order */
      for (LmInt t = 0; t < ntri; t++) lt[t] = key[t] > cut_value ? 1 : 0;
    nhi = 0;
    for (LmInt t = 0; t < ntri; t++) nhi += lt[t];
    if (nhi == 0 || nhi == ntri)
      for (LmInt t = 0; t < ntri; t++) lt[t] = t >= ntri / 2;
  }
  for (LmInt t = 0; t < ntri; t++) part[gtri[t]] = lt[t] ? newid : which;
  /* each side may fall apart into several components */
  {
    LmInt *l0, *l1, n0 = 0, n1 = 0, nn;
    PetscCall(PetscMalloc2(ntri, &l0, ntri, &l1));
    for (LmInt t = 0; t < ntri; t++) {
      if (lt[t]) l1[n1++] = gtri[t];
      else l0[n0++] = gtri[t];
    }
    if (n0) PetscCall(split_components(s, part, n0, l0, npart, &nn));
    if (n1) PetscCall(split_components(s, part, n1, l1, npart, &nn));
    PetscCall(PetscFree2(l0, l1));
  }
  PetscCall(PetscFree2(key, lt));
  PetscCall(PetscFree3(dof, fix, f));
  PetscCall(PetscFree(d));
  PetscCall(PetscFree(dB));
  PetscCall(PetscFree(gs));
  PetscCall(PetscFree(ga));
  PetscCall(LmPatchFree(&p));
  PetscFunctionReturn(0);
}

PetscErrorCode LmPartListsFree(LmPartLists *L)
{
  PetscFunctionBegin;
  for (LmInt i = 0; i < L->n; i++) PetscCall(PetscFree(L->tri[i]));
  PetscCall(PetscFree(L->tri));
  PetscCall(PetscFree(L->cnt));
  PetscCall(PetscMemzero(L, sizeof(*L)));
  PetscFunctionReturn(0);
}

static PetscErrorCode lists_grow(LmPartLists *L, LmInt n)
{
  PetscFunctionBegin;
  if (n > L->cap) {
    LmInt   cap = PetscMax(2 * L->cap, n + 16), *cnt;
    LmInt **tri;
    PetscCall(PetscCalloc1(cap, &cnt));
    PetscCall(PetscCalloc1(cap, &tri));
    if (L->n) {
      PetscCall(PetscArraycpy(cnt, L->cnt, L->n));
      PetscCall(PetscArraycpy(tri, L->tri, L->n));
    }
    PetscCall(PetscFree(L->cnt));
    PetscCall(PetscFree(L->tri));
    L->cnt = cnt, L->tri = tri, L->cap = cap;
  }
  for (LmInt i = L->n; i < n; i++) L->cnt[i] = 0, L->tri[i] = NULL;
  if (n > L->n) L->n = n;
  PetscFunctionReturn(0);
}

/* after a split of the triangles `list` (previously all part `which`): lists of which and new ids */
static PetscErrorCode lists_update(LmPartLists *L, const LmInt *part, LmInt which, LmInt np0, LmInt np1, LmInt nl, const LmInt *list)
{
  PetscFunctionBegin;
  PetscCall(lists_grow(L, np1));
  for (LmInt i = 0; i < nl; i++) {
    LmInt q = part[list[i]];
    if (q == which || q >= np0) L->cnt[q]++;
  }
  LmInt *keep = L->tri[which];
  L->tri[which] = NULL;
  for (LmInt q = np0; q < np1; q++) PetscCall(PetscMalloc1(L->cnt[q] + 1, &L->tri[q]));
  PetscCall(PetscMalloc1(L->cnt[which] - nl + 1 > 0 ? L->cnt[which] - nl + 1 : 1, &L->tri[which]));
  for (LmInt q = np0; q < np1; q++) L->cnt[q] = 0;
  L->cnt[which] = 0;
  for (LmInt i = 0; i < nl; i++) {
    LmInt q = part[list[i]];
    L->tri[q][L->cnt[q]++] = list[i];
  }
  PetscCall(PetscFree(keep));
  PetscFunctionReturn(0);
}

PetscErrorCode LmPartitionSplit(LmSurface s, LmInt *part, LmInt which, LmInt *npart, LmPartLists *L)
{
  LmInt n = L->cnt[which], *list, np0 = *npart;

  PetscFunctionBegin;
  PetscCall(LmSurfaceBuildAdjacency(s));
  if (n <= 1) PetscFunctionReturn(0);
  PetscCall(PetscMalloc1(n, &list));
  PetscCall(PetscArraycpy(list, L->tri[which], n));
  L->cnt[which] += n; /* lists_update subtracts the old count */
  PetscCall(bisect(s, part, n, list, npart));
  L->cnt[which] -= n;
  PetscCall(lists_update(L, part, which, np0, *npart, n, list));
  PetscCall(PetscFree(list));
  PetscFunctionReturn(0);
}

PetscErrorCode LmPartitionSurface(LmSurface s, double maxaspect, double minarea, LmInt *part, LmInt *npart, LmPartLists *L)
{
  LmInt *stack, n;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(L, sizeof(*L)));
  PetscCall(LmSurfaceBuildAdjacency(s));
  /* components of equal tag (tag changes and non-manifold edges cut) */
  for (LmInt t = 0; t < s->ntri; t++) part[t] = -1;
  *npart = 0;
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &stack));
  for (LmInt t0 = 0; t0 < s->ntri; t0++) {
    if (part[t0] >= 0) continue;
    LmInt id = (*npart)++;
    n        = 0;
    stack[n++] = t0;
    part[t0]   = id;
    while (n) {
      LmInt t = stack[--n];
      for (int e = 0; e < 3; e++) {
        LmInt u = s->nbr[3 * t + e];
        if (u < 0 || part[u] >= 0 || s->tag[u] != s->tag[t]) continue;
        part[u]    = id;
        stack[n++] = u;
      }
    }
  }
  PetscCall(PetscFree(stack));
  PetscCall(lists_grow(L, *npart));
  for (LmInt t = 0; t < s->ntri; t++) L->cnt[part[t]]++;
  for (LmInt q = 0; q < *npart; q++) {
    PetscCall(PetscMalloc1(L->cnt[q] + 1, &L->tri[q]));
    L->cnt[q] = 0;
  }
  for (LmInt t = 0; t < s->ntri; t++) L->tri[part[t]][L->cnt[part[t]]++] = t;
  /* recursive bisection: a bisected part keeps its id for one side and is looked at again */
  for (LmInt which = 0; which < *npart; which++) {
    LmInt   nl = L->cnt[which], chi, genus;
    LmPatch p;
    double  aspect = 0;
    if (nl <= 1) continue;
    PetscCall(LmPatchBuild(s, nl, L->tri[which], &p));
    LmPatchGenus(&p, &chi, &genus);
    PetscBool disc = genus == 0 && p.nloops == 1;
    LmInt     nloops = p.nloops;
    PetscCall(LmPatchFree(&p));
    p.nloops = nloops;
    /* a patch smaller than minarea (a few output triangles) needs no well-shaped map: it is never
       split for its aspect ratio (raw staircase pieces are needle-like at every scale) */
    if (disc && nl >= 64) {
      double area = 0;
      for (LmInt i = 0; i < nl; i++) {
        const LmInt *v = s->tri + 3 * L->tri[which][i];
        double       e1[3], e2[3], c[3];
        LmSub3(s->xyz + 3 * v[1], s->xyz + 3 * v[0], e1);
        LmSub3(s->xyz + 3 * v[2], s->xyz + 3 * v[0], e2);
        LmCross3(e1, e2, c);
        area += 0.5 * LmNorm3(c);
      }
      if (area > minarea) PetscCall(LmPartitionAspect(s, nl, L->tri[which], &aspect));
    }
    if (getenv("LUMEN_DEBUG_PARTITION") && (!disc || aspect > maxaspect)) fprintf(stderr, "partition: part %d, %d triangles, genus %d, loops %d, aspect %g: split\n", (int)which, (int)nl, (int)genus, (int)p.nloops, aspect);
    if (!disc || aspect > maxaspect) {
      PetscCall(LmPartitionSplit(s, part, which, npart, L));
      which--;
    }
  }
  PetscFunctionReturn(0);
}
