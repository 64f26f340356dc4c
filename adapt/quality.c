/* Element quality and edge lengths in a metric.
 * The radius ratio rho = 3 r_in / r_circ of a tet with volume V, total face area S and products
 * p, q, r of the lengths of opposite edges is rho = 216 V^2 / (S sqrt((p+q+r)(p+q-r)(p-q+r)(-p+q+r)))
 * (in-radius 3V/S; circumradius from Crelle's formula 24 V R = sqrt(...)).  In a constant metric m
 * the lengths are |e|_m = sqrt(e^T m e), the areas (1/2) sqrt(n^T adj(m) n) for the face normal n = u x v,
 * and the volume sqrt(det m) V. */
#include "adaptimpl.h"

const double LmAdaptHistEdges[LM_ADAPT_HIST_BINS + 1] = {0, 0.3, 0.5, 0.6, 0.70710678118654752, 1.0, 1.41421356237309505, 1.7, 2.0, 3.0, 1e300};

double LmMetricRadiusRatio(const double *a, const double *b, const double *c, const double *d, const double m[6]) { return LmARadiusRatio(a, b, c, d, m); }

/* the adapter's tet quality: radius ratio in the mean metric of the four vertices */
double LmAMeshTetQuality(LmAMesh *M, const LmInt c[4])
{
  double m[6];
  for (int j = 0; j < 6; j++) m[j] = 0.25 * (M->met[6 * c[0] + j] + M->met[6 * c[1] + j] + M->met[6 * c[2] + j] + M->met[6 * c[3] + j]);
  return LmARadiusRatio(&M->xyz[3 * c[0]], &M->xyz[3 * c[1]], &M->xyz[3 * c[2]], &M->xyz[3 * c[3]], m);
}

PetscErrorCode LmMeshComputeMetricStats(LmVolume v, const double *met, LmMeshMetricStats *st)
{
  LmInt *edges, ne;
  double sq = 0, sl = 0;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(st, sizeof(*st)));
  st->np   = v->np;
  st->ntet = v->ntet;
  st->qmin = 1e300;
  st->vmin = 1e300;
  st->lmin = 1e300;
  for (LmInt t = 0; t < v->ntet; t++) {
    const LmInt *c = &v->tet[4 * t];
    double       m[6] = {0, 0, 0, 0, 0, 0}, q, o;
    for (int k = 0; k < 4; k++)
      for (int j = 0; j < 6; j++) m[j] += 0.25 * met[6 * c[k] + j];
    q = LmMetricRadiusRatio(&v->xyz[3 * c[0]], &v->xyz[3 * c[1]], &v->xyz[3 * c[2]], &v->xyz[3 * c[3]], m);
    o = LmOrient3d(&v->xyz[3 * c[0]], &v->xyz[3 * c[1]], &v->xyz[3 * c[2]], &v->xyz[3 * c[3]]);
    if (o <= 0) st->ninverted++;
    st->vmin = PetscMin(st->vmin, o / 6.0);
    st->qmin = PetscMin(st->qmin, q);
    if (q < 0.1) st->nbad++;
    sq += q;
  }
  st->qmean = v->ntet ? sq / v->ntet : 0;
  PetscCall(LmVolumeEdges(v, &ne, &edges));
  st->nedges = ne;
  for (LmInt e = 0; e < ne; e++) {
    LmInt  a = edges[2 * e], b = edges[2 * e + 1];
    double l = LmMetricEdgeLength(&v->xyz[3 * a], &v->xyz[3 * b], &met[6 * a], &met[6 * b]);
    int    k = 0;
    while (k < LM_ADAPT_HIST_BINS - 1 && l >= LmAdaptHistEdges[k + 1]) k++;
    st->hist[k]++;
    if (l >= LmAdaptHistEdges[4] && l <= LmAdaptHistEdges[6]) st->frac_unit += 1;
    st->lmin = PetscMin(st->lmin, l);
    st->lmax = PetscMax(st->lmax, l);
    sl += l;
  }
  if (ne) {
    st->frac_unit /= ne;
    st->lmean = sl / ne;
  }
  PetscCall(PetscFree(edges));
  PetscFunctionReturn(0);
}

PetscErrorCode LmMeshMetricStatsPrint(const LmMeshMetricStats *st, const char *label)
{
  PetscFunctionBegin;
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "%s: %d points, %d tets, %d edges; metric edge length min %.3g mean %.3g max %.3g, %.1f%% in [0.71,1.41]\n", label, (int)st->np, (int)st->ntet, (int)st->nedges, st->lmin, st->lmean, st->lmax, 100.0 * st->frac_unit));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "  length histogram:"));
  for (int k = 0; k < LM_ADAPT_HIST_BINS; k++) PetscCall(PetscPrintf(PETSC_COMM_SELF, " [%.2g,%.2g) %d", LmAdaptHistEdges[k], k == LM_ADAPT_HIST_BINS - 1 ? INFINITY : LmAdaptHistEdges[k + 1], (int)st->hist[k]));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "\n  metric radius ratio min %.3g mean %.3g, %d below 0.1; %d inverted, smallest volume %.3g\n", st->qmin, st->qmean, (int)st->nbad, (int)st->ninverted, st->vmin));
  PetscFunctionReturn(0);
}
