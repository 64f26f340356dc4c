/* Boundary-layer metric: near a wall the wall-normal size is h_n(d) = first + growth * d (linear in
 * the wall distance d), the tangential size aspect * h_n, i.e. M = n n^T / h_n^2 + (I - n n^T) / h_t^2
 * with n the unit wall normal (the direction from the closest wall point), up to the layer thickness.
 * The metric is intersected with the flow metric (Alauzet & Frey 2010), so the layer is re-grown by
 * adaptation from the metric's wall-normal size (see adapt/README.md).  The wall distance is exact
 * (closest point on each wall triangle, Eberly's region classification), found through a uniform
 * bucket grid of the wall triangles searched in growing shells. */
#include "adaptimpl.h"
#include <math.h>

PetscErrorCode LmBLMetricSetFromOptions(LmBLMetricParams *p)
{
  PetscFunctionBegin;
  p->first     = 0.01;
  p->growth    = 0.2;
  p->aspect    = 3;
  p->thickness = -1;
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "Boundary-layer metric (lumen adapt)", NULL);
  PetscCall(PetscOptionsReal("-adapt_bl_first", "wall-normal size at the wall", NULL, p->first, &p->first, NULL));
  PetscCall(PetscOptionsReal("-adapt_bl_growth", "growth of the normal size per unit wall distance", NULL, p->growth, &p->growth, NULL));
  PetscCall(PetscOptionsReal("-adapt_bl_aspect", "tangential size / normal size", NULL, p->aspect, &p->aspect, NULL));
  PetscCall(PetscOptionsReal("-adapt_bl_thickness", "layer thickness (default 10 * first)", NULL, p->thickness, &p->thickness, NULL));
  PetscOptionsEnd();
  if (p->thickness < 0) p->thickness = 10 * p->first;
  PetscCheck(p->first > 0 && p->aspect >= 1 && p->growth >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-adapt_bl_first %g must be > 0, -adapt_bl_aspect %g >= 1, -adapt_bl_growth %g >= 0", p->first, p->aspect, p->growth);
  PetscFunctionReturn(0);
}

PetscErrorCode LmBLMetricFromDistance(const LmBLMetricParams *p, LmInt n, const double *dist, const double *nrm, PetscBool intersect, double *met)
{
  PetscFunctionBegin;
  for (LmInt i = 0; i < n; i++) {
    double d = dist[i], hn, ht, m[6];
    const double *u = &nrm[3 * i];
    if (d > p->thickness) {
      if (!intersect) LmMetricIsotropic(p->aspect * (p->first + p->growth * p->thickness), &met[6 * i]);
      continue;
    }
    hn = p->first + p->growth * d;
    ht = p->aspect * hn;
    {
      double a = 1.0 / (hn * hn), b = 1.0 / (ht * ht);
      m[0] = b + (a - b) * u[0] * u[0];
      m[1] = (a - b) * u[0] * u[1];
      m[2] = b + (a - b) * u[1] * u[1];
      m[3] = (a - b) * u[0] * u[2];
      m[4] = (a - b) * u[1] * u[2];
      m[5] = b + (a - b) * u[2] * u[2];
    }
    if (intersect) LmMetricIntersect(&met[6 * i], m, &met[6 * i]);
    else PetscCall(PetscArraycpy(&met[6 * i], m, 6));
  }
  PetscFunctionReturn(0);
}

/* closest point to p on triangle (a,b,c) (Eberly, "Distance between point and triangle in 3D") */
static void closest_on_triangle(const double *p, const double *a, const double *b, const double *c, double *q)
{
  double ab[3], ac[3], ap[3], bp[3], cp[3], d1, d2, d3, d4, d5, d6, va, vb, vc, v, w, den;
  LmSub3(b, a, ab);
  LmSub3(c, a, ac);
  LmSub3(p, a, ap);
  d1 = LmDot3(ab, ap), d2 = LmDot3(ac, ap);
  if (d1 <= 0 && d2 <= 0) { for (int k = 0; k < 3; k++) q[k] = a[k]; return; }
  LmSub3(p, b, bp);
  d3 = LmDot3(ab, bp), d4 = LmDot3(ac, bp);
  if (d3 >= 0 && d4 <= d3) { for (int k = 0; k < 3; k++) q[k] = b[k]; return; }
  vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) { v = d1 / (d1 - d3); for (int k = 0; k < 3; k++) q[k] = a[k] + v * ab[k]; return; }
  LmSub3(p, c, cp);
  d5 = LmDot3(ab, cp), d6 = LmDot3(ac, cp);
  if (d6 >= 0 && d5 <= d6) { for (int k = 0; k < 3; k++) q[k] = c[k]; return; }
  vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) { w = d2 / (d2 - d6); for (int k = 0; k < 3; k++) q[k] = a[k] + w * ac[k]; return; }
  va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    for (int k = 0; k < 3; k++) q[k] = b[k] + w * (c[k] - b[k]);
    return;
  }
  den = 1.0 / (va + vb + vc);
  v = vb * den, w = vc * den;
  for (int k = 0; k < 3; k++) q[k] = a[k] + ab[k] * v + ac[k] * w;
}

PetscErrorCode LmWallDistance(LmVolume v, LmInt ntags, const LmInt tags[], double *dist, double *nrm)
{
  LmInt  *wall, nw = 0, n[3], *start, *items, ncell;
  double  lo[3], hi[3], h[3];

  PetscFunctionBegin;
  PetscCall(PetscMalloc1((size_t)v->nbtri + 1, &wall));
  for (LmInt b = 0; b < v->nbtri; b++)
    for (LmInt k = 0; k < ntags; k++)
      if (v->btri_tag[b] == tags[k]) { wall[nw++] = b; break; }
  PetscCheck(nw > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: no boundary triangle carries a wall tag", v->name);
  for (int k = 0; k < 3; k++) lo[k] = 1e300, hi[k] = -1e300;
  for (LmInt i = 0; i < v->np; i++)
    for (int k = 0; k < 3; k++) lo[k] = PetscMin(lo[k], v->xyz[3 * i + k]), hi[k] = PetscMax(hi[k], v->xyz[3 * i + k]);
  {
    double side = 0;
    for (int k = 0; k < 3; k++) side = PetscMax(side, hi[k] - lo[k]);
    side = PetscMax(side / cbrt((double)nw), 1e-300) * 2;
    for (int k = 0; k < 3; k++) {
      n[k] = (LmInt)PetscMin(PetscMax((hi[k] - lo[k]) / side, 1.0), 128.0);
      h[k] = PetscMax(hi[k] - lo[k], 1e-300) / n[k];
    }
  }
  ncell = n[0] * n[1] * n[2];
  /* bucket triangles by the cells their bounding box covers */
  PetscCall(PetscCalloc1((size_t)ncell + 1, &start));
  for (int pass = 0; pass < 2; pass++) {
    for (LmInt i = 0; i < nw; i++) {
      LmInt *c = &v->btri[3 * wall[i]], i0[3], i1[3];
      for (int k = 0; k < 3; k++) {
        double a = PetscMin(v->xyz[3 * c[0] + k], PetscMin(v->xyz[3 * c[1] + k], v->xyz[3 * c[2] + k]));
        double b = PetscMax(v->xyz[3 * c[0] + k], PetscMax(v->xyz[3 * c[1] + k], v->xyz[3 * c[2] + k]));
        i0[k] = PetscMin(PetscMax((LmInt)((a - lo[k]) / h[k]), 0), n[k] - 1);
        i1[k] = PetscMin(PetscMax((LmInt)((b - lo[k]) / h[k]), 0), n[k] - 1);
      }
      for (LmInt z = i0[2]; z <= i1[2]; z++)
        for (LmInt y = i0[1]; y <= i1[1]; y++)
          for (LmInt x = i0[0]; x <= i1[0]; x++) {
            LmInt cell = (z * n[1] + y) * n[0] + x;
            if (pass == 0) start[cell + 1]++;
            else items[start[cell]++] = wall[i];
          }
    }
    if (pass == 0) {
      for (LmInt c = 0; c < ncell; c++) start[c + 1] += start[c];
      PetscCall(PetscMalloc1((size_t)start[ncell] + 1, &items));
    } else {
      for (LmInt c = ncell; c > 0; c--) start[c] = start[c - 1];
      start[0] = 0;
    }
  }
  for (LmInt i = 0; i < v->np; i++) {
    const double *p = &v->xyz[3 * i];
    double        best = 1e300, bq[3] = {p[0], p[1], p[2]};
    LmInt         id[3];
    for (int k = 0; k < 3; k++) id[k] = PetscMin(PetscMax((LmInt)((p[k] - lo[k]) / h[k]), 0), n[k] - 1);
    for (LmInt r = 0; r < PetscMax(n[0], PetscMax(n[1], n[2])); r++) {
      /* shell r of cells; stop once the nearest found is closer than the shell's inner distance */
      double hmin = PetscMin(h[0], PetscMin(h[1], h[2]));
      if (best < (r - 1) * hmin) break;
      for (LmInt z = id[2] - r; z <= id[2] + r; z++)
        for (LmInt y = id[1] - r; y <= id[1] + r; y++)
          for (LmInt x = id[0] - r; x <= id[0] + r; x++) {
            LmInt cell;
            if (x < 0 || y < 0 || z < 0 || x >= n[0] || y >= n[1] || z >= n[2]) continue;
            if (PetscMax(PetscAbsInt(x - id[0]), PetscMax(PetscAbsInt(y - id[1]), PetscAbsInt(z - id[2]))) != r) continue;
            cell = (z * n[1] + y) * n[0] + x;
            for (LmInt j = start[cell]; j < start[cell + 1]; j++) {
              LmInt *c = &v->btri[3 * items[j]];
              double q[3], d;
              closest_on_triangle(p, &v->xyz[3 * c[0]], &v->xyz[3 * c[1]], &v->xyz[3 * c[2]], q);
              d = LmDist3(p, q);
              if (d < best) best = d, bq[0] = q[0], bq[1] = q[1], bq[2] = q[2];
            }
          }
    }
    dist[i] = best;
    if (best > 1e-300)
      for (int k = 0; k < 3; k++) nrm[3 * i + k] = (p[k] - bq[k]) / best;
    else nrm[3 * i] = nrm[3 * i + 1] = nrm[3 * i + 2] = 0;
  }
  /* wall points: the mean outward... inward normal of their wall triangles */
  {
    double *acc;
    PetscCall(PetscCalloc1(3 * (size_t)v->np + 3, &acc));
    for (LmInt i = 0; i < nw; i++) {
      LmInt *c = &v->btri[3 * wall[i]];
      double e1[3], e2[3], nn[3];
      LmSub3(&v->xyz[3 * c[1]], &v->xyz[3 * c[0]], e1);
      LmSub3(&v->xyz[3 * c[2]], &v->xyz[3 * c[0]], e2);
      LmCross3(e1, e2, nn);
      for (int j = 0; j < 3; j++)
        for (int k = 0; k < 3; k++) acc[3 * c[j] + k] -= nn[k]; /* btri are outward: the layer grows inward */
    }
    for (LmInt i = 0; i < v->np; i++)
      if (dist[i] <= 1e-300) {
        double l = LmNorm3(&acc[3 * i]);
        if (l > 0)
          for (int k = 0; k < 3; k++) nrm[3 * i + k] = acc[3 * i + k] / l;
      }
    PetscCall(PetscFree(acc));
  }
  PetscCall(PetscFree(items));
  PetscCall(PetscFree(start));
  PetscCall(PetscFree(wall));
  PetscFunctionReturn(0);
}
