/* Fallback orientation predicate used only until src/mesh/predicates.c (robust, Shewchuk 1997)
 * exists on the branch: plain floating-point determinant with a relative error filter; a result
 * whose magnitude is below the filter is reported as 0 (degenerate), which the adapter treats as
 * invalid, so the fallback is conservative.  adapt/meson.build drops this file once the real
 * predicates are built. */
#include "predicates.h"
#include <math.h>

double LmOrient3d(const double a[3], const double b[3], const double c[3], const double d[3])
{
  double adx = a[0] - d[0], ady = a[1] - d[1], adz = a[2] - d[2];
  double bdx = b[0] - d[0], bdy = b[1] - d[1], bdz = b[2] - d[2];
  double cdx = c[0] - d[0], cdy = c[1] - d[1], cdz = c[2] - d[2];
  double t1 = bdx * cdy - bdy * cdx, t2 = cdx * ady - cdy * adx, t3 = adx * bdy - ady * bdx;
  double det = adz * t1 + bdz * t2 + cdz * t3;
  double perm = (fabs(bdx * cdy) + fabs(bdy * cdx)) * fabs(adz) + (fabs(cdx * ady) + fabs(cdy * adx)) * fabs(bdz) + (fabs(adx * bdy) + fabs(ady * bdx)) * fabs(cdz);
  /* (b-a).((c-a)x(d-a)) has the sign of -det(a-d, b-d, c-d) */
  if (fabs(det) <= 1e-14 * perm) return 0.0;
  return -det;
}

void LmPredicatesInit(void) {}
