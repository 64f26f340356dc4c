/* Robust geometric predicates with adaptive exact arithmetic (Shewchuk, "Adaptive precision
 * floating-point arithmetic and fast robust geometric predicates", DCG 18, 1997).
 * The sign of each result is exact; the magnitude is an approximation of the determinant.
 * Not collective; thread-safe after LmPredicatesInit() (called lazily, idempotent). */
#ifndef LUMEN_PREDICATES_H
#define LUMEN_PREDICATES_H

/* > 0 when a, b, c turn counter-clockwise, < 0 clockwise, 0 collinear.  (2D) */
double LmOrient2d(const double a[2], const double b[2], const double c[2]);
/* Six times the signed volume of the tetrahedron (a,b,c,d): (b-a).((c-a)x(d-a)), exact sign.
   > 0 when d lies on the side of plane abc towards which (b-a)x(c-a) points. */
double LmOrient3d(const double a[3], const double b[3], const double c[3], const double d[3]);
/* > 0 when d lies inside the circle through a, b, c (a, b, c counter-clockwise), < 0 outside, 0 on it. */
double LmIncircle(const double a[2], const double b[2], const double c[2], const double d[2]);
/* > 0 when e lies inside the sphere through a, b, c, d (with LmOrient3d(a,b,c,d) > 0), < 0 outside. */
double LmInsphere(const double a[3], const double b[3], const double c[3], const double d[3], const double e[3]);
void   LmPredicatesInit(void);

#endif
