/* Test meshes and checks for the adapt tests: a structured unit cube (Kuhn split, 6 tets per
 * cell, each face its own tag 11..16), a structured cylinder (elliptic disc mapping, wall tag 1,
 * caps 2 and 3), analytic metrics, and a checker of validity, conformity, closed tagged boundary. */
#ifndef LUMEN_ADAPT_TESTMESH_H
#define LUMEN_ADAPT_TESTMESH_H

#include "adaptimpl.h"
#include "lmtest.h"
#include <math.h>

/* structured tets of the box [0,1]^3 mapped by map(); boundary faces tagged by tagfn(centroid) */
static inline PetscErrorCode tm_structured(LmInt n, LmInt nz, void (*map)(const double *, double *), LmInt (*tagfn)(const double *), LmVolume *vout)
{
  LmVolume v;
  LmInt   *adj;
  const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

  PetscFunctionBegin;
  PetscCall(LmVolumeCreate(&v));
  PetscCall(PetscSNPrintf(v->name, sizeof(v->name), "structured test mesh"));
  for (LmInt k = 0; k <= nz; k++)
    for (LmInt j = 0; j <= n; j++)
      for (LmInt i = 0; i <= n; i++) {
        double u[3] = {(double)i / n, (double)j / n, (double)k / nz}, x[3];
        if (map) map(u, x);
        else x[0] = u[0], x[1] = u[1], x[2] = u[2];
        PetscCall(LmVolumeAddPoint(v, x, NULL));
      }
#define TM_ID(i, j, k) (((k) * (n + 1) + (j)) * (n + 1) + (i))
  for (LmInt k = 0; k < nz; k++)
    for (LmInt j = 0; j < n; j++)
      for (LmInt i = 0; i < n; i++)
        for (int p = 0; p < 6; p++) {
          LmInt o[3] = {i, j, k}, c[4];
          c[0] = TM_ID(o[0], o[1], o[2]);
          for (int s = 0; s < 3; s++) {
            o[perm[p][s]]++;
            c[s + 1] = TM_ID(o[0], o[1], o[2]);
          }
          {
            double o3 = LmOrient3d(&v->xyz[3 * c[0]], &v->xyz[3 * c[1]], &v->xyz[3 * c[2]], &v->xyz[3 * c[3]]);
            if (o3 < 0) {
              LmInt t = c[2];
              c[2] = c[3], c[3] = t;
            }
          }
          PetscCall(LmVolumeAddTet(v, c, LM_REGION_FLUID_CORE, NULL));
        }
#undef TM_ID
  PetscCall(LmAdaptTetAdjacency(v, &adj));
  for (LmInt t = 0; t < v->ntet; t++)
    for (int f = 0; f < 4; f++) {
      LmInt  c[3];
      double g[3] = {0, 0, 0};
      if (adj[4 * t + f] >= 0) continue;
      for (int j = 0; j < 3; j++) {
        c[j] = v->tet[4 * t + LmAFace[f][j]];
        for (int k = 0; k < 3; k++) g[k] += v->xyz[3 * c[j] + k] / 3.0;
      }
      PetscCall(LmVolumeAddBoundaryTri(v, c, tagfn(g), NULL));
    }
  PetscCall(PetscFree(adj));
  *vout = v;
  PetscFunctionReturn(0);
}

static inline LmInt tm_cube_tag(const double *g)
{
  const double e = 1e-9;
  if (g[0] < e) return 11;
  if (g[0] > 1 - e) return 12;
  if (g[1] < e) return 13;
  if (g[1] > 1 - e) return 14;
  if (g[2] < e) return 15;
  return 16;
}

static inline PetscErrorCode tm_cube(LmInt n, LmVolume *v) { return tm_structured(n, n, NULL, tm_cube_tag, v); }

/* cylinder of radius TM_R around the z axis, z in [0, TM_L] */
#define TM_R 0.5
#define TM_L 1.0
static inline void tm_cyl_map(const double *u, double *x)
{
  double a = 2 * u[0] - 1, b = 2 * u[1] - 1;
  x[0] = TM_R * a * sqrt(1 - b * b / 2);
  x[1] = TM_R * b * sqrt(1 - a * a / 2);
  x[2] = TM_L * u[2];
}
static inline LmInt tm_cyl_tag(const double *g)
{
  if (g[2] < 1e-9) return 2;
  if (g[2] > TM_L - 1e-9) return 3;
  return 1;
}
static inline PetscErrorCode tm_cylinder(LmInt n, LmInt nz, LmVolume *v) { return tm_structured(n, nz, tm_cyl_map, tm_cyl_tag, v); }
/* projection onto the cylinder wall (tag 1); caps are planar and handled by the adapter */
static inline PetscErrorCode tm_cyl_project(void *ctx, LmInt tag, const double x[3], double y[3])
{
  double r = sqrt(x[0] * x[0] + x[1] * x[1]), z = x[2];
  if (tag == 1 && r > 0) {
    y[0] = x[0] * TM_R / r;
    y[1] = x[1] * TM_R / r;
  } else y[0] = x[0], y[1] = x[1];
  y[2] = z;
  return 0;
}

/* analytic metrics */
typedef enum { TM_ISO, TM_SHOCK, TM_SHELL } TmMetricKind;
typedef struct {
  TmMetricKind kind;
  double       h0, hmax, delta, ht, r0;
} TmMetric;

static inline PetscErrorCode tm_metric_fn(void *ctx, const double x[3], double m[6])
{
  const TmMetric *p = (const TmMetric *)ctx;
  if (p->kind == TM_ISO) {
    double d = sqrt((x[0] - 0.5) * (x[0] - 0.5) + (x[1] - 0.5) * (x[1] - 0.5) + (x[2] - 0.5) * (x[2] - 0.5));
    LmMetricIsotropic(p->h0 + (p->hmax - p->h0) * PetscMin(d / 0.8, 1.0), m);
  } else if (p->kind == TM_SHOCK) {
    double hn = p->h0 + (p->hmax - p->h0) * fabs(tanh((x[0] - 0.5) / p->delta)), h[3], dir[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    h[0] = PetscMin(hn, p->ht), h[1] = p->ht, h[2] = p->ht;
    LmMetricFromSizes(h, dir, m);
  } else {
    double cx = x[0] - 0.5, cy = x[1] - 0.5, r = sqrt(cx * cx + cy * cy), n[3], t1[3] = {0, 0, 1}, t2[3], h[3], dir[9];
    double hn = p->h0 + (p->hmax - p->h0) * fabs(tanh((r - p->r0) / p->delta));
    if (r < 1e-12) cx = 1, cy = 0, r = 1;
    n[0] = cx / r, n[1] = cy / r, n[2] = 0;
    LmCross3(t1, n, t2);
    h[0] = PetscMin(hn, p->ht), h[1] = p->ht, h[2] = p->ht;
    for (int k = 0; k < 3; k++) dir[k] = n[k], dir[3 + k] = t1[k], dir[6 + k] = t2[k];
    LmMetricFromSizes(h, dir, m);
  }
  return 0;
}

static inline PetscErrorCode tm_sample(LmVolume v, TmMetric *p, double **met)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(*met));
  PetscCall(PetscMalloc1(6 * (size_t)v->np, met));
  for (LmInt i = 0; i < v->np; i++) PetscCall(tm_metric_fn(p, &v->xyz[3 * i], &(*met)[6 * i]));
  PetscFunctionReturn(0);
}

/* checks: positive tets, closed consistently oriented boundary of the expected volume, only the
   expected tags, each tag's triangles' area as expected (areas[k] for tags[k], -1 to skip) */
typedef struct {
  LmInt  nneg, nopen, nnonmanifold, ninconsistent, nbadtag;
  double volume, tagarea[16];
} TmCheck;

static inline PetscErrorCode tm_check(LmVolume v, LmInt ntags, const LmInt *tags, TmCheck *c)
{
  LmSurface         s;
  LmSurfaceTopology topo;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(c, sizeof(*c)));
  for (LmInt t = 0; t < v->ntet; t++) {
    const LmInt *q = &v->tet[4 * t];
    double       o = LmOrient3d(&v->xyz[3 * q[0]], &v->xyz[3 * q[1]], &v->xyz[3 * q[2]], &v->xyz[3 * q[3]]);
    if (!(o > 0)) c->nneg++;
    c->volume += o / 6.0;
  }
  PetscCall(LmVolumeBoundarySurface(v, &s));
  PetscCall(LmSurfaceComputeTopology(s, &topo));
  c->nopen         = topo.nboundary_edges;
  c->nnonmanifold  = topo.nnonmanifold_edges;
  c->ninconsistent = topo.ninconsistent_edges;
  for (LmInt b = 0; b < v->nbtri; b++) {
    LmInt  k;
    double e1[3], e2[3], n[3];
    for (k = 0; k < ntags; k++)
      if (tags[k] == v->btri_tag[b]) break;
    if (k == ntags) {
      c->nbadtag++;
      continue;
    }
    LmSub3(&v->xyz[3 * v->btri[3 * b + 1]], &v->xyz[3 * v->btri[3 * b]], e1);
    LmSub3(&v->xyz[3 * v->btri[3 * b + 2]], &v->xyz[3 * v->btri[3 * b]], e2);
    LmCross3(e1, e2, n);
    c->tagarea[k] += 0.5 * LmNorm3(n);
  }
  /* the boundary encloses the tets' volume */
  if (fabs(topo.volume - c->volume) > 1e-9 * PetscMax(1.0, fabs(c->volume))) c->nopen += 1000000;
  PetscCall(LmSurfaceDestroy(&s));
  PetscFunctionReturn(0);
}

#endif
