/* Edge swap (edge removal) and face swap.
 *
 * Edge removal (Shewchuk, "Two discrete optimization algorithms for the topological improvement of
 * tetrahedral meshes", 2002): the n tets around an interior edge (a,b) with ring r_0..r_{n-1} are
 * replaced by the 2(n-2) tets (r_i,r_j,r_k,b), (r_i,r_k,r_j,a) of a triangulation of the ring; the
 * triangulation maximising the worst metric quality is found by dynamic programming over sub-polygons
 * (Klincsek's algorithm), O(n^3).  n = 3 is the 3-2 swap, n = 4 the 4-4, n = 5 the 5-6 and so on.
 * A boundary edge between two coplanar-enough triangles of one tag has an open shell r_0..r_n; the
 * same triangulation of the closed polygon r_0..r_n flips the boundary edge (a,b) to (r_0,r_n).
 * Face swap 2-3: two tets (a,b,c,d), (a,b,c,e) across an interior face become three around (d,e).
 * A swap is accepted only when every new tet is positive and the worst quality strictly improves. */
#include "adaptimpl.h"

#define MAXP 10

PetscErrorCode LmAdaptSwapEdge(LmAMesh *M, LmInt t, LmInt a, LmInt b, double qtarget, PetscBool *done)
{
  LmInt     n, sh[64], ring[66], m, nn = 0, tag = -1, stack[2 * MAXP], ns = 0;
  PetscBool open, ok;
  double    oldmin = 1e300, best[MAXP][MAXP], thr;
  int       arg[MAXP][MAXP];

  PetscFunctionBegin;
  *done = PETSC_FALSE;
  PetscCall(LmAMeshShell(M, t, a, b, &n, sh, ring, &open));
  if (n <= 0) PetscFunctionReturn(0);
  m = open ? n + 1 : n;
  if (m < 3 || m > 7) PetscFunctionReturn(0);
  for (LmInt i = 0; i < n; i++) {
    LmInt *c = &M->tet[8 * sh[i]];
    if (M->region[sh[i]] != M->region[sh[0]]) PetscFunctionReturn(0);
    for (int f = 0; f < 4; f++)
      if (c[f] != a && c[f] != b && M->tet[8 * sh[i] + 4 + f] >= 0 && M->ftag[4 * sh[i] + f]) PetscFunctionReturn(0);
    oldmin = PetscMin(oldmin, M->qual[sh[i]]);
  }
  if (oldmin >= qtarget) PetscFunctionReturn(0);
  if (open) {
    LmInt  f0 = 4 * sh[0] + LmALocal(&M->tet[8 * sh[0]], ring[1]);
    LmInt  f1 = 4 * sh[n - 1] + LmALocal(&M->tet[8 * sh[n - 1]], ring[n - 1]);
    double n0[3], n1[3];
    if (M->ftag[f0] != M->ftag[f1] || M->ftag[f0] == LM_AFACE_FROZEN) PetscFunctionReturn(0);
    if ((M->vflag[a] & M->vflag[b] & (LM_AV_RIDGE | LM_AV_CORNER)) && LmAMeshIsRidge(M, f0, f1)) PetscFunctionReturn(0);
    LmAMeshFaceNormal(M, f0 / 4, f0 % 4, n0);
    LmAMeshFaceNormal(M, f1 / 4, f1 % 4, n1);
    if (LmDot3(n0, n1) < M->cos_bdy * LmNorm3(n0) * LmNorm3(n1)) {
      /* the flip turns the triangles by more than the bound: allowed when both new boundary triangles
         (r_0,b,r_n), (r_0,r_n,a) fit the true surface (LmAMeshBdyTurnOK) */
      double    nm[3];
      PetscBool ok1, ok2;
      if (!M->nfn) PetscFunctionReturn(0);
      for (int k = 0; k < 3; k++) nm[k] = n0[k] / LmNorm3(n0) + n1[k] / LmNorm3(n1);
      PetscCall(LmAMeshBdyTurnOK(M, M->ftag[f0], nm, &M->xyz[3 * ring[0]], &M->xyz[3 * b], &M->xyz[3 * ring[n]], &ok1));
      PetscCall(LmAMeshBdyTurnOK(M, M->ftag[f0], nm, &M->xyz[3 * ring[0]], &M->xyz[3 * ring[n]], &M->xyz[3 * a], &ok2));
      if (!ok1 || !ok2) PetscFunctionReturn(0);
    }
    tag = M->ftag[f0];
  }
  /* Klincsek's dynamic programme with the triangle qualities evaluated lazily: a triangle (i,k,j) is
     only measured when both sub-polygons beat the best so far and the acceptance threshold (a
     triangulation not above the threshold is useless) */
  thr = oldmin * 1.001 + 1e-9;
  for (int i = 0; i + 1 < m; i++) best[i][i + 1] = 1e300;
  for (int len = 2; len < m; len++)
    for (int i = 0; i + len < m; i++) {
      int j = i + len;
      best[i][j] = -1;
      arg[i][j]  = -1;
      for (int k = i + 1; k < j; k++) {
        double v = PetscMin(best[i][k], best[k][j]), q;
        LmInt  t1[4] = {ring[i], ring[k], ring[j], b}, t2[4] = {ring[i], ring[j], ring[k], a};
        if (!(v > best[i][j] && v > thr)) continue;
        /* the qualities first (a tet that is not positive has a ratio <= 0 < thr), the robust
           orientations only for the two tets of a triangle that would be taken */
        q = LmAMeshTetQuality(M, t1);
        if (!(q > best[i][j] && q > thr)) continue;
        q = PetscMin(q, LmAMeshTetQuality(M, t2));
        v = PetscMin(v, q);
        if (!(v > best[i][j] && v > thr)) continue;
        if (LmAMeshOrient(M, t1) <= 0 || LmAMeshOrient(M, t2) <= 0) continue;
        best[i][j] = v, arg[i][j] = k;
      }
    }
  if (!(best[0][m - 1] > thr) || arg[0][m - 1] < 0) PetscFunctionReturn(0);
  /* triangles of the optimal triangulation */
  stack[ns++] = 0, stack[ns++] = m - 1;
  while (ns) {
    int j = stack[--ns], i = stack[--ns], k;
    if (j - i < 2) continue;
    k = arg[i][j];
    for (int h = 0; h < 2; h++) {
      LmInt *nv = &M->tv[4 * nn], *hi = &M->th[4 * nn];
      if (h == 0) nv[0] = ring[i], nv[1] = ring[k], nv[2] = ring[j], nv[3] = b;
      else nv[0] = ring[i], nv[1] = ring[j], nv[2] = ring[k], nv[3] = a;
      for (int f = 0; f < 4; f++) hi[f] = -1;
      if (open && i == 0 && j == m - 1) hi[LmALocal(nv, ring[k])] = tag; /* the new boundary triangle */
      M->tq[nn] = LmAMeshTetQuality(M, nv);
      M->tr[nn] = M->region[sh[0]];
      nn++;
    }
    stack[ns++] = i, stack[ns++] = k;
    stack[ns++] = k, stack[ns++] = j;
  }
  PetscCall(LmAMeshReplace(M, n, sh, nn, M->tv, M->th, M->tr, M->tq, &ok));
  if (!ok) {
    M->rep->nrejected++;
    PetscFunctionReturn(0);
  }
  if (n == 3 && !open) M->rep->nswap32++;
  else M->rep->nswapedge++;
  *done = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode LmAdaptSwapFace(LmAMesh *M, LmInt t, int f, PetscBool *done)
{
  LmInt     nb = M->tet[8 * t + 4 + f], u, e, old[2], nn = 0;
  PetscBool ok;
  double    oldmin, newmin = 1e300;

  PetscFunctionBegin;
  *done = PETSC_FALSE;
  if (nb < 0 || M->ftag[4 * t + f]) PetscFunctionReturn(0);
  u = nb >> 2;
  if (M->region[u] != M->region[t]) PetscFunctionReturn(0);
  e      = M->tet[8 * u + (nb & 3)];
  oldmin = PetscMin(M->qual[t], M->qual[u]);
  for (int p = 0; p < 4; p++) {
    LmInt *nv = &M->tv[4 * nn], *hi = &M->th[4 * nn];
    if (p == f) continue;
    for (int k = 0; k < 4; k++) nv[k] = M->tet[8 * t + k], hi[k] = -1;
    nv[p] = e;
    if (LmAMeshOrient(M, nv) <= 0) PetscFunctionReturn(0);
    M->tq[nn] = LmAMeshTetQuality(M, nv);
    M->tr[nn] = M->region[t];
    newmin    = PetscMin(newmin, M->tq[nn]);
    nn++;
  }
  if (!(newmin > oldmin * 1.001 + 1e-9)) PetscFunctionReturn(0);
  old[0] = t, old[1] = u;
  PetscCall(LmAMeshReplace(M, 2, old, nn, M->tv, M->th, M->tr, M->tq, &ok));
  if (!ok) {
    M->rep->nrejected++;
    PetscFunctionReturn(0);
  }
  M->rep->nswap23++;
  *done = PETSC_TRUE;
  PetscFunctionReturn(0);
}
