/* Map back from the parameter plane onto the surface: point location in the patch's parameter-plane
 * triangulation through a uniform bucket grid, then the barycentric coordinates of the containing
 * triangle applied to its 3D vertices (the piecewise-linear inverse of the discrete map, eq. 4). */
#include "remeshimpl.h"
#include <math.h>

PetscErrorCode LmMapBackCreate(const LmPatch *p, const double *uv, LmMapBack *m)
{
  double bb[4] = {PETSC_MAX_REAL, PETSC_MAX_REAL, -PETSC_MAX_REAL, -PETSC_MAX_REAL};
  LmInt  ncell, *fill;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(m, sizeof(*m)));
  m->patch = p;
  m->uv    = uv;
  for (LmInt v = 0; v < p->nv; v++) {
    bb[0] = PetscMin(bb[0], uv[2 * v]);
    bb[1] = PetscMin(bb[1], uv[2 * v + 1]);
    bb[2] = PetscMax(bb[2], uv[2 * v]);
    bb[3] = PetscMax(bb[3], uv[2 * v + 1]);
  }
  double w = PetscMax(bb[2] - bb[0], 1e-300), h = PetscMax(bb[3] - bb[1], 1e-300);
  double cells = PetscMax(1.0, (double)p->ntri);
  m->nx = (LmInt)PetscMax(1, PetscMin(4096, ceil(sqrt(cells * w / h))));
  m->ny = (LmInt)PetscMax(1, PetscMin(4096, ceil(cells / m->nx)));
  m->x0 = bb[0];
  m->y0 = bb[1];
  m->dx = w / m->nx;
  m->dy = h / m->ny;
  ncell = m->nx * m->ny;
  PetscCall(PetscCalloc1((size_t)ncell + 1, &m->cstart));
  for (int pass = 0; pass < 2; pass++) {
    for (LmInt t = 0; t < p->ntri; t++) {
      const LmInt *tv = p->tri + 3 * t;
      double       lo[2] = {PETSC_MAX_REAL, PETSC_MAX_REAL}, hi[2] = {-PETSC_MAX_REAL, -PETSC_MAX_REAL};
      for (int k = 0; k < 3; k++)
        for (int c = 0; c < 2; c++) {
          lo[c] = PetscMin(lo[c], uv[2 * tv[k] + c]);
          hi[c] = PetscMax(hi[c], uv[2 * tv[k] + c]);
        }
      LmInt i0 = (LmInt)PetscClipInterval(floor((lo[0] - m->x0) / m->dx), 0, m->nx - 1), i1 = (LmInt)PetscClipInterval(floor((hi[0] - m->x0) / m->dx), 0, m->nx - 1);
      LmInt j0 = (LmInt)PetscClipInterval(floor((lo[1] - m->y0) / m->dy), 0, m->ny - 1), j1 = (LmInt)PetscClipInterval(floor((hi[1] - m->y0) / m->dy), 0, m->ny - 1);
      for (LmInt j = j0; j <= j1; j++)
        for (LmInt i = i0; i <= i1; i++) {
          if (pass == 0) m->cstart[j * m->nx + i + 1]++;
          else m->ctri[fill[j * m->nx + i]++] = t;
        }
    }
    if (pass == 0) {
      for (LmInt c = 0; c < ncell; c++) m->cstart[c + 1] += m->cstart[c];
      PetscCall(PetscMalloc1((size_t)m->cstart[ncell] + 1, &m->ctri));
      PetscCall(PetscMalloc1((size_t)ncell + 1, &fill));
      PetscCall(PetscArraycpy(fill, m->cstart, ncell));
    }
  }
  PetscCall(PetscFree(fill));
  PetscFunctionReturn(0);
}

PetscErrorCode LmMapBackFree(LmMapBack *m)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(m->cstart));
  PetscCall(PetscFree(m->ctri));
  PetscFunctionReturn(0);
}

static void bary2(const double *a, const double *b, const double *c, const double *q, double l[3])
{
  double det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
  if (!(PetscAbsReal(det) > 0)) {
    l[0] = l[1] = l[2] = -1;
    return;
  }
  l[1] = ((q[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (q[1] - a[1])) / det;
  l[2] = ((b[0] - a[0]) * (q[1] - a[1]) - (q[0] - a[0]) * (b[1] - a[1])) / det;
  l[0] = 1 - l[1] - l[2];
}

static LmInt locate(const LmMapBack *m, const double q[2], double bl[3])
{
  const LmPatch *p = m->patch;
  LmInt          ci = (LmInt)PetscClipInterval(floor((q[0] - m->x0) / m->dx), 0, m->nx - 1);
  LmInt          cj = (LmInt)PetscClipInterval(floor((q[1] - m->y0) / m->dy), 0, m->ny - 1);
  double         best = -PETSC_MAX_REAL;
  LmInt          bt = 0;

  bl[0] = bl[1] = bl[2] = 1.0 / 3;

  for (LmInt ring = 0; ring < PetscMax(m->nx, m->ny); ring++) {
    for (LmInt j = cj - ring; j <= cj + ring; j++)
      for (LmInt i = ci - ring; i <= ci + ring; i++) {
        if (i < 0 || j < 0 || i >= m->nx || j >= m->ny) continue;
        if (ring > 0 && i > ci - ring && i < ci + ring && j > cj - ring && j < cj + ring) continue;
        LmInt c = j * m->nx + i;
        for (LmInt k = m->cstart[c]; k < m->cstart[c + 1]; k++) {
          LmInt        t  = m->ctri[k];
          const LmInt *tv = p->tri + 3 * t;
          double       l[3];
          bary2(m->uv + 2 * tv[0], m->uv + 2 * tv[1], m->uv + 2 * tv[2], q, l);
          double mn = PetscMin(l[0], PetscMin(l[1], l[2]));
          if (mn > best) {
            best = mn;
            bt   = t;
            bl[0] = l[0], bl[1] = l[1], bl[2] = l[2];
          }
        }
      }
    if (best >= -1e-12 || (ring >= 2 && best > -PETSC_MAX_REAL)) break;
  }
  /* outside every triangle (a chord of a concave boundary): clamp into the nearest one */
  if (best < 0) {
    double s = 0;
    (void)PetscInfo(NULL, "mapback: (%g, %g) outside every parameter-plane triangle by %g (barycentrics clamped)\n", q[0], q[1], best);
    for (int k = 0; k < 3; k++) {
      bl[k] = PetscMax(bl[k], 0);
      s += bl[k];
    }
    for (int k = 0; k < 3; k++) bl[k] = s > 0 ? bl[k] / s : 1.0 / 3;
  }
  return bt;
}

void LmMapBackEval(const LmMapBack *m, const double q[2], double x[3], LmInt *host, double bary[3])
{
  const LmPatch *p = m->patch;
  double         bl[3];
  LmInt          bt = locate(m, q, bl);
  const LmInt   *tv = p->tri + 3 * bt;
  for (int c = 0; c < 3; c++) x[c] = bl[0] * p->xyz[3 * tv[0] + c] + bl[1] * p->xyz[3 * tv[1] + c] + bl[2] * p->xyz[3 * tv[2] + c];
  *host = p->gtri[bt];
  /* barycentrics in the surface triangle's own vertex order */
  for (int k = 0; k < 3; k++) bary[k] = bl[k];
}

void LmMapBackMetric(const LmMapBack *m, const double q[2], double F[4])
{
  const LmPatch *p = m->patch;
  double         bl[3];
  LmInt          bt = locate(m, q, bl);
  const LmInt   *tv = p->tri + 3 * bt;
  const double  *u0 = m->uv + 2 * tv[0], *u1 = m->uv + 2 * tv[1], *u2 = m->uv + 2 * tv[2];
  double         a = u1[0] - u0[0], b = u2[0] - u0[0], c = u1[1] - u0[1], d = u2[1] - u0[1], det = a * d - b * c;
  double         e1[3], e2[3], J[3][2];
  F[0] = 1, F[1] = 0, F[2] = 0, F[3] = 1;
  if (!(PetscAbsReal(det) > 0)) return;
  LmSub3(p->xyz + 3 * tv[1], p->xyz + 3 * tv[0], e1);
  LmSub3(p->xyz + 3 * tv[2], p->xyz + 3 * tv[0], e2);
  /* J = [e1 e2] [a b; c d]^-1 */
  for (int i = 0; i < 3; i++) {
    J[i][0] = (e1[i] * d - e2[i] * c) / det;
    J[i][1] = (-e1[i] * b + e2[i] * a) / det;
  }
  double g11 = 0, g12 = 0, g22 = 0;
  for (int i = 0; i < 3; i++) {
    g11 += J[i][0] * J[i][0];
    g12 += J[i][0] * J[i][1];
    g22 += J[i][1] * J[i][1];
  }
  /* Cholesky G = F^T F, F upper triangular */
  if (!(g11 > 0)) return;
  double f11 = sqrt(g11), f12 = g12 / f11, r = g22 - f12 * f12;
  if (!(r > 0)) return;
  F[0] = f11, F[1] = f12, F[2] = 0, F[3] = sqrt(r);
}
