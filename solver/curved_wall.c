/* Curved (isoparametric P2) wall: the mid-edge node of every wall edge is moved from the chord midpoint onto a
 * smooth surface through the edge's end points, the midpoint of the cubic Hermite curve whose end tangents are the
 * chord projected on the tangent planes of the end vertices (vertex normals: angle-weighted means of the wall face
 * normals, Thuermer and Wuethrich 1998), scaled to the arc length |c| theta / (2 sin(theta/2)) of the circle
 * through the end points with those normals:   m = (a + b)/2 + (T_a - T_b)/8.
 * On a circle this is exact to 0.2 % of the sagitta at 17 degrees between the end normals (error O(h^4)).
 * A wall edge on the rim of a cap (inlet/outlet) moves in the cap's plane only, so caps stay planar.
 * Interior mid-edge nodes stay at the chord midpoints (the element map is the P2 blend of its curved edges; carrying
 * the curving into the layer cells was tried and made the vertex WSS worse, 2.9 % vs 1.0 % max on a coarse pipe).
 * A tetrahedron whose map would fold (min over its 14 quadrature points and 10 nodes of det J / det J_affine below
 * 0.2, possible in thin layer cells on a wall curved towards the fluid) has its wall edges straightened in halves
 * until it is valid. */
#include "nsimpl.h"

static void outward_normal(const LmP2Mesh *m, LmInt b, double nr[3])
{
  const double *A = &m->x[3 * m->bf[3 * b]], *B = &m->x[3 * m->bf[3 * b + 1]], *C = &m->x[3 * m->bf[3 * b + 2]];
  const double  sgn = LmNSFaceOrientation(m, b);
  double        e1[3], e2[3];
  LmSub3(B, A, e1);
  LmSub3(C, A, e2);
  LmCross3(e1, e2, nr);
  for (int k = 0; k < 3; k++) nr[k] *= sgn;
}

/* min of det J / det J_affine over the quadrature points and nodes of tet t */
static double tet_ratio(const LmP2Mesh *m, LmInt t)
{
  double X[10][3], X4[4][3], g[4][3], det0, r = PETSC_MAX_REAL;
  LmP2MeshTetX(m, t, X);
  for (int k = 0; k < 4; k++)
    for (int d = 0; d < 3; d++) X4[k][d] = X[k][d];
  det0 = LmTetGeometry(X4, g);
  for (int q = 0; q < LM_TET_NQ + 10; q++) {
    double L[4] = {0, 0, 0, 0};
    if (q < LM_TET_NQ)
      for (int k = 0; k < 4; k++) L[k] = LmTetQ14[q][k];
    else if (q < LM_TET_NQ + 4) L[q - LM_TET_NQ] = 1;
    else {
      L[LmTetEdge[q - LM_TET_NQ - 4][0]] = 0.5;
      L[LmTetEdge[q - LM_TET_NQ - 4][1]] = 0.5;
    }
    r = PetscMin(r, LmP2IsoGeometry(X, L, g) / det0);
  }
  return r;
}

PetscErrorCode LmP2MeshCurveWall(LmP2Mesh *m, LmInt *nmoved, LmInt *nstraightened)
{
  double *vn, *disp, *scale;
  char   *onwall;
  LmInt   nmv = 0, nstr = 0;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1(3 * (size_t)m->nv, &vn));
  PetscCall(PetscCalloc1(3 * (size_t)m->ne, &disp));
  PetscCall(PetscCalloc1((size_t)m->ne, &scale));
  PetscCall(PetscCalloc1((size_t)m->ne, &onwall));
  if (!m->curved) PetscCall(PetscCalloc1((size_t)m->ntet, &m->curved));
  /* angle-weighted vertex normals of the wall */
  for (LmInt b = 0; b < m->nbf; b++) {
    double nr[3], nn;
    if (m->bfkind[b] != 'w') continue;
    outward_normal(m, b, nr);
    nn = LmNorm3(nr);
    for (int k = 0; k < 3; k++) {
      const double *P = &m->x[3 * m->bf[3 * b + k]], *Q = &m->x[3 * m->bf[3 * b + (k + 1) % 3]], *S = &m->x[3 * m->bf[3 * b + (k + 2) % 3]];
      double        u[3], w[3], c, ang;
      LmSub3(Q, P, u);
      LmSub3(S, P, w);
      c   = LmDot3(u, w) / (LmNorm3(u) * LmNorm3(w));
      ang = acos(PetscMax(-1.0, PetscMin(1.0, c)));
      for (int d = 0; d < 3; d++) vn[3 * m->bf[3 * b + k] + d] += ang * nr[d] / nn;
    }
    for (int k = 0; k < 3; k++) onwall[m->bfe[3 * b + k]] = 1;
  }
  for (LmInt v = 0; v < m->nv; v++) {
    double nn = LmNorm3(&vn[3 * v]);
    if (nn > 0)
      for (int d = 0; d < 3; d++) vn[3 * v + d] /= nn;
  }
  {
    LmInt nref;
    PetscCall(LmP2MeshWallNormalsQuadric(m, vn, &nref));
    PetscCall(PetscInfo(NULL, "curved wall: %d vertex normals from quadric fits\n", (int)nref));
  }
  /* Hermite midpoints */
  for (LmInt e = 0; e < m->ne; e++) {
    const LmInt   a = m->ev[2 * e], b = m->ev[2 * e + 1];
    const double *na = &vn[3 * a], *nb = &vn[3 * b];
    double        c[3], ta[3], tb[3], lc, th, larc, la, lb;
    if (!onwall[e]) continue;
    LmSub3(&m->x[3 * b], &m->x[3 * a], c);
    lc = LmNorm3(c);
    th = acos(PetscMax(-1.0, PetscMin(1.0, LmDot3(na, nb))));
    larc = th > 1e-8 ? lc * th / (2 * sin(th / 2)) : lc;
    for (int d = 0; d < 3; d++) {
      ta[d] = c[d] - LmDot3(c, na) * na[d];
      tb[d] = c[d] - LmDot3(c, nb) * nb[d];
    }
    la = LmNorm3(ta);
    lb = LmNorm3(tb);
    if (la < 0.5 * lc || lb < 0.5 * lc || th > 1.0) continue; /* normals too far from the edge: a sharp feature, keep straight */
    for (int d = 0; d < 3; d++) disp[3 * e + d] = (larc * ta[d] / la - larc * tb[d] / lb) / 8;
    scale[e] = 1;
  }
  /* rim edges stay in the planes of the caps */
  for (LmInt b = 0; b < m->nbf; b++) {
    double nr[3], nn;
    if (m->bfkind[b] == 'w') continue;
    outward_normal(m, b, nr);
    nn = LmNorm3(nr);
    for (int k = 0; k < 3; k++) {
      const LmInt e = m->bfe[3 * b + k];
      double      dn;
      if (scale[e] <= 0) continue;
      dn = LmDot3(&disp[3 * e], nr) / (nn * nn);
      for (int d = 0; d < 3; d++) disp[3 * e + d] -= dn * nr[d];
    }
  }
  for (LmInt e = 0; e < m->ne; e++)
    if (scale[e] > 0) {
      nmv++;
      for (int d = 0; d < 3; d++) m->x[3 * (m->nv + e) + d] += disp[3 * e + d];
      for (LmInt k = m->n2t_off[m->nv + e]; k < m->n2t_off[m->nv + e + 1]; k++) m->curved[m->n2t[k]] = 1;
    }
  /* validity: straighten the wall edges of folded elements in halves */
  for (int pass = 0; pass < 8; pass++) {
    LmInt bad = 0;
    for (LmInt t = 0; t < m->ntet; t++) {
      if (!m->curved[t] || tet_ratio(m, t) >= 0.2) continue;
      bad++;
      for (int k = 0; k < 6; k++) {
        const LmInt e = m->te[6 * t + k];
        if (scale[e] <= 0) continue;
        const double s = pass == 7 ? 0 : 0.5 * scale[e];
        for (int d = 0; d < 3; d++) m->x[3 * (m->nv + e) + d] += (s - scale[e]) * disp[3 * e + d];
        if (s == 0) nstr++;
        scale[e] = s;
      }
    }
    PetscCall(PetscInfo(NULL, "curved wall: pass %d, %d elements with det J ratio < 0.2\n", pass, (int)bad));
    if (!bad) break;
  }
  PetscCall(PetscFree(vn));
  PetscCall(PetscFree(disp));
  PetscCall(PetscFree(scale));
  PetscCall(PetscFree(onwall));
  if (nmoved) *nmoved = nmv;
  if (nstraightened) *nstraightened = nstr;
  PetscFunctionReturn(0);
}
