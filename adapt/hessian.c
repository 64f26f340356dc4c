/* Hessian recovery of a P1 field by double L2-projection (Clement interpolation) of gradients:
 * the constant gradient of each tet is averaged over each vertex's ball with volume weights (the
 * lumped L2 projection of a P0 field onto P1), and the same is applied to each component of the
 * recovered gradient; the result is symmetrised.  On a mesh whose vertex balls are point-symmetric
 * (structured interior) this is exact for quadratics and second-order accurate on smooth fields
 * (Zienkiewicz & Zhu 1992; Vallet, Manole, Dompierre, Dufour & Guibault, "Numerical comparison of
 * some Hessian recovery techniques", IJNME 2007).  Boundary vertices, whose balls are one-sided,
 * take the value of the interior neighbour ball average (extrapolation of order zero), the usual
 * remedy for the boundary layer of recovery errors. */
#include "adaptimpl.h"

static void tet_grad(LmVolume v, LmInt t, const double *f, LmInt stride, double g[3], double *vol)
{
  const LmInt  *c = &v->tet[4 * t];
  const double *x0 = &v->xyz[3 * c[0]], *x1 = &v->xyz[3 * c[1]], *x2 = &v->xyz[3 * c[2]], *x3 = &v->xyz[3 * c[3]];
  double        e1[3], e2[3], e3[3], n1[3], n2[3], n3[3], d, df1, df2, df3;
  LmSub3(x1, x0, e1);
  LmSub3(x2, x0, e2);
  LmSub3(x3, x0, e3);
  LmCross3(e2, e3, n1);
  LmCross3(e3, e1, n2);
  LmCross3(e1, e2, n3);
  d   = LmDot3(e1, n1);
  df1 = f[stride * c[1]] - f[stride * c[0]];
  df2 = f[stride * c[2]] - f[stride * c[0]];
  df3 = f[stride * c[3]] - f[stride * c[0]];
  for (int k = 0; k < 3; k++) g[k] = (df1 * n1[k] + df2 * n2[k] + df3 * n3[k]) / d;
  *vol = d / 6.0;
}

/* project the gradients of the ncomp fields f[ncomp*i + k] to the vertices: g[3*(ncomp*i+k) + j] */
static PetscErrorCode clement(LmVolume v, LmInt ncomp, const double *f, double *g)
{
  double *w;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1((size_t)v->np + 1, &w));
  PetscCall(PetscArrayzero(g, 3 * (size_t)ncomp * v->np));
  for (LmInt t = 0; t < v->ntet; t++) {
    double vol = 0;
    for (LmInt k = 0; k < ncomp; k++) {
      double gr[3];
      tet_grad(v, t, f + k, ncomp, gr, &vol);
      vol = PetscAbsReal(vol);
      for (int j = 0; j < 4; j++)
        for (int d = 0; d < 3; d++) g[3 * (ncomp * v->tet[4 * t + j] + k) + d] += vol * gr[d];
    }
    for (int j = 0; j < 4; j++) w[v->tet[4 * t + j]] += vol;
  }
  for (LmInt i = 0; i < v->np; i++)
    if (w[i] > 0)
      for (LmInt k = 0; k < 3 * ncomp; k++) g[3 * ncomp * i + k] /= w[i];
  PetscCall(PetscFree(w));
  PetscFunctionReturn(0);
}

PetscErrorCode LmRecoverGradient(LmVolume v, const double *f, double *g)
{
  PetscFunctionBegin;
  PetscCall(clement(v, 1, f, g));
  PetscFunctionReturn(0);
}

PetscErrorCode LmRecoverHessian(LmVolume v, const double *f, double *hess)
{
  double   *g, *H, *acc, *cnt;
  PetscBool *bdy;

  PetscFunctionBegin;
  PetscCall(PetscMalloc2(3 * (size_t)v->np + 3, &g, 9 * (size_t)v->np + 9, &H));
  PetscCall(clement(v, 1, f, g));
  PetscCall(clement(v, 3, g, H)); /* H[9i + 3k + j] = d/dx_j of g_k */
  for (LmInt i = 0; i < v->np; i++) {
    double *h = &H[9 * i], *o = &hess[6 * i];
    o[0] = h[0];
    o[1] = 0.5 * (h[1] + h[3]);
    o[2] = h[4];
    o[3] = 0.5 * (h[2] + h[6]);
    o[4] = 0.5 * (h[5] + h[7]);
    o[5] = h[8];
  }
  /* boundary vertices: mean of the Hessians of their interior neighbours (if any) */
  PetscCall(PetscCalloc1((size_t)v->np + 1, &bdy));
  for (LmInt b = 0; b < 3 * v->nbtri; b++) bdy[v->btri[b]] = PETSC_TRUE;
  PetscCall(PetscCalloc2(6 * (size_t)v->np + 6, &acc, (size_t)v->np + 1, &cnt));
  for (LmInt t = 0; t < v->ntet; t++)
    for (int a = 0; a < 4; a++) {
      LmInt p = v->tet[4 * t + a];
      if (!bdy[p]) continue;
      for (int b = 0; b < 4; b++) {
        LmInt q = v->tet[4 * t + b];
        if (bdy[q]) continue;
        for (int k = 0; k < 6; k++) acc[6 * p + k] += hess[6 * q + k];
        cnt[p] += 1;
      }
    }
  for (LmInt i = 0; i < v->np; i++)
    if (bdy[i] && cnt[i] > 0)
      for (int k = 0; k < 6; k++) hess[6 * i + k] = acc[6 * i + k] / cnt[i];
  PetscCall(PetscFree2(acc, cnt));
  PetscCall(PetscFree(bdy));
  PetscCall(PetscFree2(g, H));
  PetscFunctionReturn(0);
}

/* the same double Clement projection on the boundary triangles of the given tags: gradients in each
   triangle's plane, area-weighted to the vertices and projected onto the vertex tangent plane (normal:
   the area-weighted mean of the triangle normals), twice */
static PetscBool tag_in(LmInt tag, LmInt ntags, const LmInt tags[])
{
  for (LmInt k = 0; k < ntags; k++)
    if (tags[k] == tag) return PETSC_TRUE;
  return PETSC_FALSE;
}

/* gradients (3 per component) of ncomp P1 fields over the chosen triangles, to the vertices */
static PetscErrorCode surf_clement(LmVolume v, LmInt ntags, const LmInt tags[], const double *nrm, LmInt ncomp, const double *f, double *g)
{
  double *w;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1((size_t)v->np + 1, &w));
  PetscCall(PetscArrayzero(g, 3 * (size_t)ncomp * v->np));
  for (LmInt b = 0; b < v->nbtri; b++) {
    const LmInt  *c = &v->btri[3 * b];
    const double *p[3] = {&v->xyz[3 * c[0]], &v->xyz[3 * c[1]], &v->xyz[3 * c[2]]};
    double        e1[3], e2[3], n[3], a2, gl[3][3];
    if (!tag_in(v->btri_tag[b], ntags, tags)) continue;
    LmSub3(p[1], p[0], e1);
    LmSub3(p[2], p[0], e2);
    LmCross3(e1, e2, n);
    a2 = LmNorm3(n);
    if (!(a2 > 0)) continue;
    for (int k = 0; k < 3; k++) n[k] /= a2;
    for (int i = 0; i < 3; i++) { /* grad lambda_i = n x (edge opposite i, counter-clockwise) / 2A */
      double e[3];
      LmSub3(p[(i + 2) % 3], p[(i + 1) % 3], e);
      LmCross3(n, e, gl[i]);
      for (int k = 0; k < 3; k++) gl[i][k] /= a2;
    }
    for (LmInt k = 0; k < ncomp; k++) {
      double gr[3] = {0, 0, 0};
      for (int i = 0; i < 3; i++)
        for (int d = 0; d < 3; d++) gr[d] += f[ncomp * c[i] + k] * gl[i][d];
      for (int j = 0; j < 3; j++)
        for (int d = 0; d < 3; d++) g[3 * (ncomp * c[j] + k) + d] += 0.5 * a2 * gr[d];
    }
    for (int j = 0; j < 3; j++) w[c[j]] += 0.5 * a2;
  }
  for (LmInt i = 0; i < v->np; i++)
    if (w[i] > 0)
      for (LmInt k = 0; k < ncomp; k++) {
        double *gk = &g[3 * (ncomp * i + k)], d = LmDot3(gk, &nrm[3 * i]);
        for (int j = 0; j < 3; j++) gk[j] = gk[j] / w[i] - d / w[i] * nrm[3 * i + j];
      }
  PetscCall(PetscFree(w));
  PetscFunctionReturn(0);
}

PetscErrorCode LmRecoverSurfaceHessian(LmVolume v, LmInt ntags, const LmInt tags[], const double *f, double *hess, double *nrm)
{
  double *g, *H;

  PetscFunctionBegin;
  PetscCall(PetscArrayzero(nrm, 3 * (size_t)v->np));
  PetscCall(PetscArrayzero(hess, 6 * (size_t)v->np));
  for (LmInt b = 0; b < v->nbtri; b++) {
    const LmInt *c = &v->btri[3 * b];
    double       e1[3], e2[3], n[3];
    if (!tag_in(v->btri_tag[b], ntags, tags)) continue;
    LmSub3(&v->xyz[3 * c[1]], &v->xyz[3 * c[0]], e1);
    LmSub3(&v->xyz[3 * c[2]], &v->xyz[3 * c[0]], e2);
    LmCross3(e1, e2, n);
    for (int j = 0; j < 3; j++)
      for (int k = 0; k < 3; k++) nrm[3 * c[j] + k] += n[k];
  }
  for (LmInt i = 0; i < v->np; i++) {
    double l = LmNorm3(&nrm[3 * i]);
    if (l > 0)
      for (int k = 0; k < 3; k++) nrm[3 * i + k] /= l;
  }
  PetscCall(PetscMalloc2(3 * (size_t)v->np + 3, &g, 9 * (size_t)v->np + 9, &H));
  PetscCall(surf_clement(v, ntags, tags, nrm, 1, f, g));
  PetscCall(surf_clement(v, ntags, tags, nrm, 3, g, H)); /* H[9i + 3k + j] = d/dx_j of g_k, tangential */
  for (LmInt i = 0; i < v->np; i++) {
    double *h = &H[9 * i], *o = &hess[6 * i], s[3][3], ps[3][3], P[3][3];
    if (LmNorm3(&nrm[3 * i]) == 0) continue;
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) {
        s[a][b] = 0.5 * (h[3 * a + b] + h[3 * b + a]);
        P[a][b] = (a == b) - nrm[3 * i + a] * nrm[3 * i + b];
      }
    for (int a = 0; a < 3; a++) /* P s P: the tangential part */
      for (int b = 0; b < 3; b++) {
        ps[a][b] = 0;
        for (int c = 0; c < 3; c++)
          for (int d = 0; d < 3; d++) ps[a][b] += P[a][c] * s[c][d] * P[d][b];
      }
    o[0] = ps[0][0], o[1] = ps[0][1], o[2] = ps[1][1], o[3] = ps[0][2], o[4] = ps[1][2], o[5] = ps[2][2];
  }
  PetscCall(PetscFree2(g, H));
  PetscFunctionReturn(0);
}
