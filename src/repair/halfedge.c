/* Half-edge matching, vertex corners and boundary loops: the flat-array adjacency the repair passes share.
 * Half-edges are bucketed by their smaller vertex with a counting sort and matched inside each bucket,
 * so every function here is O(n) in the number of triangles. */
#include "repair_impl.h"
#include <math.h>
#include <time.h>

PetscErrorCode LmRepairHalfEdges(LmSurface s, LmInt **twin_out, LmInt *nnm_out)
{
  LmInt  nh = 3 * s->ntri, *start, *he, *fill, *twin, *key, nnm = 0;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1((size_t)s->np + 1, &start));
  PetscCall(PetscMalloc1((size_t)nh + 1, &he));
  PetscCall(PetscMalloc1((size_t)nh + 1, &key));
  PetscCall(PetscMalloc1((size_t)nh + 1, &twin));
  for (LmInt h = 0; h < nh; h++) {
    LmInt a = s->tri[h], b = s->tri[LmHeNext(h)];
    start[PetscMin(a, b) + 1]++;
  }
  for (LmInt v = 0; v < s->np; v++) start[v + 1] += start[v];
  PetscCall(PetscMalloc1((size_t)s->np + 1, &fill));
  PetscCall(PetscArraycpy(fill, start, (size_t)s->np + 1));
  for (LmInt h = 0; h < nh; h++) {
    LmInt a = s->tri[h], b = s->tri[LmHeNext(h)], i = fill[PetscMin(a, b)]++;
    he[i]  = h;
    key[i] = PetscMax(a, b);
  }
  PetscCall(PetscFree(fill));
  for (LmInt v = 0; v < s->np; v++) {
    LmInt b0 = start[v], b1 = start[v + 1];
    for (LmInt i = b0 + 1; i < b1; i++) { /* insertion sort by the other end (buckets are small) */
      LmInt k = key[i], h = he[i], j = i - 1;
      while (j >= b0 && key[j] > k) {
        key[j + 1] = key[j];
        he[j + 1]  = he[j];
        j--;
      }
      key[j + 1] = k;
      he[j + 1]  = h;
    }
    for (LmInt i = b0; i < b1;) {
      LmInt j = i;
      while (j < b1 && key[j] == key[i]) j++;
      if (j - i == 1) twin[he[i]] = -1;
      else if (j - i == 2) {
        twin[he[i]]     = he[i + 1];
        twin[he[i + 1]] = he[i];
      } else {
        for (LmInt k = i; k < j; k++) twin[he[k]] = -2;
        nnm++;
      }
      i = j;
    }
  }
  PetscCall(PetscFree(start));
  PetscCall(PetscFree(he));
  PetscCall(PetscFree(key));
  *twin_out = twin;
  if (nnm_out) *nnm_out = nnm;
  PetscFunctionReturn(0);
}

PetscErrorCode LmRepairVertexCorners(LmSurface s, LmInt **start_out, LmInt **corner_out)
{
  LmInt nh = 3 * s->ntri, *start, *corner, *fill;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1((size_t)s->np + 1, &start));
  PetscCall(PetscMalloc1((size_t)nh + 1, &corner));
  for (LmInt h = 0; h < nh; h++) start[s->tri[h] + 1]++;
  for (LmInt v = 0; v < s->np; v++) start[v + 1] += start[v];
  PetscCall(PetscMalloc1((size_t)s->np + 1, &fill));
  PetscCall(PetscArraycpy(fill, start, (size_t)s->np + 1));
  for (LmInt h = 0; h < nh; h++) corner[fill[s->tri[h]]++] = h;
  PetscCall(PetscFree(fill));
  *start_out  = start;
  *corner_out = corner;
  PetscFunctionReturn(0);
}

PetscErrorCode LmRepairDeleteTriangles(LmSurface s, const char *del)
{
  LmInt n = 0;

  PetscFunctionBegin;
  for (LmInt t = 0; t < s->ntri; t++) {
    if (del[t]) continue;
    if (n != t) {
      for (int i = 0; i < 3; i++) s->tri[3 * n + i] = s->tri[3 * t + i];
      s->tag[n] = s->tag[t];
    }
    n++;
  }
  s->ntri = n;
  PetscCall(LmSurfaceInvalidate(s));
  PetscFunctionReturn(0);
}

double LmRepairTriangleArea(LmSurface s, LmInt t)
{
  const double *a = &s->xyz[3 * (size_t)s->tri[3 * t]], *b = &s->xyz[3 * (size_t)s->tri[3 * t + 1]], *c = &s->xyz[3 * (size_t)s->tri[3 * t + 2]];
  double        u[3], w[3], n[3];
  LmSub3(b, a, u);
  LmSub3(c, a, w);
  LmCross3(u, w, n);
  return 0.5 * LmNorm3(n);
}

/* Boundary loops: follow, from each unvisited boundary half-edge a->b, the boundary half-edge leaving b.
   After LmRepairSplitNonManifold every boundary vertex has exactly one outgoing boundary half-edge when
   the orientation is consistent; a vertex with several (inconsistent input) ends its loop early. */
PetscErrorCode LmRepairFindLoops(LmSurface s, LmRepairLoops *loops)
{
  LmInt *twin;

  PetscFunctionBegin;
  PetscCall(LmRepairHalfEdges(s, &twin, NULL));
  PetscCall(LmRepairFindLoopsTwin(s, twin, loops));
  PetscCall(PetscFree(twin));
  PetscFunctionReturn(0);
}

PetscErrorCode LmRepairFindLoopsTwin(LmSurface s, const LmInt *twin, LmRepairLoops *loops)
{
  LmInt *out, *seen, nb = 0, n = 0, nv = 0;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(loops, sizeof(*loops)));
  PetscCall(PetscMalloc1((size_t)s->np + 1, &out));
  for (LmInt v = 0; v < s->np; v++) out[v] = -1;
  for (LmInt h = 0; h < 3 * s->ntri; h++)
    if (twin[h] == -1) {
      out[s->tri[h]] = h;
      nb++;
    }
  PetscCall(PetscCalloc1((size_t)3 * s->ntri + 1, &seen));
  PetscCall(PetscMalloc1((size_t)nb + 2, &loops->start));
  PetscCall(PetscMalloc1((size_t)nb + 1, &loops->vert));
  loops->start[0] = 0;
  for (LmInt h0 = 0; h0 < 3 * s->ntri; h0++) {
    if (twin[h0] != -1 || seen[h0]) continue;
    LmInt h = h0, len = 0;
    while (h >= 0 && !seen[h] && twin[h] == -1) {
      seen[h]          = 1;
      loops->vert[nv++] = s->tri[h];
      len++;
      h = out[LmHeTo(s, h)];
    }
    if (h != h0 || len < 3) { /* not a clean loop: drop it */
      nv -= len;
      continue;
    }
    loops->start[++n] = nv;
  }
  loops->n = n;
  PetscCall(PetscFree(seen));
  PetscCall(PetscFree(out));
  PetscFunctionReturn(0);
}

PetscErrorCode LmRepairLoopsDestroy(LmRepairLoops *loops)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(loops->start));
  PetscCall(PetscFree(loops->vert));
  loops->n = 0;
  PetscFunctionReturn(0);
}

void LmRepairEigSym3(const double A[9], double w[3], double V[9])
{
  double a[3][3], v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) a[i][j] = A[3 * i + j];
  for (int sweep = 0; sweep < 50; sweep++) {
    double off = fabs(a[0][1]) + fabs(a[0][2]) + fabs(a[1][2]);
    if (off < 1e-300) break;
    for (int p = 0; p < 2; p++)
      for (int q = p + 1; q < 3; q++) {
        if (fabs(a[p][q]) < 1e-300) continue;
        double th = 0.5 * (a[q][q] - a[p][p]) / a[p][q];
        double t  = (th >= 0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1.0));
        double c = 1.0 / sqrt(t * t + 1.0), sn = t * c;
        for (int k = 0; k < 3; k++) { /* A <- A J */
          double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - sn * akq;
          a[k][q] = sn * akp + c * akq;
        }
        for (int k = 0; k < 3; k++) { /* A <- J^T A */
          double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - sn * aqk;
          a[q][k] = sn * apk + c * aqk;
        }
        for (int k = 0; k < 3; k++) {
          double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - sn * vkq;
          v[k][q] = sn * vkp + c * vkq;
        }
      }
  }
  int idx[3] = {0, 1, 2};
  for (int i = 0; i < 3; i++)
    for (int j = i + 1; j < 3; j++)
      if (a[idx[j]][idx[j]] < a[idx[i]][idx[i]]) {
        int tmp = idx[i];
        idx[i]  = idx[j];
        idx[j]  = tmp;
      }
  for (int i = 0; i < 3; i++) {
    w[i] = a[idx[i]][idx[i]];
    for (int k = 0; k < 3; k++) V[3 * k + i] = v[k][idx[i]];
  }
}

double LmRepairWallTime(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Fast topology of a surface from its half-edge twins (O(n)): boundary and non-manifold edges, used points,
   components, Euler characteristic, genus (closed manifold only, else -1), area and enclosed volume. */
PetscErrorCode LmRepairTopology(LmSurface s, LmRepairTopo *T)
{
  LmInt *twin, nnm, *uf, nh = 3 * s->ntri, nint = 0;
  char  *used;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(T, sizeof(*T)));
  PetscCall(LmRepairHalfEdges(s, &twin, &nnm));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &uf));
  PetscCall(PetscCalloc1((size_t)s->np + 1, &used));
  for (LmInt t = 0; t < s->ntri; t++) uf[t] = t;
  for (LmInt h = 0; h < nh; h++) {
    used[s->tri[h]] = 1;
    if (twin[h] == -1) T->nboundary++;
    else if (twin[h] >= 0) {
      nint++;
      if (s->tri[twin[h]] == s->tri[h]) T->ninconsistent++;
      LmInt a = LmUFFind(uf, h / 3), b = LmUFFind(uf, twin[h] / 3);
      if (a != b) uf[a] = b;
    }
  }
  T->ninconsistent /= 2;
  T->nnonmanifold = nnm;
  for (LmInt v = 0; v < s->np; v++) T->nused += used[v];
  for (LmInt t = 0; t < s->ntri; t++) T->ncomponents += uf[t] == t;
  /* edges: interior pairs, boundary ones, and the non-manifold ones (counted once each) */
  T->euler = T->nused - (nint / 2 + T->nboundary + nnm) + s->ntri;
  T->genus = -1;
  if (nnm == 0 && T->nboundary == 0) T->genus = (2 * T->ncomponents - T->euler) / 2;
  else if (nnm == 0) {
    LmRepairLoops L;
    PetscCall(LmRepairFindLoopsTwin(s, twin, &L));
    if (L.start[L.n] == T->nboundary) T->genus = (2 * T->ncomponents - T->euler - L.n) / 2;
    PetscCall(LmRepairLoopsDestroy(&L));
  }
  for (LmInt t = 0; t < s->ntri; t++) {
    const double *a = &s->xyz[3 * (size_t)s->tri[3 * t]], *b = &s->xyz[3 * (size_t)s->tri[3 * t + 1]], *c = &s->xyz[3 * (size_t)s->tri[3 * t + 2]];
    double        u[3], w[3], n[3];
    LmSub3(b, a, u);
    LmSub3(c, a, w);
    LmCross3(u, w, n);
    T->area += 0.5 * LmNorm3(n);
    LmCross3(b, c, n);
    T->volume += LmDot3(a, n) / 6.0;
  }
  PetscCall(PetscFree(used));
  PetscCall(PetscFree(uf));
  PetscCall(PetscFree(twin));
  PetscFunctionReturn(0);
}
