/* Checks of a volume mesh shared by the layer and volume tests: conformity, positivity, boundary =
 * exactly the tagged faces, no overlap (the cells' volumes add up to the volume the boundary encloses,
 * and the boundary does not cross itself), planar caps. */
#ifndef LUMEN_TEST_VCHECK_H
#define LUMEN_TEST_VCHECK_H

#include "lmvolume.h"
#include "lmtest.h"

typedef struct {
  LmVolumeConformity cf;
  double             vol_cells, vol_boundary; /* sum of cell volumes, volume enclosed by the boundary faces */
  double             cap_planarity;           /* max distance of a cap-face point to its input plane / bbox diagonal */
  LmInt              crossing;                /* boundary triangles crossing (t1 >= 0) */
} VCheck;

static double vc_orient(const double *P, LmInt a, LmInt b, LmInt c, LmInt d)
{
  double u[3], v[3], w[3], x[3];
  LmSub3(&P[3 * b], &P[3 * a], u);
  LmSub3(&P[3 * c], &P[3 * a], v);
  LmSub3(&P[3 * d], &P[3 * a], w);
  LmCross3(v, w, x);
  return LmDot3(u, x) / 6;
}

static PetscErrorCode vcheck(LmVolume v, LmSurface in, VCheck *r)
{
  LmSurface b;
  double    diag, bb[6], where[3];
  LmInt     t1, t2;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(r, sizeof(*r)));
  PetscCall(LmVolumeComputeConformity(v, LM_REGION_FLUID_CORE, &r->cf));
  for (LmInt t = 0; t < v->ntet; t++) r->vol_cells += vc_orient(v->xyz, v->tet[4 * t], v->tet[4 * t + 1], v->tet[4 * t + 2], v->tet[4 * t + 3]);
  for (LmInt p = 0; p < v->nprism; p++) {
    LmInt tt[12];
    LmPrismSplit(&v->prism[6 * p], tt);
    for (int k = 0; k < 3; k++) r->vol_cells += vc_orient(v->xyz, tt[4 * k], tt[4 * k + 1], tt[4 * k + 2], tt[4 * k + 3]);
  }
  /* the boundary as triangles (quads cut by the same rule) */
  PetscCall(LmSurfaceCreate(&b));
  PetscCall(LmSurfaceSetSize(b, v->np, 0));
  PetscCall(PetscArraycpy(b->xyz, v->xyz, 3 * (size_t)v->np));
  for (LmInt t = 0; t < v->nbtri; t++)
    PetscCall(LmSurfaceAddTriangle(b, v->btri[3 * t], v->btri[3 * t + 1], v->btri[3 * t + 2], v->btri_tag[t], NULL));
  for (LmInt q = 0; q < v->nbquad; q++) {
    LmInt tr[6];
    LmQuadSplit(&v->bquad[4 * q], tr);
    PetscCall(LmSurfaceAddTriangle(b, tr[0], tr[1], tr[2], v->bquad_tag[q], NULL));
    PetscCall(LmSurfaceAddTriangle(b, tr[3], tr[4], tr[5], v->bquad_tag[q], NULL));
  }
  for (LmInt t = 0; t < b->ntri; t++) {
    const double *p = &b->xyz[3 * b->tri[3 * t]], *q = &b->xyz[3 * b->tri[3 * t + 1]], *s = &b->xyz[3 * b->tri[3 * t + 2]];
    double        x[3];
    LmCross3(q, s, x);
    r->vol_boundary += LmDot3(p, x) / 6;
  }
  PetscCall(LmSurfaceFindIntersection(b, NULL, &t1, &t2, where));
  r->crossing = t1;
  /* caps: each output cap's points against the plane of its faces (area-weighted normal through the
     mean of its points) */
  PetscCall(LmSurfaceBoundingBox(in->np ? in : b, bb, &diag));
  for (LmInt k = 0; k < in->tags.n; k++) {
    LmInt  g = in->tags.id[k], cnt = 0;
    double n[3] = {0, 0, 0}, c[3] = {0, 0, 0};
    if (g == LM_TAG_WALL) continue;
    for (LmInt f = 0; f < b->ntri; f++) {
      if (b->tag[f] != g) continue;
      double u[3], w[3], x[3];
      LmSub3(&b->xyz[3 * b->tri[3 * f + 1]], &b->xyz[3 * b->tri[3 * f]], u);
      LmSub3(&b->xyz[3 * b->tri[3 * f + 2]], &b->xyz[3 * b->tri[3 * f]], w);
      LmCross3(u, w, x);
      for (int i = 0; i < 3; i++) n[i] += x[i];
      for (int q = 0; q < 3; q++, cnt++)
        for (int i = 0; i < 3; i++) c[i] += b->xyz[3 * b->tri[3 * f + q] + i];
    }
    if (!cnt) continue;
    double l = LmNorm3(n);
    for (int i = 0; i < 3; i++) {
      n[i] /= l;
      c[i] /= cnt;
    }
    for (LmInt f = 0; f < b->ntri; f++) {
      if (b->tag[f] != g) continue;
      for (int i = 0; i < 3; i++) {
        double d[3];
        LmSub3(&b->xyz[3 * b->tri[3 * f + i]], c, d);
        r->cap_planarity = PetscMax(r->cap_planarity, PetscAbsReal(LmDot3(d, n)) / diag);
      }
    }
  }
  PetscCall(LmSurfaceDestroy(&b));
  PetscFunctionReturn(0);
}

/* the expectations every volume mesh must meet */
#define VCHECK_EXPECT(v, r, what) \
  do { \
    LM_EXPECT((r).cf.nnonpositive == 0, "%s: %d non-positive cells", what, (int)(r).cf.nnonpositive); \
    LM_EXPECT((r).cf.nfaces_overshared == 0, "%s: %d faces shared by more than two cells", what, (int)(r).cf.nfaces_overshared); \
    LM_EXPECT((r).cf.nboundary_untagged == 0, "%s: %d one-cell faces are not tagged boundary faces", what, (int)(r).cf.nboundary_untagged); \
    LM_EXPECT((r).cf.ntagged_interior == 0 && (r).cf.nfaces_boundary == (v)->nbtri + (v)->nbquad, "%s: boundary faces %d, tagged faces %d, tagged interior %d", what, (int)(r).cf.nfaces_boundary, (int)((v)->nbtri + (v)->nbquad), (int)(r).cf.ntagged_interior); \
    LM_EXPECT(PetscAbsReal((r).vol_cells - (r).vol_boundary) <= 1e-9 * PetscAbsReal((r).vol_boundary), "%s: cells' volume %.15g != enclosed volume %.15g (overlap or hole)", what, (r).vol_cells, (r).vol_boundary); \
    LM_EXPECT((r).crossing < 0, "%s: boundary triangle %d crosses another", what, (int)(r).crossing); \
    LM_EXPECT((r).cap_planarity <= 1e-9, "%s: caps planar to %.3g relative", what, (r).cap_planarity); \
  } while (0)

#endif
