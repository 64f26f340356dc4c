/* Exact triangle-triangle intersection (closed sets), from the signs of LmOrient3d / LmOrient2d.
 *
 * Non-coplanar triangles meet iff an edge of one meets the other (their intersection is a segment
 * of the line common to both planes whose end points lie on edges; cf. Moller, "A fast
 * triangle-triangle intersection test", JGT 1997, and Guigue & Devillers, JGT 2003, which use the
 * same orientation signs).  A segment pq meets a triangle abc crossing its plane iff the signed
 * volumes [p,q,a,b], [p,q,b,c], [p,q,c,a] do not have strictly opposite signs (Plucker test).
 * Coplanar cases are decided in a coordinate projection chosen so that the projected triangle is
 * non-degenerate (exactly, by LmOrient2d), so the projection is one-to-one on the common plane.
 * Degenerate (zero-area) triangles are treated as the union of their edges.
 *
 * Adjacent triangles (sharing vertex ids): sharing an edge uv, they meet elsewhere iff they are
 * coplanar with their third vertices strictly on the same side of uv; sharing a vertex v, they meet
 * elsewhere iff the edge opposite v in one meets the other (the intersection is convex, contains v,
 * and its far end lies on an opposite edge). */
#include "aabb.h"
#include "predicates.h"

#include <math.h>

static inline int Sgn(double x) { return (x > 0) - (x < 0); }

/* projections: drop coordinate k */
static inline void Proj2(const double *x, int k, double y[2])
{
  y[0] = x[(k + 1) % 3];
  y[1] = x[(k + 2) % 3];
}
static inline int O2(const double *a, const double *b, const double *c, int k)
{
  double pa[2], pb[2], pc[2];
  Proj2(a, k, pa);
  Proj2(b, k, pb);
  Proj2(c, k, pc);
  return Sgn(LmOrient2d(pa, pb, pc));
}
static inline int O3(const double *a, const double *b, const double *c, const double *d) { return Sgn(LmOrient3d(a, b, c, d)); }

/* an axis k such that triangle abc projected by dropping k is non-degenerate, or -1 */
static int ProjAxis(const double *a, const double *b, const double *c)
{
  double u[3], v[3], n[3];
  int    order[3] = {0, 1, 2};
  LmSub3(b, a, u);
  LmSub3(c, a, v);
  LmCross3(u, v, n);
  for (int i = 0; i < 3; i++) n[i] = fabs(n[i]);
  for (int i = 0; i < 2; i++)
    for (int j = i + 1; j < 3; j++)
      if (n[order[j]] > n[order[i]]) {
        int t    = order[i];
        order[i] = order[j];
        order[j] = t;
      }
  for (int i = 0; i < 3; i++)
    if (O2(a, b, c, order[i]) != 0) return order[i];
  return -1;
}

/* r (collinear with pq in projection k) within the box of pq */
static inline int OnSeg2(const double *p, const double *q, const double *r, int k)
{
  for (int j = 1; j <= 2; j++) {
    int i = (k + j) % 3;
    if (r[i] < PetscMin(p[i], q[i]) || r[i] > PetscMax(p[i], q[i])) return 0;
  }
  return 1;
}

static int SegSeg2(const double *p, const double *q, const double *r, const double *s, int k)
{
  int d1 = O2(p, q, r, k), d2 = O2(p, q, s, k), d3 = O2(r, s, p, k), d4 = O2(r, s, q, k);
  if (d1 * d2 < 0 && d3 * d4 < 0) return 1;
  if (d1 == 0 && OnSeg2(p, q, r, k)) return 1;
  if (d2 == 0 && OnSeg2(p, q, s, k)) return 1;
  if (d3 == 0 && OnSeg2(r, s, p, k)) return 1;
  if (d4 == 0 && OnSeg2(r, s, q, k)) return 1;
  return 0;
}

/* p in the closed triangle abc (non-degenerate in projection k) */
static inline int PointInTri2(const double *p, const double *a, const double *b, const double *c, int k)
{
  int o1 = O2(a, b, p, k), o2 = O2(b, c, p, k), o3 = O2(c, a, p, k);
  return (o1 >= 0 && o2 >= 0 && o3 >= 0) || (o1 <= 0 && o2 <= 0 && o3 <= 0);
}

static int SegTri2(const double *p, const double *q, const double *a, const double *b, const double *c, int k)
{
  return PointInTri2(p, a, b, c, k) || PointInTri2(q, a, b, c, k) || SegSeg2(p, q, a, b, k) || SegSeg2(p, q, b, c, k) || SegSeg2(p, q, c, a, k);
}

/* closed segments in 3D */
static int SegSeg3(const double *p, const double *q, const double *r, const double *s)
{
  const double *tr[4][3] = {{p, q, r}, {p, q, s}, {r, s, p}, {r, s, q}};
  if (O3(p, q, r, s) != 0) return 0;
  for (int i = 0; i < 4; i++) {
    int k = ProjAxis(tr[i][0], tr[i][1], tr[i][2]);
    if (k >= 0) return SegSeg2(p, q, r, s, k);
  }
  { /* all four points on one line: compare along the coordinate of largest spread */
    const double *x[4] = {p, q, r, s};
    int           kb = 0;
    double        best = -1;
    for (int k = 0; k < 3; k++) {
      double mn = x[0][k], mx = x[0][k];
      for (int i = 1; i < 4; i++) {
        mn = PetscMin(mn, x[i][k]);
        mx = PetscMax(mx, x[i][k]);
      }
      if (mx - mn > best) {
        best = mx - mn;
        kb   = k;
      }
    }
    return !(PetscMax(p[kb], q[kb]) < PetscMin(r[kb], s[kb]) || PetscMax(r[kb], s[kb]) < PetscMin(p[kb], q[kb]));
  }
}

PetscBool LmSegmentTriangleIntersect(const double p[3], const double q[3], const double a[3], const double b[3], const double c[3])
{
  int sp = O3(a, b, c, p), sq = O3(a, b, c, q), s1, s2, s3;

  if (sp == sq && sp != 0) return PETSC_FALSE;
  if (sp == 0 && sq == 0) { /* coplanar, or a degenerate triangle (then every sign is 0) */
    int k = ProjAxis(a, b, c);
    if (k < 0) return (SegSeg3(p, q, a, b) || SegSeg3(p, q, b, c) || SegSeg3(p, q, c, a)) ? PETSC_TRUE : PETSC_FALSE;
    return SegTri2(p, q, a, b, c, k) ? PETSC_TRUE : PETSC_FALSE;
  }
  s1 = O3(p, q, a, b);
  s2 = O3(p, q, b, c);
  s3 = O3(p, q, c, a);
  return ((s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0)) ? PETSC_TRUE : PETSC_FALSE;
}

/* some edge of d (degenerate or not) meets triangle o */
static PetscBool EdgesMeet(const double *const d[3], const double *const o[3])
{
  for (int i = 0; i < 3; i++)
    if (LmSegmentTriangleIntersect(d[i], d[(i + 1) % 3], o[0], o[1], o[2])) return PETSC_TRUE;
  return PETSC_FALSE;
}

PetscBool LmTriTriIntersect(const double *const a[3], const double *const b[3])
{
  int sa[3], sb[3];

  for (int i = 0; i < 3; i++) sb[i] = O3(a[0], a[1], a[2], b[i]);
  if (sb[0] == sb[1] && sb[1] == sb[2] && sb[0] != 0) return PETSC_FALSE;
  for (int i = 0; i < 3; i++) sa[i] = O3(b[0], b[1], b[2], a[i]);
  if (sa[0] == sa[1] && sa[1] == sa[2] && sa[0] != 0) return PETSC_FALSE;
  if (sb[0] == 0 && sb[1] == 0 && sb[2] == 0) { /* coplanar, or a degenerate */
    int ka = ProjAxis(a[0], a[1], a[2]), bdeg;
    if (ka < 0) return EdgesMeet(a, b);
    bdeg = O2(b[0], b[1], b[2], ka) == 0; /* b coplanar with a: degenerate iff its projection is */
    for (int i = 0; i < 3; i++) {
      if (PointInTri2(b[i], a[0], a[1], a[2], ka) || (!bdeg && PointInTri2(a[i], b[0], b[1], b[2], ka))) return PETSC_TRUE;
      for (int j = 0; j < 3; j++)
        if (SegSeg2(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3], ka)) return PETSC_TRUE;
    }
    return PETSC_FALSE;
  }
  /* not coplanar (a is non-degenerate; b may be degenerate, then all of sa are 0) */
  for (int i = 0; i < 3; i++) {
    int j = (i + 1) % 3;
    /* only edges crossing or touching the other's plane can meet it */
    if ((sa[i] != sa[j] || sa[i] == 0) && LmSegmentTriangleIntersect(a[i], a[j], b[0], b[1], b[2])) return PETSC_TRUE;
    if ((sb[i] != sb[j] || sb[i] == 0) && LmSegmentTriangleIntersect(b[i], b[j], a[0], a[1], a[2])) return PETSC_TRUE;
  }
  return PETSC_FALSE;
}

PetscBool LmTriTriIntersectAdjacent(const double *const a[3], const LmInt ia[3], const double *const b[3], const LmInt ib[3])
{
  int ns = 0, sa[3] = {-1, -1, -1}; /* sa[i]: position in b of a's vertex i, or -1 */

  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      if (ia[i] == ib[j]) {
        sa[i] = j;
        ns++;
        break;
      }
  if (ns == 0) return LmTriTriIntersect(a, b);
  if (ns >= 3) return PETSC_TRUE;
  if (ns == 2) {
    int           ic = sa[0] < 0 ? 0 : (sa[1] < 0 ? 1 : 2), id = -1, k;
    const double *u = a[(ic + 1) % 3], *v = a[(ic + 2) % 3], *c = a[ic], *d;
    for (int j = 0; j < 3; j++)
      if (j != sa[(ic + 1) % 3] && j != sa[(ic + 2) % 3]) id = j;
    d = b[id];
    if (O3(u, v, c, d) != 0) return PETSC_FALSE;
    k = ProjAxis(u, v, c);
    if (k < 0) k = ProjAxis(u, v, d);
    if (k < 0) return PETSC_FALSE;
    return O2(u, v, c, k) * O2(u, v, d, k) > 0 ? PETSC_TRUE : PETSC_FALSE;
  }
  { /* one shared vertex: a[iv] == b[jv] */
    int iv = sa[0] >= 0 ? 0 : (sa[1] >= 0 ? 1 : 2), jv = sa[iv];
    int s1 = O3(a[0], a[1], a[2], b[(jv + 1) % 3]), s2 = O3(a[0], a[1], a[2], b[(jv + 2) % 3]);
    if (s1 == s2 && s1 != 0) return PETSC_FALSE; /* b meets a's plane only at the shared vertex */
    if (s1 == 0 && s2 == 0) {                      /* coplanar: do the closed wedges at v overlap beyond v? */
      const double *v = a[iv], *a1 = a[(iv + 1) % 3], *a2 = a[(iv + 2) % 3], *b1 = b[(jv + 1) % 3], *b2 = b[(jv + 2) % 3];
      int           k = ProjAxis(a[0], a[1], a[2]), oa, ob;
      if (k >= 0 && (oa = O2(v, a1, a2, k)) != 0 && (ob = O2(v, b1, b2, k)) != 0) {
        /* x in the closed convex wedge (v; p1, p2) of orientation o: O2(v,p1,x) o >= 0 and O2(v,x,p2) o >= 0 */
#define IN_WEDGE(p1, p2, o, x) (O2(v, p1, x, k) * (o) >= 0 && O2(v, x, p2, k) * (o) >= 0)
        return (IN_WEDGE(a1, a2, oa, b1) || IN_WEDGE(a1, a2, oa, b2) || IN_WEDGE(b1, b2, ob, a1) || IN_WEDGE(b1, b2, ob, a2)) ? PETSC_TRUE : PETSC_FALSE;
#undef IN_WEDGE
      }
    }
    if (LmSegmentTriangleIntersect(a[(iv + 1) % 3], a[(iv + 2) % 3], b[0], b[1], b[2])) return PETSC_TRUE;
    if (LmSegmentTriangleIntersect(b[(jv + 1) % 3], b[(jv + 2) % 3], a[0], a[1], a[2])) return PETSC_TRUE;
    return PETSC_FALSE;
  }
}
