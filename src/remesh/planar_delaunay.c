/* Constrained Delaunay kernel in the parameter plane and Delaunay-refinement meshing (Bowyer-Watson
 * insertion, Bowyer 1981 / Watson 1981; segment recovery by flips, Sloan 1993; refinement by
 * inserting circumcentres of triangles too large in 3D, Ruppert/Chew style).  Sizes are measured in
 * 3D on the mapped points, so the mesh follows the metric the parametrization induces times the
 * 3D size field.  All topology decisions use the robust predicates (LmOrient2d, LmIncircle). */
#include "remeshimpl.h"
#include "predicates.h"
#include <math.h>

#define TV(d_, t_, i_) ((d_)->t[3 * (t_) + (i_)])

static PetscErrorCode grow_points(LmDel2 *d)
{
  PetscFunctionBegin;
  if (d->np < d->pcap) PetscFunctionReturn(0);
  LmInt   cap = PetscMax(64, 2 * d->pcap);
  double *uv, *xyz, *bary;
  LmInt  *host, *gid;
  PetscCall(PetscMalloc5(2 * (size_t)cap, &uv, 3 * (size_t)cap, &xyz, 3 * (size_t)cap, &bary, (size_t)cap, &host, (size_t)cap, &gid));
  if (d->np) {
    PetscCall(PetscArraycpy(uv, d->uv, 2 * d->np));
    PetscCall(PetscArraycpy(xyz, d->xyz, 3 * d->np));
    PetscCall(PetscArraycpy(bary, d->bary, 3 * d->np));
    PetscCall(PetscArraycpy(host, d->host, d->np));
    PetscCall(PetscArraycpy(gid, d->gid, d->np));
  }
  PetscCall(PetscFree5(d->uv, d->xyz, d->bary, d->host, d->gid));
  d->uv = uv; d->xyz = xyz; d->bary = bary; d->host = host; d->gid = gid;
  d->pcap = cap;
  PetscFunctionReturn(0);
}

static PetscErrorCode grow_tris(LmDel2 *d, LmInt need)
{
  PetscFunctionBegin;
  if (d->nt + need <= d->tcap) PetscFunctionReturn(0);
  LmInt          cap = PetscMax(d->nt + need, PetscMax(128, 2 * d->tcap));
  LmInt         *t, *nb;
  unsigned char *cons, *dead, *inside;
  PetscCall(PetscMalloc5(3 * (size_t)cap, &t, 3 * (size_t)cap, &nb, 3 * (size_t)cap, &cons, (size_t)cap, &dead, (size_t)cap, &inside));
  if (d->nt) {
    PetscCall(PetscArraycpy(t, d->t, 3 * d->nt));
    PetscCall(PetscArraycpy(nb, d->nb, 3 * d->nt));
    PetscCall(PetscArraycpy(cons, d->cons, 3 * d->nt));
    PetscCall(PetscArraycpy(dead, d->dead, d->nt));
    PetscCall(PetscArraycpy(inside, d->inside, d->nt));
  }
  PetscCall(PetscFree5(d->t, d->nb, d->cons, d->dead, d->inside));
  d->t = t; d->nb = nb; d->cons = cons; d->dead = dead; d->inside = inside;
  d->tcap = cap;
  PetscFunctionReturn(0);
}

static PetscErrorCode grow_scratch(LmDel2 *d, LmInt need)
{
  PetscFunctionBegin;
  if (need <= d->scap) PetscFunctionReturn(0);
  LmInt cap = PetscMax(need, 2 * d->scap);
  PetscCall(PetscFree2(d->stack, d->cav));
  PetscCall(PetscMalloc2(cap, &d->stack, cap, &d->cav));
  d->scap = cap;
  PetscFunctionReturn(0);
}

PetscErrorCode LmDel2Create(const double bb[4], LmDel2 *d)
{
  double cx = 0.5 * (bb[0] + bb[2]), cy = 0.5 * (bb[1] + bb[3]);
  double L  = PetscMax(bb[2] - bb[0], bb[3] - bb[1]);

  PetscFunctionBegin;
  PetscCall(PetscMemzero(d, sizeof(*d)));
  if (!(L > 0)) L = 1;
  PetscCall(grow_points(d));
  PetscCall(grow_tris(d, 1));
  PetscCall(grow_scratch(d, 256));
  const double S[3][2] = {{cx - 50 * L, cy - 40 * L}, {cx + 50 * L, cy - 40 * L}, {cx, cy + 60 * L}};
  for (int i = 0; i < 3; i++) {
    d->uv[2 * i]     = S[i][0];
    d->uv[2 * i + 1] = S[i][1];
    d->gid[i]        = -2;
    d->host[i]       = -1;
    for (int k = 0; k < 3; k++) d->xyz[3 * i + k] = 0, d->bary[3 * i + k] = 0;
  }
  d->np = 3;
  d->nt = 1;
  for (int i = 0; i < 3; i++) {
    d->t[i]    = i;
    d->nb[i]   = -1;
    d->cons[i] = 0;
  }
  d->dead[0]   = 0;
  d->inside[0] = 0;
  d->hint      = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode LmDel2Free(LmDel2 *d)
{
  PetscFunctionBegin;
  PetscCall(PetscFree5(d->uv, d->xyz, d->bary, d->host, d->gid));
  PetscCall(PetscFree5(d->t, d->nb, d->cons, d->dead, d->inside));
  PetscCall(PetscFree2(d->stack, d->cav));
  PetscCall(PetscFree(d->newt));
  PetscCall(PetscMemzero(d, sizeof(*d)));
  PetscFunctionReturn(0);
}

static const double *P(const LmDel2 *d, LmInt v) { return d->uv + 2 * v; }

/* walk to the triangle containing q; returns -1 when lost */
static LmInt locate(const LmDel2 *d, const double q[2])
{
  LmInt    t = d->hint;
  unsigned r = 12345u;

  if (t < 0 || t >= d->nt || d->dead[t]) {
    t = -1;
    for (LmInt i = d->nt - 1; i >= 0; i--)
      if (!d->dead[i]) {
        t = i;
        break;
      }
  }
  for (LmInt step = 0; step < 4 * d->nt + 100 && t >= 0; step++) {
    int moved = 0, s0;
    r  = r * 1103515245u + 12345u;
    s0 = (int)((r >> 16) % 3);
    for (int k = 0; k < 3; k++) {
      int i = (s0 + k) % 3;
      if (LmOrient2d(P(d, TV(d, t, (i + 1) % 3)), P(d, TV(d, t, (i + 2) % 3)), q) < 0) {
        t     = d->nb[3 * t + i];
        moved = 1;
        break;
      }
    }
    if (!moved) return t;
  }
  /* fall back to a scan */
  for (LmInt u = 0; u < d->nt; u++) {
    if (d->dead[u]) continue;
    int in = 1;
    for (int i = 0; i < 3 && in; i++) in = LmOrient2d(P(d, TV(d, u, (i + 1) % 3)), P(d, TV(d, u, (i + 2) % 3)), q) >= 0;
    if (in) return u;
  }
  return -1;
}

static double incircle_metric(const LmDel2 *d, LmInt t, const double q[2], const double *F)
{
  if (!F) return LmIncircle(P(d, TV(d, t, 0)), P(d, TV(d, t, 1)), P(d, TV(d, t, 2)), q);
  double x[4][2];
  for (int k = 0; k < 4; k++) {
    const double *p = k < 3 ? P(d, TV(d, t, k)) : q;
    /* relative to q keeps the products small and the metric transform exact enough */
    double du = p[0] - q[0], dv = p[1] - q[1];
    x[k][0]   = F[0] * du + F[1] * dv;
    x[k][1]   = F[2] * du + F[3] * dv;
  }
  return LmIncircle(x[0], x[1], x[2], x[3]);
}

PetscErrorCode LmDel2Insert(LmDel2 *d, const double q[2], PetscBool inside_only, const double *F, const double *X, double dmin, LmInt *id)
{
  LmInt t, ncav = 0, nst = 0, nbe = 0;
  /* boundary edges of the cavity: (a, b, outside neighbour, constraint flag) */
  LmInt         *be;
  unsigned char *bc;

  PetscFunctionBegin;
  *id = -1;
  t   = locate(d, q);
  if (t < 0) PetscFunctionReturn(0);
  if (inside_only && !d->inside[t]) PetscFunctionReturn(0);
  for (int i = 0; i < 3; i++) {
    const double *a = P(d, TV(d, t, i));
    if (a[0] == q[0] && a[1] == q[1]) PetscFunctionReturn(0);
    if (d->cons[3 * t + i] && LmOrient2d(P(d, TV(d, t, (i + 1) % 3)), P(d, TV(d, t, (i + 2) % 3)), q) == 0) PetscFunctionReturn(0);
  }
  PetscCall(grow_scratch(d, 64));
  /* cavity: triangles whose circumcircle holds q, grown across non-constrained edges */
  d->cav[ncav++]   = t;
  d->stack[nst++] = t;
  d->dead[t]       = 2; /* in cavity */
  while (nst) {
    LmInt c = d->stack[--nst];
    for (int i = 0; i < 3; i++) {
      LmInt u = d->nb[3 * c + i];
      if (u < 0 || d->cons[3 * c + i] || d->dead[u] == 2) continue;
      if (incircle_metric(d, u, q, F) > 0) {
        PetscCall(grow_scratch(d, ncav + nst + 2));
        d->dead[u]       = 2;
        d->cav[ncav++]   = u;
        d->stack[nst++] = u;
      }
    }
  }
  /* boundary edges, and the star-shape check */
  PetscCall(PetscMalloc2(3 * (size_t)(ncav + 2) * 3, &be, (size_t)(ncav + 2) * 3, &bc));
  PetscBool ok = PETSC_TRUE;
  for (LmInt k = 0; k < ncav; k++) {
    LmInt c = d->cav[k];
    for (int i = 0; i < 3; i++) {
      LmInt u = d->nb[3 * c + i];
      if (u >= 0 && d->dead[u] == 2 && !d->cons[3 * c + i]) continue;
      LmInt a = TV(d, c, (i + 1) % 3), b = TV(d, c, (i + 2) % 3);
      if (LmOrient2d(P(d, a), P(d, b), q) <= 0) ok = PETSC_FALSE;
      if (X && (LmDist3(X, d->xyz + 3 * a) < dmin || LmDist3(X, d->xyz + 3 * b) < dmin)) ok = PETSC_FALSE;
      be[3 * nbe]     = a;
      be[3 * nbe + 1] = b;
      be[3 * nbe + 2] = u;
      bc[nbe++]       = d->cons[3 * c + i];
    }
  }
  if (!ok) {
    for (LmInt k = 0; k < ncav; k++) d->dead[d->cav[k]] = 0;
    PetscCall(PetscFree2(be, bc));
    PetscFunctionReturn(0);
  }
  unsigned char ins = d->inside[t];
  PetscCall(grow_points(d));
  LmInt pv = d->np++;
  d->uv[2 * pv]     = q[0];
  d->uv[2 * pv + 1] = q[1];
  d->gid[pv]        = -1;
  d->host[pv]       = -1;
  if (X)
    for (int k = 0; k < 3; k++) d->xyz[3 * pv + k] = X[k];
  /* new triangles (a, b, pv): reuse the cavity's slots */
  PetscCall(grow_tris(d, nbe - ncav + 1));
  if (nbe > d->newcap) {
    PetscCall(PetscFree(d->newt));
    d->newcap = 2 * nbe;
    PetscCall(PetscMalloc1(d->newcap, &d->newt));
  }
  LmInt *newt = d->newt;
  d->nnew     = nbe;
  for (LmInt k = 0; k < nbe; k++) {
    LmInt T = k < ncav ? d->cav[k] : d->nt++;
    newt[k] = T;
    d->t[3 * T]        = be[3 * k];
    d->t[3 * T + 1]    = be[3 * k + 1];
    d->t[3 * T + 2]    = pv;
    d->nb[3 * T + 2]   = be[3 * k + 2];
    d->cons[3 * T + 2] = bc[k];
    d->cons[3 * T]     = 0;
    d->cons[3 * T + 1] = 0;
    d->dead[T]         = 0;
    d->inside[T]       = ins;
    LmInt u = be[3 * k + 2];
    if (u >= 0)
      for (int i = 0; i < 3; i++)
        if (TV(d, u, (i + 1) % 3) == be[3 * k + 1] && TV(d, u, (i + 2) % 3) == be[3 * k]) d->nb[3 * u + i] = T;
  }
  /* link the fan: T = (a, b, p): across (b, p) is the triangle starting at b */
  for (LmInt k = 0; k < nbe; k++) {
    LmInt T = newt[k], b = d->t[3 * T + 1];
    for (LmInt j = 0; j < nbe; j++)
      if (d->t[3 * newt[j]] == b) {
        d->nb[3 * T]           = newt[j];
        d->nb[3 * newt[j] + 1] = T;
        break;
      }
  }
  d->hint = newt[0];
  PetscCall(PetscFree2(be, bc));
  *id = pv;
  PetscFunctionReturn(0);
}

static int vindex(const LmDel2 *d, LmInt t, LmInt v)
{
  for (int i = 0; i < 3; i++)
    if (TV(d, t, i) == v) return i;
  return -1;
}

static void set_nb(LmDel2 *d, LmInt X, LmInt va, LmInt vb, LmInt T)
{
  if (X < 0) return;
  for (int i = 0; i < 3; i++) {
    LmInt a = TV(d, X, (i + 1) % 3), b = TV(d, X, (i + 2) % 3);
    if ((a == va && b == vb) || (a == vb && b == va)) d->nb[3 * X + i] = T;
  }
}

/* flip the edge opposite vertex i of t if the quad is strictly convex; returns 1 on success */
static int flip(LmDel2 *d, LmInt t, int i)
{
  LmInt u = d->nb[3 * t + i];
  if (u < 0 || d->cons[3 * t + i]) return 0;
  LmInt vi = TV(d, t, i), v1 = TV(d, t, (i + 1) % 3), v2 = TV(d, t, (i + 2) % 3);
  int   j  = -1;
  for (int k = 0; k < 3; k++)
    if (TV(d, u, k) != v1 && TV(d, u, k) != v2) j = k;
  if (j < 0) return 0;
  LmInt w = TV(d, u, j);
  if (LmOrient2d(P(d, vi), P(d, v1), P(d, w)) <= 0 || LmOrient2d(P(d, vi), P(d, w), P(d, v2)) <= 0) return 0;
  /* outer neighbours */
  LmInt         N1 = d->nb[3 * t + (i + 2) % 3], N2 = d->nb[3 * t + (i + 1) % 3];
  unsigned char c1 = d->cons[3 * t + (i + 2) % 3], c2 = d->cons[3 * t + (i + 1) % 3];
  int           j1 = vindex(d, u, v2), j2 = vindex(d, u, v1); /* u: opp v2 is (v1,w)?  check below */
  LmInt         M1 = -1, M2 = -1;
  unsigned char m1 = 0, m2 = 0;
  /* in u the edge (v1, w) is opposite v2 and the edge (w, v2) is opposite v1 */
  M1 = d->nb[3 * u + j1];
  m1 = d->cons[3 * u + j1];
  M2 = d->nb[3 * u + j2];
  m2 = d->cons[3 * u + j2];
  /* t' = (vi, v1, w), u' = (vi, w, v2) */
  d->t[3 * t] = vi; d->t[3 * t + 1] = v1; d->t[3 * t + 2] = w;
  d->nb[3 * t] = M1; d->cons[3 * t] = m1;
  d->nb[3 * t + 1] = u; d->cons[3 * t + 1] = 0;
  d->nb[3 * t + 2] = N1; d->cons[3 * t + 2] = c1;
  d->t[3 * u] = vi; d->t[3 * u + 1] = w; d->t[3 * u + 2] = v2;
  d->nb[3 * u] = M2; d->cons[3 * u] = m2;
  d->nb[3 * u + 1] = N2; d->cons[3 * u + 1] = c2;
  d->nb[3 * u + 2] = t; d->cons[3 * u + 2] = 0;
  set_nb(d, M1, v1, w, t);
  set_nb(d, N2, v2, vi, u);
  return 1;
}

/* a triangle incident to v (scan; recovery is rare enough) */
static LmInt tri_of(const LmDel2 *d, LmInt v, int *iv)
{
  for (LmInt t = 0; t < d->nt; t++) {
    if (d->dead[t]) continue;
    int i = vindex(d, t, v);
    if (i >= 0) {
      *iv = i;
      return t;
    }
  }
  return -1;
}

static void mark_constraint(LmDel2 *d, LmInt t, int j)
{
  LmInt u = d->nb[3 * t + j], x = TV(d, t, (j + 1) % 3), y = TV(d, t, (j + 2) % 3);
  d->cons[3 * t + j] = 1;
  if (u >= 0)
    for (int m = 0; m < 3; m++) {
      LmInt p = TV(d, u, (m + 1) % 3), q = TV(d, u, (m + 2) % 3);
      if (p == y && q == x) d->cons[3 * u + m] = 1;
    }
}

/* the triangle holding edge (x,y) as the edge opposite its vertex *i: turn around x one way, and the
   other way from the start when the fan is open (x a super-triangle vertex on the hull, or the fan cut
   by a missing neighbour) */
static LmInt find_edge(const LmDel2 *d, LmInt x, LmInt y, int *i)
{
  int   ix;
  LmInt t0 = tri_of(d, x, &ix);
  for (int dir = 0; dir < 2 && t0 >= 0; dir++) {
    LmInt t = t0;
    for (int k = 0; t >= 0 && k < 100000; k++) {
      int   j = vindex(d, t, x);
      LmInt c = TV(d, t, (j + 1) % 3), e = TV(d, t, (j + 2) % 3);
      if (c == y) {
        *i = (j + 2) % 3;
        return t;
      }
      if (e == y) {
        *i = (j + 1) % 3;
        return t;
      }
      t = d->nb[3 * t + (dir ? (j + 2) % 3 : (j + 1) % 3)];
      if (t == t0) return -1; /* closed fan: all seen */
    }
  }
  return -1;
}

static int crosses(const LmDel2 *d, LmInt a, LmInt b, LmInt x, LmInt y)
{
  if (x == a || x == b || y == a || y == b) return 0;
  return LmOrient2d(P(d, a), P(d, b), P(d, x)) * LmOrient2d(P(d, a), P(d, b), P(d, y)) < 0 && LmOrient2d(P(d, x), P(d, y), P(d, a)) * LmOrient2d(P(d, x), P(d, y), P(d, b)) < 0;
}

PetscErrorCode LmDel2Recover(LmDel2 *d, LmInt a, LmInt b, PetscBool *ok)
{
  int    i;
  LmInt  t, *list, nl = 0, cap = 64, head = 0;

  PetscFunctionBegin;
  *ok = PETSC_FALSE;
  t   = find_edge(d, a, b, &i);
  if (t >= 0) {
    mark_constraint(d, t, i);
    *ok = PETSC_TRUE;
    PetscFunctionReturn(0);
  }
  /* the edges crossed by ab (Sloan 1993): turn around a, then walk to b */
  {
    int   ia;
    LmInt t0 = tri_of(d, a, &ia), cross = -1;
    t        = t0;
    for (int k = 0; t >= 0 && k < 100000; k++) {
      int   j = vindex(d, t, a);
      LmInt c = TV(d, t, (j + 1) % 3), e = TV(d, t, (j + 2) % 3);
      if (LmOrient2d(P(d, a), P(d, c), P(d, b)) > 0 && LmOrient2d(P(d, a), P(d, e), P(d, b)) < 0) {
        cross = t;
        break;
      }
      t = d->nb[3 * t + (j + 1) % 3];
      if (t == t0) break;
    }
    if (cross < 0) { PetscCall(PetscInfo(NULL, "recover %d-%d: no crossing triangle around a (t0 %d)\n", (int)a, (int)b, (int)t0)); PetscFunctionReturn(0); } /* a vertex on the segment */
    PetscCall(PetscMalloc1(2 * cap, &list));
    t = cross;
    i = vindex(d, t, a);
    for (int k = 0; k < 1000000; k++) {
      LmInt x = TV(d, t, (i + 1) % 3), y = TV(d, t, (i + 2) % 3), u = d->nb[3 * t + i], w = -1;
      if (d->cons[3 * t + i] || u < 0) {
        PetscCall(PetscFree(list));
        PetscCall(PetscInfo(NULL, "recover %d-%d: crosses constraint %d-%d (u %d)\n", (int)a, (int)b, (int)x, (int)y, (int)u)); PetscFunctionReturn(0); /* crosses another constraint */
      }
      if (nl >= cap) {
        LmInt *nlst;
        PetscCall(PetscMalloc1(4 * cap, &nlst));
        PetscCall(PetscArraycpy(nlst, list, 2 * nl));
        PetscCall(PetscFree(list));
        list = nlst;
        cap *= 2;
      }
      list[2 * nl]     = x;
      list[2 * nl + 1] = y;
      nl++;
      for (int m = 0; m < 3; m++)
        if (TV(d, u, m) != x && TV(d, u, m) != y) w = TV(d, u, m);
      if (w == b) break;
      double ow = LmOrient2d(P(d, a), P(d, b), P(d, w)), ox = LmOrient2d(P(d, a), P(d, b), P(d, x));
      if (ow == 0) {
        PetscCall(PetscFree(list));
        PetscCall(PetscInfo(NULL, "recover %d-%d: vertex on segment\n", (int)a, (int)b)); PetscFunctionReturn(0); /* a vertex exactly on the segment */
      }
      LmInt s = (ow > 0) == (ox > 0) ? x : y;
      t       = u;
      i       = vindex(d, t, s);
    }
  }
  /* flip the crossing edges: non-convex ones go to the back of the queue, as do flipped edges that
     still cross */
  for (LmInt it = 0; head < nl && it < 100000; it++) {
    LmInt x = list[2 * head], y = list[2 * head + 1];
    head++;
    t = find_edge(d, x, y, &i);
    if (t < 0) continue;
    if (!flip(d, t, i)) {
      if (nl >= cap) { /* compact */
        LmInt *nlst, m = nl - head + 1;
        PetscCall(PetscMalloc1(2 * (2 * m + 2), &nlst));
        PetscCall(PetscArraycpy(nlst, list + 2 * head, 2 * (nl - head)));
        PetscCall(PetscFree(list));
        list = nlst;
        nl -= head;
        head = 0;
        cap  = 2 * m + 2;
      }
      list[2 * nl]     = x;
      list[2 * nl + 1] = y;
      nl++;
      continue;
    }
    /* after the flip t = (vi, v1, w): the new edge is (t0, t2) */
    LmInt p = TV(d, t, 0), q = TV(d, t, 2);
    if (crosses(d, a, b, p, q)) {
      if (nl >= cap) {
        LmInt *nlst, m = nl - head + 1;
        PetscCall(PetscMalloc1(2 * (2 * m + 2), &nlst));
        PetscCall(PetscArraycpy(nlst, list + 2 * head, 2 * (nl - head)));
        PetscCall(PetscFree(list));
        list = nlst;
        nl -= head;
        head = 0;
        cap  = 2 * m + 2;
      }
      list[2 * nl]     = p;
      list[2 * nl + 1] = q;
      nl++;
    }
  }
  PetscCall(PetscFree(list));
  t = find_edge(d, a, b, &i);
  if (t >= 0) {
    mark_constraint(d, t, i);
    *ok = PETSC_TRUE;
  } else PetscCall(PetscInfo(NULL, "recover %d-%d: flips did not make the edge (head %d nl %d)\n", (int)a, (int)b, (int)head, (int)nl));
  PetscFunctionReturn(0);
}

PetscErrorCode LmDel2Classify(LmDel2 *d)
{
  LmInt *lev, *queue, qh = 0, qt = 0;

  PetscFunctionBegin;
  PetscCall(PetscMalloc2(d->nt, &lev, d->nt, &queue));
  for (LmInt t = 0; t < d->nt; t++) lev[t] = -1;
  for (LmInt t = 0; t < d->nt; t++)
    if (!d->dead[t] && (TV(d, t, 0) < 3 || TV(d, t, 1) < 3 || TV(d, t, 2) < 3)) {
      lev[t]      = 0;
      queue[qt++] = t;
    }
  /* 0-1 BFS by rounds: first flood level 0 fully, then cross constraints */
  for (LmInt level = 0; qh < qt; level++) {
    LmInt *next, nn = 0;
    PetscCall(PetscMalloc1(d->nt, &next));
    while (qh < qt) {
      LmInt t = queue[qh++];
      for (int i = 0; i < 3; i++) {
        LmInt u = d->nb[3 * t + i];
        if (u < 0 || lev[u] >= 0) continue;
        if (d->cons[3 * t + i]) {
          next[nn++] = u;
          continue;
        }
        lev[u]      = level;
        queue[qt++] = u;
      }
    }
    for (LmInt k = 0; k < nn; k++)
      if (lev[next[k]] < 0) {
        lev[next[k]] = level + 1;
        queue[qt++]  = next[k];
      }
    PetscCall(PetscFree(next));
  }
  for (LmInt t = 0; t < d->nt; t++) d->inside[t] = !d->dead[t] && lev[t] >= 0 && (lev[t] % 2 == 1);
  PetscCall(PetscFree2(lev, queue));
  PetscFunctionReturn(0);
}

double LmDel2Radius3(const LmDel2 *d, LmInt t)
{
  const double *a = d->xyz + 3 * TV(d, t, 0), *b = d->xyz + 3 * TV(d, t, 1), *c = d->xyz + 3 * TV(d, t, 2);
  double        u[3], v[3], w[3], x[3];
  LmSub3(b, a, u);
  LmSub3(c, a, v);
  LmSub3(c, b, w);
  LmCross3(u, v, x);
  double A2 = LmNorm3(x);
  if (!(A2 > 0)) return PETSC_MAX_REAL;
  return LmNorm3(u) * LmNorm3(v) * LmNorm3(w) / (2 * A2);
}

/* circumcentre of triangle t in 3D, expressed in the parameter plane */
void LmDel2CircumcentreUV(const LmDel2 *d, LmInt t, double uv[2])
{
  const double *A = d->xyz + 3 * TV(d, t, 0), *B = d->xyz + 3 * TV(d, t, 1), *C = d->xyz + 3 * TV(d, t, 2);
  double        a2 = 0, b2 = 0, c2 = 0, w[3], l[3];
  for (int i = 0; i < 3; i++) {
    a2 += (B[i] - C[i]) * (B[i] - C[i]);
    b2 += (C[i] - A[i]) * (C[i] - A[i]);
    c2 += (A[i] - B[i]) * (A[i] - B[i]);
  }
  w[0] = a2 * (b2 + c2 - a2);
  w[1] = b2 * (c2 + a2 - b2);
  w[2] = c2 * (a2 + b2 - c2);
  double s = w[0] + w[1] + w[2];
  for (int i = 0; i < 3; i++) l[i] = s != 0 ? w[i] / s : 1.0 / 3;
  uv[0] = uv[1] = 0;
  for (int i = 0; i < 3; i++) {
    uv[0] += l[i] * d->uv[2 * TV(d, t, i)];
    uv[1] += l[i] * d->uv[2 * TV(d, t, i) + 1];
  }
}

/* ---- refinement driver -------------------------------------------------------------------- */
typedef struct {
  double key;
  LmInt  t, stamp;
} HeapItem;

static void heap_push(HeapItem *h, LmInt *n, HeapItem x)
{
  LmInt i = (*n)++;
  while (i > 0 && h[(i - 1) / 2].key < x.key) {
    h[i] = h[(i - 1) / 2];
    i    = (i - 1) / 2;
  }
  h[i] = x;
}
static HeapItem heap_pop(HeapItem *h, LmInt *n)
{
  HeapItem top = h[0], x = h[--(*n)];
  LmInt    i   = 0;
  for (;;) {
    LmInt l = 2 * i + 1, r = l + 1, m = i;
    double km = x.key;
    if (l < *n && h[l].key > km) m = l, km = h[l].key;
    if (r < *n && h[r].key > km) m = r;
    if (m == i) break;
    h[i] = h[m];
    i    = m;
  }
  if (*n > 0) h[i] = x;
  return top;
}

static double tri_h(const LmDel2 *d, LmInt t, LmSizeField sf, double hscale)
{
  double c[3];
  for (int i = 0; i < 3; i++) c[i] = (d->xyz[3 * TV(d, t, 0) + i] + d->xyz[3 * TV(d, t, 1) + i] + d->xyz[3 * TV(d, t, 2) + i]) / 3;
  return hscale * LmSizeFieldEvaluate(sf, c);
}

PetscErrorCode LmPlanarRefine(LmDel2 *d, const LmMapBack *m, LmSizeField sf, double hscale, PetscBool frontal, LmInt maxpoints)
{
  const double thr = frontal ? 1.32 : 1.30; /* accepted when R3 <= thr * h / sqrt(3) */
  HeapItem    *heap;
  LmInt        nh = 0, hcap, *stamp, scap, *rejected;

  PetscFunctionBegin;
  hcap = 4 * d->nt + 64;
  scap = d->tcap;
  PetscCall(PetscMalloc1(hcap, &heap));
  PetscCall(PetscCalloc1(scap, &stamp));
  PetscCall(PetscCalloc1(scap, &rejected));
#define RATIO(t) (LmDel2Radius3(d, t) * sqrt(3.0) / tri_h(d, t, sf, hscale))
#define PUSH(tt) \
  do { \
    LmInt t_ = (tt); \
    if (t_ >= 0 && !d->dead[t_] && d->inside[t_] && rejected[t_] != stamp[t_] + 1) { \
      double r_ = RATIO(t_); \
      if (r_ > thr) { \
        if (nh >= hcap) { \
          HeapItem *nhp; \
          PetscCall(PetscMalloc1(2 * hcap, &nhp)); \
          PetscCall(PetscArraycpy(nhp, heap, nh)); \
          PetscCall(PetscFree(heap)); \
          heap = nhp; \
          hcap *= 2; \
        } \
        HeapItem it_ = {r_, t_, stamp[t_]}; \
        heap_push(heap, &nh, it_); \
      } \
    } \
  } while (0)
  for (LmInt t = 0; t < d->nt; t++) PUSH(t);
  LmInt added = 0;
  while (nh > 0 && added < maxpoints) {
    HeapItem it = heap_pop(heap, &nh);
    LmInt    t  = it.t, e = -1;
    if (d->dead[t] || it.stamp != stamp[t] || !d->inside[t]) continue;
    double h = tri_h(d, t, sf, hscale), uv[2];
    if (frontal) {
      /* active: an edge on a constraint or next to an accepted triangle; take the longest such */
      double best = -1;
      for (int i = 0; i < 3; i++) {
        LmInt u = d->nb[3 * t + i];
        int   front = d->cons[3 * t + i] || (u >= 0 && d->inside[u] && RATIO(u) <= thr);
        if (!front) continue;
        double l = LmDist3(d->xyz + 3 * TV(d, t, (i + 1) % 3), d->xyz + 3 * TV(d, t, (i + 2) % 3));
        if (l > best) best = l, e = i;
      }
      if (e < 0) continue; /* not on the front yet: it is pushed again when a neighbour changes */
      PetscCall(LmPlanarFrontalPoint(d, t, e, h, uv));
    } else LmDel2CircumcentreUV(d, t, uv);
    LmInt  id = -1, nt0 = d->nt;
    double F[4], X[3], bq[3];
    LmInt  hq;
    for (int attempt = 0; attempt < (frontal ? 2 : 1) && id < 0; attempt++) {
      if (attempt == 1) LmDel2CircumcentreUV(d, t, uv); /* the frontal point failed: the circumcentre */
      /* where the affine estimate is poor (strongly varying metric) the mapped point can land on an
         existing vertex: refuse points closer than h/4 in 3D to the triangle's vertices */
      LmMapBackEval(m, uv, X, &hq, bq);
      LmMapBackMetric(m, uv, F);
      PetscCall(LmDel2Insert(d, uv, PETSC_TRUE, F, X, 0.3 * h, &id));
    }
    if (d->tcap > scap) {
      LmInt *ns, *nr;
      PetscCall(PetscCalloc1(d->tcap, &ns));
      PetscCall(PetscCalloc1(d->tcap, &nr));
      PetscCall(PetscArraycpy(ns, stamp, scap));
      PetscCall(PetscArraycpy(nr, rejected, scap));
      PetscCall(PetscFree(stamp));
      PetscCall(PetscFree(rejected));
      stamp    = ns;
      rejected = nr;
      scap     = d->tcap;
    }
    if (id < 0) {
      rejected[t] = stamp[t] + 1;
      continue;
    }
    d->host[id] = hq;
    for (int k = 0; k < 3; k++) d->bary[3 * id + k] = bq[k];
    added++;
    /* the new triangles are those with vertex id: reused slots and appended ones */
    (void)nt0;
    for (LmInt k = 0; k < d->nnew; k++) {
      LmInt T = d->newt[k];
      stamp[T]++;
      rejected[T] = 0;
      PUSH(T);
      if (frontal)
        for (int i = 0; i < 3; i++) PUSH(d->nb[3 * T + i]);
    }
  }
#undef PUSH
#undef RATIO
  PetscCall(PetscFree(heap));
  PetscCall(PetscFree(stamp));
  PetscCall(PetscFree(rejected));
  PetscFunctionReturn(0);
}
