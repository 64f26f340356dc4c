/* Wall vertex normals by a local quadric fit: in the frame (t1, t2, n0) of a first normal n0 at vertex v, the
 * wall vertices of the two-ring of v are fitted in the least-squares sense by the height function
 *     z = d1 x + d2 y + a x^2 + b x y + c y^2      (through v itself),
 * and the normal is (n0 - d1 t1 - d2 t2) / |.|.  The linear coefficients of the quadratic fit are O(h^2) accurate
 * on any smooth surface whatever the triangulation, whereas the angle-weighted mean of the face normals
 * (Thuermer and Wuethrich 1998) is only O(h) accurate on irregular meshes (Meek and Walton 2000, "On surface
 * normal and Gaussian curvature approximations given data sampled from a smooth surface", CAGD 17; Goldfeather
 * and Interrante 2004, ACM TOG 23).  Used by curved_wall.c, where the mid-edge nodes are placed from the vertex
 * normals: a normal error eps moves a mid-edge node by ~ h eps / 4, and a wall bump of amplitude delta over a
 * length h changes the WSS by ~ 2 pi delta / h.  A vertex keeps n0 when the fit is ill-posed (fewer than 8 ring
 * vertices, a near-singular normal matrix) or turns the normal by more than 0.35 rad (a ridge or a corner). */
#include "nsimpl.h"

/* Gaussian elimination with partial pivoting on the 5x5 system A x = b; returns 0 when singular */
static int solve5(double A[5][5], double b[5], double x[5])
{
  double scale = 0;
  for (int i = 0; i < 5; i++) scale = PetscMax(scale, PetscAbsReal(A[i][i]));
  for (int k = 0; k < 5; k++) {
    int p = k;
    for (int i = k + 1; i < 5; i++)
      if (PetscAbsReal(A[i][k]) > PetscAbsReal(A[p][k])) p = i;
    if (PetscAbsReal(A[p][k]) <= 1e-10 * scale) return 0;
    for (int j = 0; j < 5; j++) {
      double t = A[k][j];
      A[k][j]  = A[p][j];
      A[p][j]  = t;
    }
    {
      double t = b[k];
      b[k]     = b[p];
      b[p]     = t;
    }
    for (int i = k + 1; i < 5; i++) {
      const double f = A[i][k] / A[k][k];
      for (int j = k; j < 5; j++) A[i][j] -= f * A[k][j];
      b[i] -= f * b[k];
    }
  }
  for (int k = 4; k >= 0; k--) {
    double s = b[k];
    for (int j = k + 1; j < 5; j++) s -= A[k][j] * x[j];
    x[k] = s / A[k][k];
  }
  return 1;
}

PetscErrorCode LmP2MeshWallNormalsQuadric(const LmP2Mesh *m, double *vn, LmInt *nrefined)
{
  LmInt *off, *v2f, *stamp, *ring, cnt = 0;
  LmInt  nring;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1((size_t)m->nv + 1, &off));
  for (LmInt b = 0; b < m->nbf; b++)
    if (m->bfkind[b] == 'w')
      for (int k = 0; k < 3; k++) off[m->bf[3 * b + k] + 1]++;
  for (LmInt v = 0; v < m->nv; v++) off[v + 1] += off[v];
  PetscCall(PetscMalloc1((size_t)off[m->nv] + 1, &v2f));
  {
    LmInt *c;
    PetscCall(PetscCalloc1((size_t)m->nv, &c));
    for (LmInt b = 0; b < m->nbf; b++)
      if (m->bfkind[b] == 'w')
        for (int k = 0; k < 3; k++) {
          const LmInt v = m->bf[3 * b + k];
          v2f[off[v] + c[v]++] = b;
        }
    PetscCall(PetscFree(c));
  }
  PetscCall(PetscMalloc1((size_t)m->nv, &stamp));
  for (LmInt v = 0; v < m->nv; v++) stamp[v] = -1;
  PetscCall(PetscMalloc1(4096, &ring));
  for (LmInt v = 0; v < m->nv; v++) {
    const double *n0 = &vn[3 * v], *xv = &m->x[3 * v];
    double        t1[3], t2[3], A[5][5] = {{0}}, rhs[5] = {0}, c[5], h2 = 0, nn[3], len, ang;
    LmInt         first;
    if (off[v + 1] == off[v]) continue;
    /* the one-ring, then the two-ring */
    nring    = 0;
    stamp[v] = v;
    for (LmInt i = off[v]; i < off[v + 1]; i++)
      for (int k = 0; k < 3; k++) {
        const LmInt q = m->bf[3 * v2f[i] + k];
        if (stamp[q] != v && nring < 4096) {
          stamp[q]      = v;
          ring[nring++] = q;
        }
      }
    first = nring;
    for (LmInt r = 0; r < first; r++)
      for (LmInt i = off[ring[r]]; i < off[ring[r] + 1]; i++)
        for (int k = 0; k < 3; k++) {
          const LmInt q = m->bf[3 * v2f[i] + k];
          if (stamp[q] != v && nring < 4096) {
            stamp[q]      = v;
            ring[nring++] = q;
          }
        }
    if (nring < 8) continue;
    /* tangent frame */
    if (PetscAbsReal(n0[0]) < 0.6) {
      const double e[3] = {1, 0, 0};
      LmCross3(n0, e, t1);
    } else {
      const double e[3] = {0, 1, 0};
      LmCross3(n0, e, t1);
    }
    len = LmNorm3(t1);
    for (int d = 0; d < 3; d++) t1[d] /= len;
    LmCross3(n0, t1, t2);
    for (LmInt r = 0; r < first; r++) {
      double d[3];
      LmSub3(&m->x[3 * ring[r]], xv, d);
      h2 += LmDot3(d, d) / first;
    }
    /* least squares in coordinates scaled by the mean one-ring edge length */
    for (LmInt r = 0; r < nring; r++) {
      double       d[3], x, y, z, row[5];
      const double s = 1 / PetscSqrtReal(h2), w = r < first ? 1.0 : 0.5;
      LmSub3(&m->x[3 * ring[r]], xv, d);
      x      = s * LmDot3(d, t1);
      y      = s * LmDot3(d, t2);
      z      = s * LmDot3(d, n0);
      row[0] = x;
      row[1] = y;
      row[2] = x * x;
      row[3] = x * y;
      row[4] = y * y;
      for (int i = 0; i < 5; i++) {
        rhs[i] += w * row[i] * z;
        for (int j = 0; j < 5; j++) A[i][j] += w * row[i] * row[j];
      }
    }
    if (!solve5(A, rhs, c)) continue;
    for (int d = 0; d < 3; d++) nn[d] = n0[d] - c[0] * t1[d] - c[1] * t2[d];
    len = LmNorm3(nn);
    ang = acos(PetscMin(1.0, LmDot3(nn, n0) / len));
    if (ang > 0.35) continue;
    for (int d = 0; d < 3; d++) vn[3 * v + d] = nn[d] / len;
    cnt++;
  }
  PetscCall(PetscFree(ring));
  PetscCall(PetscFree(stamp));
  PetscCall(PetscFree(v2f));
  PetscCall(PetscFree(off));
  if (nrefined) *nrefined = cnt;
  PetscFunctionReturn(0);
}
