/* Edge collapse: vertex a is merged into b along the edge (a,b); the tets of the shell of (a,b)
 * vanish and every other tet of the ball of a has a replaced by b.  Allowed moves keep the geometry:
 * an interior a collapses anywhere, a smooth surface vertex only along a boundary edge of its patch,
 * a ridge vertex only along a ridge, a corner never.  The link condition (the common neighbours of a
 * and b are exactly the ring of (a,b)) keeps the mesh a manifold; the new tets must be positive
 * (LmOrient3d), reach min(floor, worst of the ball) in metric radius ratio, create no edge longer
 * than -adapt_lcollapse in the metric and bend no boundary triangle by more than -adapt_bdy_angle. */
#include "adaptimpl.h"

PetscErrorCode LmAdaptCollapseEdge(LmAMesh *M, LmInt t, LmInt a, LmInt b, PetscBool *done)
{
  LmInt     n, sh[64], ring[66], nb, nbb, nn = 0, G;
  PetscBool open, ok;
  double    oldmin = 1e300, newmin = 1e300;
  LmInt    *ball = M->ball, *ball2 = M->ball2;

  PetscFunctionBegin;
  *done = PETSC_FALSE;
  if (M->vflag[a] & (LM_AV_CORNER | LM_AV_DEAD)) PetscFunctionReturn(0);
  M->vgen += 4;
  G = M->vgen;
  /* the ball of a (as LmAMeshBall), with the cheap tests on each tet as it is reached, so most
     refusals stop early: one region, and no new edge (b, w) too long */
  {
    LmInt  head = 0, t0 = M->v2t[a], r0;
    double lc = M->relax ? 2.0 : M->lcollmax;
    PetscCheck(t0 >= 0 && M->tet[8 * t0] >= 0 && LmALocal(&M->tet[8 * t0], a) >= 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "adapt: vertex %d has no valid tet", (int)a);
    M->mgen++;
    nb          = 0;
    ball[nb++]  = t0;
    M->mark[t0] = M->mgen;
    r0          = M->region[t0];
    while (head < nb) {
      LmInt  u = ball[head++], *c = &M->tet[8 * u];
      int    la = LmALocal(c, a);
      if (M->region[u] != r0) PetscFunctionReturn(0);
      oldmin = PetscMin(oldmin, M->qual[u]);
      for (int k = 0; k < 4; k++) {
        LmInt w = c[k];
        if (w == a || w == b || M->vmark[w] == G + 2) continue;
        M->vmark[w] = G + 2;
        if (LmAMeshEdgeLonger(M, b, w, lc)) goto reject;
      }
      for (int f = 0; f < 4; f++) {
        LmInt o;
        if (f == la || (o = M->tet[8 * u + 4 + f]) < 0) continue;
        o >>= 2;
        if (M->mark[o] == M->mgen) continue;
        M->mark[o] = M->mgen;
        if (nb >= M->bcap / 4) PetscFunctionReturn(0);
        ball[nb++] = o;
      }
    }
  }
  PetscCall(LmAMeshShell(M, t, a, b, &n, sh, ring, &open));
  if (n <= 0) PetscFunctionReturn(0);
  if (M->vflag[a] & LM_AV_BDY) {
    LmInt f0, f1;
    if (!open) PetscFunctionReturn(0);
    f0 = 4 * sh[0] + LmALocal(&M->tet[8 * sh[0]], ring[1]);
    f1 = 4 * sh[n - 1] + LmALocal(&M->tet[8 * sh[n - 1]], ring[n - 1]);
    if (M->ftag[f0] == LM_AFACE_FROZEN || M->ftag[f1] == LM_AFACE_FROZEN) PetscFunctionReturn(0);
    if (M->vflag[a] & LM_AV_RIDGE) {
      if (!(M->vflag[b] & (LM_AV_RIDGE | LM_AV_CORNER)) || !LmAMeshIsRidge(M, f0, f1)) PetscFunctionReturn(0);
    } else if (M->ftag[f0] != M->ftag[f1] || M->ftag[f0] != M->vtag[a]) PetscFunctionReturn(0);
    /* an inner ring vertex r joined to both a and b by boundary edges would pinch the surface */
    for (LmInt i = 1; i < n; i++)
      if (M->vflag[ring[i]] & LM_AV_BDY) {
        LmInt     n2, sh2[64], ring2[66];
        PetscBool open2, open3;
        PetscCall(LmAMeshShell(M, sh[i], a, ring[i], &n2, sh2, ring2, &open2));
        if (n2 <= 0) PetscFunctionReturn(0);
        if (!open2) continue;
        PetscCall(LmAMeshShell(M, sh[i], b, ring[i], &n2, sh2, ring2, &open3));
        if (n2 <= 0 || open3) PetscFunctionReturn(0);
      }
  } else if (open) PetscFunctionReturn(0);
  for (LmInt i = 0; i < n; i++) {
    LmInt *c = &M->tet[8 * sh[i]];
    int    fa = LmALocal(c, a), fb = LmALocal(c, b);
    /* the face opposite b must be interior: its neighbour takes the place of the vanishing tet; the
       face opposite a may be a boundary face, which the neighbour across the face opposite b then owns */
    if (M->tet[8 * sh[i] + 4 + fb] < 0 || M->ftag[4 * sh[i] + fb]) PetscFunctionReturn(0);
    if (M->tet[8 * sh[i] + 4 + fa] >= 0 ? M->ftag[4 * sh[i] + fa] != 0 : M->ftag[4 * sh[i] + fa] == LM_AFACE_FROZEN) PetscFunctionReturn(0);
  }
  for (LmInt i = 0; i < nb; i++) {
    LmInt *c = &M->tet[8 * ball[i]], *nv = &M->tv[4 * nn], *hi = &M->th[4 * nn];
    int    ia = LmALocal(c, a);
    if (LmALocal(c, b) >= 0) continue;
    for (int k = 0; k < 4; k++) nv[k] = c[k], hi[k] = M->ftag[4 * ball[i] + k];
    nv[ia] = b;
    if (LmAMeshOrient(M, nv) <= 0) goto reject;
    M->tq[nn] = LmAMeshTetQuality(M, nv);
    if (M->relax ? M->tq[nn] <= oldmin * 1.01 : M->tq[nn] < PetscMin(M->qfloor, oldmin)) goto reject;
    newmin    = PetscMin(newmin, M->tq[nn]);
    M->tr[nn] = M->region[ball[i]];
    /* boundary faces keep their orientation (no folds on curved walls) */
    for (int f = 0; f < 4; f++) {
      double    n0[3], x0[3];
      PetscBool tok;
      if (f == ia || M->tet[8 * ball[i] + 4 + f] >= 0) continue;
      LmAMeshFaceNormal(M, ball[i], f, n0);
      for (int k = 0; k < 3; k++) x0[k] = M->xyz[3 * a + k], M->xyz[3 * a + k] = M->xyz[3 * b + k];
      PetscCall(LmAMeshBdyTurnOK(M, M->ftag[4 * ball[i] + f], n0, &M->xyz[3 * c[LmAFace[f][0]]], &M->xyz[3 * c[LmAFace[f][1]]], &M->xyz[3 * c[LmAFace[f][2]]], &tok));
      for (int k = 0; k < 3; k++) M->xyz[3 * a + k] = x0[k];
      if (!tok) goto reject;
    }
    nn++;
  }
  /* link condition on vertices: the common neighbours of a and b are the ring of (a,b) */
  PetscCall(LmAMeshBall(M, b, &nbb, ball2));
  if (nbb < 0) goto reject;
  for (LmInt i = 0; i < nbb; i++)
    for (int k = 0; k < 4; k++) M->vmark[M->tet[8 * ball2[i] + k]] = G;
  for (LmInt i = 0; i < (open ? n + 1 : n); i++) M->vmark[ring[i]] = G + 1;
  for (LmInt i = 0; i < nb; i++) {
    LmInt *c = &M->tet[8 * ball[i]];
    for (int k = 0; k < 4; k++)
      if (c[k] != a && c[k] != b && M->vmark[c[k]] == G) goto reject;
  }
  (void)newmin;
  PetscCall(LmAMeshReplace(M, nb, ball, nn, M->tv, M->th, M->tr, M->tq, &ok));
  if (!ok) goto reject;
  M->vflag[a] |= LM_AV_DEAD;
  M->v2t[a] = -1;
  M->rep->ncollapse++;
  *done = PETSC_TRUE;
  PetscFunctionReturn(0);
reject:
  M->rep->nrejected++;
  M->rep->nrej_collapse++;
  PetscFunctionReturn(0);
}
