/* Vertex welding by spatial hashing (uniform grid in a hash table, e.g. Teschner et al., "Optimized spatial
 * hashing for collision detection of deformable objects", VMV 2003).
 *
 * The grid cell is 64 x the tolerance, so a point is within tol of a cell face only rarely and usually
 * one cell is probed.  Points are visited in index order; a point within tol of an earlier representative
 * is merged into it (greedy clustering, deterministic), otherwise it becomes a representative itself.
 * Cost O(n) expected. */
#include "repair_impl.h"
#include <math.h>

typedef struct {
  double        org[3], h;
  uint64_t      mask;
  LmInt        *table; /* head representative per slot, -1 empty; its cell is recomputed from its point */
  const double *xyz;
} Grid;

static inline void cell_of(const Grid *g, const double *x, int64_t c[3])
{
  for (int d = 0; d < 3; d++) c[d] = (int64_t)floor((x[d] - g->org[d]) / g->h);
}

static inline uint64_t hash3(int64_t i, int64_t j, int64_t k)
{
  uint64_t x = (uint64_t)i * 0x9E3779B97F4A7C15ull ^ (uint64_t)j * 0xC2B2AE3D27D4EB4Full ^ (uint64_t)k * 0x165667B19E3779F9ull;
  x ^= x >> 29;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 32;
  return x;
}

/* slot of cell (i,j,k): existing or the empty slot where it would go */
static inline uint64_t slot_of(const Grid *g, int64_t i, int64_t j, int64_t k)
{
  uint64_t sl = hash3(i, j, k) & g->mask;
  for (;; sl = (sl + 1) & g->mask) {
    int64_t c[3];
    if (g->table[sl] < 0) return sl;
    cell_of(g, &g->xyz[3 * (size_t)g->table[sl]], c);
    if (c[0] == i && c[1] == j && c[2] == k) return sl;
  }
}

PetscErrorCode LmRepairWeld(LmSurface s, double tol, LmInt *nmerged)
{
  Grid    g;
  double  bbox[6], diag, tol2 = tol * tol;
  LmInt  *map, *next, nm = 0;
  size_t  nslot = 16;

  PetscFunctionBegin;
  PetscCheck(tol >= 0 && isfinite(tol), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "weld tolerance %g must be finite and >= 0", tol);
  if (nmerged) *nmerged = 0;
  if (!s->np) PetscFunctionReturn(0);
  PetscCall(LmSurfaceBoundingBox(s, bbox, &diag));
  g.h = 64 * tol;
  if (g.h < 1e-9 * diag) g.h = 1e-9 * diag; /* keeps cell coordinates well inside int64 */
  if (!(g.h > 0)) g.h = 1;
  for (int d = 0; d < 3; d++) g.org[d] = bbox[d];
  while (nslot < 2 * (size_t)s->np) nslot *= 2;
  g.mask = nslot - 1;
  PetscCall(PetscMalloc1(nslot, &g.table));
  g.xyz = s->xyz;
  for (size_t i = 0; i < nslot; i++) g.table[i] = -1;
  PetscCall(PetscMalloc1((size_t)s->np, &map));
  PetscCall(PetscMalloc1((size_t)s->np, &next));
  for (LmInt p = 0; p < s->np; p++) {
    const double *x = &s->xyz[3 * (size_t)p];
    int64_t       c[3];
    int           lo[3], hi[3];
    LmInt         found = -1;
    for (int d = 0; d < 3; d++) {
      double f = (x[d] - g.org[d]) / g.h;
      c[d]     = (int64_t)floor(f); /* the same expression as cell_of() */
      double r = (f - (double)c[d]) * g.h; /* distance to the lower face */
      lo[d]    = (r <= tol) ? -1 : 0;
      hi[d]    = (g.h - r <= tol) ? 1 : 0;
    }
    uint64_t own = slot_of(&g, c[0], c[1], c[2]);
    for (int di = lo[0]; di <= hi[0] && found < 0; di++)
      for (int dj = lo[1]; dj <= hi[1] && found < 0; dj++)
        for (int dk = lo[2]; dk <= hi[2] && found < 0; dk++) {
          uint64_t sl = (di || dj || dk) ? slot_of(&g, c[0] + di, c[1] + dj, c[2] + dk) : own;
          for (LmInt q = g.table[sl]; q >= 0; q = next[q]) {
            const double *y = &s->xyz[3 * (size_t)q];
            double        d2 = (x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) + (x[2] - y[2]) * (x[2] - y[2]);
            if (d2 <= tol2) {
              found = q;
              break;
            }
          }
        }
    if (found >= 0) {
      map[p] = found;
      nm++;
    } else {
      map[p]       = p;
      next[p]      = g.table[own];
      g.table[own] = p;
    }
  }
  for (size_t k = 0; k < 3 * (size_t)s->ntri; k++) s->tri[k] = map[s->tri[k]];
  PetscCall(PetscFree(map));
  PetscCall(PetscFree(next));
  PetscCall(PetscFree(g.table));
  PetscCall(LmSurfaceRemoveUnusedPoints(s, NULL));
  PetscCall(LmSurfaceInvalidate(s));
  if (nmerged) *nmerged = nm;
  PetscFunctionReturn(0);
}
