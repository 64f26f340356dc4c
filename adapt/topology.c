/* The adapter's working mesh: tet-to-tet adjacency (faces matched by bucketing their sorted vertex
 * triples on the smallest vertex, O(n)), vertex balls and edge shells by walking the adjacency,
 * boundary classification (ridges: edges between two tags or with a dihedral angle sharper than
 * -adapt_ridge_angle; corners: ridge ends and junctions), and the generic cavity replacement every
 * local operation commits through: the new tets' faces are matched among themselves and against
 * the cavity's external faces with a small hash table, so adjacency and face tags are rebuilt
 * consistently, and a non-conforming replacement is refused before anything changes. */
#include "adaptimpl.h"
#include <math.h>
#include <string.h>

static void sort3(LmInt *k)
{
  LmInt t;
  if (k[0] > k[1]) t = k[0], k[0] = k[1], k[1] = t;
  if (k[1] > k[2]) t = k[1], k[1] = k[2], k[2] = t;
  if (k[0] > k[1]) t = k[0], k[0] = k[1], k[1] = t;
}

static inline int key_less(const LmInt *a, const LmInt *b) { return a[0] != b[0] ? a[0] < b[0] : a[1] != b[1] ? a[1] < b[1] : a[2] < b[2]; }
static inline int key_eq(const LmInt *a, const LmInt *b) { return a[0] == b[0] && a[1] == b[1] && a[2] == b[2]; }

/* order[] of n sorted keys (3 per item): counting sort on key[0], insertion sort inside buckets */
static PetscErrorCode sort_keys(LmInt n, const LmInt *key, LmInt nv, LmInt **order_out)
{
  LmInt *start, *order;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1((size_t)nv + 2, &start));
  PetscCall(PetscMalloc1((size_t)n + 1, &order));
  for (LmInt i = 0; i < n; i++) start[key[3 * i] + 1]++;
  for (LmInt v = 0; v < nv; v++) start[v + 1] += start[v];
  for (LmInt i = 0; i < n; i++) order[start[key[3 * i]]++] = i;
  /* start[v] now is the end of bucket v */
  for (LmInt v = 0, b = 0; v < nv; v++) {
    LmInt e = start[v];
    for (LmInt i = b + 1; i < e; i++) {
      LmInt x = order[i], j = i - 1;
      while (j >= b && key_less(&key[3 * x], &key[3 * order[j]])) {
        order[j + 1] = order[j];
        j--;
      }
      order[j + 1] = x;
    }
    b = e;
  }
  PetscCall(PetscFree(start));
  *order_out = order;
  PetscFunctionReturn(0);
}

double LmAMeshOrient(LmAMesh *M, const LmInt c[4]) { return LmOrient3d(&M->xyz[3 * c[0]], &M->xyz[3 * c[1]], &M->xyz[3 * c[2]], &M->xyz[3 * c[3]]); }


static inline uint32_t edge_hash(uint64_t k) { return (uint32_t)((k * 0x9E3779B97F4A7C15ull) >> 32); }

PetscBool LmAMeshEdgeFailed(LmAMesh *M, LmInt a, LmInt b)
{
  uint64_t k;
  uint32_t mask, h;

  if (!M->efcap || M->efgen[M->efcap] != M->curstamp) return PETSC_FALSE;
  if (a > b) { LmInt s = a; a = b; b = s; }
  k    = ((uint64_t)(uint32_t)a << 32) | (uint32_t)b;
  mask = (uint32_t)M->efcap - 1;
  for (h = edge_hash(k) & mask; M->efgen[h] == M->curstamp; h = (h + 1) & mask)
    if (M->efkey[h] == k) return PETSC_TRUE;
  return PETSC_FALSE;
}

PetscErrorCode LmAMeshEdgeSetFailed(LmAMesh *M, LmInt a, LmInt b)
{
  uint64_t k;
  uint32_t mask, h;

  PetscFunctionBegin;
  if (M->efcount > 0 && M->efgen[M->efcap] != M->curstamp) M->efcount = 0; /* a new sweep */
  if (2 * (M->efcount + 1) > M->efcap) { /* grow (or create) and rehash the current sweep's keys */
    LmInt     oc = M->efcap, nc = oc ? 2 * oc : 1024;
    uint64_t *ok = M->efkey;
    LmInt    *og = M->efgen;
    PetscCall(PetscMalloc1((size_t)nc, &M->efkey));
    PetscCall(PetscMalloc1((size_t)nc + 1, &M->efgen));
    for (LmInt i = 0; i <= nc; i++) M->efgen[i] = -1;
    M->efcap = nc;
    mask     = (uint32_t)nc - 1;
    for (LmInt i = 0; i < oc; i++)
      if (og[i] == M->curstamp) {
        for (h = edge_hash(ok[i]) & mask; M->efgen[h] == M->curstamp; h = (h + 1) & mask) {}
        M->efkey[h] = ok[i], M->efgen[h] = M->curstamp;
      }
    PetscCall(PetscFree(ok));
    PetscCall(PetscFree(og));
  }
  if (a > b) { LmInt s = a; a = b; b = s; }
  k    = ((uint64_t)(uint32_t)a << 32) | (uint32_t)b;
  mask = (uint32_t)M->efcap - 1;
  for (h = edge_hash(k) & mask; M->efgen[h] == M->curstamp; h = (h + 1) & mask)
    if (M->efkey[h] == k) PetscFunctionReturn(0);
  M->efkey[h] = k, M->efgen[h] = M->curstamp;
  M->efgen[M->efcap] = M->curstamp; /* the sweep the set belongs to */
  M->efcount++;
  PetscFunctionReturn(0);
}

void LmAMeshFaceNormal(LmAMesh *M, LmInt t, int f, double n[3])
{
  const LmInt *c = &M->tet[8 * t];
  double       u[3], w[3];
  LmSub3(&M->xyz[3 * c[LmAFace[f][1]]], &M->xyz[3 * c[LmAFace[f][0]]], u);
  LmSub3(&M->xyz[3 * c[LmAFace[f][2]]], &M->xyz[3 * c[LmAFace[f][0]]], w);
  LmCross3(u, w, n);
}

PetscErrorCode LmAMeshBdyTurnOK(LmAMesh *M, LmInt tag, const double n0[3], const double *p, const double *q, const double *r, PetscBool *ok)
{
  double u[3], w[3], n1[3], l0, l1, c[3], nr[3], lr;
  LmInt  i;

  PetscFunctionBegin;
  LmSub3(q, p, u);
  LmSub3(r, p, w);
  LmCross3(u, w, n1);
  l0  = LmNorm3(n0), l1 = LmNorm3(n1);
  *ok = PETSC_FALSE;
  if (!(l0 > 0 && l1 > 0)) PetscFunctionReturn(0);
  if (LmDot3(n0, n1) >= M->cos_bdy * l0 * l1) {
    *ok = PETSC_TRUE;
    PetscFunctionReturn(0);
  }
  { /* even so, no turn beyond three times the bound (cos 3t = 4 cos^3 t - 3 cos t) */
    double c = M->cos_bdy, c3 = 4 * c * c * c - 3 * c;
    if (!M->nfn || LmDot3(n0, n1) < PetscMax(c3, 0.0) * l0 * l1) PetscFunctionReturn(0);
  }
  for (i = 0; i < M->nplane; i++)
    if (M->plane_tag[i] == tag && M->plane_ok[i]) PetscFunctionReturn(0); /* planar: the turn bound only */
  for (int k = 0; k < 3; k++) c[k] = (p[k] + q[k] + r[k]) / 3.0;
  PetscCall(M->nfn(M->nctx, tag, c, nr));
  lr = LmNorm3(nr);
  if (lr > 0 && PetscAbsReal(LmDot3(nr, n1)) >= M->cos_bdy * lr * l1) *ok = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAMeshStarQuality(LmAMesh *M, LmInt v, const LmInt *ball, LmInt n, const double x0[3], const double x[3], PetscBool bdy, double *qmin, double *qmean)
{
  double q = 1e300, sum = 0;

  PetscFunctionBegin;
  if (!M->mfn && M->movemet) { /* the metric at x: interpolated in the tet of the unmoved ball that contains x (or
                                  is closest to containing it, negative weights clipped) */
    double wbest[4] = {0, 0, 0, 0}, score = -1e300, mv[6 * 4];
    LmInt  cbest[4] = {v, v, v, v};
    for (int k = 0; k < 3; k++) M->xyz[3 * v + k] = x0[k];
    for (int k = 0; k < 6; k++) M->met[6 * v + k] = M->movemet[k];
    for (LmInt i = 0; i < n; i++) {
      const LmInt *c = &M->tet[8 * ball[i]];
      double       p[4][3], vol, w[4], wmin = 1e300;
      for (int j = 0; j < 4; j++)
        for (int k = 0; k < 3; k++) p[j][k] = M->xyz[3 * c[j] + k];
      vol = LmOrient3d(p[0], p[1], p[2], p[3]);
      if (!(vol > 0)) continue;
      for (int j = 0; j < 4; j++) {
        double q[3] = {p[j][0], p[j][1], p[j][2]};
        for (int k = 0; k < 3; k++) p[j][k] = x[k];
        w[j] = LmOrient3d(p[0], p[1], p[2], p[3]) / vol;
        for (int k = 0; k < 3; k++) p[j][k] = q[k];
        wmin = PetscMin(wmin, w[j]);
      }
      if (wmin > score) {
        score = wmin;
        for (int j = 0; j < 4; j++) wbest[j] = w[j], cbest[j] = c[j];
      }
      if (wmin >= 0) break;
    }
    {
      double s = 0;
      for (int j = 0; j < 4; j++) wbest[j] = PetscMax(wbest[j], 0.0), s += wbest[j];
      if (s > 0) {
        for (int j = 0; j < 4; j++) {
          wbest[j] /= s;
          for (int k = 0; k < 6; k++) mv[6 * j + k] = M->met[6 * cbest[j] + k];
        }
        LmMetricInterpolate(LM_METRIC_INTERP_LINEAR, 4, wbest, mv, &M->met[6 * v]); /* linear: cheap, and SPD as a convex combination */
      }
    }
  }
  for (int k = 0; k < 3; k++) M->xyz[3 * v + k] = x[k];
  if (M->mfn) PetscCall(M->mfn(M->mctx, x, &M->met[6 * v]));
  for (LmInt i = 0; i < n && q > 0; i++) {
    LmInt *c = &M->tet[8 * ball[i]];
    if (LmAMeshOrient(M, c) <= 0) {
      q = -1;
      break;
    }
    M->tq[i] = LmAMeshTetQuality(M, c);
    q        = PetscMin(q, M->tq[i]);
    sum += M->tq[i];
    if (bdy) { /* its boundary triangles may not fold or leave the surface's tangent plane */
      int lv = LmALocal(c, v);
      for (int f = 0; f < 4 && q > 0; f++) {
        double    n0[3];
        PetscBool tok;
        if (f == lv || M->tet[8 * ball[i] + 4 + f] >= 0) continue;
        for (int k = 0; k < 3; k++) M->xyz[3 * v + k] = x0[k];
        LmAMeshFaceNormal(M, ball[i], f, n0);
        for (int k = 0; k < 3; k++) M->xyz[3 * v + k] = x[k];
        PetscCall(LmAMeshBdyTurnOK(M, M->ftag[4 * ball[i] + f], n0, &M->xyz[3 * c[LmAFace[f][0]]], &M->xyz[3 * c[LmAFace[f][1]]], &M->xyz[3 * c[LmAFace[f][2]]], &tok));
        if (!tok) q = -1;
      }
    }
  }
  *qmin = q;
  if (qmean) *qmean = n > 0 ? sum / n : 0;
  PetscFunctionReturn(0);
}

PetscBool LmAMeshIsRidge(LmAMesh *M, LmInt fa, LmInt fb)
{
  double na[3], nb[3], la, lb;
  if (M->ftag[fa] != M->ftag[fb]) return PETSC_TRUE;
  LmAMeshFaceNormal(M, fa / 4, fa % 4, na);
  LmAMeshFaceNormal(M, fb / 4, fb % 4, nb);
  la = LmNorm3(na), lb = LmNorm3(nb);
  if (!(la > 0 && lb > 0)) return PETSC_TRUE;
  return LmDot3(na, nb) < M->cos_ridge * la * lb ? PETSC_TRUE : PETSC_FALSE;
}

PetscErrorCode LmAMeshReserveScratch(LmAMesh *M, LmInt n)
{
  PetscFunctionBegin;
  if (n > M->bcap) {
    LmInt c = PetscMax(2 * M->bcap, n);
    PetscCall(PetscFree(M->ball));
    PetscCall(PetscFree(M->ball2));
    PetscCall(PetscMalloc1((size_t)c, &M->ball));
    PetscCall(PetscMalloc1((size_t)c, &M->ball2));
    PetscCall(PetscFree(M->tv));
    PetscCall(PetscFree(M->th));
    PetscCall(PetscFree(M->tr));
    PetscCall(PetscFree(M->tq));
    PetscCall(PetscMalloc1(4 * (size_t)c, &M->tv));
    PetscCall(PetscMalloc1(4 * (size_t)c, &M->th));
    PetscCall(PetscMalloc1((size_t)c, &M->tr));
    PetscCall(PetscMalloc1((size_t)c, &M->tq));
    M->bcap = c;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmAMeshBall(LmAMesh *M, LmInt v, LmInt *n, LmInt *ball)
{
  LmInt cnt = 0, head = 0, t0 = M->v2t[v];

  PetscFunctionBegin;
  PetscCheck(t0 >= 0 && M->tet[8 * t0] >= 0 && LmALocal(&M->tet[8 * t0], v) >= 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "adapt: vertex %d has no valid tet", (int)v);
  M->mgen++;
  ball[cnt++]  = t0;
  M->mark[t0] = M->mgen;
  while (head < cnt) {
    LmInt t = ball[head++];
    int   lv = LmALocal(&M->tet[8 * t], v);
    for (int f = 0; f < 4; f++) {
      LmInt nb;
      if (f == lv) continue;
      nb = M->tet[8 * t + 4 + f];
      if (nb < 0) continue;
      nb >>= 2;
      if (M->mark[nb] == M->mgen) continue;
      M->mark[nb] = M->mgen;
      if (cnt >= M->bcap) { /* ball arrays are caller scratch of size bcap */
        *n = -1;
        PetscFunctionReturn(0);
      }
      ball[cnt++] = nb;
    }
  }
  *n = cnt;
  PetscFunctionReturn(0);
}

/* the two vertices of c other than a, b ordered so that (a,b,x,y) is an even permutation of c */
static void others(const LmInt *c, int ia, int ib, LmInt *x, LmInt *y)
{
  int o[2], k = 0, perm[4], inv = 0;
  for (int i = 0; i < 4; i++)
    if (i != ia && i != ib) o[k++] = i;
  perm[0] = ia, perm[1] = ib, perm[2] = o[0], perm[3] = o[1];
  for (int i = 0; i < 4; i++)
    for (int j = i + 1; j < 4; j++) inv += perm[i] > perm[j];
  if (inv % 2) *x = c[o[1]], *y = c[o[0]];
  else *x = c[o[0]], *y = c[o[1]];
}

static inline LmInt third(const LmInt *c, LmInt a, LmInt b, LmInt d)
{
  for (int i = 0; i < 4; i++)
    if (c[i] != a && c[i] != b && c[i] != d) return c[i];
  return -1;
}

PetscErrorCode LmAMeshShell(LmAMesh *M, LmInt t, LmInt a, LmInt b, LmInt *n, LmInt *shell, LmInt *ring, PetscBool *open)
{
  LmInt       *c = &M->tet[8 * t], x, y, cur, cc, dd, cnt = 0, nb;
  LmInt        back[64], bring[64], nback = 0;
  const LmInt  cap = 60;

  PetscFunctionBegin;
  others(c, LmALocal(c, a), LmALocal(c, b), &x, &y);
  *open    = PETSC_FALSE;
  shell[0] = t, ring[0] = x, ring[1] = y, cnt = 1;
  cur = t, cc = x, dd = y;
  for (;;) {
    nb = M->tet[8 * cur + 4 + LmALocal(&M->tet[8 * cur], cc)];
    if (nb < 0) {
      *open = PETSC_TRUE;
      break;
    }
    nb >>= 2;
    if (nb == t) break;
    if (cnt >= cap) {
      *n = -1;
      PetscFunctionReturn(0);
    }
    shell[cnt]    = nb;
    ring[cnt + 1] = third(&M->tet[8 * nb], a, b, dd);
    cc = dd, dd = ring[cnt + 1], cur = nb;
    cnt++;
  }
  if (!*open) {
    *n = cnt; /* ring has cnt entries (ring[cnt] == ring[0]) */
    PetscFunctionReturn(0);
  }
  /* walk backwards from t across the face opposite y */
  cur = t, cc = x, dd = y;
  for (;;) {
    nb = M->tet[8 * cur + 4 + LmALocal(&M->tet[8 * cur], dd)];
    if (nb < 0) break;
    nb >>= 2;
    if (nback + cnt >= cap) {
      *n = -1;
      PetscFunctionReturn(0);
    }
    back[nback]  = nb;
    bring[nback] = third(&M->tet[8 * nb], a, b, cc);
    dd = cc, cc = bring[nback], cur = nb;
    nback++;
  }
  if (nback) {
    for (LmInt i = cnt; i >= 0; i--) ring[i + nback] = ring[i];
    for (LmInt i = cnt - 1; i >= 0; i--) shell[i + nback] = shell[i];
    for (LmInt i = 0; i < nback; i++) {
      shell[nback - 1 - i] = back[i];
      ring[nback - 1 - i]  = bring[i];
    }
  }
  *n = cnt + nback; /* ring has n+1 entries */
  PetscFunctionReturn(0);
}

PetscErrorCode LmAMeshGrowTets(LmAMesh *M, LmInt need)
{
  LmInt c;

  PetscFunctionBegin;
  if (need <= M->tcap) PetscFunctionReturn(0);
  c = PetscMax(need, M->tcap + M->tcap / 2 + 64);
  PetscCall(PetscRealloc(sizeof(LmInt) * 8 * (size_t)c, &M->tet));
  PetscCall(PetscRealloc(sizeof(LmInt) * 4 * (size_t)c, &M->ftag));
  PetscCall(PetscRealloc(sizeof(LmInt) * (size_t)c, &M->region));
  PetscCall(PetscRealloc(sizeof(LmInt) * (size_t)c, &M->stamp));
  PetscCall(PetscRealloc(sizeof(LmInt) * (size_t)c, &M->mark));
  PetscCall(PetscRealloc(sizeof(double) * (size_t)c, &M->qual));
  for (int k = 0; k < 3; k++) PetscCall(PetscRealloc(sizeof(LmInt) * (size_t)c, &M->fail[k]));
  for (LmInt t = M->tcap; t < c; t++) M->mark[t] = 0, M->stamp[t] = 0, M->fail[0][t] = M->fail[1][t] = M->fail[2][t] = 0;
  M->tcap = c;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAMeshAddVertex(LmAMesh *M, const double x[3], const double m[6], LmInt flag, LmInt tag, LmInt *id)
{
  PetscFunctionBegin;
  if (M->np == M->pcap) {
    LmInt c = M->pcap + M->pcap / 2 + 64;
    PetscCall(PetscRealloc(sizeof(double) * 3 * (size_t)c, &M->xyz));
    PetscCall(PetscRealloc(sizeof(double) * 6 * (size_t)c, &M->met));
    PetscCall(PetscRealloc(sizeof(LmInt) * (size_t)c, &M->vflag));
    PetscCall(PetscRealloc(sizeof(LmInt) * (size_t)c, &M->vtag));
    PetscCall(PetscRealloc(sizeof(LmInt) * (size_t)c, &M->v2t));
    PetscCall(PetscRealloc(sizeof(LmInt) * (size_t)c, &M->vmark));
    PetscCall(PetscRealloc(sizeof(LmInt) * (size_t)c, &M->vtry));
    for (LmInt i = M->pcap; i < c; i++) M->vmark[i] = 0, M->vtry[i] = 0;
    M->pcap = c;
  }
  for (int k = 0; k < 3; k++) M->xyz[3 * M->np + k] = x[k];
  for (int k = 0; k < 6; k++) M->met[6 * M->np + k] = m[k];
  M->vflag[M->np] = flag;
  M->vtag[M->np]  = tag;
  M->v2t[M->np]   = -1;
  *id             = M->np++;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAMeshMetricAt(LmAMesh *M, const double x[3], int n, const LmInt *vs, const double *w, double m[6])
{
  double ms[6 * 8];

  PetscFunctionBegin;
  if (M->mfn) {
    PetscCall(M->mfn(M->mctx, x, m));
    PetscFunctionReturn(0);
  }
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 6; k++) ms[6 * i + k] = M->met[6 * vs[i] + k];
  LmMetricInterpolate(M->interp, n, w, ms, m);
  PetscFunctionReturn(0);
}

static LmInt plane_index(LmAMesh *M, LmInt tag)
{
  for (LmInt i = 0; i < M->nplane; i++)
    if (M->plane_tag[i] == tag) return i;
  return -1;
}

PetscBool LmAMeshCanProject(LmAMesh *M, LmInt tag)
{
  LmInt i = plane_index(M, tag);
  if (i >= 0 && M->plane_ok[i]) return PETSC_TRUE;
  return M->proj ? PETSC_TRUE : PETSC_FALSE;
}

PetscErrorCode LmAMeshProject(LmAMesh *M, LmInt tag, double x[3])
{
  LmInt i = plane_index(M, tag);

  PetscFunctionBegin;
  if (i >= 0 && M->plane_ok[i]) {
    const double *p = &M->plane[4 * i];
    double        d = LmDot3(p, x) - p[3];
    for (int k = 0; k < 3; k++) x[k] -= d * p[k];
  } else if (M->proj) PetscCall(M->proj(M->projctx, tag, x, x));
  PetscFunctionReturn(0);
}

/* planes of tags whose boundary faces are all coplanar */
static PetscErrorCode find_planes(LmAMesh *M)
{
  double bb[6] = {1e300, 1e300, 1e300, -1e300, -1e300, -1e300}, diag = 0;

  PetscFunctionBegin;
  for (LmInt i = 0; i < M->np; i++)
    for (int k = 0; k < 3; k++) bb[k] = PetscMin(bb[k], M->xyz[3 * i + k]), bb[3 + k] = PetscMax(bb[3 + k], M->xyz[3 * i + k]);
  for (int k = 0; k < 3; k++) diag += (bb[3 + k] - bb[k]) * (bb[3 + k] - bb[k]);
  diag = sqrt(diag);
  /* pass 1: tags, area-weighted normal and centroid */
  for (LmInt t = 0; t < M->nt; t++)
    for (int f = 0; f < 4; f++) {
      LmInt tag = M->ftag[4 * t + f], i;
      if (M->tet[8 * t + 4 + f] >= 0 || tag == LM_AFACE_FROZEN) continue;
      i = plane_index(M, tag);
      if (i < 0) {
        i = M->nplane++;
        PetscCall(PetscRealloc(sizeof(LmInt) * (size_t)M->nplane, &M->plane_tag));
        PetscCall(PetscRealloc(sizeof(double) * 8 * (size_t)M->nplane, &M->plane));
        PetscCall(PetscRealloc(sizeof(PetscBool) * (size_t)M->nplane, &M->plane_ok));
        M->plane_tag[i] = tag;
        M->plane_ok[i]  = PETSC_TRUE;
        for (int k = 0; k < 8; k++) M->plane[8 * i + k] = 0;
      }
      {
        double n[3];
        const LmInt *c = &M->tet[8 * t];
        LmAMeshFaceNormal(M, t, f, n);
        for (int k = 0; k < 3; k++) {
          M->plane[8 * i + k] += n[k];
          M->plane[8 * i + 4 + k] += (M->xyz[3 * c[LmAFace[f][0]] + k] + M->xyz[3 * c[LmAFace[f][1]] + k] + M->xyz[3 * c[LmAFace[f][2]] + k]) / 3.0;
        }
        M->plane[8 * i + 7] += 1;
      }
    }
  for (LmInt i = 0; i < M->nplane; i++) {
    double *p = &M->plane[8 * i], l = LmNorm3(p), c[3];
    if (!(l > 0)) {
      M->plane_ok[i] = PETSC_FALSE;
      continue;
    }
    for (int k = 0; k < 3; k++) p[k] /= l, c[k] = p[4 + k] / p[7];
    p[3] = LmDot3(p, c);
  }
  /* pass 2: every vertex of the tag within 1e-10 diag of the plane */
  for (LmInt t = 0; t < M->nt; t++)
    for (int f = 0; f < 4; f++) {
      LmInt tag = M->ftag[4 * t + f], i;
      if (M->tet[8 * t + 4 + f] >= 0 || tag == LM_AFACE_FROZEN) continue;
      i = plane_index(M, tag);
      for (int k = 0; k < 3; k++) {
        const double *x = &M->xyz[3 * M->tet[8 * t + LmAFace[f][k]]];
        if (fabs(LmDot3(&M->plane[8 * i], x) - M->plane[8 * i + 3]) > 1e-10 * diag) M->plane_ok[i] = PETSC_FALSE;
      }
    }
  /* compact to 4 doubles per plane */
  for (LmInt i = 0; i < M->nplane; i++)
    for (int k = 0; k < 4; k++) M->plane[4 * i + k] = M->plane[8 * i + k];
  PetscFunctionReturn(0);
}

PetscErrorCode LmAMeshCreate(LmVolume v, const double *met, double cos_ridge, LmAMesh *M)
{
  LmInt  nf = 4 * v->ntet, *key, *order, *rc;
  LmInt *pv;
  char  *tagged;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(M, sizeof(*M)));
  PetscCheck(v->ntet > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: no tetrahedra to adapt", v->name);
  M->np = M->pcap = v->np;
  PetscCall(PetscMalloc1(3 * (size_t)v->np, &M->xyz));
  PetscCall(PetscMalloc1(6 * (size_t)v->np, &M->met));
  PetscCall(PetscCalloc1((size_t)v->np, &M->vflag));
  PetscCall(PetscCalloc1((size_t)v->np, &M->vtag));
  PetscCall(PetscMalloc1((size_t)v->np, &M->v2t));
  PetscCall(PetscCalloc1((size_t)v->np, &M->vmark));
  PetscCall(PetscCalloc1((size_t)v->np, &M->vtry));
  PetscCall(PetscArraycpy(M->xyz, v->xyz, 3 * (size_t)v->np));
  for (LmInt i = 0; i < v->np; i++) {
    PetscCheck(LmMetricDet(&met[6 * i]) > 0 && met[6 * i] > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: metric at vertex %d is not positive definite", v->name, (int)i);
    M->v2t[i] = -1;
  }
  PetscCall(PetscArraycpy(M->met, met, 6 * (size_t)v->np));
  M->nt = M->nalive = v->ntet;
  M->tcap           = 0;
  PetscCall(LmAMeshGrowTets(M, v->ntet));
  for (LmInt t = 0; t < v->ntet; t++) {
    LmInt *c = &M->tet[8 * t];
    for (int k = 0; k < 4; k++) {
      c[k] = v->tet[4 * t + k];
      PetscCheck(c[k] >= 0 && c[k] < v->np, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "%s: tet %d refers to point %d, out of range [0,%d)", v->name, (int)t, (int)c[k], (int)v->np);
    }
    if (LmAMeshOrient(M, c) < 0) {
      LmInt s = c[2];
      c[2] = c[3], c[3] = s;
    }
    PetscCheck(LmAMeshOrient(M, c) > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: tet %d is flat", v->name, (int)t);
    M->region[t] = v->tet_region ? v->tet_region[t] : 0;
    for (int k = 0; k < 4; k++) M->v2t[c[k]] = t;
  }
  /* face adjacency */
  PetscCall(PetscMalloc1(3 * (size_t)nf + 3, &key));
  for (LmInt t = 0; t < v->ntet; t++)
    for (int f = 0; f < 4; f++) {
      LmInt *k = &key[3 * (4 * t + f)];
      for (int j = 0; j < 3; j++) k[j] = M->tet[8 * t + LmAFace[f][j]];
      sort3(k);
    }
  PetscCall(sort_keys(nf, key, v->np, &order));
  for (LmInt i = 0; i < nf;) {
    LmInt j = i + 1;
    while (j < nf && key_eq(&key[3 * order[i]], &key[3 * order[j]])) j++;
    PetscCheck(j - i <= 2, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: a face (%d %d %d) is shared by %d tets", v->name, (int)key[3 * order[i]], (int)key[3 * order[i] + 1], (int)key[3 * order[i] + 2], (int)(j - i));
    if (j - i == 2) {
      M->tet[LM_AA(order[i])]     = order[i + 1];
      M->tet[LM_AA(order[i + 1])] = order[i];
    } else M->tet[LM_AA(order[i])] = -1;
    i = j;
  }
  for (LmInt i = 0; i < nf; i++) M->ftag[i] = 0;
  PetscCall(PetscCalloc1((size_t)nf, &tagged));
  /* boundary triangles -> face tags */
  for (LmInt b = 0; b < v->nbtri; b++) {
    LmInt k[3] = {v->btri[3 * b], v->btri[3 * b + 1], v->btri[3 * b + 2]}, lo = 0, hi, bucket0;
    sort3(k);
    PetscCheck(k[0] >= 0 && k[2] < v->np, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "%s: boundary triangle %d refers to a point out of range", v->name, (int)b);
    /* binary search the first key >= k */
    hi = nf;
    while (lo < hi) {
      LmInt mid = (lo + hi) / 2;
      if (key_less(&key[3 * order[mid]], k)) lo = mid + 1;
      else hi = mid;
    }
    bucket0 = lo;
    if (!(bucket0 < nf && key_eq(&key[3 * order[bucket0]], k))) {
      PetscCall(PetscRealloc(sizeof(LmInt) * (size_t)(M->nkeep + 1), &M->keep));
      M->keep[M->nkeep++] = b;
    }
    for (LmInt i = bucket0; i < nf && key_eq(&key[3 * order[i]], k); i++) M->ftag[order[i]] = v->btri_tag[b], tagged[order[i]] = 1;
  }
  PetscCall(PetscFree(order));
  PetscCall(PetscFree(key));
  /* faces shared with prisms (all vertices on prisms) are frozen; so are prism vertices */
  PetscCall(PetscCalloc1((size_t)v->np, &pv));
  for (LmInt p = 0; p < 6 * v->nprism; p++) pv[v->prism[p]] = 1;
  for (LmInt t = 0; t < M->nt; t++)
    for (int f = 0; f < 4; f++) {
      LmInt *c = &M->tet[8 * t];
      if (M->tet[8 * t + 4 + f] >= 0 || tagged[4 * t + f]) continue;
      if (pv[c[LmAFace[f][0]]] && pv[c[LmAFace[f][1]]] && pv[c[LmAFace[f][2]]]) M->ftag[4 * t + f] = LM_AFACE_FROZEN;
    }
  PetscCall(PetscFree(tagged));
  /* classification */
  PetscCall(PetscCalloc1((size_t)v->np, &rc));
  M->cos_ridge = cos_ridge;
  M->bcap      = 0;
  PetscCall(LmAMeshReserveScratch(M, 4096));
  for (LmInt t = 0; t < M->nt; t++)
    for (int f = 0; f < 4; f++) {
      LmInt *c = &M->tet[8 * t], tag = M->ftag[4 * t + f];
      PetscBool interface = M->tet[8 * t + 4 + f] >= 0 && (tag != 0 || M->region[M->tet[8 * t + 4 + f] >> 2] != M->region[t]);
      if (interface) { /* internal interfaces are kept as they are */
        for (int j = 0; j < 3; j++) M->vflag[c[LmAFace[f][j]]] |= LM_AV_CORNER | LM_AV_BDY;
        continue;
      }
      if (M->tet[8 * t + 4 + f] >= 0) continue;
      if (tag == LM_AFACE_FROZEN) {
        for (int j = 0; j < 3; j++) M->vflag[c[LmAFace[f][j]]] |= LM_AV_CORNER | LM_AV_BDY;
        continue;
      }
      for (int j = 0; j < 3; j++) {
        LmInt x = c[LmAFace[f][j]], y = c[LmAFace[f][(j + 1) % 3]], n, sh[64], ring[66], fo;
        PetscBool open;
        M->vflag[x] |= LM_AV_BDY;
        M->vtag[x] = tag;
        PetscCall(LmAMeshShell(M, t, x, y, &n, sh, ring, &open));
        PetscCheck(n > 0 && open, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: boundary edge (%d,%d) has an invalid shell", v->name, (int)x, (int)y);
        /* the two end faces: opposite ring[1] in sh[0], opposite ring[n-1] in sh[n-1] */
        {
          LmInt f0 = 4 * sh[0] + LmALocal(&M->tet[8 * sh[0]], ring[1]);
          LmInt f1 = 4 * sh[n - 1] + LmALocal(&M->tet[8 * sh[n - 1]], ring[n - 1]);
          LmInt me = 4 * t + f;
          fo = f0 == me ? f1 : f0;
          if (me < fo && LmAMeshIsRidge(M, me, fo)) rc[x]++, rc[y]++;
        }
      }
    }
  for (LmInt i = 0; i < M->np; i++) {
    if (rc[i] == 2) M->vflag[i] |= LM_AV_RIDGE;
    else if (rc[i]) M->vflag[i] |= LM_AV_CORNER;
    if (pv[i]) M->vflag[i] |= LM_AV_CORNER;
    if (M->v2t[i] < 0) M->vflag[i] |= LM_AV_CORNER | LM_AV_DEAD; /* not in a tet (prism-only) */
  }
  PetscCall(PetscFree(rc));
  PetscCall(PetscFree(pv));
  PetscCall(find_planes(M));
  for (LmInt t = 0; t < M->nt; t++) M->qual[t] = LmAMeshTetQuality(M, &M->tet[8 * t]);
  M->hcap = 0;
  M->ecap = 0;
  M->ncap = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAMeshDestroy(LmAMesh *M)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(M->xyz));
  PetscCall(PetscFree(M->met));
  PetscCall(PetscFree(M->vflag));
  PetscCall(PetscFree(M->vtag));
  PetscCall(PetscFree(M->v2t));
  PetscCall(PetscFree(M->vmark));
  PetscCall(PetscFree(M->vtry));
  PetscCall(PetscFree(M->tet));
  PetscCall(PetscFree(M->ftag));
  PetscCall(PetscFree(M->region));
  PetscCall(PetscFree(M->stamp));
  PetscCall(PetscFree(M->mark));
  PetscCall(PetscFree(M->qual));
  for (int k = 0; k < 3; k++) PetscCall(PetscFree(M->fail[k]));
  PetscCall(PetscFree(M->freelist));
  PetscCall(PetscFree(M->plane_tag));
  PetscCall(PetscFree(M->plane));
  PetscCall(PetscFree(M->plane_ok));
  PetscCall(PetscFree(M->keep));
  PetscCall(PetscFree(M->ball));
  PetscCall(PetscFree(M->ball2));
  PetscCall(PetscFree(M->tv));
  PetscCall(PetscFree(M->th));
  PetscCall(PetscFree(M->tr));
  PetscCall(PetscFree(M->tq));
  PetscCall(PetscFree(M->hash));
  PetscCall(PetscFree(M->ext));
  PetscCall(PetscFree(M->extv));
  PetscCall(PetscFree(M->nslot));
  PetscCall(PetscFree(M->nlink));
  PetscCall(PetscFree(M->nltag));
  PetscCall(PetscFree(M->efkey));
  PetscCall(PetscFree(M->efgen));
  PetscCall(PetscFree(M->rs));
  PetscFunctionReturn(0);
}

static inline LmInt hash3(const LmInt *k) { return (LmInt)(((uint32_t)k[0] * 73856093u) ^ ((uint32_t)k[1] * 19349663u) ^ ((uint32_t)k[2] * 83492791u)); }

/* find or insert key; returns slot */
static LmAFaceSlot *hash_get(LmAMesh *M, const LmInt *k, PetscBool *found)
{
  uint32_t mask = (uint32_t)M->hcap - 1, h = (uint32_t)hash3(k) & mask;
  for (;;) {
    LmAFaceSlot *s = &M->hash[h];
    if (s->gen != M->hgen) {
      s->gen = M->hgen;
      s->key[0] = k[0], s->key[1] = k[1], s->key[2] = k[2];
      s->used = 0;
      *found  = PETSC_FALSE;
      return s;
    }
    if (key_eq(s->key, k)) {
      *found = PETSC_TRUE;
      return s;
    }
    h = (h + 1) & mask;
  }
}

/* LmAMeshCommitTets - the commit shared by every cavity replacement: slot[i] for new tet i is old[i] while
   there are old slots, then a freed slot, then a new one at the end; the old slots left over are freed.  Writes
   the new tets' vertices (nv, 4 per tet), v2t, regions, qualities (q, or measured when q is NULL) and resets
   their stamps, marks and failure counters.  Adjacency and face tags are the caller's.  Not collective. */
PetscErrorCode LmAMeshCommitTets(LmAMesh *M, LmInt nold, const LmInt *old, LmInt nnew, const LmInt *nv, const LmInt *reg, const double *q, LmInt *slot)
{
  PetscFunctionBegin;
  for (LmInt i = 0; i < nnew; i++) {
    if (i < nold) slot[i] = old[i];
    else if (M->nfree) slot[i] = M->freelist[--M->nfree];
    else {
      if (M->nt == M->tcap) PetscCall(LmAMeshGrowTets(M, M->nt + 1));
      slot[i] = M->nt++;
    }
  }
  for (LmInt i = nnew; i < nold; i++) {
    if (M->nfree == M->freecap) {
      M->freecap = 2 * M->freecap + 64;
      PetscCall(PetscRealloc(sizeof(LmInt) * (size_t)M->freecap, &M->freelist));
    }
    M->tet[8 * old[i]]        = -1;
    M->freelist[M->nfree++] = old[i];
  }
  M->nalive += nnew - nold;
  for (LmInt i = 0; i < nnew; i++) {
    LmInt t = slot[i];
    for (int k = 0; k < 4; k++) {
      M->tet[8 * t + k] = nv[4 * i + k];
      M->v2t[nv[4 * i + k]] = t;
    }
    M->region[t] = reg[i];
    M->qual[t]   = q ? q[i] : LmAMeshTetQuality(M, &nv[4 * i]);
    M->stamp[t]  = M->curstamp;
    M->mark[t]   = 0;
    M->fail[0][t] = M->fail[1][t] = M->fail[2][t] = 0;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmAMeshReplace(LmAMesh *M, LmInt nold, const LmInt *old, LmInt nnew, const LmInt *nv, const LmInt *hint, const LmInt *reg, const double *q, PetscBool *ok)
{
  LmInt next = 0, need;

  PetscFunctionBegin;
  *ok = PETSC_FALSE;
  /* scratch */
  need = 4 * (nold + nnew);
  if (need > M->ecap) {
    M->ecap = 2 * need;
    PetscCall(PetscFree(M->ext));
    PetscCall(PetscFree(M->extv));
    PetscCall(PetscMalloc1(3 * (size_t)M->ecap, &M->ext));
    PetscCall(PetscMalloc1(3 * (size_t)M->ecap, &M->extv));
  }
  if (nnew > M->ncap) {
    M->ncap = 2 * nnew;
    PetscCall(PetscFree(M->nslot));
    PetscCall(PetscFree(M->nlink));
    PetscCall(PetscFree(M->nltag));
    PetscCall(PetscMalloc1((size_t)M->ncap, &M->nslot));
    PetscCall(PetscMalloc1(4 * (size_t)M->ncap, &M->nlink));
    PetscCall(PetscMalloc1(4 * (size_t)M->ncap, &M->nltag));
  }
  if (4 * need > M->hcap) {
    LmInt c = 64;
    while (c < 4 * need) c *= 2;
    PetscCall(PetscFree(M->hash));
    PetscCall(PetscCalloc1((size_t)c, &M->hash));
    M->hcap = c;
    M->hgen = 0;
  }
  M->hgen++;
  M->mgen++;
  for (LmInt i = 0; i < nold; i++) M->mark[old[i]] = M->mgen;
  /* external faces of the cavity */
  for (LmInt i = 0; i < nold; i++) {
    LmInt t = old[i];
    for (int f = 0; f < 4; f++) {
      LmInt        nb = M->tet[8 * t + 4 + f], *k = &M->extv[3 * next];
      LmAFaceSlot *s;
      PetscBool    found;
      if (nb >= 0 && M->mark[nb >> 2] == M->mgen) continue;
      for (int j = 0; j < 3; j++) k[j] = M->tet[8 * t + LmAFace[f][j]];
      sort3(k);
      M->ext[3 * next]     = nb;
      M->ext[3 * next + 1] = M->ftag[4 * t + f];
      M->ext[3 * next + 2] = 4 * t + f;
      s                    = hash_get(M, k, &found);
      if (found) PetscFunctionReturn(0); /* two external faces with the same vertices: refuse */
      s->val = -next - 2;
      next++;
    }
  }
  /* new faces */
  for (LmInt i = 0; i < nnew; i++)
    for (int f = 0; f < 4; f++) {
      LmInt        k[3];
      LmAFaceSlot *s;
      PetscBool    found;
      for (int j = 0; j < 3; j++) k[j] = nv[4 * i + LmAFace[f][j]];
      sort3(k);
      s                        = hash_get(M, k, &found);
      M->nlink[4 * i + f]      = -1;
      M->nltag[4 * i + f]      = hint[4 * i + f];
      if (!found) {
        s->val  = 4 * i + f;
        s->used = 0;
        continue;
      }
      if (s->used) PetscFunctionReturn(0); /* a third face on the same triangle */
      s->used = 1;
      if (s->val <= -2) { /* external */
        LmInt e = -s->val - 2;
        M->nlink[4 * i + f] = -3 - e;
        M->nltag[4 * i + f] = M->ext[3 * e + 1];
      } else {
        LmInt o = s->val;
        if (o / 4 == i) PetscFunctionReturn(0);
        M->nlink[4 * i + f] = o; /* new-new: encoded as new index */
        M->nlink[o]         = 4 * i + f;
        if (hint[4 * i + f] < 0 || hint[o] < 0) { /* interior face: tag from hints if any */
          M->nltag[4 * i + f] = 0;
          M->nltag[o]         = 0;
        }
      }
    }
  /* every external face with a neighbour must be matched; unmatched new faces need a tag hint */
  for (LmInt e = 0; e < next; e++) {
    PetscBool    found;
    LmAFaceSlot *s = hash_get(M, &M->extv[3 * e], &found);
    if (!s->used && M->ext[3 * e] >= 0) PetscFunctionReturn(0);
  }
  for (LmInt i = 0; i < nnew; i++)
    for (int f = 0; f < 4; f++)
      if (M->nlink[4 * i + f] == -1 && hint[4 * i + f] < 0) PetscFunctionReturn(0);
  /* commit: slots */
  PetscCall(LmAMeshCommitTets(M, nold, old, nnew, nv, reg, q, M->nslot));
  for (LmInt i = 0; i < nnew; i++) {
    LmInt t = M->nslot[i];
    for (int f = 0; f < 4; f++) {
      LmInt l = M->nlink[4 * i + f];
      M->ftag[4 * t + f] = M->nltag[4 * i + f] < 0 ? 0 : M->nltag[4 * i + f];
      if (l == -1) M->tet[8 * t + 4 + f] = -1;
      else if (l <= -3) {
        LmInt e = -3 - l, outer = M->ext[3 * e];
        M->tet[8 * t + 4 + f] = outer;
        if (outer >= 0) M->tet[LM_AA(outer)] = 4 * t + f;
      } else M->tet[8 * t + 4 + f] = 4 * M->nslot[l / 4] + l % 4;
    }
  }
  *ok = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAMeshExport(LmAMesh *M, LmVolume in, LmVolume *out, double **metout)
{
  LmVolume v;
  LmInt   *newid, np = 0;

  PetscFunctionBegin;
  PetscCall(LmVolumeCreate(&v));
  PetscCall(PetscStrncpy(v->name, in->name, sizeof(v->name)));
  PetscCall(LmTagTableCopy(&in->face_tags, &v->face_tags));
  PetscCall(LmTagTableCopy(&in->region_tags, &v->region_tags));
  PetscCall(PetscMalloc1((size_t)M->np, &newid));
  for (LmInt i = 0; i < M->np; i++) newid[i] = -1;
  for (LmInt t = 0; t < M->nt; t++)
    if (M->tet[8 * t] >= 0)
      for (int k = 0; k < 4; k++) newid[M->tet[8 * t + k]] = 1;
  for (LmInt p = 0; p < 6 * in->nprism; p++) newid[in->prism[p]] = 1;
  for (LmInt p = 0; p < 4 * in->nbquad; p++) newid[in->bquad[p]] = 1;
  for (LmInt i = 0; i < M->np; i++)
    if (newid[i] >= 0) newid[i] = np++;
  PetscCall(LmVolumeReserve(v, np, M->nalive, in->nprism, 0, in->nbquad));
  for (LmInt i = 0; i < M->np; i++)
    if (newid[i] >= 0) PetscCall(LmVolumeAddPoint(v, &M->xyz[3 * i], NULL));
  if (metout) {
    PetscCall(PetscMalloc1(6 * (size_t)np + 1, metout));
    for (LmInt i = 0; i < M->np; i++)
      if (newid[i] >= 0) PetscCall(PetscArraycpy(&(*metout)[6 * newid[i]], &M->met[6 * i], 6));
  }
  for (LmInt t = 0; t < M->nt; t++) {
    LmInt c[4];
    if (M->tet[8 * t] < 0) continue;
    for (int k = 0; k < 4; k++) c[k] = newid[M->tet[8 * t + k]];
    PetscCall(LmVolumeAddTet(v, c, M->region[t], NULL));
  }
  for (LmInt t = 0; t < M->nt; t++) {
    if (M->tet[8 * t] < 0) continue;
    for (int f = 0; f < 4; f++) {
      LmInt nb = M->tet[8 * t + 4 + f], tag = M->ftag[4 * t + f], c[3];
      if (tag == LM_AFACE_FROZEN) continue;
      if (nb >= 0 && (tag == 0 || nb < 4 * t + f)) continue;
      for (int j = 0; j < 3; j++) c[j] = newid[M->tet[8 * t + LmAFace[f][j]]];
      PetscCall(LmVolumeAddBoundaryTri(v, c, tag, NULL));
    }
  }
  for (LmInt p = 0; p < in->nprism; p++) {
    LmInt c[6];
    for (int k = 0; k < 6; k++) c[k] = newid[in->prism[6 * p + k]];
    PetscCall(LmVolumeAddPrism(v, c, in->prism_region[p], NULL));
  }
  for (LmInt p = 0; p < in->nbquad; p++) {
    LmInt c[4];
    for (int k = 0; k < 4; k++) c[k] = newid[in->bquad[4 * p + k]];
    PetscCall(LmVolumeAddBoundaryQuad(v, c, in->bquad_tag[p], NULL));
  }
  /* input boundary triangles that are not tet faces (prism walls) are kept */
  for (LmInt i = 0; i < M->nkeep; i++) {
    LmInt *c = &in->btri[3 * M->keep[i]], d[3];
    for (int k = 0; k < 3; k++) d[k] = newid[c[k]];
    PetscCall(LmVolumeAddBoundaryTri(v, d, in->btri_tag[M->keep[i]], NULL));
  }
  PetscCall(PetscFree(newid));
  *out = v;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptTetAdjacency(LmVolume v, LmInt **adj_out)
{
  LmInt nf = 4 * v->ntet, *key, *order, *adj;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1(3 * (size_t)nf + 3, &key));
  PetscCall(PetscMalloc1((size_t)nf + 1, &adj));
  for (LmInt t = 0; t < v->ntet; t++)
    for (int f = 0; f < 4; f++) {
      LmInt *k = &key[3 * (4 * t + f)];
      for (int j = 0; j < 3; j++) k[j] = v->tet[4 * t + LmAFace[f][j]];
      sort3(k);
    }
  PetscCall(sort_keys(nf, key, v->np, &order));
  for (LmInt i = 0; i < nf;) {
    LmInt j = i + 1;
    while (j < nf && key_eq(&key[3 * order[i]], &key[3 * order[j]])) j++;
    if (j - i == 2) {
      adj[order[i]]     = order[i + 1];
      adj[order[i + 1]] = order[i];
    } else
      for (LmInt k = i; k < j; k++) adj[order[k]] = -1;
    i = j;
  }
  PetscCall(PetscFree(order));
  PetscCall(PetscFree(key));
  *adj_out = adj;
  PetscFunctionReturn(0);
}
