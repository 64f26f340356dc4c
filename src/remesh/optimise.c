/* Mesh improvement after the map back (the paper's planar meshers are followed by edge swaps and
 * smoothing): edge swaps that raise the smaller kappa (eq. 7) of the two triangles sharing an edge,
 * and tangential Laplacian smoothing; every moved vertex is put back onto the input surface by a local
 * closest-point walk from its previous host triangle, so points never leave the input surface.
 * Tag boundaries and open boundaries are never swapped; vertices on them (fixed[]) do not move.
 * Before these sweeps, rounds of isotropic edge operations to the size field (Botsch & Kobbelt, "A
 * remeshing approach to multiresolution modeling", SGP 2004): split edges > 4/3 h, collapse edges
 * < 4/5 h (link condition, no fold, no new edge > 4/3 h; along open boundaries and cap rims only the
 * vertex goes, each tag keeps >= 6 triangles), valence-driven flips, tangential smoothing, then a
 * targeted repair of the triangles left below kappa 0.5; after the sweeps, a point relocation of the
 * vertices of triangles below kappa 0.6 (compass search on the input surface, relocate_worst).  Measured (bench/remesh_cases.sh): the raw
 * aorta at 10k triangles, conformal kappa min/mean 0.575/0.969 -> 0.891/0.988, harmonic
 * 0.188/0.938 -> 0.82/0.985. */
#include "remeshimpl.h"
#include <math.h>

void LmVertexTriangles(LmInt np, LmInt ntri, const LmInt *tri, LmInt *vs, LmInt *vt, LmInt *fill)
{
  for (LmInt v = 0; v <= np; v++) vs[v] = 0;
  for (LmInt k = 0; k < 3 * ntri; k++) vs[tri[k] + 1]++;
  for (LmInt v = 0; v < np; v++) vs[v + 1] += vs[v];
  for (LmInt v = 0; v < np; v++) fill[v] = vs[v];
  for (LmInt k = 0; k < 3 * ntri; k++) vt[fill[tri[k]]++] = k / 3;
}

PetscErrorCode LmProjectorCreate(LmSurface in, LmProjector *pr)
{
  LmInt *fill;

  PetscFunctionBegin;
  pr->in = in;
  PetscCall(PetscMalloc1((size_t)in->np + 1, &pr->vtstart));
  PetscCall(PetscMalloc1(3 * (size_t)in->ntri + 1, &pr->vt));
  PetscCall(PetscMalloc1((size_t)in->np + 1, &fill));
  LmVertexTriangles(in->np, in->ntri, in->tri, pr->vtstart, pr->vt, fill);
  PetscCall(PetscFree(fill));
  /* single precision (half the memory traffic of the walk's culls, which are bound by cache misses on
     a fine input): the centre is rounded to float and the radius, measured from the rounded centre in
     double, rounded up, so the sphere still contains the triangle and the cull stays conservative */
  PetscCall(PetscMalloc1(4 * (size_t)in->ntri + 1, &pr->sph));
  for (LmInt t = 0; t < in->ntri; t++) {
    float *c = pr->sph + 4 * t;
    double cd[3], r = 0;
    for (int i = 0; i < 3; i++) {
      c[i]  = (float)((in->xyz[3 * in->tri[3 * t] + i] + in->xyz[3 * in->tri[3 * t + 1] + i] + in->xyz[3 * in->tri[3 * t + 2] + i]) / 3);
      cd[i] = c[i];
    }
    for (int k = 0; k < 3; k++) r = PetscMax(r, LmDist3(cd, in->xyz + 3 * in->tri[3 * t + k]));
    r    = r * (1 + 1e-6) + 1e-30;
    c[3] = (float)r;
    while ((double)c[3] < r) c[3] = nextafterf(c[3], HUGE_VALF);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmProjectorFree(LmProjector *pr)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(pr->vtstart));
  PetscCall(PetscFree(pr->vt));
  PetscCall(PetscFree(pr->sph));
  PetscFunctionReturn(0);
}

/* Closest-point walk: from the host triangle, move to the closest triangle of the current triangle's
   vertex ring while that is strictly closer.  Each ring triangle is measured once per step: a triangle
   that shares a vertex with an earlier vertex of the current triangle, or with the previous triangle
   (whose whole ring was measured in the step before), is skipped, and squared distances cull before
   the square root -- neither can change the result, since a triangle measured before can never be
   strictly closer than the best so far. */
void LmProjectorProject(const LmProjector *pr, const double q[3], LmInt *host, double out[3])
{
  const LmSurface s = pr->in;
  const LmInt    *tri = s->tri;
  const double   *xyz = s->xyz;
  LmInt           t = *host, prev[3] = {-1, -1, -1};
  double          best, x[3];

  double          bq[3];

  best = sqrt(LmClosestPointTriangle(q, xyz + 3 * tri[3 * t], xyz + 3 * tri[3 * t + 1], xyz + 3 * tri[3 * t + 2], out, bq));
  for (int it = 0; it < 64; it++) {
    LmInt        bt = t;
    const LmInt *tv = tri + 3 * t;
    double       best2 = best * best;
    for (int k = 0; k < 3; k++) {
      LmInt v = tv[k];
      for (LmInt j = pr->vtstart[v]; j < pr->vtstart[v + 1]; j++) {
        LmInt        u = pr->vt[j];
        const LmInt *uv = tri + 3 * u;
        if (u == t) continue;
        { /* no point of u's bounding sphere is closer than best: u cannot be */
          const float *c = pr->sph + 4 * u;
          double       ex = q[0] - (double)c[0], ey = q[1] - (double)c[1], ez = q[2] - (double)c[2], rb = best + (double)c[3];
          if (ex * ex + ey * ey + ez * ez > rb * rb * (1 + 1e-12)) continue;
        }
        {
          int skip = 0;
          for (int i = 0; i < 3 && !skip; i++) {
            LmInt w = uv[i];
            skip = (k > 0 && w == tv[0]) || (k > 1 && w == tv[1]) || w == prev[0] || w == prev[1] || w == prev[2];
          }
          if (skip) continue;
        }
        double d2 = LmClosestPointTriangle(q, xyz + 3 * uv[0], xyz + 3 * uv[1], xyz + 3 * uv[2], x, bq);
        if (!(d2 < best2)) continue;
        double d = sqrt(d2);
        if (d < best - 1e-15 * (1 + d)) {
          best  = d;
          best2 = d2;
          bt    = u;
          for (int i = 0; i < 3; i++) out[i] = x[i];
        }
      }
    }
    if (bt == t) break;
    for (int i = 0; i < 3; i++) prev[i] = tv[i];
    t = bt;
  }
  *host = t;
}

static void tri_normal(const double *a, const double *b, const double *c, double n[3])
{
  double e1[3], e2[3];
  LmSub3(b, a, e1);
  LmSub3(c, a, e2);
  LmCross3(e1, e2, n);
  double l = LmNorm3(n);
  if (l > 0)
    for (int i = 0; i < 3; i++) n[i] /= l;
}

/* is d a neighbour of c?  walk c's fan through nbr */
static int has_edge(LmSurface s, LmInt t0, LmInt c, LmInt d)
{
  for (int dir = 0; dir < 2; dir++) {
    LmInt t = t0;
    for (int k = 0; k < 1000 && t >= 0; k++) {
      int kc = -1;
      for (int i = 0; i < 3; i++) {
        if (s->tri[3 * t + i] == d) return 1;
        if (s->tri[3 * t + i] == c) kc = i;
      }
      if (kc < 0) break;
      t = s->nbr[3 * t + (dir ? kc : (kc + 2) % 3)];
      if (t == t0) break;
    }
  }
  return 0;
}

static void set_back(LmSurface s, LmInt X, LmInt from, LmInt to)
{
  if (X < 0) return;
  for (int i = 0; i < 3; i++)
    if (s->nbr[3 * X + i] == from) s->nbr[3 * X + i] = to;
}

/* may (a,b,c),(b,a,d) -> (a,d,c),(d,b,c) be made without a self-intersection? */
static PetscErrorCode flip_clear(LmGuard *g, LmSurface s, LmInt t, LmInt u, LmInt a, LmInt b, LmInt c, LmInt d, PetscBool *clear)
{
  LmInt         tv[6] = {a, d, c, d, b, c}, ex[2] = {t, u};
  const double *P[6];

  PetscFunctionBegin;
  for (int k = 0; k < 6; k++) P[k] = s->xyz + 3 * tv[k];
  PetscCall(LmGuardClear(g, s, 2, tv, P, 2, ex, clear));
  PetscFunctionReturn(0);
}

static PetscErrorCode flip_done(LmGuard *g, LmSurface s, LmInt t, LmInt u)
{
  PetscFunctionBegin;
  PetscCall(LmGuardTouch(g, s, t));
  PetscCall(LmGuardTouch(g, s, u));
  PetscFunctionReturn(0);
}

static PetscErrorCode swap_pass(LmSurface s, LmGuard *g, LmInt *nsw)
{
  PetscFunctionBegin;
  *nsw = 0;
  for (LmInt t = 0; t < s->ntri; t++)
    for (int e = 0; e < 3; e++) {
      LmInt u = s->nbr[3 * t + e];
      if (u < 0 || u < t || s->tag[u] != s->tag[t]) continue;
      LmInt a = s->tri[3 * t + e], b = s->tri[3 * t + (e + 1) % 3], c = s->tri[3 * t + (e + 2) % 3];
      int   f = -1;
      for (int i = 0; i < 3; i++)
        if (s->tri[3 * u + i] == b && s->tri[3 * u + (i + 1) % 3] == a) f = i;
      if (f < 0) continue;
      LmInt         d = s->tri[3 * u + (f + 2) % 3];
      const double *A = s->xyz + 3 * a, *B = s->xyz + 3 * b, *C = s->xyz + 3 * c, *D = s->xyz + 3 * d;
      double        k0 = PetscMin(LmTriKappa(A, B, C), LmTriKappa(B, A, D));
      double        k1 = PetscMin(LmTriKappa(A, D, C), LmTriKappa(D, B, C));
      if (!(k1 > k0 + 1e-4)) continue;
      double n0[3], n1[3], m0[3], m1[3];
      tri_normal(A, B, C, n0);
      tri_normal(B, A, D, n1);
      tri_normal(A, D, C, m0);
      tri_normal(D, B, C, m1);
      /* a (nearly) flat old triangle has no reliable normal: use its neighbour's */
      double ka = LmTriKappa(A, B, C), kb = LmTriKappa(B, A, D);
      if (ka < 0.25 && kb >= 0.25)
        for (int i = 0; i < 3; i++) n0[i] = n1[i];
      if (kb < 0.25 && ka >= 0.25)
        for (int i = 0; i < 3; i++) n1[i] = n0[i];
      double dold = LmDot3(n0, n1), dnew = LmDot3(m0, m1);
      if (dnew < 0.5 || dnew < dold - 0.03) continue; /* the swap would fold or crease the surface */
      if (LmDot3(m0, n0) < 0.5 || LmDot3(m1, n1) < 0.5) continue;
      if (has_edge(s, t, c, d)) continue;
      {
        PetscBool clear;
        PetscCall(flip_clear(g, s, t, u, a, b, c, d, &clear));
        if (!clear) continue;
      }
      LmInt Nbc = s->nbr[3 * t + (e + 1) % 3], Nca = s->nbr[3 * t + (e + 2) % 3];
      LmInt Nad = s->nbr[3 * u + (f + 1) % 3], Ndb = s->nbr[3 * u + (f + 2) % 3];
      /* t' = (a, d, c), u' = (d, b, c) */
      s->tri[3 * t] = a, s->tri[3 * t + 1] = d, s->tri[3 * t + 2] = c;
      s->nbr[3 * t] = Nad, s->nbr[3 * t + 1] = u, s->nbr[3 * t + 2] = Nca;
      s->tri[3 * u] = d, s->tri[3 * u + 1] = b, s->tri[3 * u + 2] = c;
      s->nbr[3 * u] = Ndb, s->nbr[3 * u + 1] = Nbc, s->nbr[3 * u + 2] = t;
      set_back(s, Nad, u, t);
      set_back(s, Nbc, t, u);
      PetscCall(flip_done(g, s, t, u));
      (*nsw)++;
      break; /* t changed: go to the next triangle */
    }
  PetscFunctionReturn(0);
}

/* min and sum of kappa over a ring; with nrm, 0 when a triangle turns against nrm */
static int ring_quality(LmSurface s, const LmInt *ring, LmInt n, const double *nrm, double *kmin, double *ksum)
{
  *kmin = 1;
  *ksum = 0;
  for (LmInt j = 0; j < n; j++) {
    const LmInt *tv = s->tri + 3 * ring[j];
    if (nrm) {
      double nn[3], e1[3], e2[3];
      LmSub3(s->xyz + 3 * tv[1], s->xyz + 3 * tv[0], e1);
      LmSub3(s->xyz + 3 * tv[2], s->xyz + 3 * tv[0], e2);
      LmCross3(e1, e2, nn);
      if (LmDot3(nn, nrm) <= 0.2 * LmNorm3(nn)) return 0;
    }
    double k = LmTriKappa(s->xyz + 3 * tv[0], s->xyz + 3 * tv[1], s->xyz + 3 * tv[2]);
    *kmin    = PetscMin(*kmin, k);
    *ksum += k;
  }
  return 1;
}

/* remove free vertices of valence 3 (their three triangles become one); the vertex stays unused */
static PetscErrorCode remove_valence3(LmSurface s, LmGuard *g, const unsigned char *fixed, LmInt *vs, LmInt *vt, LmInt *fill, LmInt *nrem)
{
  LmInt nt = 0;

  PetscFunctionBegin;
  *nrem = 0;
  LmVertexTriangles(s->np, s->ntri, s->tri, vs, vt, fill);
  for (LmInt v = 0; v < s->np; v++) {
    if (fixed[v] || vs[v + 1] - vs[v] != 3) continue;
    LmInt t[3], nx[3], pv[3], ok = 1;
    for (int j = 0; j < 3; j++) {
      t[j] = vt[vs[v] + j];
      if (s->tri[3 * t[j]] < 0 || s->tag[t[j]] != s->tag[t[0]]) ok = 0;
      for (int k = 0; k < 3 && ok; k++)
        if (s->tri[3 * t[j] + k] == v) {
          nx[j] = s->tri[3 * t[j] + (k + 1) % 3];
          pv[j] = s->tri[3 * t[j] + (k + 2) % 3];
        }
    }
    if (!ok) continue;
    /* a closed fan: the three "next" vertices are the three "previous" ones */
    LmInt a = nx[0], b = pv[0], c = -1;
    for (int j = 1; j < 3; j++)
      if (nx[j] == b) c = pv[j];
    if (c < 0 || c == a || c == b) continue;
    int closed = 0;
    for (int j = 1; j < 3; j++)
      if (nx[j] == c && pv[j] == a) closed = 1;
    if (!closed) continue;
    /* refuse if triangle (a,b,c) exists already */
    int dup = 0;
    for (LmInt j = vs[a]; j < vs[a + 1] && !dup; j++) {
      LmInt u = vt[j], hb = 0, hc = 0;
      if (u == t[0] || u == t[1] || u == t[2] || s->tri[3 * u] < 0) continue;
      for (int k = 0; k < 3; k++) hb |= s->tri[3 * u + k] == b, hc |= s->tri[3 * u + k] == c;
      dup = hb && hc;
    }
    if (dup) continue;
    {
      LmInt         tv[3] = {a, b, c};
      const double *P[3]  = {s->xyz + 3 * a, s->xyz + 3 * b, s->xyz + 3 * c};
      PetscBool     clear;
      PetscCall(LmGuardClear(g, s, 1, tv, P, 3, t, &clear));
      if (!clear) continue;
    }
    /* (v, a, b) counter-clockwise means (a, b, ...) around: the new triangle is (a, b, c) */
    s->tri[3 * t[0]] = a, s->tri[3 * t[0] + 1] = b, s->tri[3 * t[0] + 2] = c;
    s->tri[3 * t[1]] = s->tri[3 * t[1] + 1] = s->tri[3 * t[1] + 2] = -1;
    s->tri[3 * t[2]] = s->tri[3 * t[2] + 1] = s->tri[3 * t[2] + 2] = -1;
    PetscCall(LmGuardTouch(g, s, t[0]));
    (*nrem)++;
  }
  if (!*nrem) PetscFunctionReturn(0);
  for (LmInt t = 0; t < s->ntri; t++) {
    if (s->tri[3 * t] < 0) continue;
    for (int k = 0; k < 3; k++) s->tri[3 * nt + k] = s->tri[3 * t + k];
    s->tag[nt++] = s->tag[t];
  }
  s->ntri = nt;
  PetscCall(LmSurfaceInvalidate(s));
  PetscCall(LmSurfaceBuildAdjacency(s));
  PetscCall(LmGuardRebuild(g, s)); /* triangle ids changed */
  PetscFunctionReturn(0);
}

/* ---- isotropic edge operations (Botsch & Kobbelt, "A remeshing approach to multiresolution
 * modeling", SGP 2004): split edges longer than 4/3 h, collapse edges shorter than 4/5 h, flip edges
 * to bring the valences to 6 (4 on an open boundary), tangential smoothing; h = hscale * size field.
 * Points are projected onto the input surface; tag and open boundary edges are never touched. */
typedef struct {
  LmSurface      s;
  const LmProjector *pr;
  LmSizeField    sf;
  double         hscale;
  LmInt          vcap;
  LmInt         *host;
  unsigned char *fixed, *open, *touched;
  LmInt         *vs, *vt, *val, *nfeat; /* nfeat: open boundary and tag-line edges at a vertex */
  LmInt         *tagcnt;                /* triangles per tag (NULL if the tags are too large) */
  LmGuard       *g;                     /* no self-intersection from any change */
} Iso;

static double iso_h(const Iso *Z, const double *a, const double *b)
{
  double m[3];
  for (int i = 0; i < 3; i++) m[i] = 0.5 * (a[i] + b[i]);
  return Z->hscale * LmSizeFieldEvaluate(Z->sf, m);
}

static PetscErrorCode iso_grow(Iso *Z, LmInt np)
{
  PetscFunctionBegin;
  if (np <= Z->vcap) PetscFunctionReturn(0);
  LmInt          cap = PetscMax(2 * Z->vcap, np + 1024), *h;
  unsigned char *f, *o, *t;
  PetscCall(PetscMalloc1(cap, &h));
  PetscCall(PetscCalloc1(cap, &f));
  PetscCall(PetscCalloc1(cap, &o));
  PetscCall(PetscCalloc1(cap, &t));
  PetscCall(PetscArraycpy(h, Z->host, Z->vcap));
  PetscCall(PetscArraycpy(f, Z->fixed, Z->vcap));
  PetscCall(PetscArraycpy(o, Z->open, Z->vcap));
  PetscCall(PetscFree(Z->host));
  PetscCall(PetscFree(Z->fixed));
  PetscCall(PetscFree(Z->open));
  PetscCall(PetscFree(Z->touched));
  Z->host = h, Z->fixed = f, Z->open = o, Z->touched = t, Z->vcap = cap;
  PetscFunctionReturn(0);
}

/* vertex -> triangles (dead triangles, tri[0] < 0, skipped), valences, open-boundary flags */
static PetscErrorCode iso_incidence(Iso *Z)
{
  LmSurface s = Z->s;
  LmInt    *fill;

  PetscFunctionBegin;
  PetscCall(PetscFree(Z->vs));
  PetscCall(PetscFree(Z->vt));
  PetscCall(PetscFree(Z->val));
  PetscCall(PetscMalloc1((size_t)s->np + 1, &Z->vs));
  PetscCall(PetscMalloc1(3 * (size_t)s->ntri + 1, &Z->vt));
  PetscCall(PetscCalloc1((size_t)s->np + 1, &Z->val));
  PetscCall(PetscMalloc1((size_t)s->np + 1, &fill));
  LmVertexTriangles(s->np, s->ntri, s->tri, Z->vs, Z->vt, fill);
  PetscCall(PetscFree(fill));
  /* valence = incident triangles (+1 on an open boundary) */
  for (LmInt v = 0; v < s->np; v++) Z->open[v] = 0;
  for (LmInt t = 0; t < s->ntri; t++)
    for (int e = 0; e < 3; e++)
      if (s->nbr[3 * t + e] < 0) Z->open[s->tri[3 * t + e]] = Z->open[s->tri[3 * t + (e + 1) % 3]] = 1;
  for (LmInt v = 0; v < s->np; v++) Z->val[v] = Z->vs[v + 1] - Z->vs[v] + Z->open[v];
  PetscCall(PetscFree(Z->nfeat));
  PetscCall(PetscCalloc1((size_t)s->np + 1, &Z->nfeat));
  for (LmInt t = 0; t < s->ntri; t++)
    for (int e = 0; e < 3; e++) {
      LmInt u = s->nbr[3 * t + e];
      if (u == -1 || (u >= 0 && u > t && s->tag[u] != s->tag[t])) Z->nfeat[s->tri[3 * t + e]]++, Z->nfeat[s->tri[3 * t + (e + 1) % 3]]++;
    }
  PetscFunctionReturn(0);
}

static void tri_n(const double *a, const double *b, const double *c, double n[3])
{
  double e1[3], e2[3];
  LmSub3(b, a, e1);
  LmSub3(c, a, e2);
  LmCross3(e1, e2, n);
}

/* would moving vertex `v` to x (and renaming vertex `rem` to v, dropping triangles t0,t1) keep the ring
   valid?  Checks orientation against the old normals, kappa >= kfloor, edges from x shorter than lmax. */
static int iso_ring_ok(const Iso *Z, LmInt v, LmInt rem, LmInt t0, LmInt t1, const double *x, double kfloor, double lmax, double ncos)
{
  LmSurface s = Z->s;
  /* the ring's mean normal over the triangles of the same tag stands in for the normal of a sliver (not
     reliable); at a cap rim, mixing the cap's and the wall's normals would tilt it by ~45 degrees and
     block the collapse of the rim's short edges */
  for (int w = 0; w < 2; w++) {
    LmInt z = w ? rem : v;
    if (z < 0) continue;
    for (LmInt j = Z->vs[z]; j < Z->vs[z + 1]; j++) {
      LmInt t = Z->vt[j];
      if (t == t0 || t == t1 || s->tri[3 * t] < 0) continue;
      const double *P[3];
      double        nold[3], nnew[3];
      for (int k = 0; k < 3; k++) {
        LmInt q = s->tri[3 * t + k];
        P[k]    = s->xyz + 3 * q;
      }
      tri_n(P[0], P[1], P[2], nold);
      if (LmTriKappa(P[0], P[1], P[2]) < 0.2) {
        double nring[3] = {0, 0, 0};
        for (int w2 = 0; w2 < 2; w2++) {
          LmInt z2 = w2 ? rem : v;
          if (z2 < 0) continue;
          for (LmInt j2 = Z->vs[z2]; j2 < Z->vs[z2 + 1]; j2++) {
            LmInt  t2 = Z->vt[j2];
            double n2[3];
            if (s->tri[3 * t2] < 0 || s->tag[t2] != s->tag[t]) continue;
            tri_n(s->xyz + 3 * s->tri[3 * t2], s->xyz + 3 * s->tri[3 * t2 + 1], s->xyz + 3 * s->tri[3 * t2 + 2], n2);
            for (int i = 0; i < 3; i++) nring[i] += n2[i];
          }
        }
        for (int i = 0; i < 3; i++) nold[i] = nring[i];
      }
      for (int k = 0; k < 3; k++) {
        LmInt q = s->tri[3 * t + k];
        if (q == z) P[k] = x;
        else if (lmax > 0 && LmDist3(x, s->xyz + 3 * q) > lmax) return 0;
      }
      tri_n(P[0], P[1], P[2], nnew);
      double ln = LmNorm3(nnew), lo = LmNorm3(nold);
      if (!(ln > 0) || LmDot3(nnew, nold) < ncos * ln * lo) return 0;
      if (LmTriKappa(P[0], P[1], P[2]) < kfloor) return 0;
    }
  }
  return 1;
}

/* the same change (v to x, rem renamed v, t0 and t1 dropped): would the new ring meet another part of
   the surface?  (guard.c; a ring of more than 64 triangles is refused) */
static PetscErrorCode iso_ring_clear(const Iso *Z, LmInt v, LmInt rem, LmInt t0, LmInt t1, const double *x, PetscBool *clear)
{
  LmSurface     s = Z->s;
  LmInt         tv[3 * 64], ex[2 * 64 + 2], n = 0, nex = 0;
  const double *P[3 * 64];

  PetscFunctionBegin;
  *clear = PETSC_FALSE;
  for (int w = 0; w < 2; w++) {
    LmInt z = w ? rem : v;
    if (z < 0) continue;
    for (LmInt j = Z->vs[z]; j < Z->vs[z + 1]; j++) {
      LmInt t = Z->vt[j];
      if (s->tri[3 * t] < 0) continue;
      if (nex >= 2 * 64 + 2 || n >= 64) PetscFunctionReturn(0);
      ex[nex++] = t;
      if (t == t0 || t == t1) continue;
      for (int k = 0; k < 3; k++) {
        LmInt q = s->tri[3 * t + k];
        if (q == rem) q = v;
        tv[3 * n + k] = q;
        P[3 * n + k]  = q == v ? x : s->xyz + 3 * q;
      }
      n++;
    }
  }
  PetscCall(LmGuardClear(Z->g, s, n, tv, P, nex, ex, clear));
  PetscFunctionReturn(0);
}

/* after that change: triangles renamed, v moved */
static PetscErrorCode iso_ring_done(const Iso *Z, LmInt v, LmInt rem, const double *x)
{
  LmSurface s = Z->s;

  PetscFunctionBegin;
  (void)x;
  PetscCall(LmGuardPoint(Z->g, s, v));
  for (int w = 0; w < 2; w++) {
    LmInt z = w ? rem : v;
    if (z < 0) continue;
    for (LmInt j = Z->vs[z]; j < Z->vs[z + 1]; j++) PetscCall(LmGuardTouch(Z->g, s, Z->vt[j]));
  }
  PetscFunctionReturn(0);
}

/* the edge of t opposite... : t's edge e runs tri[e] -> tri[e+1] */
static PetscErrorCode iso_split_collapse(Iso *Z, PetscBool split, LmInt *nops)
{
  LmSurface s = Z->s;
  LmInt     ntri0 = s->ntri;

  PetscFunctionBegin;
  *nops = 0;
  PetscCall(iso_incidence(Z));
  PetscCall(PetscArrayzero(Z->touched, s->np));
  for (LmInt t = 0; t < ntri0; t++) {
    if (s->tri[3 * t] < 0) continue;
    for (int e = 0; e < 3; e++) {
      LmInt u = s->nbr[3 * t + e];
      if (u < -1 || u >= ntri0 || (u >= 0 && s->tri[3 * u] < 0)) continue;
      /* a feature edge (open boundary or tag line) is only collapsed, along its line */
      PetscBool feature = u < 0 || s->tag[u] != s->tag[t];
      if (feature && split) continue;
      /* along a tag line (cap rim), keep at least 6 triangles of each tag: a small cap must not vanish */
      if (feature && u >= 0 && (!Z->tagcnt || Z->tagcnt[s->tag[t]] <= 1 || Z->tagcnt[s->tag[u]] <= 1)) continue;
      LmInt a = s->tri[3 * t + e], b = s->tri[3 * t + (e + 1) % 3], c = s->tri[3 * t + (e + 2) % 3];
      if (u >= 0 && u < t && (split || feature)) continue;
      int f = -1;
      if (u >= 0) {
        for (int i = 0; i < 3; i++)
          if (s->tri[3 * u + i] == b && s->tri[3 * u + (i + 1) % 3] == a) f = i;
        if (f < 0) continue;
      }
      LmInt d = u >= 0 ? s->tri[3 * u + (f + 2) % 3] : -1;
      if (Z->touched[a] || Z->touched[b] || Z->touched[c] || (d >= 0 && Z->touched[d])) continue;
      double len = LmDist3(s->xyz + 3 * a, s->xyz + 3 * b), h = iso_h(Z, s->xyz + 3 * a, s->xyz + 3 * b);
      if (split) {
        if (len <= 4.0 / 3.0 * h) continue;
        double m[3], x[3];
        for (int i = 0; i < 3; i++) m[i] = 0.5 * (s->xyz[3 * a + i] + s->xyz[3 * b + i]);
        LmInt hh = Z->host[a], id, tn;
        LmProjectorProject(Z->pr, m, &hh, x);
        {
          LmInt         q = s->np, tv[12] = {a, q, c, q, b, c, b, q, d, q, a, d}, ex[2] = {t, u};
          const double *P[12];
          PetscBool     clear;
          for (int k = 0; k < 12; k++) P[k] = tv[k] == q ? x : s->xyz + 3 * tv[k];
          PetscCall(LmGuardClear(Z->g, s, 4, tv, P, 2, ex, &clear));
          if (!clear) continue;
        }
        PetscCall(LmSurfaceAddPoint(s, x, &id));
        PetscCall(iso_grow(Z, s->np));
        Z->host[id] = hh, Z->fixed[id] = 0, Z->open[id] = 0, Z->touched[id] = 1;
        /* t = (a,b,c) -> (a,m,c) + (m,b,c); u = (b,a,d) -> (b,m,d) + (m,a,d) */
        s->tri[3 * t + (e + 1) % 3] = id;
        PetscCall(LmSurfaceAddTriangle(s, id, b, c, s->tag[t], &tn));
        s->tri[3 * u + (f + 1) % 3] = id;
        PetscCall(LmSurfaceAddTriangle(s, id, a, d, s->tag[u], &tn));
        PetscCall(LmGuardPoint(Z->g, s, id));
        PetscCall(LmGuardTouch(Z->g, s, t));
        PetscCall(LmGuardTouch(Z->g, s, u));
        PetscCall(LmGuardTouch(Z->g, s, tn - 1));
        PetscCall(LmGuardTouch(Z->g, s, tn));
        if (Z->tagcnt) Z->tagcnt[s->tag[t]]++, Z->tagcnt[s->tag[u]]++; /* the counts guard rim collapses */
        Z->touched[a] = Z->touched[b] = Z->touched[c] = Z->touched[d] = 1;
        (*nops)++;
        break;
      } else {
        LmInt keep, rem;
        if (feature) { /* remove a vertex of the line that has exactly two feature edges */
          if (len >= 0.6 * h) continue;
          if (Z->nfeat[b] == 2) keep = a, rem = b;
          else if (Z->nfeat[a] == 2) keep = b, rem = a;
          else continue;
        } else {
          if (len >= 0.8 * h) continue;
          if (Z->fixed[a] && Z->fixed[b]) continue;
          keep = Z->fixed[b] ? b : a, rem = keep == a ? b : a;
        }
        /* link condition: the common neighbours of a and b are c and d only */
        int bad = 0;
        for (LmInt j = Z->vs[a]; j < Z->vs[a + 1] && !bad; j++) {
          LmInt ta = Z->vt[j];
          for (int k = 0; k < 3 && !bad; k++) {
            LmInt q = s->tri[3 * ta + k];
            if (q == a || q == b || q == c || q == d) continue;
            for (LmInt jj = Z->vs[b]; jj < Z->vs[b + 1]; jj++) {
              LmInt tb = Z->vt[jj];
              if (s->tri[3 * tb] == q || s->tri[3 * tb + 1] == q || s->tri[3 * tb + 2] == q) {
                bad = 1;
                break;
              }
            }
          }
        }
        if (bad || Z->val[c] <= 4 || (d >= 0 && Z->val[d] <= 4)) continue;
        if (Z->val[a] + Z->val[b] - 4 > (len < 0.5 * h ? 11 : 9)) continue; /* would make a high valence */
        double x[3];
        LmInt  hh = Z->host[keep];
        if (Z->fixed[keep]) {
          for (int i = 0; i < 3; i++) x[i] = s->xyz[3 * keep + i];
        } else {
          double m[3];
          for (int i = 0; i < 3; i++) m[i] = 0.5 * (s->xyz[3 * a + i] + s->xyz[3 * b + i]);
          LmProjectorProject(Z->pr, m, &hh, x);
        }
        if (!iso_ring_ok(Z, keep, rem, t, u, x, feature ? 0.2 : 0.3, 4.0 / 3.0 * h, 0.7)) {
          /* along a line, the other end may go instead */
          if (!(feature && Z->nfeat[keep] == 2)) continue;
          LmInt tmp = keep;
          keep = rem, rem = tmp;
          for (int i = 0; i < 3; i++) x[i] = s->xyz[3 * keep + i];
          hh = Z->host[keep];
          if (!iso_ring_ok(Z, keep, rem, t, u, x, 0.2, 4.0 / 3.0 * h, 0.7)) continue;
        }
        {
          PetscBool clear;
          PetscCall(iso_ring_clear(Z, keep, rem, t, u, x, &clear));
          if (!clear) continue;
        }
        /* do it */
        for (LmInt j = Z->vs[rem]; j < Z->vs[rem + 1]; j++) {
          LmInt tr = Z->vt[j];
          for (int k = 0; k < 3; k++)
            if (s->tri[3 * tr + k] == rem) s->tri[3 * tr + k] = keep;
        }
        s->tri[3 * t] = s->tri[3 * t + 1] = s->tri[3 * t + 2] = -1;
        if (u >= 0) s->tri[3 * u] = s->tri[3 * u + 1] = s->tri[3 * u + 2] = -1;
        for (int i = 0; i < 3; i++) s->xyz[3 * keep + i] = x[i];
        Z->host[keep] = hh;
        PetscCall(iso_ring_done(Z, keep, rem, x));
        if (Z->tagcnt) {
          Z->tagcnt[s->tag[t]]--;
          if (u >= 0) Z->tagcnt[s->tag[u]]--;
        }
        /* touch both rings */
        for (int w = 0; w < 2; w++) {
          LmInt z = w ? rem : keep;
          for (LmInt j = Z->vs[z]; j < Z->vs[z + 1]; j++)
            for (int k = 0; k < 3; k++) {
              LmInt q = s->tri[3 * Z->vt[j] + k];
              if (q >= 0) Z->touched[q] = 1;
            }
        }
        Z->touched[rem] = 1;
        (*nops)++;
        break;
      }
    }
  }
  if (!split && *nops) { /* drop dead triangles */
    LmInt nt = 0;
    for (LmInt t = 0; t < s->ntri; t++) {
      if (s->tri[3 * t] < 0) continue;
      for (int k = 0; k < 3; k++) s->tri[3 * nt + k] = s->tri[3 * t + k];
      s->tag[nt++] = s->tag[t];
    }
    s->ntri = nt;
  }
  if (*nops) {
    PetscCall(LmSurfaceInvalidate(s));
    PetscCall(LmSurfaceBuildAdjacency(s));
    if (!split) PetscCall(LmGuardRebuild(Z->g, s)); /* triangle ids changed */
  }
  PetscFunctionReturn(0);
}

/* flips that lower the valence excess sum (val - 6)^2 (4 on open boundaries), if the triangles stay
   reasonable (kappa >= 0.2 and >= half the old minimum) and the surface does not crease */
static PetscErrorCode iso_valence_flips(Iso *Z, LmInt *nflips)
{
  LmSurface s = Z->s;

  PetscFunctionBegin;
  *nflips = 0;
  for (LmInt t = 0; t < s->ntri; t++)
    for (int e = 0; e < 3; e++) {
      LmInt u = s->nbr[3 * t + e];
      if (u < 0 || u < t || s->tag[u] != s->tag[t]) continue;
      LmInt a = s->tri[3 * t + e], b = s->tri[3 * t + (e + 1) % 3], c = s->tri[3 * t + (e + 2) % 3];
      int   f = -1;
      for (int i = 0; i < 3; i++)
        if (s->tri[3 * u + i] == b && s->tri[3 * u + (i + 1) % 3] == a) f = i;
      if (f < 0) continue;
      LmInt d = s->tri[3 * u + (f + 2) % 3];
      if (Z->val[a] <= 3 || Z->val[b] <= 3) continue;
      LmInt ta = Z->open[a] ? 4 : 6, tb = Z->open[b] ? 4 : 6, tc = Z->open[c] ? 4 : 6, td = Z->open[d] ? 4 : 6;
      LmInt da = Z->val[a] - ta, db = Z->val[b] - tb, dc = Z->val[c] - tc, dd = Z->val[d] - td;
      LmInt before = da * da + db * db + dc * dc + dd * dd;
      LmInt after  = (da - 1) * (da - 1) + (db - 1) * (db - 1) + (dc + 1) * (dc + 1) + (dd + 1) * (dd + 1);
      if (after >= before) continue;
      const double *A = s->xyz + 3 * a, *B = s->xyz + 3 * b, *C = s->xyz + 3 * c, *D = s->xyz + 3 * d;
      double        k0 = PetscMin(LmTriKappa(A, B, C), LmTriKappa(B, A, D));
      double        k1 = PetscMin(LmTriKappa(A, D, C), LmTriKappa(D, B, C));
      if (k1 < 0.2 || k1 < 0.5 * k0) continue;
      double n0[3], n1[3], m0[3], m1[3];
      tri_normal(A, B, C, n0);
      tri_normal(B, A, D, n1);
      tri_normal(A, D, C, m0);
      tri_normal(D, B, C, m1);
      double dold = LmDot3(n0, n1), dnew = LmDot3(m0, m1);
      if (dnew < 0.5 || dnew < dold - 0.03) continue;
      if (LmDot3(m0, n0) < 0.5 || LmDot3(m1, n1) < 0.5) continue;
      if (has_edge(s, t, c, d)) continue;
      {
        PetscBool clear;
        PetscCall(flip_clear(Z->g, s, t, u, a, b, c, d, &clear));
        if (!clear) continue;
      }
      LmInt Nbc = s->nbr[3 * t + (e + 1) % 3], Nca = s->nbr[3 * t + (e + 2) % 3];
      LmInt Nad = s->nbr[3 * u + (f + 1) % 3], Ndb = s->nbr[3 * u + (f + 2) % 3];
      s->tri[3 * t] = a, s->tri[3 * t + 1] = d, s->tri[3 * t + 2] = c;
      s->nbr[3 * t] = Nad, s->nbr[3 * t + 1] = u, s->nbr[3 * t + 2] = Nca;
      s->tri[3 * u] = d, s->tri[3 * u + 1] = b, s->tri[3 * u + 2] = c;
      s->nbr[3 * u] = Ndb, s->nbr[3 * u + 1] = Nbc, s->nbr[3 * u + 2] = t;
      set_back(s, Nad, u, t);
      set_back(s, Nbc, t, u);
      Z->val[a]--, Z->val[b]--, Z->val[c]++, Z->val[d]++;
      PetscCall(flip_done(Z->g, s, t, u));
      (*nflips)++;
      break;
    }
  PetscFunctionReturn(0);
}

/* tangential smoothing: each free vertex towards the area-weighted centroid of its ring's triangle
   centroids, in its tangent plane, then projected onto the input (refused if the ring folds) */
static PetscErrorCode iso_smooth(Iso *Z, double lambda)
{
  LmSurface s = Z->s;

  PetscFunctionBegin;
  PetscCall(iso_incidence(Z));
  for (LmInt v = 0; v < s->np; v++) {
    if (Z->fixed[v] || Z->open[v] || Z->vs[v + 1] == Z->vs[v]) continue;
    double cen[3] = {0, 0, 0}, nrm[3] = {0, 0, 0}, wsum = 0;
    for (LmInt j = Z->vs[v]; j < Z->vs[v + 1]; j++) {
      const LmInt *tv = s->tri + 3 * Z->vt[j];
      double       n[3];
      tri_n(s->xyz + 3 * tv[0], s->xyz + 3 * tv[1], s->xyz + 3 * tv[2], n);
      double w = LmNorm3(n);
      for (int i = 0; i < 3; i++) {
        nrm[i] += n[i];
        cen[i] += w * (s->xyz[3 * tv[0] + i] + s->xyz[3 * tv[1] + i] + s->xyz[3 * tv[2] + i]) / 3;
      }
      wsum += w;
    }
    double nl = LmNorm3(nrm);
    if (!(nl > 0) || !(wsum > 0)) continue;
    double dl[3], q[3], x[3];
    for (int i = 0; i < 3; i++) {
      nrm[i] /= nl;
      dl[i] = cen[i] / wsum - s->xyz[3 * v + i];
    }
    double dn = LmDot3(dl, nrm);
    for (int i = 0; i < 3; i++) q[i] = s->xyz[3 * v + i] + lambda * (dl[i] - dn * nrm[i]);
    LmInt hh = Z->host[v];
    LmProjectorProject(Z->pr, q, &hh, x);
    if (!iso_ring_ok(Z, v, -1, -1, -1, x, 0.05, 0, 0.7)) continue;
    {
      PetscBool clear;
      PetscCall(iso_ring_clear(Z, v, -1, -1, -1, x, &clear));
      if (!clear) continue;
    }
    for (int i = 0; i < 3; i++) s->xyz[3 * v + i] = x[i];
    Z->host[v] = hh;
    PetscCall(iso_ring_done(Z, v, -1, x));
  }
  PetscFunctionReturn(0);
}

/* targeted repair of the triangles still below kappa 0.5: collapse the shortest edge (when it is short)
   or flip the longest, with looser creasing checks than the sweeps, if the worst kappa around rises */
static PetscErrorCode iso_fix_worst(Iso *Z, LmInt *nfix)
{
  LmSurface s = Z->s;

  PetscFunctionBegin;
  *nfix = 0;
  PetscCall(iso_incidence(Z));
  PetscCall(PetscArrayzero(Z->touched, s->np));
  for (LmInt t = 0; t < s->ntri; t++) {
    const LmInt *tv = s->tri + 3 * t;
    if (tv[0] < 0) continue;
    double kt = LmTriKappa(s->xyz + 3 * tv[0], s->xyz + 3 * tv[1], s->xyz + 3 * tv[2]);
    if (kt >= 0.5 || Z->touched[tv[0]] || Z->touched[tv[1]] || Z->touched[tv[2]]) continue;
    double len[3];
    int    es = 0, el = 0;
    for (int e = 0; e < 3; e++) {
      len[e] = LmDist3(s->xyz + 3 * tv[e], s->xyz + 3 * tv[(e + 1) % 3]);
      if (len[e] < len[es]) es = e;
      if (len[e] > len[el]) el = e;
    }
    for (int pass = 0; pass < 2; pass++) {
      int   e = pass ? el : es;
      LmInt u = s->nbr[3 * t + e];
      if (u < 0 || s->tri[3 * u] < 0 || s->tag[u] != s->tag[t]) continue;
      LmInt a = tv[e], b = tv[(e + 1) % 3], c = tv[(e + 2) % 3];
      int   f = -1;
      for (int i = 0; i < 3; i++)
        if (s->tri[3 * u + i] == b && s->tri[3 * u + (i + 1) % 3] == a) f = i;
      if (f < 0) continue;
      LmInt d = s->tri[3 * u + (f + 2) % 3];
      if (Z->touched[d]) continue;
      double h = iso_h(Z, s->xyz + 3 * a, s->xyz + 3 * b);
      if (pass == 0) { /* collapse */
        if (len[e] > 0.7 * h || (Z->fixed[a] && Z->fixed[b]) || Z->val[c] <= 4 || Z->val[d] <= 4) continue;
        LmInt keep = Z->fixed[b] ? b : a, rem = keep == a ? b : a;
        int   bad = 0;
        for (LmInt j = Z->vs[a]; j < Z->vs[a + 1] && !bad; j++)
          for (int k = 0; k < 3 && !bad; k++) {
            LmInt q = s->tri[3 * Z->vt[j] + k];
            if (q == a || q == b || q == c || q == d) continue;
            for (LmInt jj = Z->vs[b]; jj < Z->vs[b + 1]; jj++) {
              const LmInt *w = s->tri + 3 * Z->vt[jj];
              if (w[0] == q || w[1] == q || w[2] == q) {
                bad = 1;
                break;
              }
            }
          }
        if (bad) continue;
        double x[3];
        LmInt  hh = Z->host[keep];
        if (Z->fixed[keep])
          for (int i = 0; i < 3; i++) x[i] = s->xyz[3 * keep + i];
        else {
          double m[3];
          for (int i = 0; i < 3; i++) m[i] = 0.5 * (s->xyz[3 * a + i] + s->xyz[3 * b + i]);
          LmProjectorProject(Z->pr, m, &hh, x);
        }
        if (!iso_ring_ok(Z, keep, rem, t, u, x, PetscMin(kt + 0.1, 0.5), 1.6 * h, 0.3)) continue;
        {
          PetscBool clear;
          PetscCall(iso_ring_clear(Z, keep, rem, t, u, x, &clear));
          if (!clear) continue;
        }
        for (LmInt j = Z->vs[rem]; j < Z->vs[rem + 1]; j++)
          for (int k = 0; k < 3; k++)
            if (s->tri[3 * Z->vt[j] + k] == rem) s->tri[3 * Z->vt[j] + k] = keep;
        for (int i = 0; i < 3; i++) s->xyz[3 * keep + i] = x[i];
        Z->host[keep] = hh;
        PetscCall(iso_ring_done(Z, keep, rem, x));
        for (int w = 0; w < 2; w++) {
          LmInt z = w ? rem : keep;
          for (LmInt j = Z->vs[z]; j < Z->vs[z + 1]; j++)
            for (int k = 0; k < 3; k++) {
              LmInt q = s->tri[3 * Z->vt[j] + k];
              if (q >= 0) Z->touched[q] = 1;
            }
        }
        Z->touched[rem] = 1;
        s->tri[3 * t] = s->tri[3 * t + 1] = s->tri[3 * t + 2] = -1;
        s->tri[3 * u] = s->tri[3 * u + 1] = s->tri[3 * u + 2] = -1;
        if (Z->tagcnt) Z->tagcnt[s->tag[t]] -= 2;
        (*nfix)++;
        break;
      } else { /* flip the longest edge: (a,b,c),(b,a,d) -> (a,d,c),(d,b,c) */
        const double *A = s->xyz + 3 * a, *B = s->xyz + 3 * b, *C = s->xyz + 3 * c, *D = s->xyz + 3 * d;
        double        k0 = PetscMin(kt, LmTriKappa(B, A, D)), k1 = PetscMin(LmTriKappa(A, D, C), LmTriKappa(D, B, C));
        if (!(k1 > k0 + 0.05)) continue;
        double n0[3], n1[3], m0[3], m1[3], nq[3];
        tri_n(A, B, C, n0);
        tri_n(B, A, D, n1);
        for (int i = 0; i < 3; i++) nq[i] = n0[i] + n1[i];
        tri_normal(A, D, C, m0);
        tri_normal(D, B, C, m1);
        double lq = LmNorm3(nq);
        if (!(lq > 0) || LmDot3(m0, m1) < 0.3 || LmDot3(m0, nq) < 0.3 * lq || LmDot3(m1, nq) < 0.3 * lq) continue;
        if (has_edge(s, t, c, d)) continue;
        {
          PetscBool clear;
          PetscCall(flip_clear(Z->g, s, t, u, a, b, c, d, &clear));
          if (!clear) continue;
        }
        /* rewrite both triangles; adjacency is rebuilt after the pass */
        s->tri[3 * t] = a, s->tri[3 * t + 1] = d, s->tri[3 * t + 2] = c;
        s->tri[3 * u] = d, s->tri[3 * u + 1] = b, s->tri[3 * u + 2] = c;
        PetscCall(flip_done(Z->g, s, t, u));
        Z->touched[a] = Z->touched[b] = Z->touched[c] = Z->touched[d] = 1;
        (*nfix)++;
        break;
      }
    }
  }
  if (*nfix) {
    LmInt nt = 0;
    for (LmInt t = 0; t < s->ntri; t++) {
      if (s->tri[3 * t] < 0) continue;
      for (int k = 0; k < 3; k++) s->tri[3 * nt + k] = s->tri[3 * t + k];
      s->tag[nt++] = s->tag[t];
    }
    s->ntri = nt;
    PetscCall(LmSurfaceInvalidate(s));
    PetscCall(LmSurfaceBuildAdjacency(s));
    PetscCall(LmGuardRebuild(Z->g, s)); /* triangle ids changed */
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode iso_improve(Iso *Z, LmInt rounds)
{
  PetscFunctionBegin;
  /* `rounds` rounds, more (up to 4x) while splits and collapses still change over 0.5 % of the mesh */
  for (LmInt r = 0, nops = Z->s->ntri; r < rounds || (r < 4 * rounds && nops > 0.005 * Z->s->ntri); r++) {
    LmInt ns, nc, nf, nft = 0;
    PetscCall(iso_split_collapse(Z, PETSC_TRUE, &ns));
    PetscCall(iso_split_collapse(Z, PETSC_FALSE, &nc));
    PetscCall(iso_incidence(Z));
    for (int k = 0; k < 4; k++) {
      PetscCall(iso_valence_flips(Z, &nf));
      nft += nf;
      if (!nf) break;
    }
    PetscCall(iso_smooth(Z, 0.5));
    PetscCall(iso_smooth(Z, 0.5));
    nops = ns + nc;
    { /* (a linear sweep: cheap next to a round) */
      double kmin, kmean;
      PetscCall(LmSurfaceKappa(Z->s, &kmin, &kmean));
      PetscCall(PetscInfo(NULL, "iso round %d: %d splits, %d collapses, %d flips; %d triangles, kappa min %.3f mean %.4f\n", (int)r, (int)ns, (int)nc, (int)nft, (int)Z->s->ntri, kmin, kmean));
    }
  }
  for (int k = 0; k < 4; k++) {
    LmInt nfix;
    PetscCall(iso_fix_worst(Z, &nfix));
    {
      double kmin, kmean;
      PetscCall(LmSurfaceKappa(Z->s, &kmin, &kmean));
      PetscCall(PetscInfo(NULL, "worst-triangle repairs: %d, kappa min %.3f mean %.4f\n", (int)nfix, kmin, kmean));
    }
    if (!nfix) break;
    PetscCall(iso_smooth(Z, 0.5));
  }
  PetscFunctionReturn(0);
}

/* Point relocation for the worst triangles (a final pass): every free vertex of a triangle below kappa
   kbad is moved by a compass search in its tangent plane (8 directions, steps from 0.3 down to 0.02 of
   its ring's mean edge length, each trial point projected onto the input surface) to the position that
   maximises the smallest kappa of its ring; the move is kept when that minimum rises, no ring triangle
   turns against the ring normal and the self-intersection guard admits it.  Only the few vertices of
   bad triangles are visited, so the pass costs little next to the sweeps. */
static PetscErrorCode relocate_worst(LmSurface s, const LmProjector *pr, LmGuard *G, LmInt *host, const unsigned char *fixed, double kbad, LmInt *vs, LmInt *vt, LmInt *fill, LmInt *nmoved)
{
  unsigned char *mark;

  PetscFunctionBegin;
  *nmoved = 0;
  LmVertexTriangles(s->np, s->ntri, s->tri, vs, vt, fill);
  PetscCall(PetscCalloc1((size_t)s->np + 1, &mark));
  for (LmInt t = 0; t < s->ntri; t++) {
    const LmInt *tv = s->tri + 3 * t;
    if (LmTriKappa(s->xyz + 3 * tv[0], s->xyz + 3 * tv[1], s->xyz + 3 * tv[2]) < kbad)
      for (int k = 0; k < 3; k++) mark[tv[k]] = 1;
  }
  for (LmInt v = 0; v < s->np; v++) {
    LmInt nr = vs[v + 1] - vs[v];
    if (!mark[v] || fixed[v] || nr == 0 || nr > 64) continue;
    double nrm[3] = {0, 0, 0}, x0[3], xb[3], lsum = 0, kold, ksum, kbest, sbest;
    LmInt  hb = host[v];
    for (int i = 0; i < 3; i++) x0[i] = xb[i] = s->xyz[3 * v + i];
    for (LmInt j = vs[v]; j < vs[v + 1]; j++) {
      const LmInt *tv = s->tri + 3 * vt[j];
      double       n[3];
      tri_n(s->xyz + 3 * tv[0], s->xyz + 3 * tv[1], s->xyz + 3 * tv[2], n);
      for (int i = 0; i < 3; i++) nrm[i] += n[i];
      for (int k = 0; k < 3; k++)
        if (tv[k] == v) lsum += LmDist3(x0, s->xyz + 3 * tv[(k + 1) % 3]);
    }
    double nl = LmNorm3(nrm);
    if (!(nl > 0)) continue;
    for (int i = 0; i < 3; i++) nrm[i] /= nl;
    ring_quality(s, vt + vs[v], nr, NULL, &kold, &ksum);
    kbest = kold, sbest = ksum;
    /* tangent basis */
    double e1[3], e2[3], ax[3] = {1, 0, 0};
    if (PetscAbsReal(nrm[0]) > 0.6) ax[0] = 0, ax[1] = 1;
    LmCross3(nrm, ax, e1);
    double l1 = LmNorm3(e1);
    for (int i = 0; i < 3; i++) e1[i] /= l1;
    LmCross3(nrm, e1, e2);
    double step = 0.3 * lsum / nr;
    for (int it = 0; it < 40 && step > 0.02 * lsum / nr; it++) {
      double cb[3] = {xb[0], xb[1], xb[2]}, kc = kbest, sc = sbest;
      LmInt  hc = hb;
      int    better = 0;
      for (int d = 0; d < 8; d++) {
        double c = cos(0.25 * PETSC_PI * d), sn = sin(0.25 * PETSC_PI * d), q[3], x1[3], kn, sn2;
        for (int i = 0; i < 3; i++) q[i] = xb[i] + step * (c * e1[i] + sn * e2[i]);
        LmInt h = hb;
        LmProjectorProject(pr, q, &h, x1);
        for (int i = 0; i < 3; i++) s->xyz[3 * v + i] = x1[i];
        if (!ring_quality(s, vt + vs[v], nr, nrm, &kn, &sn2)) continue;
        if (kn > kc + 1e-9) {
          kc = kn, sc = sn2, hc = h, better = 1;
          for (int i = 0; i < 3; i++) cb[i] = x1[i];
        }
      }
      if (better) {
        kbest = kc, sbest = sc, hb = hc;
        for (int i = 0; i < 3; i++) xb[i] = cb[i];
      } else step *= 0.5;
    }
    for (int i = 0; i < 3; i++) s->xyz[3 * v + i] = x0[i];
    if (!(kbest > kold + 1e-6)) continue;
    {
      LmInt         tv[3 * 64];
      const double *P[3 * 64];
      PetscBool     clear;
      for (LmInt j = 0; j < nr; j++)
        for (int k = 0; k < 3; k++) {
          tv[3 * j + k] = s->tri[3 * vt[vs[v] + j] + k];
          P[3 * j + k]  = tv[3 * j + k] == v ? xb : s->xyz + 3 * tv[3 * j + k];
        }
      PetscCall(LmGuardClear(G, s, nr, tv, P, nr, vt + vs[v], &clear));
      if (!clear) continue;
    }
    for (int i = 0; i < 3; i++) s->xyz[3 * v + i] = xb[i];
    host[v] = hb;
    PetscCall(LmGuardPoint(G, s, v));
    for (LmInt j = vs[v]; j < vs[v + 1]; j++) PetscCall(LmGuardTouch(G, s, vt[j]));
    (*nmoved)++;
  }
  PetscCall(PetscFree(mark));
  PetscFunctionReturn(0);
}

static PetscErrorCode optimise_run(LmSurface s, const LmProjector *pr, LmSizeField sf, double hscale, LmInt **host_io, unsigned char **fixed_io, LmInt niter, PetscBool guard, LmInt *nswaps)
{
  LmInt *vs, *vt, *fill, *host;
  unsigned char *fixed;
  LmGuard        G = {0};

  PetscFunctionBegin;
  *nswaps = 0;
  PetscCall(LmSurfaceBuildAdjacency(s));
  G.off = !guard;
  PetscCall(LmGuardRebuild(&G, s));
  if (sf && niter > 0) {
    Iso Z = {0};
    Z.s = s, Z.pr = pr, Z.sf = sf, Z.hscale = hscale, Z.vcap = s->np, Z.g = &G;
    Z.host = *host_io, Z.fixed = *fixed_io;
    PetscCall(PetscCalloc1(Z.vcap + 1, &Z.open));
    PetscCall(PetscCalloc1(Z.vcap + 1, &Z.touched));
    {
      LmInt maxtag = 0, mintag = 0;
      for (LmInt t = 0; t < s->ntri; t++) maxtag = PetscMax(maxtag, s->tag[t]), mintag = PetscMin(mintag, s->tag[t]);
      if (mintag >= 0 && maxtag < (1 << 20)) {
        PetscCall(PetscCalloc1((size_t)maxtag + 1, &Z.tagcnt));
        for (LmInt t = 0; t < s->ntri; t++) Z.tagcnt[s->tag[t]]++;
      }
    }
    PetscCall(iso_improve(&Z, niter));
    PetscCall(PetscFree(Z.tagcnt));
    *host_io = Z.host, *fixed_io = Z.fixed;
    PetscCall(PetscFree(Z.open));
    PetscCall(PetscFree(Z.touched));
    PetscCall(PetscFree(Z.vs));
    PetscCall(PetscFree(Z.vt));
    PetscCall(PetscFree(Z.val));
    PetscCall(PetscFree(Z.nfeat));
  }
  host = *host_io, fixed = *fixed_io;
  PetscCall(PetscMalloc3((size_t)s->np + 1, &vs, 3 * (size_t)s->ntri + 1, &vt, (size_t)s->np + 1, &fill));
  for (LmInt it = 0; it < niter; it++) {
    LmInt nsw, nmoved = 0, nrem;
    PetscCall(remove_valence3(s, &G, fixed, vs, vt, fill, &nrem));
    for (int k = 0; k < 3; k++) {
      PetscCall(swap_pass(s, &G, &nsw));
      *nswaps += nsw;
      if (!nsw) break;
    }
    /* vertex -> triangles */
    LmVertexTriangles(s->np, s->ntri, s->tri, vs, vt, fill);
    for (LmInt v = 0; v < s->np; v++) {
      if (fixed[v] || vs[v + 1] == vs[v]) continue;
      double avg[3] = {0, 0, 0}, apex[3] = {0, 0, 0}, nrm[3] = {0, 0, 0}, wsum = 0, kold, ksum_old, x0[3];
      for (int i = 0; i < 3; i++) x0[i] = s->xyz[3 * v + i];
      ring_quality(s, vt + vs[v], vs[v + 1] - vs[v], NULL, &kold, &ksum_old);
      for (LmInt j = vs[v]; j < vs[v + 1]; j++) {
        const LmInt *tv = s->tri + 3 * vt[j];
        double       n[3], e1[3], e2[3];
        LmSub3(s->xyz + 3 * tv[1], s->xyz + 3 * tv[0], e1);
        LmSub3(s->xyz + 3 * tv[2], s->xyz + 3 * tv[0], e2);
        LmCross3(e1, e2, n);
        for (int i = 0; i < 3; i++) nrm[i] += n[i];
        for (int k = 0; k < 3; k++)
          if (tv[k] == v) {
            const double *A = s->xyz + 3 * tv[(k + 1) % 3], *B = s->xyz + 3 * tv[(k + 2) % 3];
            double        ab[3], w[3], nn[3];
            /* the apex of the equilateral triangle on the opposite edge, in this triangle's plane */
            LmSub3(B, A, ab);
            LmCross3(e1, e2, nn);
            LmCross3(nn, ab, w); /* points from AB towards v for a counter-clockwise (v, A, B) */
            double wl = LmNorm3(w), l = LmNorm3(ab);
            for (int i = 0; i < 3; i++) {
              avg[i] += 0.5 * (A[i] + B[i]);
              apex[i] += 0.5 * (A[i] + B[i]) + (wl > 0 ? 0.5 * sqrt(3.0) * l * w[i] / wl : 0);
            }
            wsum += 1;
          }
      }
      double nl = LmNorm3(nrm);
      if (!(nl > 0) || !(wsum > 0)) continue;
      for (int i = 0; i < 3; i++) {
        nrm[i] /= nl;
        avg[i] /= wsum;
        apex[i] /= wsum;
      }
      /* candidates: Laplacian, equilateral apexes, and half steps; keep the best ring */
      double cand[4][3], best[3], kbest = -1, sbest = 0;
      LmInt  hbest = host[v];
      for (int i = 0; i < 3; i++) {
        cand[0][i] = avg[i];
        cand[1][i] = apex[i];
        cand[2][i] = 0.5 * (x0[i] + avg[i]);
        cand[3][i] = 0.5 * (x0[i] + apex[i]);
      }
      for (int c = 0; c < 4; c++) {
        double dlt[3], q[3], x1[3], kn, sn;
        LmSub3(cand[c], x0, dlt);
        double dn = LmDot3(dlt, nrm);
        for (int i = 0; i < 3; i++) q[i] = x0[i] + dlt[i] - dn * nrm[i];
        LmInt h = host[v];
        LmProjectorProject(pr, q, &h, x1);
        for (int i = 0; i < 3; i++) s->xyz[3 * v + i] = x1[i];
        if (!ring_quality(s, vt + vs[v], vs[v + 1] - vs[v], nrm, &kn, &sn)) continue;
        if (kn > kbest + 1e-12 || (kn > kbest - 1e-12 && sn > sbest)) {
          kbest = kn, sbest = sn, hbest = h;
          for (int i = 0; i < 3; i++) best[i] = x1[i];
        }
      }
      PetscBool clear = PETSC_FALSE;
      if (kbest >= 0 && (kbest > kold + 1e-9 || (sbest > ksum_old + 1e-9 && kbest >= PetscMin(kold, 0.6)))) {
        LmInt         tv[3 * 64], nr = vs[v + 1] - vs[v];
        const double *P[3 * 64];
        for (int i = 0; i < 3; i++) s->xyz[3 * v + i] = x0[i];
        if (nr <= 64) {
          for (LmInt j = 0; j < nr; j++)
            for (int k = 0; k < 3; k++) {
              tv[3 * j + k] = s->tri[3 * vt[vs[v] + j] + k];
              P[3 * j + k]  = tv[3 * j + k] == v ? best : s->xyz + 3 * tv[3 * j + k];
            }
          PetscCall(LmGuardClear(&G, s, nr, tv, P, nr, vt + vs[v], &clear));
        }
      }
      if (clear) {
        for (int i = 0; i < 3; i++) s->xyz[3 * v + i] = best[i];
        host[v] = hbest;
        PetscCall(LmGuardPoint(&G, s, v));
        for (LmInt j = vs[v]; j < vs[v + 1]; j++) PetscCall(LmGuardTouch(&G, s, vt[j]));
        nmoved++;
      } else
        for (int i = 0; i < 3; i++) s->xyz[3 * v + i] = x0[i];
    }
    {
      double kmin, kmean;
      PetscCall(LmSurfaceKappa(s, &kmin, &kmean));
      PetscCall(PetscInfo(NULL, "sweep %d: %d valence-3 vertices removed, %d vertices moved; kappa min %.3f mean %.4f\n", (int)it, (int)nrem, (int)nmoved, kmin, kmean));
    }
    if (!nmoved && it > 0) break;
  }
  for (int k = 0; k < 3 && niter > 0; k++) {
    LmInt nmoved;
    PetscCall(relocate_worst(s, pr, &G, host, fixed, 0.6, vs, vt, fill, &nmoved));
    {
      double kmin, kmean;
      PetscCall(LmSurfaceKappa(s, &kmin, &kmean));
      PetscCall(PetscInfo(NULL, "worst-triangle relocation %d: %d vertices moved; kappa min %.3f mean %.4f\n", k, (int)nmoved, kmin, kmean));
    }
    if (!nmoved) break;
  }
  PetscCall(PetscFree3(vs, vt, fill));
  if (guard) PetscCall(PetscInfo(NULL, "optimise: self-intersection guard: %d changes refused, %d snapshots, %lld queries, %lld candidate triangles\n", (int)G.nreject, (int)G.nrebuild, (long long)G.nquery, (long long)G.ntest));
  PetscCall(LmGuardFree(&G));
  PetscFunctionReturn(0);
}

/* The improvement runs without the self-intersection guard first (it costs several times the
   improvement itself); when the result intersects itself (two sheets of the surface closer than about
   the triangle size: the crotch of two branches, a coarse size on a thin vessel), it is redone from
   the same start with the guard (guard.c), which then admits no change that makes an intersection.
   (When the start itself intersects, the unguarded result is kept: it has the fewest.) */
PetscErrorCode LmOptimise(LmSurface s, const LmProjector *pr, LmSizeField sf, double hscale, LmInt **host_io, unsigned char **fixed_io, LmInt niter, LmInt *nswaps)
{
  LmSurface      s0;
  LmInt         *host0, np0, nx = 0;
  unsigned char *fixed0;

  PetscFunctionBegin;
  PetscCall(LmSurfaceDuplicate(s, &s0));
  np0 = s->np;
  PetscCall(PetscMalloc2((size_t)np0 + 1, &host0, (size_t)np0 + 1, &fixed0));
  PetscCall(PetscArraycpy(host0, *host_io, np0));
  PetscCall(PetscArraycpy(fixed0, *fixed_io, np0));
  PetscCall(optimise_run(s, pr, sf, hscale, host_io, fixed_io, niter, PETSC_FALSE, nswaps));
  PetscCall(LmSurfaceFindSelfIntersections(s, 0, &nx, NULL, NULL));
  if (nx) {
    LmInt nx0 = 0;
    PetscCall(LmSurfaceFindSelfIntersections(s0, 0, &nx0, NULL, NULL));
    if (nx0) /* the planar meshes already intersected (folded maps of a raw input): the guard would only
                hold the start's intersections in place, the unguarded result is kept */
      PetscCall(PetscInfo(NULL, "optimise: the start intersects itself in %d triangle pairs, the improvement leaves %d\n", (int)nx0, (int)nx));
    else {
      LmInt nx1 = nx;
      PetscCall(LmSurfaceSetSize(s, s0->np, s0->ntri));
      PetscCall(PetscArraycpy(s->xyz, s0->xyz, 3 * (size_t)s0->np));
      PetscCall(PetscArraycpy(s->tri, s0->tri, 3 * (size_t)s0->ntri));
      PetscCall(PetscArraycpy(s->tag, s0->tag, s0->ntri));
      PetscCall(LmSurfaceInvalidate(s));
      PetscCall(PetscArraycpy(*host_io, host0, np0));
      PetscCall(PetscArraycpy(*fixed_io, fixed0, np0));
      PetscCall(optimise_run(s, pr, sf, hscale, host_io, fixed_io, niter, PETSC_TRUE, nswaps));
      PetscCall(LmSurfaceFindSelfIntersections(s, 0, &nx, NULL, NULL));
      PetscCall(PetscInfo(NULL, "optimise: %d self-intersecting triangle pairs without the guard: redone with it, %d after\n", (int)nx1, (int)nx));
    }
  }
  PetscCall(PetscFree2(host0, fixed0));
  PetscCall(LmSurfaceDestroy(&s0));
  PetscFunctionReturn(0);
}
