/* Spatial reordering of the working mesh: the live tets are renumbered (and compacted, so the free
 * slots left by collapses disappear) along the Morton (Z-order) curve of their centroids, and the
 * vertices created by the adapter along the Morton curve of their positions, so that tets and vertices
 * close in space are close in memory.  A split appends its children and its new vertex at the end of
 * the arrays, so after a few sweeps the neighbours of a tet lie in as many far-apart regions as there
 * were sweeps, and walking a shell or a ball (the inner loop of every operation) misses the cache at
 * almost every step.  Morton order: G. M. Morton, "A computer oriented geodetic data base and a new
 * technique in file sequencing", IBM 1966).  The vertices of the input mesh keep their numbers (prisms and kept boundary triangles of the input
 * refer to them). */
#include "adaptimpl.h"
#include <string.h>

/* interleave the low 10 bits of x, y, z */
static inline uint32_t morton3(uint32_t x, uint32_t y, uint32_t z)
{
  uint32_t r = 0;
  for (int b = 0; b < 10; b++) r |= ((x >> b) & 1u) << (3 * b) | ((y >> b) & 1u) << (3 * b + 1) | ((z >> b) & 1u) << (3 * b + 2);
  return r;
}

/* key of point p in the box lo + [0, s)^3 */
static inline uint32_t point_key(const double p[3], const double lo[3], const double inv[3])
{
  uint32_t q[3];
  for (int k = 0; k < 3; k++) {
    double t = (p[k] - lo[k]) * inv[k];
    q[k]     = t <= 0 ? 0u : t >= 1023 ? 1023u : (uint32_t)t;
  }
  return morton3(q[0], q[1], q[2]);
}

/* order[] of n 30-bit keys, stable (LSD radix sort, 3 passes of 10 bits); key and tmp are scratch */
static PetscErrorCode radix_order(LmInt n, uint32_t *key, LmInt *order)
{
  LmInt    *o2, cnt[1025];
  uint32_t *k2;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1((size_t)n + 1, &o2));
  PetscCall(PetscMalloc1((size_t)n + 1, &k2));
  for (LmInt i = 0; i < n; i++) order[i] = i;
  for (int pass = 0; pass < 3; pass++) {
    int sh = 10 * pass;
    memset(cnt, 0, sizeof(cnt));
    for (LmInt i = 0; i < n; i++) cnt[((key[i] >> sh) & 1023u) + 1]++;
    for (int b = 0; b < 1024; b++) cnt[b + 1] += cnt[b];
    for (LmInt i = 0; i < n; i++) {
      LmInt d = cnt[(key[i] >> sh) & 1023u]++;
      o2[d] = order[i], k2[d] = key[i];
    }
    memcpy(order, o2, sizeof(LmInt) * (size_t)n);
    memcpy(key, k2, sizeof(uint32_t) * (size_t)n);
  }
  PetscCall(PetscFree(o2));
  PetscCall(PetscFree(k2));
  PetscFunctionReturn(0);
}

/* permute an array of n items of k LmInt (or k doubles): item i becomes old item from[i]; buf has room for n items */
static void permute_int(LmInt *a, int k, LmInt n, const LmInt *from, LmInt *buf)
{
  for (LmInt i = 0; i < n; i++)
    for (int j = 0; j < k; j++) buf[(size_t)k * i + j] = a[(size_t)k * from[i] + j];
  memcpy(a, buf, sizeof(LmInt) * (size_t)k * (size_t)n);
}
static void permute_real(double *a, int k, LmInt n, const LmInt *from, double *buf)
{
  for (LmInt i = 0; i < n; i++)
    for (int j = 0; j < k; j++) buf[(size_t)k * i + j] = a[(size_t)k * from[i] + j];
  memcpy(a, buf, sizeof(double) * (size_t)k * (size_t)n);
}

PetscErrorCode LmAMeshReorder(LmAMesh *M, LmInt nfixed)
{
  double    lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, inv[3];
  LmInt     np = M->np, nt = 0, n = PetscMax(M->nt, np), *from, *newid;
  uint32_t *key;
  void     *buf;

  PetscFunctionBegin;
  nfixed = PetscMin(nfixed, np);
  for (LmInt v = 0; v < np; v++)
    for (int k = 0; k < 3; k++) lo[k] = PetscMin(lo[k], M->xyz[3 * v + k]), hi[k] = PetscMax(hi[k], M->xyz[3 * v + k]);
  for (int k = 0; k < 3; k++) inv[k] = hi[k] > lo[k] ? 1024.0 / (hi[k] - lo[k]) : 0;
  PetscCall(PetscMalloc(PetscMax(sizeof(LmInt) * 8 * (size_t)M->nt, sizeof(double) * 6 * (size_t)np) + 16, &buf));
  PetscCall(PetscMalloc1((size_t)n + 1, &key));
  PetscCall(PetscMalloc1((size_t)n + 1, &from));
  PetscCall(PetscMalloc1((size_t)n + 1, &newid));

  /* vertices: from[i] the old id of new vertex i; the first nfixed stay */
  for (LmInt i = 0; i < nfixed; i++) from[i] = i;
  if (np > nfixed) {
    for (LmInt i = nfixed; i < np; i++) key[i - nfixed] = point_key(&M->xyz[3 * i], lo, inv);
    PetscCall(radix_order(np - nfixed, key, from + nfixed));
    for (LmInt i = nfixed; i < np; i++) from[i] += nfixed;
  }
  for (LmInt i = 0; i < np; i++) newid[from[i]] = i;
  permute_real(M->xyz, 3, np, from, (double *)buf);
  permute_real(M->met, 6, np, from, (double *)buf);
  permute_int(M->vflag, 1, np, from, (LmInt *)buf);
  permute_int(M->vtag, 1, np, from, (LmInt *)buf);
  permute_int(M->v2t, 1, np, from, (LmInt *)buf);
  permute_int(M->vmark, 1, np, from, (LmInt *)buf);
  permute_int(M->vtry, 1, np, from, (LmInt *)buf);
  for (LmInt t = 0; t < M->nt; t++)
    if (M->tet[8 * t] >= 0)
      for (int k = 0; k < 4; k++) M->tet[8 * t + k] = newid[M->tet[8 * t + k]];

  /* live tets, compacted: from[i] the old slot of new tet i */
  for (LmInt t = 0; t < M->nt; t++) {
    const LmInt *c = &M->tet[8 * t];
    double       g[3];
    if (c[0] < 0) continue;
    for (int k = 0; k < 3; k++) g[k] = 0.25 * (M->xyz[3 * c[0] + k] + M->xyz[3 * c[1] + k] + M->xyz[3 * c[2] + k] + M->xyz[3 * c[3] + k]);
    key[nt]  = point_key(g, lo, inv);
    newid[nt] = t; /* the old slot of live tet nt, before sorting */
    nt++;
  }
  PetscCall(radix_order(nt, key, from));
  for (LmInt i = 0; i < nt; i++) from[i] = newid[from[i]];
  for (LmInt t = 0; t < M->nt; t++) newid[t] = -1;
  for (LmInt i = 0; i < nt; i++) newid[from[i]] = i;
  permute_int(M->tet, 8, nt, from, (LmInt *)buf);
  permute_int(M->ftag, 4, nt, from, (LmInt *)buf);
  permute_int(M->region, 1, nt, from, (LmInt *)buf);
  permute_int(M->stamp, 1, nt, from, (LmInt *)buf);
  permute_int(M->mark, 1, nt, from, (LmInt *)buf);
  permute_real(M->qual, 1, nt, from, (double *)buf);
  for (int k = 0; k < 3; k++) permute_int(M->fail[k], 1, nt, from, (LmInt *)buf);
  for (LmInt i = 0; i < 4 * nt; i++) {
    LmInt a = M->tet[LM_AA(i)];
    if (a >= 0) M->tet[LM_AA(i)] = 4 * newid[a >> 2] + (a & 3);
  }
  for (LmInt v = 0; v < np; v++)
    if (M->v2t[v] >= 0) M->v2t[v] = newid[M->v2t[v]];
  for (LmInt t = nt; t < M->nt; t++) M->tet[8 * t] = -1, M->mark[t] = 0, M->stamp[t] = 0, M->fail[0][t] = M->fail[1][t] = M->fail[2][t] = 0;
  M->nt    = nt;
  M->nfree = 0;
  PetscCall(PetscFree(buf));
  PetscCall(PetscFree(key));
  PetscCall(PetscFree(from));
  PetscCall(PetscFree(newid));
  PetscFunctionReturn(0);
}
