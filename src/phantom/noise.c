/* Smooth seeded value noise (Perlin, "Improving noise", SIGGRAPH 2002, quintic fade; values instead of
 * gradients at the lattice nodes).  Lattice values come from a 64-bit integer hash of (i, j, k, seed)
 * (the SplitMix64 finaliser, Steele, Lea, Flood, OOPSLA 2014), so the field is identical on every
 * platform and run.  Two octaves (cell and cell/2, weights 2/3 and 1/3): |noise| <= 1, C2 smooth. */
#include "phantom_impl.h"
#include <math.h>

static inline uint64_t mix64(uint64_t z)
{
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

static inline double lattice(int64_t i, int64_t j, int64_t k, uint64_t seed)
{
  uint64_t h = mix64(seed * 0x9e3779b97f4a7c15ULL + 0x632be59bd9b4e019ULL);
  h          = mix64(h ^ (uint64_t)i);
  h          = mix64(h ^ ((uint64_t)j * 0xff51afd7ed558ccdULL));
  h          = mix64(h ^ ((uint64_t)k * 0xc4ceb9fe1a85ec53ULL));
  return (double)(h >> 11) * (2.0 / 9007199254740992.0) - 1.0; /* [-1, 1) */
}

static inline double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }

static double octave(const double x[3], double cell, uint64_t seed)
{
  double  u[3], w[3], v = 0;
  int64_t i0[3];
  for (int d = 0; d < 3; d++) {
    double q = x[d] / cell, f = floor(q);
    i0[d]    = (int64_t)f;
    u[d]     = fade(q - f);
  }
  for (int c = 0; c < 8; c++) {
    double wt = 1;
    for (int d = 0; d < 3; d++) {
      w[d] = (c >> d) & 1 ? u[d] : 1 - u[d];
      wt *= w[d];
    }
    v += wt * lattice(i0[0] + (c & 1), i0[1] + ((c >> 1) & 1), i0[2] + ((c >> 2) & 1), seed);
  }
  return v;
}

double LmPhNoise(const double x[3], double cell, uint64_t seed)
{
  return (2.0 * octave(x, cell, seed) + octave(x, 0.5 * cell, seed + 7919)) / 3.0;
}

/* one octave on a block: separable per-axis fade weights, lattice values cached for the block */
static PetscErrorCode octave_block(const double o[3], double h, const PetscInt base[3], int n, double cell, uint64_t seed, double amp, double *out)
{
  int64_t *idx, lo[3], nl[3];
  double  *u, *lat;

  PetscFunctionBegin;
  PetscCall(PetscMalloc2(3 * n, &idx, 3 * n, &u));
  for (int d = 0; d < 3; d++) {
    int64_t mn = INT64_MAX, mx = INT64_MIN;
    for (int a = 0; a < n; a++) {
      double x = o[d] + h * (double)(base[d] + a), q = x / cell, f = floor(q);
      idx[d * n + a] = (int64_t)f;
      u[d * n + a]   = fade(q - f);
      mn             = PetscMin(mn, (int64_t)f);
      mx             = PetscMax(mx, (int64_t)f);
    }
    lo[d] = mn;
    nl[d] = mx - mn + 2;
  }
  PetscCall(PetscMalloc1(nl[0] * nl[1] * nl[2], &lat));
  for (int64_t k = 0; k < nl[2]; k++)
    for (int64_t j = 0; j < nl[1]; j++)
      for (int64_t i = 0; i < nl[0]; i++) lat[(k * nl[1] + j) * nl[0] + i] = lattice(lo[0] + i, lo[1] + j, lo[2] + k, seed);
  for (int c = 0, q = 0; c < n; c++)
    for (int b = 0; b < n; b++)
      for (int a = 0; a < n; a++, q++) {
        const int64_t ii = idx[a] - lo[0], jj = idx[n + b] - lo[1], kk = idx[2 * n + c] - lo[2];
        const double  ux = u[a], uy = u[n + b], uz = u[2 * n + c];
        double        v = 0;
        for (int e = 0; e < 8; e++) {
          double w = ((e & 1) ? ux : 1 - ux) * (((e >> 1) & 1) ? uy : 1 - uy) * (((e >> 2) & 1) ? uz : 1 - uz);
          v += w * lat[((kk + ((e >> 2) & 1)) * nl[1] + jj + ((e >> 1) & 1)) * nl[0] + ii + (e & 1)];
        }
        out[q] += amp * v;
      }
  PetscCall(PetscFree(lat));
  PetscCall(PetscFree2(idx, u));
  PetscFunctionReturn(0);
}

PetscErrorCode LmPhNoiseBlock(const double o[3], double h, const PetscInt base[3], int n, double cell, uint64_t seed, double amp, double *out)
{
  PetscFunctionBegin;
  PetscCall(octave_block(o, h, base, n, cell, seed, amp * 2.0 / 3.0, out));
  PetscCall(octave_block(o, h, base, n, 0.5 * cell, seed + 7919, amp / 3.0, out));
  PetscFunctionReturn(0);
}
