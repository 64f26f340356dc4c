/* Sliver removal by optimisation-based vertex relocation (Freitag and Ollivier-Gooch, "Tetrahedral mesh
 * improvement using swapping and smoothing", IJNME 40, 1997: move a free vertex to maximise the worst
 * quality of the tetrahedra around it).  For each tet whose smallest dihedral angle is below the
 * target, each of its movable vertices is tried at a few candidate positions (the centroid of its star,
 * points between, and small deterministic perturbations of the size of the local edges); the best one
 * is kept when it raises the star's smallest dihedral angle and every tet of the star stays positive. */
#include "lmvolume.h"
#include <math.h>

static double tet_min_dihedral(const double *a, const double *b, const double *c, const double *d)
{
  const double *p[4] = {a, b, c, d};
  static const int fc[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  double           n[4][3], m = 180, u[3], v[3], w[3], x[3];
  LmSub3(b, a, u);
  LmSub3(c, a, v);
  LmSub3(d, a, w);
  LmCross3(v, w, x);
  if (!(LmDot3(u, x) > 0)) return -1; /* inverted or flat */
  for (int f = 0; f < 4; f++) {
    double e1[3], e2[3], o[3];
    LmSub3(p[fc[f][1]], p[fc[f][0]], e1);
    LmSub3(p[fc[f][2]], p[fc[f][0]], e2);
    LmCross3(e1, e2, n[f]);
    LmSub3(p[f], p[fc[f][0]], o);
    double l = LmNorm3(n[f]);
    if (LmDot3(o, n[f]) > 0) l = -l;
    for (int i = 0; i < 3; i++) n[f][i] /= l;
  }
  for (int i = 0; i < 4; i++)
    for (int j = i + 1; j < 4; j++) m = PetscMin(m, 180 - acos(PetscMax(-1.0, PetscMin(1.0, LmDot3(n[i], n[j])))) * 180 / PETSC_PI);
  return m;
}

static double star_quality(const LmVolume v, const LmInt *off, const LmInt *adj, LmInt p)
{
  double q = 180;
  for (LmInt k = off[p]; k < off[p + 1]; k++) {
    const LmInt *t = &v->tet[4 * adj[k]];
    q              = PetscMin(q, tet_min_dihedral(&v->xyz[3 * t[0]], &v->xyz[3 * t[1]], &v->xyz[3 * t[2]], &v->xyz[3 * t[3]]));
    if (q < 0) return q;
  }
  return q;
}

/* LmVolumeImproveSlivers - relocates the points with index >= nfixed (the others stay: boundary and
   layer points) to raise the smallest dihedral angle of the tets of `region` above target degrees.
   Output: *nleft tets of the region still below target (may be NULL), *worst their smallest angle. */
PetscErrorCode LmVolumeImproveSlivers(LmVolume v, LmInt region, LmInt nfixed, double target, LmInt *nleft, double *worst)
{
  LmInt *off, *adj, *cnt, left = 0;
  double wmin = 180;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1(v->np + 1, &off));
  for (LmInt t = 0; t < v->ntet; t++)
    if (v->tet_region[t] == region)
      for (int i = 0; i < 4; i++) off[v->tet[4 * t + i] + 1]++;
  for (LmInt i = 0; i < v->np; i++) off[i + 1] += off[i];
  PetscCall(PetscMalloc1(off[v->np] + 1, &adj));
  PetscCall(PetscCalloc1(v->np, &cnt));
  for (LmInt t = 0; t < v->ntet; t++)
    if (v->tet_region[t] == region)
      for (int i = 0; i < 4; i++) {
        LmInt p                 = v->tet[4 * t + i];
        adj[off[p] + cnt[p]++] = t;
      }
  for (int pass = 0; pass < 8; pass++) {
    LmInt nbad = 0;
    for (LmInt t = 0; t < v->ntet; t++) {
      const LmInt *c = &v->tet[4 * t];
      if (v->tet_region[t] != region) continue;
      if (tet_min_dihedral(&v->xyz[3 * c[0]], &v->xyz[3 * c[1]], &v->xyz[3 * c[2]], &v->xyz[3 * c[3]]) >= target) continue;
      nbad++;
      for (int i = 0; i < 4; i++) {
        LmInt   p = c[i];
        double *x = &v->xyz[3 * p], x0[3], best[3], cen[3] = {0, 0, 0}, h = 0, q0, qb;
        LmInt   n = 0;
        if (p < nfixed) continue;
        q0 = qb = star_quality(v, off, adj, p);
        for (int k = 0; k < 3; k++) x0[k] = best[k] = x[k];
        for (LmInt k = off[p]; k < off[p + 1]; k++)
          for (int j = 0; j < 4; j++) {
            LmInt r = v->tet[4 * adj[k] + j];
            if (r == p) continue;
            for (int d = 0; d < 3; d++) cen[d] += v->xyz[3 * r + d];
            h += LmDist3(&v->xyz[3 * r], x0);
            n++;
          }
        for (int d = 0; d < 3; d++) cen[d] /= n;
        h /= n;
        for (int cand = 0; cand < 40; cand++) {
          double y[3];
          if (cand < 4) {
            double a = 1.0 / (1 << cand);
            for (int d = 0; d < 3; d++) y[d] = x0[d] + a * (cen[d] - x0[d]);
          } else {
            /* deterministic perturbations around the best so far, shrinking */
            double s = 0.25 * h / (1 + (cand - 4) / 6);
            for (int d = 0; d < 3; d++) y[d] = best[d] + s * sin(12.9898 * (cand + 1) * (d + 1) + 78.233 * p);
          }
          for (int d = 0; d < 3; d++) x[d] = y[d];
          double q = star_quality(v, off, adj, p);
          if (q > qb) {
            qb = q;
            for (int d = 0; d < 3; d++) best[d] = y[d];
          }
        }
        for (int d = 0; d < 3; d++) x[d] = qb > q0 ? best[d] : x0[d];
      }
    }
    if (!nbad) break;
  }
  for (LmInt t = 0; t < v->ntet; t++) {
    const LmInt *c = &v->tet[4 * t];
    if (v->tet_region[t] != region) continue;
    double q = tet_min_dihedral(&v->xyz[3 * c[0]], &v->xyz[3 * c[1]], &v->xyz[3 * c[2]], &v->xyz[3 * c[3]]);
    if (q < target) left++;
    wmin = PetscMin(wmin, q);
  }
  if (nleft) *nleft = left;
  if (worst) *worst = wmin;
  PetscCall(PetscFree(off));
  PetscCall(PetscFree(adj));
  PetscCall(PetscFree(cnt));
  PetscFunctionReturn(0);
}
