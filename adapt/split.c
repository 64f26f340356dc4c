/* Edge split: the edge (a,b) gets a new vertex m at its midpoint (projected onto the surface for a
 * boundary edge, onto both patches for a ridge) and each tet (a,b,c,d) of its shell becomes (m,b,c,d)
 * and (a,m,c,d).  Each child face inside a parent face inherits the parent's tag, so boundary
 * triangles and their tags follow.  Refused when a new tet is not positive (LmOrient3d) or its
 * metric radius ratio falls below min(floor, worst of the shell). */
#include "adaptimpl.h"

PetscErrorCode LmAdaptSplitEdge(LmAMesh *M, LmInt t, LmInt a, LmInt b, PetscBool *done)
{
  LmInt     n, sh[64], ring[66], m, flag = 0, tag = 0, nn = 0;
  PetscBool open, ok;
  double    x[3], met[6], w[2] = {0.5, 0.5}, oldmin = 1e300, newmin = 1e300;
  LmInt     ab[2] = {a, b};

  PetscFunctionBegin;
  *done = PETSC_FALSE;
  PetscCall(LmAMeshShell(M, t, a, b, &n, sh, ring, &open));
  if (n <= 0) PetscFunctionReturn(0);
  for (LmInt i = 0; i < n; i++) {
    LmInt *c = &M->tet[4 * sh[i]];
    for (int f = 0; f < 4; f++) {
      if (c[f] == a || c[f] == b) continue;
      if (M->ftag[4 * sh[i] + f] == LM_AFACE_FROZEN) PetscFunctionReturn(0);
      if (M->adj[4 * sh[i] + f] >= 0 && M->ftag[4 * sh[i] + f] != 0) flag = LM_AV_BDY | LM_AV_CORNER; /* internal interface */
    }
    if (M->region[sh[i]] != M->region[sh[0]]) flag = LM_AV_BDY | LM_AV_CORNER;
    oldmin = PetscMin(oldmin, M->qual[sh[i]]);
  }
  for (int k = 0; k < 3; k++) x[k] = 0.5 * (M->xyz[3 * a + k] + M->xyz[3 * b + k]);
  if (open) {
    LmInt f0 = 4 * sh[0] + LmALocal(&M->tet[4 * sh[0]], ring[1]);
    LmInt f1 = 4 * sh[n - 1] + LmALocal(&M->tet[4 * sh[n - 1]], ring[n - 1]);
    PetscBool ridge = (M->vflag[a] & (LM_AV_RIDGE | LM_AV_CORNER)) && (M->vflag[b] & (LM_AV_RIDGE | LM_AV_CORNER)) && LmAMeshIsRidge(M, f0, f1);
    tag = M->ftag[f0];
    if (ridge) {
      flag |= LM_AV_BDY | LM_AV_RIDGE;
      if (M->ftag[f0] != M->ftag[f1])
        for (int it = 0; it < 8; it++) {
          PetscCall(LmAMeshProject(M, M->ftag[f0], x));
          PetscCall(LmAMeshProject(M, M->ftag[f1], x));
        }
      else PetscCall(LmAMeshProject(M, tag, x));
    } else {
      flag |= LM_AV_BDY;
      PetscCall(LmAMeshProject(M, tag, x));
    }
  }
  PetscCall(LmAMeshMetricAt(M, x, 2, ab, w, met));
  PetscCall(LmAMeshAddVertex(M, x, met, flag, tag, &m));
  for (LmInt i = 0; i < n; i++) {
    LmInt *c = &M->tet[4 * sh[i]], ia = LmALocal(c, a), ib = LmALocal(c, b);
    for (int h = 0; h < 2; h++) {
      LmInt *nv = &M->tv[4 * nn], *hi = &M->th[4 * nn];
      int    keep = h == 0 ? ib : ia, repl = h == 0 ? ia : ib;
      for (int k = 0; k < 4; k++) nv[k] = c[k], hi[k] = M->ftag[4 * sh[i] + k];
      nv[repl] = m;
      hi[keep] = -1; /* the new face (m,c,d) inside the parent */
      if (LmAMeshOrient(M, nv) <= 0) goto reject;
      M->tq[nn] = LmAMeshTetQuality(M, nv);
      M->tr[nn] = M->region[sh[i]];
      newmin    = PetscMin(newmin, M->tq[nn]);
      nn++;
    }
  }
  /* a much too long edge is split whenever valid (its tets are poor anyway); otherwise the worst
     quality may not fall below min(floor, worst of the shell) */
  if (LmAMeshEdgeLength(M, a, b) < 2.0 * M->lmax && newmin < (M->relax ? 0.5 * oldmin : PetscMin(M->qfloor, oldmin))) goto reject;
  if (newmin < 1e-3) goto reject;
  PetscCall(LmAMeshReplace(M, n, sh, nn, M->tv, M->th, M->tr, M->tq, &ok));
  if (!ok) goto reject;
  M->rep->nsplit++;
  *done = PETSC_TRUE;
  PetscFunctionReturn(0);
reject:
  M->np--; /* drop m */
  M->rep->nrejected++;
  M->rep->nrej_split++;
  PetscFunctionReturn(0);
}
