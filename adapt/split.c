/* Edge split: the edge (a,b) gets a new vertex m at its midpoint (projected onto the surface for a
 * boundary edge, onto both patches for a ridge) and each tet (a,b,c,d) of its shell becomes (m,b,c,d)
 * and (a,m,c,d).  Each child face inside a parent face inherits the parent's tag, so boundary
 * triangles and their tags follow.  Refused when a new tet is not positive (LmOrient3d) or its
 * metric radius ratio falls below min(floor, worst of the shell). */
#include "adaptimpl.h"

/* worst metric quality of the nn children (M->tv) of a split with the new vertex m at x, each child's in
   M->tq; -1 when one is not positive or (bdycheck) a child of a boundary triangle turns by more than
   -adapt_bdy_angle from it (then M->tq is incomplete) */
static PetscErrorCode children_quality(LmAMesh *M, const LmInt *sh, LmInt nn, LmInt m, const double x[3], PetscBool bdycheck, double *qmin)
{
  double q = 1e300;

  PetscFunctionBegin;
  for (int k = 0; k < 3; k++) M->xyz[3 * m + k] = x[k];
  if (M->mfn) PetscCall(M->mfn(M->mctx, x, &M->met[6 * m]));
  for (LmInt j = 0; j < nn; j++) {
    LmInt *nv = &M->tv[4 * j], t = sh[j / 2];
    int    im = LmALocal(nv, m);
    if (LmAMeshOrient(M, nv) <= 0) {
      q = -1;
      break;
    }
    M->tq[j] = LmAMeshTetQuality(M, nv);
    q        = PetscMin(q, M->tq[j]);
    for (int f = 0; f < 4 && q > 0; f++) { /* children of a boundary face of the parent (same local face index) */
      double    n0[3];
      PetscBool tok;
      if (!bdycheck || f == im || M->tet[8 * t + 4 + f] >= 0) continue;
      LmAMeshFaceNormal(M, t, f, n0);
      PetscCall(LmAMeshBdyTurnOK(M, M->ftag[4 * t + f], n0, &M->xyz[3 * nv[LmAFace[f][0]]], &M->xyz[3 * nv[LmAFace[f][1]]], &M->xyz[3 * nv[LmAFace[f][2]]], &tok));
      if (!tok) q = -1;
    }
    if (q < 0) break;
  }
  *qmin = q;
  PetscFunctionReturn(0);
}

/* the commit of a split without the generic cavity matching (LmAMeshReplace gives the same result, slot for
   slot, and is the fallback): child 2i (a replaced by m) and 2i+1 (b replaced by m) of shell tet sh[i] keep
   the parent's outer faces opposite a and b, share the new face (m, r, r'), and meet the children of the
   neighbouring shell tets across the halves of the parent's faces that contain (a, b).  *ok false (nothing
   changed) when a shell neighbour is not found, i.e. the shell is not the one LmAMeshShell gives. */
static PetscErrorCode split_commit(LmAMesh *M, LmInt n, const LmInt *sh, LmInt a, LmInt b, PetscBool *ok)
{
  LmInt  pc[64][4], padj[64][4], ptag[64][4], nbr[64][4], slot[128];
  LmInt  nnew = 2 * n;

  PetscFunctionBegin;
  *ok = PETSC_FALSE;
  if (n > 64) PetscFunctionReturn(0);
  for (LmInt i = 0; i < n; i++) {
    LmInt t = sh[i];
    for (int k = 0; k < 4; k++) pc[i][k] = M->tet[8 * t + k], padj[i][k] = M->tet[8 * t + 4 + k], ptag[i][k] = M->ftag[4 * t + k];
    for (int k = 0; k < 4; k++) {
      LmInt o = padj[i][k], u;
      nbr[i][k] = -1;
      if (pc[i][k] == a || pc[i][k] == b || o < 0) continue;
      u = o >> 2; /* a shell neighbour: the previous or the next tet of the rotation */
      if (i > 0 && sh[i - 1] == u) nbr[i][k] = i - 1;
      else if (i + 1 < n && sh[i + 1] == u) nbr[i][k] = i + 1;
      else
        for (LmInt j = 0; j < n; j++)
          if (sh[j] == u) nbr[i][k] = j;
      if (nbr[i][k] < 0) PetscFunctionReturn(0);
    }
  }
  M->mgen++, M->hgen++; /* as LmAMeshReplace */
  PetscCall(LmAMeshCommitTets(M, n, sh, nnew, M->tv, M->tr, M->tq, slot));
  for (LmInt i = 0; i < n; i++) {
    int ia = LmALocal(pc[i], a), ib = LmALocal(pc[i], b);
    for (int h = 0; h < 2; h++) {
      LmInt t = slot[2 * i + h];
      int   im = h == 0 ? ia : ib, io = h == 0 ? ib : ia; /* m's place, and the kept end's */
      for (int f = 0; f < 4; f++) {
        if (f == im) { /* the parent's outer face opposite the replaced end */
          LmInt outer = padj[i][f];
          M->tet[8 * t + 4 + f]  = outer;
          M->ftag[4 * t + f] = ptag[i][f];
          if (outer >= 0) M->tet[LM_AA(outer)] = 4 * t + f;
        } else if (f == io) { /* the new face (m, r, r') shared with the sibling */
          M->tet[8 * t + 4 + f]  = 4 * slot[2 * i + 1 - h] + (h == 0 ? ia : ib);
          M->ftag[4 * t + f] = 0;
        } else { /* half of a parent face containing (a, b) */
          M->ftag[4 * t + f] = ptag[i][f];
          M->tet[8 * t + 4 + f]  = nbr[i][f] < 0 ? -1 : 4 * slot[2 * nbr[i][f] + h] + (padj[i][f] & 3);
        }
      }
    }
  }
  *ok = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptSplitEdge(LmAMesh *M, LmInt t, LmInt a, LmInt b, PetscBool *done)
{
  LmInt     n, sh[64], ring[66], m, flag = 0, tag = 0, nn = 0;
  PetscBool open, ok;
  double    x[3], met[6], w[2] = {0.5, 0.5}, oldmin = 1e300, newmin = 1e300, lab = LmAMeshEdgeLength(M, a, b);
  LmInt     ab[2] = {a, b};

  PetscFunctionBegin;
  *done = PETSC_FALSE;
  PetscCall(LmAMeshShell(M, t, a, b, &n, sh, ring, &open));
  if (n <= 0) PetscFunctionReturn(0);
  for (LmInt i = 0; i < n; i++) {
    LmInt *c = &M->tet[8 * sh[i]];
    for (int f = 0; f < 4; f++) {
      if (c[f] == a || c[f] == b) continue;
      if (M->ftag[4 * sh[i] + f] == LM_AFACE_FROZEN) PetscFunctionReturn(0);
      if (M->tet[8 * sh[i] + 4 + f] >= 0 && M->ftag[4 * sh[i] + f] != 0) flag = LM_AV_BDY | LM_AV_CORNER; /* internal interface */
    }
    if (M->region[sh[i]] != M->region[sh[0]]) flag = LM_AV_BDY | LM_AV_CORNER;
    oldmin = PetscMin(oldmin, M->qual[sh[i]]);
  }
  for (int k = 0; k < 3; k++) x[k] = 0.5 * (M->xyz[3 * a + k] + M->xyz[3 * b + k]);
  if (open) {
    LmInt f0 = 4 * sh[0] + LmALocal(&M->tet[8 * sh[0]], ring[1]);
    LmInt f1 = 4 * sh[n - 1] + LmALocal(&M->tet[8 * sh[n - 1]], ring[n - 1]);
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
    LmInt *c = &M->tet[8 * sh[i]], ia = LmALocal(c, a), ib = LmALocal(c, b);
    for (int h = 0; h < 2; h++) {
      LmInt *nv = &M->tv[4 * nn], *hi = &M->th[4 * nn];
      int    keep = h == 0 ? ib : ia, repl = h == 0 ? ia : ib;
      for (int k = 0; k < 4; k++) nv[k] = c[k], hi[k] = M->ftag[4 * sh[i] + k];
      nv[repl] = m;
      hi[keep] = -1; /* the new face (m,c,d) inside the parent */
      M->tr[nn] = M->region[sh[i]];
      nn++;
    }
  }
  PetscCall(children_quality(M, sh, nn, m, M->xyz + 3 * m, PETSC_FALSE, &newmin));
  if (newmin < (M->strict ? M->qfloor : M->relax ? 0.5 * oldmin : PetscMin(M->qfloor, oldmin)) && !(flag & (LM_AV_CORNER | LM_AV_RIDGE)) && M->relax && (M->strict || lab > 1.6)) {
    /* the midpoint is not always the best place: search along the edge and across it (in the
       tangent plane for a boundary edge, then projected) for the position maximising the worst child */
    double x0[3], xb[3], dir[3][3], nrm[3] = {0, 0, 0}, step = 0.25, best = newmin, lam[3], vec[9];
    for (int k = 0; k < 3; k++) x0[k] = xb[k] = M->xyz[3 * m + k];
    LmMetricEigen(met, lam, vec);
    for (int j = 0; j < 3; j++) {
      double hh = 1.0 / sqrt(PetscMax(lam[j], 1e-300));
      for (int k = 0; k < 3; k++) dir[j][k] = hh * vec[3 * k + j];
    }
    if (open) {
      LmInt  f0 = 4 * sh[0] + LmALocal(&M->tet[8 * sh[0]], ring[1]), f1 = 4 * sh[n - 1] + LmALocal(&M->tet[8 * sh[n - 1]], ring[n - 1]);
      double n0[3], n1[3], l;
      LmAMeshFaceNormal(M, f0 / 4, f0 % 4, n0);
      LmAMeshFaceNormal(M, f1 / 4, f1 % 4, n1);
      for (int k = 0; k < 3; k++) nrm[k] = n0[k] / LmNorm3(n0) + n1[k] / LmNorm3(n1);
      l = LmNorm3(nrm);
      for (int k = 0; k < 3; k++) nrm[k] /= l;
      for (int j = 0; j < 3; j++) {
        double p = LmDot3(dir[j], nrm);
        for (int k = 0; k < 3; k++) dir[j][k] -= p * nrm[k];
      }
    }
    for (int it = 0; it < 16 && step > 0.05; it++) {
      double    xc[3], cand[3] = {0, 0, 0}, q;
      PetscBool improved = PETSC_FALSE;
      for (int j = 0; j < 3; j++)
        for (int sg = -1; sg <= 1; sg += 2) {
          for (int k = 0; k < 3; k++) xc[k] = xb[k] + sg * step * dir[j][k];
          if (open) PetscCall(LmAMeshProject(M, tag, xc));
          PetscCall(children_quality(M, sh, nn, m, xc, open, &q));
          if (q > best * 1.001 + 1e-12) best = q, improved = PETSC_TRUE, cand[0] = xc[0], cand[1] = xc[1], cand[2] = xc[2];
        }
      if (improved)
        for (int k = 0; k < 3; k++) xb[k] = cand[k];
      else step *= 0.5;
    }
    if (!(best > newmin)) /* keep the midpoint */
      for (int k = 0; k < 3; k++) xb[k] = x0[k];
    PetscCall(children_quality(M, sh, nn, m, xb, open, &newmin));
    for (int k = 0; k < 3; k++) M->xyz[3 * m + k] = xb[k];
    if (M->mfn) PetscCall(M->mfn(M->mctx, xb, &M->met[6 * m]));
  }
  if (newmin <= 0) {
    PetscCall(PetscInfo(NULL, "split (%d,%d) length %g%s: a new tet is not positive\n", (int)a, (int)b, lab, open ? " (boundary)" : ""));
    goto reject;
  }
  /* the children's qualities are in M->tq (children_quality at the chosen point); a much too long edge
     is split whenever valid (its tets are poor anyway); otherwise the worst quality may not fall below
     min(floor, worst of the shell) */
  if (lab < 2.0 * M->lmax && newmin < (M->relax ? 0.5 * oldmin : PetscMin(M->qfloor, oldmin))) {
    PetscCall(PetscInfo(NULL, "split (%d,%d) length %g%s: quality %g, shell %g\n", (int)a, (int)b, lab, open ? " (boundary)" : "", newmin, oldmin));
    goto reject;
  }
  if (newmin < 1e-3 || (M->strict && !(newmin > oldmin * 1.001 + 1e-9))) goto reject;
  PetscCall(split_commit(M, n, sh, a, b, &ok));
  if (!ok) PetscCall(LmAMeshReplace(M, n, sh, nn, M->tv, M->th, M->tr, M->tq, &ok));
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
