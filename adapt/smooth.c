/* Vertex smoothing in metric space: each neighbour w of v proposes the point at unit metric
 * distance from w along (w, v), x_w + (x_v - x_w) / L_M(w,v); v moves towards the mean proposal
 * (step 1, 1/2, 1/4) and the move is kept when every tet of its ball stays positive (LmOrient3d)
 * and the worst metric radius ratio of the ball does not drop (and the worst or the mean improves).
 * A surface vertex uses only its surface neighbours and is projected back onto its patch; ridge
 * vertices and corners do not move. */
#include "adaptimpl.h"

PetscErrorCode LmAdaptSmoothVertex(LmAMesh *M, LmInt v, PetscBool *done)
{
  LmInt     n, *ball = M->ball, G, cnt = 0;
  double    x0[3], target[3] = {0, 0, 0}, m0[6], oldmin = 1e300, oldmean = 0;
  PetscBool bdy = (M->vflag[v] & LM_AV_BDY) ? PETSC_TRUE : PETSC_FALSE;
  LmInt     ridge_tags[2] = {-1, -1};

  PetscFunctionBegin;
  *done = PETSC_FALSE;
  if (M->vflag[v] & (LM_AV_CORNER | LM_AV_DEAD)) PetscFunctionReturn(0);
  if (bdy && !(M->vflag[v] & LM_AV_RIDGE) && !LmAMeshCanProject(M, M->vtag[v])) PetscFunctionReturn(0);
  PetscCall(LmAMeshBall(M, v, &n, ball));
  if (n <= 0 || 4 * n > M->bcap) PetscFunctionReturn(0);
  M->vgen += 2;
  G = M->vgen;
  M->vmark[v] = G;
  if (M->vflag[v] & LM_AV_RIDGE) {
    /* a ridge between two tags slides along it: its ridge neighbours are joined to it by faces of both tags */
    LmInt tg[2] = {-1, -1}, nbv[64][2], nn = 0;
    for (LmInt i = 0; i < n; i++) {
      LmInt *c = &M->tet[8 * ball[i]];
      int    lv = LmALocal(c, v);
      for (int f = 0; f < 4; f++) {
        LmInt tag = M->ftag[4 * ball[i] + f], side;
        if (f == lv || M->tet[8 * ball[i] + 4 + f] >= 0) continue;
        if (tg[0] < 0 || tg[0] == tag) tg[0] = tag, side = 0;
        else if (tg[1] < 0 || tg[1] == tag) tg[1] = tag, side = 1;
        else PetscFunctionReturn(0); /* three tags: a corner in disguise */
        for (int j = 0; j < 3; j++) {
          LmInt w = c[LmAFace[f][j]];
          if (w == v || nn >= 64) continue;
          nbv[nn][0] = w, nbv[nn][1] = side, nn++;
        }
      }
    }
    if (tg[1] < 0 || !LmAMeshCanProject(M, tg[0]) || !LmAMeshCanProject(M, tg[1])) PetscFunctionReturn(0);
    for (LmInt i = 0; i < nn; i++)
      for (LmInt j = 0; j < nn; j++) {
        LmInt w = nbv[i][0];
        double l;
        if (nbv[i][1] != 0 || nbv[j][1] != 1 || nbv[j][0] != w || M->vmark[w] == G) continue;
        M->vmark[w] = G;
        l = LmAMeshEdgeLength(M, v, w);
        if (!(l > 0)) continue;
        for (int k = 0; k < 3; k++) target[k] += M->xyz[3 * w + k] + (M->xyz[3 * v + k] - M->xyz[3 * w + k]) / l;
        cnt++;
      }
    if (cnt != 2) PetscFunctionReturn(0);
    ridge_tags[0] = tg[0], ridge_tags[1] = tg[1];
    for (LmInt i = 0; i < n; i++) oldmin = PetscMin(oldmin, M->qual[ball[i]]), oldmean += M->qual[ball[i]];
  } else for (LmInt i = 0; i < n; i++) {
    LmInt *c = &M->tet[8 * ball[i]];
    int    lv = LmALocal(c, v);
    oldmin = PetscMin(oldmin, M->qual[ball[i]]);
    oldmean += M->qual[ball[i]];
    for (int f = 0; f < 4; f++) {
      if (f == lv) continue;
      if (bdy && (M->tet[8 * ball[i] + 4 + f] >= 0)) continue; /* surface neighbours only */
      for (int j = 0; j < 3; j++) {
        LmInt w = c[LmAFace[f][j]];
        double l;
        if (M->vmark[w] == G) continue;
        M->vmark[w] = G;
        l = LmAMeshEdgeLength(M, v, w);
        if (!(l > 0)) continue;
        for (int k = 0; k < 3; k++) target[k] += M->xyz[3 * w + k] + (M->xyz[3 * v + k] - M->xyz[3 * w + k]) / l;
        cnt++;
      }
    }
  }
  if (!cnt) PetscFunctionReturn(0);
  if (M->smemo) { /* the outcome depends on the ball only: refused before and unchanged since, skip it */
    LmInt newest = 0;
    for (LmInt i = 0; i < n; i++) newest = PetscMax(newest, M->stamp[ball[i]]);
    if (newest < M->vtry[v]) PetscFunctionReturn(0);
    M->vtry[v] = M->curstamp;
  }
  oldmean /= n;
  for (int k = 0; k < 3; k++) target[k] /= cnt, x0[k] = M->xyz[3 * v + k];
  for (int k = 0; k < 6; k++) m0[k] = M->met[6 * v + k];
  for (double om = 1.0; om > 0.2; om *= 0.5) {
    double x[3], newmin, newmean;
    for (int k = 0; k < 3; k++) x[k] = x0[k] + om * (target[k] - x0[k]);
    if (ridge_tags[0] >= 0)
      for (int it = 0; it < 8; it++) {
        PetscCall(LmAMeshProject(M, ridge_tags[0], x));
        PetscCall(LmAMeshProject(M, ridge_tags[1], x));
      }
    else if (bdy) PetscCall(LmAMeshProject(M, M->vtag[v], x));
    PetscCall(LmAMeshStarQuality(M, v, ball, n, x0, x, bdy, &newmin, &newmean));
    if (newmin > 0 && newmin >= oldmin && (newmin > oldmin || newmean > oldmean + 1e-6)) {
      for (LmInt i = 0; i < n; i++) {
        M->qual[ball[i]]  = M->tq[i];
        M->stamp[ball[i]] = M->curstamp;
      }
      M->rep->nsmooth++;
      *done = PETSC_TRUE;
      PetscFunctionReturn(0);
    }
  }
  for (int k = 0; k < 3; k++) M->xyz[3 * v + k] = x0[k];
  for (int k = 0; k < 6; k++) M->met[6 * v + k] = m0[k];
  PetscFunctionReturn(0);
}
