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
