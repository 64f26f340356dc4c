/* Metric tensors: eigen-decomposition, intersection by simultaneous reduction, log-Euclidean
 * interpolation, size/anisotropy clamps, L^p normalisation to a complexity and size gradation.
 * References: Alauzet & Frey, CMAME 2010 (intersection); Arsigny, Fillard, Pennec & Ayache, SIAM
 * J. Matrix Anal. Appl. 29 (2007) (log-Euclidean means); Loseille & Alauzet, SIAM J. Numer. Anal. 49
 * (2011) (continuous mesh, L^p-optimal metric); Alauzet, Finite Elem. Anal. Des. 46 (2010) (gradation).
 * Storage: 6 doubles per tensor, medit order (m11, m12, m22, m13, m23, m33). */
#include "lmadapt.h"
#include <math.h>

static inline void to_full(const double m[6], double A[3][3])
{
  A[0][0] = m[0];
  A[0][1] = A[1][0] = m[1];
  A[1][1]           = m[2];
  A[0][2] = A[2][0] = m[3];
  A[1][2] = A[2][1] = m[4];
  A[2][2]           = m[5];
}

static inline void from_full(double A[3][3], double m[6])
{
  m[0] = A[0][0];
  m[1] = 0.5 * (A[0][1] + A[1][0]);
  m[2] = A[1][1];
  m[3] = 0.5 * (A[0][2] + A[2][0]);
  m[4] = 0.5 * (A[1][2] + A[2][1]);
  m[5] = A[2][2];
}

void LmMetricEigen(const double m[6], double lambda[3], double vec[9])
{
  double A[3][3], V[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double scale;

  to_full(m, A);
  scale = fabs(A[0][0]) + fabs(A[1][1]) + fabs(A[2][2]) + fabs(A[0][1]) + fabs(A[0][2]) + fabs(A[1][2]);
  if (scale == 0.0) scale = 1.0;
  for (int sweep = 0; sweep < 50; sweep++) {
    double off = fabs(A[0][1]) + fabs(A[0][2]) + fabs(A[1][2]);
    if (off <= 1e-15 * scale) break;
    for (int p = 0; p < 2; p++)
      for (int q = p + 1; q < 3; q++) {
        double apq = A[p][q], theta, t, c, s;
        if (fabs(apq) <= 1e-300) continue;
        theta = (A[q][q] - A[p][p]) / (2.0 * apq);
        t     = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
        c     = 1.0 / sqrt(t * t + 1.0);
        s     = t * c;
        for (int k = 0; k < 3; k++) { /* A = J^T A J */
          double akp = A[k][p], akq = A[k][q];
          A[k][p] = c * akp - s * akq;
          A[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; k++) {
          double apk = A[p][k], aqk = A[q][k];
          A[p][k] = c * apk - s * aqk;
          A[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; k++) {
          double vkp = V[k][p], vkq = V[k][q];
          V[k][p] = c * vkp - s * vkq;
          V[k][q] = s * vkp + c * vkq;
        }
      }
  }
  for (int i = 0; i < 3; i++) {
    lambda[i] = A[i][i];
    for (int k = 0; k < 3; k++) vec[3 * i + k] = V[i][k];
  }
}

void LmMetricFromEigen(const double lambda[3], const double vec[9], double m[6])
{
  double A[3][3];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double s = 0;
      for (int k = 0; k < 3; k++) s += vec[3 * i + k] * lambda[k] * vec[3 * j + k];
      A[i][j] = s;
    }
  from_full(A, m);
}

void LmMetricIsotropic(double h, double m[6])
{
  double l = 1.0 / (h * h);
  m[0] = l, m[1] = 0, m[2] = l, m[3] = 0, m[4] = 0, m[5] = l;
}

void LmMetricFromSizes(const double h[3], const double dir[9], double m[6])
{
  double lam[3], vec[9];
  for (int k = 0; k < 3; k++) {
    lam[k] = 1.0 / (h[k] * h[k]);
    for (int i = 0; i < 3; i++) vec[3 * i + k] = dir[3 * k + i];
  }
  LmMetricFromEigen(lam, vec, m);
}

double LmMetricDet(const double m[6])
{
  return m[0] * (m[2] * m[5] - m[4] * m[4]) - m[1] * (m[1] * m[5] - m[4] * m[3]) + m[3] * (m[1] * m[4] - m[2] * m[3]);
}

double LmMetricLength2(const double m[6], const double e[3])
{
  return m[0] * e[0] * e[0] + m[2] * e[1] * e[1] + m[5] * e[2] * e[2] + 2.0 * (m[1] * e[0] * e[1] + m[3] * e[0] * e[2] + m[4] * e[1] * e[2]);
}

double LmMetricEdgeLength(const double x[3], const double y[3], const double mx[6], const double my[6])
{
  double e[3] = {y[0] - x[0], y[1] - x[1], y[2] - x[2]};
  double lx = sqrt(LmMetricLength2(mx, e)), ly = sqrt(LmMetricLength2(my, e));
  double d  = lx - ly;
  if (fabs(d) <= 1e-6 * (lx + ly)) return 0.5 * (lx + ly);
  return d / log(lx / ly);
}

/* Cholesky m = L L^T (lower L, row-major 3x3).  Returns 0 if not positive definite. */
static int cholesky(const double m[6], double L[3][3])
{
  double A[3][3];
  to_full(m, A);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) L[i][j] = 0;
  for (int j = 0; j < 3; j++) {
    double s = A[j][j];
    for (int k = 0; k < j; k++) s -= L[j][k] * L[j][k];
    if (!(s > 0)) return 0;
    L[j][j] = sqrt(s);
    for (int i = j + 1; i < 3; i++) {
      double t = A[i][j];
      for (int k = 0; k < j; k++) t -= L[i][k] * L[j][k];
      L[i][j] = t / L[j][j];
    }
  }
  return 1;
}

void LmMetricIntersect(const double m1[6], const double m2[6], double m[6])
{
  double L[3][3], Li[3][3], A[3][3], C[3][3], c[6], mu[3], Q[9], B[3][3], R[3][3];

  if (!cholesky(m1, L)) { /* degenerate m1: keep m2 */
    for (int k = 0; k < 6; k++) m[k] = m2[k];
    return;
  }
  /* Li = L^{-1} (lower triangular) */
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) Li[i][j] = 0;
  for (int j = 0; j < 3; j++) {
    Li[j][j] = 1.0 / L[j][j];
    for (int i = j + 1; i < 3; i++) {
      double s = 0;
      for (int k = j; k < i; k++) s -= L[i][k] * Li[k][j];
      Li[i][j] = s / L[i][i];
    }
  }
  to_full(m2, A);
  for (int i = 0; i < 3; i++) /* C = Li A Li^T */
    for (int j = 0; j < 3; j++) {
      double s = 0;
      for (int k = 0; k < 3; k++)
        for (int l = 0; l < 3; l++) s += Li[i][k] * A[k][l] * Li[j][l];
      C[i][j] = s;
    }
  from_full(C, c);
  LmMetricEigen(c, mu, Q);
  for (int k = 0; k < 3; k++) mu[k] = mu[k] > 1.0 ? mu[k] : 1.0;
  for (int i = 0; i < 3; i++) /* B = Q diag(mu) Q^T */
    for (int j = 0; j < 3; j++) {
      double s = 0;
      for (int k = 0; k < 3; k++) s += Q[3 * i + k] * mu[k] * Q[3 * j + k];
      B[i][j] = s;
    }
  for (int i = 0; i < 3; i++) /* R = L B L^T */
    for (int j = 0; j < 3; j++) {
      double s = 0;
      for (int k = 0; k < 3; k++)
        for (int l = 0; l < 3; l++) s += L[i][k] * B[k][l] * L[j][l];
      R[i][j] = s;
    }
  from_full(R, m);
}

void LmMetricInterpolate(LmMetricInterp mode, int n, const double w[], const double ms[], double m[6])
{
  double acc[6] = {0, 0, 0, 0, 0, 0};

  if (mode == LM_METRIC_INTERP_LINEAR) {
    for (int i = 0; i < n; i++)
      for (int k = 0; k < 6; k++) acc[k] += w[i] * ms[6 * i + k];
    for (int k = 0; k < 6; k++) m[k] = acc[k];
    return;
  }
  for (int i = 0; i < n; i++) {
    double lam[3], vec[9], lg[6];
    if (w[i] == 0.0) continue;
    LmMetricEigen(&ms[6 * i], lam, vec);
    for (int k = 0; k < 3; k++) lam[k] = log(lam[k] > 1e-300 ? lam[k] : 1e-300);
    LmMetricFromEigen(lam, vec, lg);
    for (int k = 0; k < 6; k++) acc[k] += w[i] * lg[k];
  }
  {
    double lam[3], vec[9];
    LmMetricEigen(acc, lam, vec);
    for (int k = 0; k < 3; k++) lam[k] = exp(lam[k]);
    LmMetricFromEigen(lam, vec, m);
  }
}

void LmMetricClampSizes(LmInt n, double *met, double hmin, double hmax, double amax)
{
  double lmax = hmin > 0 ? 1.0 / (hmin * hmin) : 1e300, lmin = hmax > 0 ? 1.0 / (hmax * hmax) : 0.0;

  for (LmInt i = 0; i < n; i++) {
    double lam[3], vec[9], top;
    LmMetricEigen(&met[6 * i], lam, vec);
    for (int k = 0; k < 3; k++) {
      lam[k] = fabs(lam[k]);
      lam[k] = PetscMin(PetscMax(lam[k], lmin), lmax);
    }
    top = PetscMax(lam[0], PetscMax(lam[1], lam[2]));
    if (amax > 1.0)
      for (int k = 0; k < 3; k++) lam[k] = PetscMax(lam[k], top / (amax * amax));
    for (int k = 0; k < 3; k++) if (!(lam[k] > 0)) lam[k] = top > 0 ? top * 1e-12 : 1.0;
    LmMetricFromEigen(lam, vec, &met[6 * i]);
  }
}

static double tet_volume(LmVolume v, LmInt t)
{
  const LmInt *c = &v->tet[4 * t];
  double       e1[3], e2[3], e3[3], n[3];
  LmSub3(&v->xyz[3 * c[1]], &v->xyz[3 * c[0]], e1);
  LmSub3(&v->xyz[3 * c[2]], &v->xyz[3 * c[0]], e2);
  LmSub3(&v->xyz[3 * c[3]], &v->xyz[3 * c[0]], e3);
  LmCross3(e2, e3, n);
  return LmDot3(e1, n) / 6.0;
}

PetscErrorCode LmMetricComplexity(LmVolume v, const double *met, double *complexity)
{
  double c = 0;

  PetscFunctionBegin;
  for (LmInt t = 0; t < v->ntet; t++) {
    double s = 0;
    for (int k = 0; k < 4; k++) s += sqrt(PetscMax(LmMetricDet(&met[6 * v->tet[4 * t + k]]), 0.0));
    c += fabs(tet_volume(v, t)) * s / 4.0;
  }
  *complexity = c;
  PetscFunctionReturn(0);
}

PetscErrorCode LmMetricNormalizeLp(LmVolume v, double *h, double p, double N, double hmin, double hmax, double amax)
{
  double *dt, integral = 0, top = 0, e = p / (2.0 * p + 3.0), scale;

  PetscFunctionBegin;
  PetscCheck(p >= 1.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "LmMetricNormalizeLp: -adapt_lp %g must be >= 1", p);
  PetscCheck(N > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "LmMetricNormalizeLp: complexity %g must be > 0", N);
  PetscCall(PetscMalloc1((size_t)v->np + 1, &dt));
  for (LmInt i = 0; i < v->np; i++) { /* |H| with a floor relative to the largest eigenvalue */
    double lam[3], vec[9];
    LmMetricEigen(&h[6 * i], lam, vec);
    for (int k = 0; k < 3; k++) top = PetscMax(top, fabs(lam[k]));
  }
  if (top <= 0) top = 1.0;
  for (LmInt i = 0; i < v->np; i++) {
    double lam[3], vec[9];
    LmMetricEigen(&h[6 * i], lam, vec);
    for (int k = 0; k < 3; k++) lam[k] = PetscMax(fabs(lam[k]), 1e-8 * top);
    LmMetricFromEigen(lam, vec, &h[6 * i]);
    dt[i] = lam[0] * lam[1] * lam[2];
  }
  for (LmInt t = 0; t < v->ntet; t++) {
    double s = 0;
    for (int k = 0; k < 4; k++) s += pow(dt[v->tet[4 * t + k]], e);
    integral += fabs(tet_volume(v, t)) * s / 4.0;
  }
  PetscCheck(integral > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "LmMetricNormalizeLp: mesh %s has zero volume", v->name);
  scale = pow(N, 2.0 / 3.0) * pow(integral, -2.0 / 3.0);
  for (LmInt i = 0; i < v->np; i++) {
    double f = scale * pow(dt[i], -1.0 / (2.0 * p + 3.0));
    for (int k = 0; k < 6; k++) h[6 * i + k] *= f;
  }
  LmMetricClampSizes(v->np, h, hmin, hmax, amax);
  PetscCall(PetscFree(dt));
  PetscFunctionReturn(0);
}

PetscErrorCode LmMetricGradation(LmVolume v, double *met, double beta)
{
  LmInt *edges, ne;
  double lb;

  PetscFunctionBegin;
  PetscCheck(beta > 1.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-adapt_gradation %g must be > 1", beta);
  lb = log(beta);
  PetscCall(LmVolumeEdges(v, &ne, &edges));
  for (int sweep = 0; sweep < 20; sweep++) {
    LmInt changed = 0;
    for (LmInt e = 0; e < ne; e++) {
      for (int dir = 0; dir < 2; dir++) {
        LmInt   a = edges[2 * e + dir], b = edges[2 * e + 1 - dir];
        double  d[3], l, eta, g[6], r[6], *mb = &met[6 * b];
        LmSub3(&v->xyz[3 * b], &v->xyz[3 * a], d);
        l   = sqrt(LmMetricLength2(&met[6 * a], d));
        eta = 1.0 + l * lb;
        eta = 1.0 / (eta * eta);
        for (int k = 0; k < 6; k++) g[k] = met[6 * a + k] * eta;
        LmMetricIntersect(mb, g, r);
        {
          double diff = 0, nrm = 0;
          for (int k = 0; k < 6; k++) diff += fabs(r[k] - mb[k]), nrm += fabs(mb[k]);
          if (diff > 1e-6 * nrm) {
            for (int k = 0; k < 6; k++) mb[k] = r[k];
            changed++;
          }
        }
      }
    }
    if (!changed) break;
  }
  PetscCall(PetscFree(edges));
  PetscFunctionReturn(0);
}
