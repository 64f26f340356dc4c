/* Voxelisation of a phantom and marching-cubes extraction on a sparse brick grid.
 *
 * Sampling.  The grid has nodes x = o + h (i, j, k); each node gets the partial-volume intensity
 *   v = clamp(1/2 - (phi(x) + a h N(x)) / (b h), 0, 1)      (b > 0; v = [phi + a h N < 0] for b = 0)
 * with phi the implicit model (implicit.c), N the seeded smooth noise (noise.c, feature size 4 h),
 * a = -phantom_noise and b = -phantom_blur: a linear ramp of width b h across the wall, i.e. a CT
 * voxel's partial-volume fraction for a box point-spread function of width b h, clamped like a
 * saturated image.  v = 1/2 is the wall.  Values within 1e-6 of 1/2 are moved off it so that no vertex
 * falls on a node.
 *
 * Sparsity.  Nodes are grouped in bricks of B^3 (B = 8).  An octree over the bricks is descended
 * with, per box, the list of primitives that can matter in it: with L the Lipschitz bound of phi and R
 * the half diagonal of the box, phi(x) lies in [phi(c) - L R, phi(c) + L R]; the box is uniform (all
 * v = 0 or all v = 1) when that interval, widened by the noise bound a h, misses [-b h/2, b h/2];
 * a primitive is dropped when its lower bound d_i(c) - L R exceeds min_j d_j(c) + L R + max blend.
 * Only the nodes of mixed bricks are evaluated.
 *
 * Extraction.  The grid is cut in slabs of brick layers; each slab, cropped to its mixed bricks, is
 * handed to vtkFlyingEdges3D (mc_vtk.cxx) at iso-value 1/2.  Every output vertex lies on a grid edge,
 * which the interpolated global node indices identify exactly; vertices are welded across slabs by
 * that edge key.  Each cell is contoured by exactly one slab, so the result is the marching-cubes
 * surface of the whole grid: closed (the grid has a margin of outside nodes) and edge-manifold. */
#include "phantom_impl.h"
#include "mc_vtk.h"
#include <math.h>

#define BR 8 /* brick size in nodes */

typedef struct {
  LmPhantomModel m;
  double         h, o[3], thr, noise_amp, noise_bound, blur, cell;
  uint64_t       seed;
  PetscInt       N[3], nb[3];
  int           *state;          /* per brick: 0 outside, 1 inside, 2 + k mixed brick k */
  float         *val;            /* BR^3 values per mixed brick */
  PetscInt       nmixed, mixcap;
  int           *candbuf;        /* per octree depth, nprim ints */
  double        *dbuf;           /* per octree depth, nprim doubles */
  double         phibuf[BR * BR * BR];
} Sampler;

static inline float node_value(const Sampler *S, double phi)
{
  double v;
  if (S->blur > 0) v = LmPhClamp(0.5 - phi / (S->blur * S->h), 0.0, 1.0);
  else v = phi < 0 ? 1.0 : 0.0;
  if (PetscAbsReal(v - 0.5) < 1e-6) v = v >= 0.5 ? 0.5 + 1e-6 : 0.5 - 1e-6;
  return (float)v;
}

static PetscErrorCode sample_brick(Sampler *S, PetscInt bx, PetscInt by, PetscInt bz, const int *cand, int ncand)
{
  float         *v;
  PetscInt       k;
  double        *phi = S->phibuf;
  const PetscInt base[3] = {bx * BR, by * BR, bz * BR};

  PetscFunctionBegin;
  if (S->nmixed == S->mixcap) {
    float   *w;
    PetscInt nc = S->mixcap ? 2 * S->mixcap : 1024;
    PetscCall(PetscMalloc1((size_t)nc * BR * BR * BR, &w));
    if (S->nmixed) PetscCall(PetscArraycpy(w, S->val, (size_t)S->nmixed * BR * BR * BR));
    PetscCall(PetscFree(S->val));
    S->val    = w;
    S->mixcap = nc;
  }
  k                                              = S->nmixed++;
  S->state[(bz * S->nb[1] + by) * S->nb[0] + bx] = 2 + (int)k;
  v                                              = &S->val[(size_t)k * BR * BR * BR];
  for (int c = 0, q = 0; c < BR; c++)
    for (int b = 0; b < BR; b++)
      for (int a = 0; a < BR; a++, q++) {
        double x[3];
        x[0]   = S->o[0] + S->h * (double)(base[0] + a);
        x[1]   = S->o[1] + S->h * (double)(base[1] + b);
        x[2]   = S->o[2] + S->h * (double)(base[2] + c);
        phi[q] = LmPhModelEvalList(S->m, cand, ncand, x);
      }
  if (S->noise_amp > 0) PetscCall(LmPhNoiseBlock(S->o, S->h, base, BR, S->cell, S->seed, S->noise_amp, phi));
  for (int q = 0; q < BR * BR * BR; q++) v[q] = node_value(S, phi[q]);
  PetscFunctionReturn(0);
}

static void fill_state(Sampler *S, PetscInt bx, PetscInt by, PetscInt bz, PetscInt size, int st)
{
  for (PetscInt z = bz; z < PetscMin(bz + size, S->nb[2]); z++)
    for (PetscInt y = by; y < PetscMin(by + size, S->nb[1]); y++)
      for (PetscInt x = bx; x < PetscMin(bx + size, S->nb[0]); x++) S->state[(z * S->nb[1] + y) * S->nb[0] + x] = st;
}

static PetscErrorCode descend(Sampler *S, PetscInt bx, PetscInt by, PetscInt bz, PetscInt size, const int *cand, int ncand, int depth)
{
  LmPhantomModel m = S->m;
  double         c[3], R, LR, dmin = PETSC_MAX_REAL, phi, lo, hi;
  int           *kept = &S->candbuf[(size_t)depth * m->nprim], nk = 0;
  double        *d    = &S->dbuf[(size_t)depth * m->nprim];

  PetscFunctionBegin;
  if (bx >= S->nb[0] || by >= S->nb[1] || bz >= S->nb[2]) PetscFunctionReturn(0);
  c[0] = S->o[0] + S->h * (double)(bx * BR) + 0.5 * S->h * (double)(size * BR);
  c[1] = S->o[1] + S->h * (double)(by * BR) + 0.5 * S->h * (double)(size * BR);
  c[2] = S->o[2] + S->h * (double)(bz * BR) + 0.5 * S->h * (double)(size * BR);
  R    = 0.5 * sqrt(3.0) * S->h * (double)(size * BR);
  LR   = m->lipschitz * R;
  for (int i = 0; i < ncand; i++) {
    d[i] = LmPhPrimEval(&m->prim[cand[i]], c);
    if (d[i] < dmin) dmin = d[i];
  }
  /* within a group only its minimum matters; a group matters when it can come within the largest
     blend of the overall minimum */
  for (int i = 0, g = 0; i < ncand;) {
    int    j;
    double gmin = PETSC_MAX_REAL;
    while (cand[i] >= m->group[g].first + m->group[g].n) g++;
    for (j = i; j < ncand && cand[j] < m->group[g].first + m->group[g].n; j++) gmin = PetscMin(gmin, d[j]);
    if (gmin - LR <= dmin + LR + m->maxblend + 1e-9)
      for (int q = i; q < j; q++)
        if (d[q] - LR <= gmin + LR + 1e-9) kept[nk++] = cand[q];
    i = j;
  }
  phi = LmPhModelEvalList(m, kept, nk, c);
  lo  = phi - LR - S->noise_bound;
  hi  = phi + LR + S->noise_bound;
  if (lo > S->thr) fill_state(S, bx, by, bz, size, 0);
  else if (hi < -S->thr) fill_state(S, bx, by, bz, size, 1);
  else if (size == 1) PetscCall(sample_brick(S, bx, by, bz, kept, nk));
  else {
    PetscInt hs = size / 2;
    for (int q = 0; q < 8; q++) PetscCall(descend(S, bx + (q & 1) * hs, by + ((q >> 1) & 1) * hs, bz + ((q >> 2) & 1) * hs, hs, kept, nk, depth + 1));
  }
  PetscFunctionReturn(0);
}

/* open-addressing hash: 64-bit edge key -> vertex id */
typedef struct {
  uint64_t *key;
  LmInt    *id;
  size_t    cap, n;
} EdgeHash;

static inline uint64_t hmix(uint64_t z)
{
  z = (z ^ (z >> 33)) * 0xff51afd7ed558ccdULL;
  z = (z ^ (z >> 33)) * 0xc4ceb9fe1a85ec53ULL;
  return z ^ (z >> 33);
}

static PetscErrorCode hash_init(EdgeHash *H, size_t cap)
{
  PetscFunctionBegin;
  H->cap = 1024;
  while (H->cap < 2 * cap) H->cap *= 2;
  H->n = 0;
  PetscCall(PetscMalloc2(H->cap, &H->key, H->cap, &H->id));
  for (size_t i = 0; i < H->cap; i++) H->key[i] = UINT64_MAX;
  PetscFunctionReturn(0);
}

static PetscErrorCode hash_grow(EdgeHash *H)
{
  EdgeHash G;

  PetscFunctionBegin;
  PetscCall(hash_init(&G, H->cap));
  for (size_t i = 0; i < H->cap; i++)
    if (H->key[i] != UINT64_MAX) {
      size_t p = hmix(H->key[i]) & (G.cap - 1);
      while (G.key[p] != UINT64_MAX) p = (p + 1) & (G.cap - 1);
      G.key[p] = H->key[i];
      G.id[p]  = H->id[i];
      G.n++;
    }
  PetscCall(PetscFree2(H->key, H->id));
  *H = G;
  PetscFunctionReturn(0);
}

/* find key; if absent insert with id = *id (returned 1 in *inserted) */
static PetscErrorCode hash_get(EdgeHash *H, uint64_t key, LmInt *id, int *inserted)
{
  size_t p;

  PetscFunctionBegin;
  if (2 * (H->n + 1) > H->cap) PetscCall(hash_grow(H));
  p = hmix(key) & (H->cap - 1);
  while (H->key[p] != UINT64_MAX && H->key[p] != key) p = (p + 1) & (H->cap - 1);
  if (H->key[p] == key) {
    *id       = H->id[p];
    *inserted = 0;
  } else {
    H->key[p] = key;
    H->id[p]  = *id;
    H->n++;
    *inserted = 1;
  }
  PetscFunctionReturn(0);
}

static inline float grid_value(const Sampler *S, PetscInt i, PetscInt j, PetscInt k)
{
  int st = S->state[((k / BR) * S->nb[1] + j / BR) * S->nb[0] + i / BR];
  if (st < 2) return (float)st;
  return S->val[(size_t)(st - 2) * BR * BR * BR + ((k % BR) * BR + j % BR) * BR + i % BR];
}

static PetscErrorCode extract(Sampler *S, LmSurface s)
{
  const PetscInt slab = 2; /* brick layers per slab */
  EdgeHash       H;
  float         *vals = NULL;
  double        *ijk  = NULL;
  size_t         bufcap = 0;

  PetscFunctionBegin;
  PetscCall(hash_init(&H, (size_t)S->nmixed * 200));
  for (PetscInt kz0 = 0; kz0 < S->nb[2]; kz0 += slab) {
    PetscInt kz1 = PetscMin(kz0 + slab, S->nb[2]), lo[3], hi[3], dims[3], bmin[2] = {PETSC_MAX_INT, PETSC_MAX_INT}, bmax[2] = {-1, -1};
    long     npts, ntri, *tri;
    double  *pts;
    LmInt   *map;
    int      rc;
    size_t   nn;

    for (PetscInt z = kz0; z < kz1; z++)
      for (PetscInt y = 0; y < S->nb[1]; y++)
        for (PetscInt x = 0; x < S->nb[0]; x++)
          if (S->state[(z * S->nb[1] + y) * S->nb[0] + x] >= 2) {
            bmin[0] = PetscMin(bmin[0], x);
            bmax[0] = PetscMax(bmax[0], x);
            bmin[1] = PetscMin(bmin[1], y);
            bmax[1] = PetscMax(bmax[1], y);
          }
    if (bmax[0] < 0) continue;
    lo[0] = bmin[0] * BR;
    hi[0] = PetscMin((bmax[0] + 1) * BR, S->N[0] - 1);
    lo[1] = bmin[1] * BR;
    hi[1] = PetscMin((bmax[1] + 1) * BR, S->N[1] - 1);
    lo[2] = kz0 * BR;
    hi[2] = PetscMin(kz1 * BR, S->N[2] - 1);
    for (int d = 0; d < 3; d++) dims[d] = (int)(hi[d] - lo[d] + 1);
    nn = (size_t)dims[0] * dims[1] * dims[2];
    if (nn > bufcap) {
      PetscCall(PetscFree(vals));
      PetscCall(PetscFree(ijk));
      bufcap = nn;
      PetscCall(PetscMalloc1(nn, &vals));
      PetscCall(PetscMalloc1(3 * nn, &ijk));
    }
    for (PetscInt k = lo[2], q = 0; k <= hi[2]; k++)
      for (PetscInt j = lo[1]; j <= hi[1]; j++)
        for (PetscInt i = lo[0]; i <= hi[0]; i++, q++) {
          vals[q]        = grid_value(S, i, j, k);
          ijk[3 * q + 0] = (double)i;
          ijk[3 * q + 1] = (double)j;
          ijk[3 * q + 2] = (double)k;
        }
    rc = LmMcVtkExtract(dims, vals, ijk, 0.5, &npts, &pts, &ntri, &tri);
    PetscCheck(rc != 2, PETSC_COMM_SELF, PETSC_ERR_MEM, "phantom: out of memory in marching cubes (slab %d of %d nodes)", (int)(kz0 / slab), (int)nn);
    PetscCheck(rc == 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "phantom: VTK marching cubes failed on slab %d", (int)(kz0 / slab));
    PetscCall(PetscMalloc1(npts ? npts : 1, &map));
    for (long p = 0; p < npts; p++) {
      const double *c    = &pts[3 * p];
      int           axis = 0, ins = 0;
      double        fr   = -1, x[3];
      int64_t       g[3];
      uint64_t      key;
      LmInt         id = s->np;
      for (int d = 0; d < 3; d++) {
        double f = PetscAbsReal(c[d] - floor(c[d] + 0.5));
        if (f > fr) {
          fr   = f;
          axis = d;
        }
      }
      for (int d = 0; d < 3; d++) {
        g[d] = d == axis ? (int64_t)floor(c[d]) : (int64_t)floor(c[d] + 0.5);
        x[d] = S->o[d] + S->h * (d == axis ? c[d] : (double)g[d]);
      }
      PetscCheck(fr > 1e-9, PETSC_COMM_SELF, PETSC_ERR_PLIB, "phantom: marching-cubes vertex at a grid node (%g %g %g)", c[0], c[1], c[2]);
      key = ((((uint64_t)g[2] * (uint64_t)S->N[1] + (uint64_t)g[1]) * (uint64_t)S->N[0] + (uint64_t)g[0]) * 3u) + (uint64_t)axis;
      PetscCall(hash_get(&H, key, &id, &ins));
      if (ins) PetscCall(LmSurfaceAddPoint(s, x, NULL));
      map[p] = id;
    }
    PetscCall(LmSurfaceReserve(s, s->np, s->ntri + (LmInt)ntri));
    for (long t = 0; t < ntri; t++) {
      LmInt a = map[tri[3 * t]], b = map[tri[3 * t + 1]], c = map[tri[3 * t + 2]];
      if (a == b || b == c || c == a) continue;
      PetscCall(LmSurfaceAddTriangle(s, a, b, c, LM_TAG_WALL, NULL));
    }
    PetscCall(PetscFree(map));
    LmMcVtkFree(pts, tri);
  }
  PetscCall(PetscFree(vals));
  PetscCall(PetscFree(ijk));
  PetscCall(PetscFree2(H.key, H.id));
  PetscFunctionReturn(0);
}

PetscErrorCode LmPhVoxelize(LmPhantomModel m, const LmPhantomOptions *o, double h, LmSurface s, LmPhantomInfo *info)
{
  Sampler        S;
  const double   frac[3] = {0.2713, 0.3371, 0.4129};
  PetscInt       size = 1, nbt;
  int           *all;
  PetscLogDouble t0, t1, t2;
  double         margin;

  PetscFunctionBegin;
  PetscCall(PetscTime(&t0));
  PetscCall(PetscMemzero(&S, sizeof(S)));
  S.m           = m;
  S.h           = h;
  S.blur        = o->blur;
  S.thr         = 0.5 * o->blur * h + 1e-12;
  S.noise_amp   = o->noise * h;
  S.noise_bound = S.noise_amp * 1.0000001;
  S.cell        = 4 * h;
  S.seed        = (uint64_t)o->seed;
  margin        = 3 * h + S.thr + S.noise_bound + m->maxblend;
  for (int d = 0; d < 3; d++) {
    double   lo = m->bbox[d] - margin, hi = m->bbox[d + 3] + margin;
    PetscInt n;
    S.o[d] = h * (floor(lo / h + 1e-7) + frac[d] - 1.0); /* 1e-7: the same grid for any -phantom_scale */
    n      = (PetscInt)ceil((hi - S.o[d]) / h - 1e-7) + 1;
    S.nb[d] = (n + BR - 1) / BR;
    S.N[d]  = S.nb[d] * BR;
    PetscCheck((double)S.N[d] < 2e6, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "phantom: spacing %g mm gives %d voxels along an axis; use a larger -phantom_spacing", h, (int)S.N[d]);
    while (size < S.nb[d]) size *= 2;
  }
  nbt = S.nb[0] * S.nb[1] * S.nb[2];
  PetscCheck((double)S.nb[0] * S.nb[1] * S.nb[2] < 1.5e9, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "phantom: spacing %g mm gives too many bricks; use a larger -phantom_spacing", h);
  PetscCall(PetscMalloc1(nbt, &S.state));
  {
    int depth = 1;
    for (PetscInt q = size; q > 1; q /= 2) depth++;
    PetscCall(PetscMalloc2((size_t)(depth + 1) * m->nprim, &S.candbuf, (size_t)(depth + 1) * m->nprim, &S.dbuf));
  }
  PetscCall(PetscMalloc1(m->nprim, &all));
  for (int i = 0; i < m->nprim; i++) all[i] = i;
  PetscCall(descend(&S, 0, 0, 0, size, all, m->nprim, 0));
  PetscCall(PetscFree(all));
  PetscCall(PetscTime(&t1));
  PetscCall(extract(&S, s));
  PetscCall(PetscTime(&t2));
  if (info) {
    for (int d = 0; d < 3; d++) info->grid[d] = S.N[d];
    info->nbricks     = nbt;
    info->nmixed      = S.nmixed;
    info->nsampled    = S.nmixed * BR * BR * BR;
    info->time_sample = t1 - t0;
    info->time_mc     = t2 - t1;
  }
  PetscCall(PetscFree(S.state));
  PetscCall(PetscFree(S.val));
  PetscCall(PetscFree2(S.candbuf, S.dbuf));
  /* outward orientation: the marching-cubes surface is closed here */
  {
    double vol = 0;
    for (LmInt t = 0; t < s->ntri; t++) {
      const double *a = &s->xyz[3 * s->tri[3 * t]], *b = &s->xyz[3 * s->tri[3 * t + 1]], *c = &s->xyz[3 * s->tri[3 * t + 2]];
      double        bc[3];
      LmCross3(b, c, bc);
      vol += LmDot3(a, bc);
    }
    if (vol < 0)
      for (LmInt t = 0; t < s->ntri; t++) {
        LmInt q         = s->tri[3 * t + 1];
        s->tri[3 * t + 1] = s->tri[3 * t + 2];
        s->tri[3 * t + 2] = q;
      }
  }
  PetscCall(LmSurfaceInvalidate(s));
  PetscFunctionReturn(0);
}
