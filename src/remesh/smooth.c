/* Taubin's lambda/mu smoothing (Taubin, "A signal processing approach to fair surface design",
 * SIGGRAPH 1995): alternating Laplacian steps with lambda > 0 and mu < -lambda form a low-pass
 * filter that removes staircase noise without the shrinkage of plain Laplacian smoothing.  Vertices on
 * open boundaries and tag boundaries stay.  With maxdisp > 0 no vertex ends farther than maxdisp from
 * where it started (each step's result is pulled back onto that ball): the filter keeps its effect on
 * the staircase's small steps but cannot cut a convex corner of the input (the top of a segmented
 * arch: 4.2 voxels moved by 10 iterations, more than the 0.5 %-of-diagonal distance budget). */
#include "remeshimpl.h"

PetscErrorCode LmTaubinSmooth(LmSurface s, LmInt iterations, double lambda, double mu, double maxdisp, double *maxmove)
{
  double        *x0, *acc;
  LmInt         *cnt;
  unsigned char *lock;

  PetscFunctionBegin;
  PetscCall(LmSurfaceBuildAdjacency(s));
  PetscCall(PetscMalloc4(3 * (size_t)s->np + 1, &x0, 3 * (size_t)s->np + 1, &acc, (size_t)s->np + 1, &cnt, (size_t)s->np + 1, &lock));
  PetscCall(PetscArraycpy(x0, s->xyz, 3 * s->np));
  PetscCall(PetscArrayzero(lock, s->np));
  for (LmInt t = 0; t < s->ntri; t++)
    for (int e = 0; e < 3; e++) {
      LmInt u = s->nbr[3 * t + e];
      if (u < 0 || s->tag[u] != s->tag[t]) lock[s->tri[3 * t + e]] = lock[s->tri[3 * t + (e + 1) % 3]] = 1;
    }
  for (LmInt it = 0; it < 2 * iterations; it++) {
    double f = it % 2 ? mu : lambda;
    PetscCall(PetscArrayzero(acc, 3 * s->np));
    PetscCall(PetscArrayzero(cnt, s->np));
    /* each undirected interior edge is seen twice (once per triangle): uniform weights */
    for (LmInt t = 0; t < s->ntri; t++)
      for (int e = 0; e < 3; e++) {
        LmInt a = s->tri[3 * t + e], b = s->tri[3 * t + (e + 1) % 3];
        for (int i = 0; i < 3; i++) {
          acc[3 * a + i] += s->xyz[3 * b + i];
          acc[3 * b + i] += s->xyz[3 * a + i];
        }
        cnt[a]++;
        cnt[b]++;
      }
    for (LmInt v = 0; v < s->np; v++) {
      if (lock[v] || !cnt[v]) continue;
      for (int i = 0; i < 3; i++) acc[3 * v + i] = s->xyz[3 * v + i] + f * (acc[3 * v + i] / cnt[v] - s->xyz[3 * v + i]);
    }
    for (LmInt v = 0; v < s->np; v++)
      if (!lock[v] && cnt[v]) {
        if (maxdisp > 0) {
          double d = LmDist3(acc + 3 * v, x0 + 3 * v);
          if (d > maxdisp)
            for (int i = 0; i < 3; i++) acc[3 * v + i] = x0[3 * v + i] + maxdisp / d * (acc[3 * v + i] - x0[3 * v + i]);
        }
        for (int i = 0; i < 3; i++) s->xyz[3 * v + i] = acc[3 * v + i];
      }
  }
  *maxmove = 0;
  for (LmInt v = 0; v < s->np; v++) *maxmove = PetscMax(*maxmove, LmDist3(x0 + 3 * v, s->xyz + 3 * v));
  PetscCall(PetscFree4(x0, acc, cnt, lock));
  PetscFunctionReturn(0);
}
