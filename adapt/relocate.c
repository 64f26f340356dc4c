/* Optimisation-based vertex relocation for sliver removal: the vertex v of a poor tet moves to the
 * position that maximises the worst metric radius ratio of its ball (the max-min smoothing of Freitag &
 * Ollivier-Gooch, "Tetrahedral mesh improvement using swapping and smoothing", IJNME 40, 1997), found
 * by a derivative-free compass (pattern) search: candidates x + s d along the metric's principal axes
 * (scaled by the metric sizes) and along the normals of the faces opposite v in the ball's poor tets
 * (the direction that inflates a sliver), step s halved when no candidate improves.  A smooth surface
 * vertex searches in its tangent plane and each candidate is projected back onto its patch; the move
 * must keep every tet positive (LmOrient3d) and turn no boundary triangle by more than
 * -adapt_bdy_angle.  Ridge vertices, corners and vertices on internal interfaces do not move.  Up to
 * 12 directions (24 candidates per step), steps 0.4 halved down to 0.04: each candidate is measured
 * with a cut-off (star_eval), worst tet first. */
#include "adaptimpl.h"

#define LM_RELOC_MAXDIR 12    /* search directions (metric axes, poor faces' normals, edges) */
#define LM_RELOC_MINSTEP 0.04 /* the search stops below this step (in metric sizes) */

/* The ball of v prepared for the search: per tet (LM_RELOC_STRIDE doubles in M->rs) the gradients of the
 * barycentric coordinates of its three vertices other than v in the unmoved tet (9; w_k(x) = g_k . (x - x0),
 * since x0 lies on the face opposite each of them), the sum of their metrics (6), v's local index (+4 when
 * the unmoved tet is not positive, so it cannot locate a point) and the ball indices of its neighbours across
 * the three faces containing v (-1 outside the ball).  A candidate is then located by a walk from the tet
 * of the previous one and its metric interpolated as LmAMeshStarQuality does (linearly, in the ball tet
 * containing it), without the robust predicates, and its ball measured worst tet first with a cut-off: the
 * search only needs to know whether the worst quality beats the best so far, so most candidates cost one
 * radius ratio. */
#define LM_RELOC_STRIDE 20
typedef struct {
  const LmInt *ball;
  LmInt        n;
  int          last, worst;
} LmAStar;

static PetscErrorCode star_prepare(LmAMesh *M, LmInt v, const LmInt *ball, LmInt n, LmAStar *S)
{
  PetscFunctionBegin;
  if (LM_RELOC_STRIDE * n > M->rscap) {
    PetscCall(PetscFree(M->rs));
    M->rscap = PetscMax(LM_RELOC_STRIDE * n, 2 * M->rscap);
    PetscCall(PetscMalloc1((size_t)M->rscap, &M->rs));
  }
  S->ball = ball, S->n = n, S->last = 0, S->worst = 0;
  for (LmInt i = 0; i < n; i++) M->mark[ball[i]] = -1 - (LmInt)i; /* ball index, restored below */
  for (LmInt i = 0; i < n; i++) {
    const LmInt *c = &M->tet[8 * ball[i]];
    double      *r = &M->rs[LM_RELOC_STRIDE * i], vol = LmAMeshOrient(M, c);
    int          lv = LmALocal(c, v), j = 0;
    if (M->qual[ball[i]] < M->qual[ball[S->worst]]) S->worst = (int)i;
    for (int k = 0; k < 6; k++) r[9 + k] = 0;
    for (int k = 0; k < 4; k++) {
      double fn[3];
      LmInt  a = M->tet[8 * ball[i] + 4 + k];
      if (k == lv) continue;
      LmAMeshFaceNormal(M, ball[i], k, fn); /* outward: minus the gradient of w_k times 6 V */
      for (int d = 0; d < 3; d++) r[3 * j + d] = vol > 0 ? -fn[d] / vol : 0;
      for (int d = 0; d < 6; d++) r[9 + d] += M->met[6 * c[k] + d];
      r[16 + j] = a >= 0 && M->mark[a >> 2] < 0 ? (double)(-1 - M->mark[a >> 2]) : -1;
      j++;
    }
    r[15] = lv + (vol > 0 ? 0 : 4);
  }
  for (LmInt i = 0; i < n; i++) M->mark[ball[i]] = M->mgen;
  PetscFunctionReturn(0);
}

/* barycentric coordinates w of x (d = x - x0) in the ball tet of r (v's own from the other three), the
   smallest returned, its slot (0..2 in the order of the other vertices) in *slot, -1 when it is v's */
static inline double star_bary(const double *r, const double d[3], double w[4], int *slot)
{
  int    lv = (int)r[15] % 4, j = 0;
  double wmin;
  w[lv] = 1;
  for (int k = 0; k < 4; k++)
    if (k != lv) w[k] = LmDot3(&r[3 * j++], d), w[lv] -= w[k];
  wmin  = w[lv];
  *slot = -1;
  j     = 0;
  for (int k = 0; k < 4; k++)
    if (k != lv) {
      if (w[k] < wmin) wmin = w[k], *slot = j;
      j++;
    }
  return wmin;
}

/* worst metric radius ratio of the ball with v at x, or any value <= cutoff as soon as one tet is not
   above cutoff (a tet that is not positive has a ratio <= 0); *iw the worst tet when above */
static PetscErrorCode star_eval(LmAMesh *M, LmAStar *S, LmInt v, const double x0[3], const double m0[6], const double x[3], PetscBool bdy, double cutoff, double *qmin, int *iw)
{
  double mv[6], q = 1e300;
  int    imin = -1;

  PetscFunctionBegin;
  if (M->mfn) PetscCall(M->mfn(M->mctx, x, mv));
  else {
    double d[3] = {x[0] - x0[0], x[1] - x0[1], x[2] - x0[2]}, score = -1e300, wb[4] = {0, 0, 0, 0}, s = 0, w[4], wmin;
    int    ib = -1, slot;
    /* walk from the last tet towards the smallest coordinate; when v's own coordinate in a tet is
       negative, moving v to x turns that tet over */
    for (int i = S->last, steps = 0; i >= 0 && steps <= S->n; steps++) {
      const double *r = &M->rs[LM_RELOC_STRIDE * i];
      if ((int)r[15] >= 4) break;
      wmin = star_bary(r, d, w, &slot);
      if (wmin > score) {
        score = wmin, ib = i;
        for (int k = 0; k < 4; k++) wb[k] = w[k];
      }
      if (wmin >= 0) break;
      if (slot < 0) {
        if (wmin < -1e-12) {
          *qmin = -1;
          PetscFunctionReturn(0);
        }
        break;
      }
      i = (int)r[16 + slot];
    }
    if (score < 0) /* the walk failed: every tet, as LmAMeshStarQuality does */
      for (LmInt i = 0; i < S->n; i++) {
        const double *r = &M->rs[LM_RELOC_STRIDE * i];
        if ((int)r[15] >= 4) continue;
        wmin = star_bary(r, d, w, &slot);
        if (wmin > score) {
          score = wmin, ib = (int)i;
          for (int k = 0; k < 4; k++) wb[k] = w[k];
        }
        if (wmin >= 0) break;
      }
    if (ib >= 0 && score < -1e-12 && !bdy) { /* outside the ball of an interior vertex: some tet is inverted */
      *qmin = -1;
      PetscFunctionReturn(0);
    }
    for (int k = 0; k < 6; k++) mv[k] = m0[k];
    if (ib >= 0) {
      const LmInt *c = &M->tet[8 * S->ball[ib]];
      if (score >= 0) S->last = ib;
      for (int k = 0; k < 4; k++) wb[k] = PetscMax(wb[k], 0.0), s += wb[k];
      if (s > 0) {
        for (int k = 0; k < 6; k++) mv[k] = 0;
        for (int j = 0; j < 4; j++) {
          const double *mj = c[j] == v ? m0 : &M->met[6 * c[j]];
          for (int k = 0; k < 6; k++) mv[k] += wb[j] / s * mj[k];
        }
      }
    }
  }
  for (LmInt s0 = -1; s0 < S->n; s0++) {
    LmInt         i = s0 < 0 ? S->worst : s0;
    const LmInt  *c = &M->tet[8 * S->ball[i]];
    const double *r = &M->rs[LM_RELOC_STRIDE * i], *p[4];
    double        m[6], qi;
    int           lv = (int)r[15] % 4;
    if (s0 >= 0 && i == S->worst) continue;
    for (int k = 0; k < 4; k++) p[k] = k == lv ? x : &M->xyz[3 * c[k]];
    for (int k = 0; k < 6; k++) m[k] = 0.25 * (mv[k] + r[9 + k]);
    qi = LmARadiusRatio(p[0], p[1], p[2], p[3], m);
    if (!(qi > cutoff)) {
      *qmin = qi;
      PetscFunctionReturn(0);
    }
    if (qi < q) q = qi, imin = (int)i;
  }
  if (bdy) /* its boundary triangles may not fold or leave the surface's tangent plane */
    for (LmInt i = 0; i < S->n; i++) {
      const LmInt *c = &M->tet[8 * S->ball[i]];
      int          lv = (int)M->rs[LM_RELOC_STRIDE * i + 15] % 4;
      for (int f = 0; f < 4; f++) {
        const double *p[3];
        double        n0[3];
        PetscBool     tok;
        if (f == lv || M->tet[8 * S->ball[i] + 4 + f] >= 0) continue;
        LmAMeshFaceNormal(M, S->ball[i], f, n0); /* v is at x0 in M->xyz during the search */
        for (int k = 0; k < 3; k++) p[k] = c[LmAFace[f][k]] == v ? x : &M->xyz[3 * c[LmAFace[f][k]]];
        PetscCall(LmAMeshBdyTurnOK(M, M->ftag[4 * S->ball[i] + f], n0, p[0], p[1], p[2], &tok));
        if (!tok) {
          *qmin = -1;
          PetscFunctionReturn(0);
        }
      }
    }
  *qmin = q;
  *iw   = imin;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptRelocateVertex(LmAMesh *M, LmInt v, PetscBool *done)
{
  LmInt     n, *ball = M->ball, nd = 0;
  double    x0[3], xb[3], m0[6], nrm[3] = {0, 0, 0}, dir[LM_RELOC_MAXDIR][3], oldmin = 1e300, best, lam[3], vec[9], step;
  PetscBool bdy = (M->vflag[v] & LM_AV_BDY) ? PETSC_TRUE : PETSC_FALSE;
  LmAStar   S = {NULL, 0, 0, 0};

  PetscFunctionBegin;
  *done = PETSC_FALSE;
  if (M->vflag[v] & (LM_AV_CORNER | LM_AV_DEAD | LM_AV_RIDGE)) PetscFunctionReturn(0);
  if (bdy && !LmAMeshCanProject(M, M->vtag[v])) PetscFunctionReturn(0);
  PetscCall(LmAMeshBall(M, v, &n, ball));
  if (n <= 0 || 4 * n > M->bcap) PetscFunctionReturn(0);
  for (LmInt i = 0; i < n; i++) {
    LmInt *c = &M->tet[8 * ball[i]];
    int    lv = LmALocal(c, v);
    if (M->region[ball[i]] != M->region[ball[0]]) PetscFunctionReturn(0);
    oldmin = PetscMin(oldmin, M->qual[ball[i]]);
    for (int f = 0; f < 4; f++) {
      LmInt  a = M->tet[8 * ball[i] + 4 + f], tg = M->ftag[4 * ball[i] + f];
      double fn[3];
      if (f == lv) continue;
      if (tg == LM_AFACE_FROZEN || (a >= 0 && tg != 0)) PetscFunctionReturn(0); /* interface or frozen */
      if (a < 0) {
        if (tg != M->vtag[v]) PetscFunctionReturn(0);
        LmAMeshFaceNormal(M, ball[i], f, fn);
        for (int k = 0; k < 3; k++) nrm[k] += fn[k];
      }
    }
  }
  if (bdy) {
    double l = LmNorm3(nrm);
    if (!(l > 0)) PetscFunctionReturn(0);
    for (int k = 0; k < 3; k++) nrm[k] /= l;
  }
  for (int k = 0; k < 3; k++) x0[k] = M->xyz[3 * v + k];
  for (int k = 0; k < 6; k++) m0[k] = M->met[6 * v + k];
  /* search directions: the metric's axes scaled by its sizes, and the inward normals (in the metric's
     size) of the faces opposite v in the poor tets */
  LmMetricEigen(m0, lam, vec);
  for (int j = 0; j < 3; j++) {
    double h = 1.0 / sqrt(PetscMax(lam[j], 1e-300));
    for (int k = 0; k < 3; k++) dir[nd][k] = h * vec[3 * k + j];
    nd++;
  }
  for (LmInt i = 0; i < n && nd < LM_RELOC_MAXDIR / 2; i++) {
    LmInt *c = &M->tet[8 * ball[i]];
    int    lv = LmALocal(c, v);
    double fn[3], l, h;
    if (M->qual[ball[i]] >= 2 * M->qfloor) continue;
    LmAMeshFaceNormal(M, ball[i], lv, fn); /* outward of the face opposite v: v lies on its inner side */
    l = LmNorm3(fn);
    if (!(l > 0)) continue;
    for (int k = 0; k < 3; k++) fn[k] = -fn[k] / l;
    h = 1.0 / sqrt(PetscMax(LmALength2(m0, fn), 1e-300));
    for (int k = 0; k < 3; k++) dir[nd][k] = h * fn[k];
    nd++;
  }
  /* and the edges from v (towards or away from each neighbour) */
  M->vgen++;
  for (LmInt i = 0; i < n && nd < LM_RELOC_MAXDIR; i++) {
    LmInt *c = &M->tet[8 * ball[i]];
    for (int k = 0; k < 4 && nd < LM_RELOC_MAXDIR; k++) {
      LmInt  w = c[k];
      double e[3], l;
      if (w == v || M->vmark[w] == M->vgen) continue;
      M->vmark[w] = M->vgen;
      LmSub3(&M->xyz[3 * w], x0, e);
      l = sqrt(LmALength2(m0, e));
      if (!(l > 0)) continue;
      for (int j = 0; j < 3; j++) dir[nd][j] = e[j] / l;
      nd++;
    }
  }
  if (bdy) /* tangent plane */
    for (int d = 0; d < nd; d++) {
      double p = LmDot3(dir[d], nrm);
      for (int k = 0; k < 3; k++) dir[d][k] -= p * nrm[k];
    }
  best = oldmin;
  step = 0.4;
  PetscCall(star_prepare(M, v, ball, n, &S));
  M->nrelcall++;
  for (int k = 0; k < 3; k++) xb[k] = x0[k];
  for (int it = 0; it < 60 && step > LM_RELOC_MINSTEP; it++) {
    double    xc[3], q = 0, cand[3] = {0, 0, 0};
    PetscBool improved = PETSC_FALSE;
    int       iw = 0, cw = S.worst;
    for (int d = 0; d < nd; d++)
      for (int s = -1; s <= 1; s += 2) {
        for (int k = 0; k < 3; k++) xc[k] = xb[k] + s * step * dir[d][k];
        if (bdy) PetscCall(LmAMeshProject(M, M->vtag[v], xc));
        PetscCall(star_eval(M, &S, v, x0, m0, xc, bdy, best * 1.001 + 1e-12, &q, &iw));
        M->nreleval++;
        if (q > best * 1.001 + 1e-12) {
          best     = q;
          improved = PETSC_TRUE;
          cw       = iw;
          for (int k = 0; k < 3; k++) cand[k] = xc[k];
        }
      }
    if (improved) {
      for (int k = 0; k < 3; k++) xb[k] = cand[k];
      S.worst = cw;
    } else step *= 0.5;
  }
  if (best > oldmin * 1.001 + 1e-12) { /* measured again with the robust predicates */
    double q;
    M->movemet = m0;
    PetscCall(LmAMeshStarQuality(M, v, ball, n, x0, xb, bdy, &q, NULL));
    M->movemet = NULL;
    if (q > oldmin) {
      for (LmInt i = 0; i < n; i++) {
        M->qual[ball[i]]  = M->tq[i];
        M->stamp[ball[i]] = M->curstamp;
      }
      M->rep->nsmooth++;
      *done = PETSC_TRUE;
      PetscFunctionReturn(0);
    }
  }
  M->movemet = NULL;
  for (int k = 0; k < 3; k++) M->xyz[3 * v + k] = x0[k];
  for (int k = 0; k < 6; k++) M->met[6 * v + k] = m0[k];
  PetscFunctionReturn(0);
}
