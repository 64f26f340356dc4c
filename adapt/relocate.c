/* Optimisation-based vertex relocation for sliver removal: the vertex v of a poor tet moves to the
 * position that maximises the worst metric radius ratio of its ball (the max-min smoothing of Freitag &
 * Ollivier-Gooch, "Tetrahedral mesh improvement using swapping and smoothing", IJNME 40, 1997), found
 * by a derivative-free compass (pattern) search: candidates x + s d along the metric's principal axes
 * (scaled by the metric sizes) and along the normals of the faces opposite v in the ball's poor tets
 * (the direction that inflates a sliver), step s halved when no candidate improves.  A smooth surface
 * vertex searches in its tangent plane and each candidate is projected back onto its patch; the move
 * must keep every tet positive (LmOrient3d) and turn no boundary triangle by more than
 * -adapt_bdy_angle.  Ridge vertices, corners and vertices on internal interfaces do not move.  Applied
 * only to the few vertices of tets below the quality floor, so its cost does not matter. */
#include "adaptimpl.h"

#define LM_RELOC_MAXDIR 40

PetscErrorCode LmAdaptRelocateVertex(LmAMesh *M, LmInt v, PetscBool *done)
{
  LmInt     n, *ball = M->ball, nd = 0;
  double    x0[3], xb[3], m0[6], nrm[3] = {0, 0, 0}, dir[LM_RELOC_MAXDIR][3], oldmin = 1e300, best, lam[3], vec[9], step;
  PetscBool bdy = (M->vflag[v] & LM_AV_BDY) ? PETSC_TRUE : PETSC_FALSE;

  PetscFunctionBegin;
  *done = PETSC_FALSE;
  if (M->vflag[v] & (LM_AV_CORNER | LM_AV_DEAD | LM_AV_RIDGE)) PetscFunctionReturn(0);
  if (bdy && !LmAMeshCanProject(M, M->vtag[v])) PetscFunctionReturn(0);
  PetscCall(LmAMeshBall(M, v, &n, ball));
  if (n <= 0 || 4 * n > M->bcap) PetscFunctionReturn(0);
  for (LmInt i = 0; i < n; i++) {
    LmInt *c = &M->tet[4 * ball[i]];
    int    lv = LmALocal(c, v);
    if (M->region[ball[i]] != M->region[ball[0]]) PetscFunctionReturn(0);
    oldmin = PetscMin(oldmin, M->qual[ball[i]]);
    for (int f = 0; f < 4; f++) {
      LmInt  a = M->adj[4 * ball[i] + f], tg = M->ftag[4 * ball[i] + f];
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
    LmInt *c = &M->tet[4 * ball[i]];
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
    LmInt *c = &M->tet[4 * ball[i]];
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
  best       = oldmin;
  step       = 0.4;
  M->movemet = m0;
  for (int k = 0; k < 3; k++) xb[k] = x0[k];
  for (int it = 0; it < 60 && step > 0.01; it++) {
    double    xc[3], q, cand[3] = {0, 0, 0};
    PetscBool improved = PETSC_FALSE;
    for (int d = 0; d < nd; d++)
      for (int s = -1; s <= 1; s += 2) {
        for (int k = 0; k < 3; k++) xc[k] = xb[k] + s * step * dir[d][k];
        if (bdy) PetscCall(LmAMeshProject(M, M->vtag[v], xc));
        PetscCall(LmAMeshStarQuality(M, v, ball, n, x0, xc, bdy, &q, NULL));
        if (q > best * 1.001 + 1e-12) {
          best     = q;
          improved = PETSC_TRUE;
          for (int k = 0; k < 3; k++) cand[k] = xc[k];
        }
      }
    if (improved)
      for (int k = 0; k < 3; k++) xb[k] = cand[k];
    else step *= 0.5;
  }
  if (best > oldmin * 1.001 + 1e-12) {
    double q;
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
