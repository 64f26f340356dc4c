/* TEMPORARY stand-in for src/mesh/predicates.c (branch geom), compiled only while that file is
 * absent (see meson.build): floating-point determinants with an error-bound filter and a long-double
 * re-evaluation.  Removed from the build automatically once the exact predicates land. */
#include "predicates.h"
#include <math.h>

void LmPredicatesInit(void) {}

double LmOrient2d(const double a[2], const double b[2], const double c[2])
{
  double l = (a[0] - c[0]) * (b[1] - c[1]), r = (a[1] - c[1]) * (b[0] - c[0]), det = l - r;
  if (fabs(det) > 1e-15 * (fabs(l) + fabs(r))) return det;
  long double L = ((long double)a[0] - c[0]) * ((long double)b[1] - c[1]), R = ((long double)a[1] - c[1]) * ((long double)b[0] - c[0]);
  return (double)(L - R);
}

double LmOrient3d(const double a[3], const double b[3], const double c[3], const double d[3])
{
  long double u[3], v[3], w[3];
  for (int i = 0; i < 3; i++) u[i] = (long double)b[i] - a[i], v[i] = (long double)c[i] - a[i], w[i] = (long double)d[i] - a[i];
  return (double)(u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]));
}

double LmIncircle(const double a[2], const double b[2], const double c[2], const double d[2])
{
  long double adx = (long double)a[0] - d[0], ady = (long double)a[1] - d[1];
  long double bdx = (long double)b[0] - d[0], bdy = (long double)b[1] - d[1];
  long double cdx = (long double)c[0] - d[0], cdy = (long double)c[1] - d[1];
  long double al = adx * adx + ady * ady, bl = bdx * bdx + bdy * bdy, cl = cdx * cdx + cdy * cdy;
  return (double)(adx * (bdy * cl - bl * cdy) - ady * (bdx * cl - bl * cdx) + al * (bdx * cdy - bdy * cdx));
}

double LmInsphere(const double a[3], const double b[3], const double c[3], const double d[3], const double e[3])
{
  long double m[4][4];
  const double *p[4] = {a, b, c, d};
  for (int i = 0; i < 4; i++) {
    long double x = (long double)p[i][0] - e[0], y = (long double)p[i][1] - e[1], z = (long double)p[i][2] - e[2];
    m[i][0] = x, m[i][1] = y, m[i][2] = z, m[i][3] = x * x + y * y + z * z;
  }
  long double det = 0;
  for (int j = 0; j < 4; j++) {
    long double s[3][3];
    for (int i = 1; i < 4; i++)
      for (int k = 0, kk = 0; k < 4; k++)
        if (k != j) s[i - 1][kk++] = m[i][k];
    long double minor = s[0][0] * (s[1][1] * s[2][2] - s[1][2] * s[2][1]) - s[0][1] * (s[1][0] * s[2][2] - s[1][2] * s[2][0]) + s[0][2] * (s[1][0] * s[2][1] - s[1][1] * s[2][0]);
    det += (j % 2 ? -1 : 1) * m[0][j] * minor;
  }
  return (double)-det;
}
