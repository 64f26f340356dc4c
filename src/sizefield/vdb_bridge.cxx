// Size fields on an OpenVDB grid (the C interface is lmsizefield.h).
//
// Modes: uniform; radius-based h = f r, with r the local lumen radius estimated on the surface from an
// unsigned distance field (OpenVDB meshToUnsignedDistanceField): walking from a surface point along the
// inward normal, the distance to the surface grows until the medial surface and then decreases, so its
// maximum is the radius of the largest inscribed ball touching there; curvature-based h <= 2 pi/(n k);
// min/max clamps; a gradation bound h(v) <= h(w) + (g - 1) |v - w| along surface edges (a discrete
// Lipschitz envelope, Borouchaki et al. 1998).  Values computed on the surface vertices are stamped into a
// sparse FloatGrid (each vertex sets the voxels around it, keeping the minimum) and sampled trilinearly.
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "lmsizefield.h"

struct _p_LmSizeField {
  double              h = 1, radius = 0, curvature = 0, hmin = 0, hmax = 0, gradation = 0, scale = 1, voxel = 0;
  openvdb::FloatGrid::Ptr grid;
  double              hfar = 1; // value off the stamped band
};

extern "C" PetscErrorCode LmSizeFieldCreate(LmSizeField *sf)
{
  PetscFunctionBegin;
  *sf = new _p_LmSizeField();
  PetscFunctionReturn(0);
}

extern "C" PetscErrorCode LmSizeFieldDestroy(LmSizeField *sf)
{
  PetscFunctionBegin;
  delete *sf;
  *sf = nullptr;
  PetscFunctionReturn(0);
}

extern "C" PetscErrorCode LmSizeFieldSetUniform(LmSizeField sf, double h)
{
  PetscFunctionBegin;
  PetscCheck(h > 0 && std::isfinite(h), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "size field: uniform size %g must be positive", h);
  sf->h = h;
  PetscFunctionReturn(0);
}

extern "C" PetscErrorCode LmSizeFieldSetRadius(LmSizeField sf, double f)
{
  PetscFunctionBegin;
  PetscCheck(f >= 0 && std::isfinite(f), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "size field: radius factor %g must be >= 0", f);
  sf->radius = f;
  PetscFunctionReturn(0);
}

extern "C" PetscErrorCode LmSizeFieldSetCurvature(LmSizeField sf, double n)
{
  PetscFunctionBegin;
  PetscCheck(n >= 0 && std::isfinite(n), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "size field: curvature resolution %g must be >= 0", n);
  sf->curvature = n;
  PetscFunctionReturn(0);
}

extern "C" PetscErrorCode LmSizeFieldSetClamp(LmSizeField sf, double hmin, double hmax)
{
  PetscFunctionBegin;
  PetscCheck(hmin >= 0 && hmax >= 0 && (hmax == 0 || hmin <= hmax), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "size field: bad clamp [%g, %g]", hmin, hmax);
  sf->hmin = hmin;
  sf->hmax = hmax;
  PetscFunctionReturn(0);
}

extern "C" PetscErrorCode LmSizeFieldSetVoxelSize(LmSizeField sf, double vs)
{
  PetscFunctionBegin;
  PetscCheck(vs >= 0 && std::isfinite(vs), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "size field: voxel size %g must be >= 0", vs);
  sf->voxel = vs;
  PetscFunctionReturn(0);
}

extern "C" PetscErrorCode LmSizeFieldSetGradation(LmSizeField sf, double g)
{
  PetscFunctionBegin;
  PetscCheck(g == 0 || g >= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "size field: gradation %g must be >= 1 (or 0 = off)", g);
  sf->gradation = g;
  PetscFunctionReturn(0);
}

extern "C" PetscErrorCode LmSizeFieldSetFromOptions(LmSizeField sf, const char *prefix)
{
  char      name[256];
  PetscBool set;
  PetscReal v;

  PetscFunctionBegin;
  PetscOptionsBegin(PETSC_COMM_SELF, prefix, "Size field", "LmSizeField");
  v = sf->h;
  PetscCall(PetscOptionsReal("-size", "uniform target edge length", "LmSizeFieldSetUniform", v, &v, &set));
  if (set) PetscCall(LmSizeFieldSetUniform(sf, v));
  v = sf->radius;
  PetscCall(PetscOptionsReal("-size_radius", "h = f * local lumen radius (0 = off)", "LmSizeFieldSetRadius", v, &v, &set));
  if (set) PetscCall(LmSizeFieldSetRadius(sf, v));
  v = sf->curvature;
  PetscCall(PetscOptionsReal("-size_curvature", "elements per 2 pi of curvature (0 = off)", "LmSizeFieldSetCurvature", v, &v, &set));
  if (set) PetscCall(LmSizeFieldSetCurvature(sf, v));
  PetscReal lo = sf->hmin, hi = sf->hmax;
  PetscCall(PetscOptionsReal("-size_min", "smallest size (0 = none)", "LmSizeFieldSetClamp", lo, &lo, NULL));
  PetscCall(PetscOptionsReal("-size_max", "largest size (0 = none)", "LmSizeFieldSetClamp", hi, &hi, NULL));
  PetscCall(LmSizeFieldSetClamp(sf, lo, hi));
  v = sf->gradation;
  PetscCall(PetscOptionsReal("-gradation", "size ratio bound between neighbours (>= 1, 0 = off)", "LmSizeFieldSetGradation", v, &v, &set));
  if (set) PetscCall(LmSizeFieldSetGradation(sf, v));
  PetscOptionsEnd();
  (void)name;
  PetscFunctionReturn(0);
}

extern "C" PetscBool LmSizeFieldIsUniform(LmSizeField sf) { return sf->grid ? PETSC_FALSE : PETSC_TRUE; }

extern "C" PetscErrorCode LmSizeFieldScale(LmSizeField sf, double s)
{
  PetscFunctionBegin;
  PetscCheck(s > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "size field: scale %g must be positive", s);
  sf->scale *= s;
  PetscFunctionReturn(0);
}

static double clampv(const _p_LmSizeField *sf, double h)
{
  if (sf->hmin > 0) h = std::max(h, sf->hmin);
  if (sf->hmax > 0) h = std::min(h, sf->hmax);
  return h;
}

extern "C" double LmSizeFieldEvaluate(LmSizeField sf, const double x[3])
{
  if (!sf->grid) return sf->scale * clampv(sf, sf->h);
  openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> s(*sf->grid);
  double h = s.wsSample(openvdb::Vec3d(x[0], x[1], x[2]));
  if (!(h > 0)) h = sf->hfar;
  return sf->scale * h;
}

extern "C" PetscErrorCode LmSizeFieldBuild(LmSizeField sf, LmSurface s)
{
  PetscFunctionBegin;
  sf->grid.reset();
  if (sf->radius <= 0 && sf->curvature <= 0 && sf->gradation <= 0) PetscFunctionReturn(0);
  PetscCheck(s->np > 0 && s->ntri > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: size field of an empty surface", s->name);
  openvdb::initialize();
  double bb[6], diag;
  PetscCall(LmSurfaceBoundingBox(s, bb, &diag));
  // vertex normals (area weighted) and vertex neighbours through triangles
  std::vector<double> nrm(3 * (size_t)s->np, 0.0), hv((size_t)s->np, clampv(sf, sf->h));
  double              elen = 0;
  for (LmInt t = 0; t < s->ntri; t++) {
    const LmInt *v = s->tri + 3 * t;
    double       e1[3], e2[3], c[3];
    LmSub3(s->xyz + 3 * v[1], s->xyz + 3 * v[0], e1);
    LmSub3(s->xyz + 3 * v[2], s->xyz + 3 * v[0], e2);
    LmCross3(e1, e2, c);
    for (int k = 0; k < 3; k++)
      for (int i = 0; i < 3; i++) nrm[3 * v[k] + i] += c[i];
    elen += LmNorm3(e1);
  }
  elen /= s->ntri;
  for (LmInt v = 0; v < s->np; v++) {
    double l = LmNorm3(&nrm[3 * v]);
    for (int i = 0; i < 3; i++) nrm[3 * v + i] = l > 0 ? nrm[3 * v + i] / l : 0;
  }
  double vs = sf->voxel > 0 ? sf->voxel : std::max(diag / 400, elen * 0.5);
  auto   xform = openvdb::math::Transform::createLinearTransform(vs);
  if (sf->radius > 0) {
    std::vector<openvdb::Vec3s> pts((size_t)s->np);
    std::vector<openvdb::Vec3I> tris((size_t)s->ntri);
    std::vector<openvdb::Vec4I> quads;
    for (LmInt v = 0; v < s->np; v++) pts[v] = openvdb::Vec3s((float)s->xyz[3 * v], (float)s->xyz[3 * v + 1], (float)s->xyz[3 * v + 2]);
    for (LmInt t = 0; t < s->ntri; t++) tris[t] = openvdb::Vec3I(s->tri[3 * t], s->tri[3 * t + 1], s->tri[3 * t + 2]);
    float band = (float)std::min(64.0, std::max(8.0, 0.25 * diag / vs));
    auto  udf  = openvdb::tools::meshToUnsignedDistanceField<openvdb::FloatGrid>(*xform, pts, tris, quads, band);
    openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> smp(*udf);
    double rmax = band * vs;
    for (LmInt v = 0; v < s->np; v++) {
      const double *p = s->xyz + 3 * v;
      double        best = 0, prev = -1;
      for (double d = 0.5 * vs; d < rmax; d += 0.5 * vs) {
        double val = smp.wsSample(openvdb::Vec3d(p[0] - d * nrm[3 * v], p[1] - d * nrm[3 * v + 1], p[2] - d * nrm[3 * v + 2]));
        if (val < prev - 0.25 * vs) break;
        best = std::max(best, val);
        prev = val;
      }
      double r = std::max(best, vs);
      hv[v]    = sf->radius * r;
    }
  }
  // vertex neighbours (edges), used by curvature and gradation
  std::vector<std::vector<LmInt>> nb((size_t)s->np);
  for (LmInt t = 0; t < s->ntri; t++)
    for (int k = 0; k < 3; k++) {
      LmInt a = s->tri[3 * t + k], b = s->tri[3 * t + (k + 1) % 3];
      nb[a].push_back(b);
      nb[b].push_back(a);
    }
  if (sf->curvature > 0) {
    for (LmInt v = 0; v < s->np; v++) {
      double kmax = 0;
      for (LmInt w : nb[v]) {
        double dn[3], dx[3];
        LmSub3(&nrm[3 * w], &nrm[3 * v], dn);
        LmSub3(s->xyz + 3 * w, s->xyz + 3 * v, dx);
        double l = LmNorm3(dx);
        if (l > 0) kmax = std::max(kmax, LmNorm3(dn) / l);
      }
      if (kmax > 0) hv[v] = std::min(hv[v], 2 * PETSC_PI / (sf->curvature * kmax));
    }
  }
  for (LmInt v = 0; v < s->np; v++) hv[v] = clampv(sf, hv[v]);
  if (sf->gradation >= 1) {
    double g = sf->gradation - 1;
    for (int sweep = 0; sweep < 100; sweep++) {
      bool changed = false;
      for (int dir = 0; dir < 2; dir++)
        for (LmInt i = 0; i < s->np; i++) {
          LmInt v = dir ? s->np - 1 - i : i;
          for (LmInt w : nb[v]) {
            double lim = hv[w] + g * LmDist3(s->xyz + 3 * v, s->xyz + 3 * w);
            if (hv[v] > lim * (1 + 1e-9)) {
              hv[v]   = lim;
              changed = true;
            }
          }
        }
      if (!changed) break;
    }
  }
  // stamp into the grid: each vertex's value into the voxels within 2 of it (minimum kept)
  sf->grid = openvdb::FloatGrid::create(0.0f);
  sf->grid->setTransform(xform);
  auto   acc = sf->grid->getAccessor();
  double hs  = 0;
  for (LmInt v = 0; v < s->np; v++) {
    openvdb::Coord c = xform->worldToIndexCellCentered(openvdb::Vec3d(s->xyz[3 * v], s->xyz[3 * v + 1], s->xyz[3 * v + 2]));
    for (int i = -2; i <= 2; i++)
      for (int j = -2; j <= 2; j++)
        for (int k = -2; k <= 2; k++) {
          openvdb::Coord q(c.x() + i, c.y() + j, c.z() + k);
          float          old;
          if (acc.probeValue(q, old) && old <= (float)hv[v]) continue;
          acc.setValue(q, (float)hv[v]);
        }
    hs += hv[v];
  }
  sf->hfar = s->np ? hs / s->np : sf->h;
  PetscFunctionReturn(0);
}

extern "C" PetscErrorCode LmSizeFieldIntegrate(LmSizeField sf, LmSurface s, double *ntri)
{
  double n = 0;

  PetscFunctionBegin;
  for (LmInt t = 0; t < s->ntri; t++) {
    const LmInt *v = s->tri + 3 * t;
    double       e1[3], e2[3], c[3], x[3];
    LmSub3(s->xyz + 3 * v[1], s->xyz + 3 * v[0], e1);
    LmSub3(s->xyz + 3 * v[2], s->xyz + 3 * v[0], e2);
    LmCross3(e1, e2, c);
    for (int i = 0; i < 3; i++) x[i] = (s->xyz[3 * v[0] + i] + s->xyz[3 * v[1] + i] + s->xyz[3 * v[2] + i]) / 3;
    double h = LmSizeFieldEvaluate(sf, x);
    n += 0.5 * LmNorm3(c) / (std::sqrt(3.0) / 4 * h * h);
  }
  *ntri = n;
  PetscFunctionReturn(0);
}
