// Size fields on an OpenVDB grid: the grid builder of the radius, curvature and gradation modes, built
// as the lazily loaded module liblumen_vdb.so (the C front end is sizefield.c, the interface lmsizefield.h).
//
// Modes: uniform; radius-based h = f r, with r the local lumen radius estimated on the surface from an
// unsigned distance field (OpenVDB meshToUnsignedDistanceField; for a closed surface the magnitude of a
// signed one, meshToSignedDistanceField, whose band is wide inside only): walking from a surface point along the
// inward normal, the distance to the surface grows until the medial surface and then decreases, so its
// maximum is the radius of the largest inscribed ball touching there (the distance is to the wall only: a
// capped surface is closed for the field by flow extensions, see cap_extensions below); curvature-based
// h <= 2 pi/(n k);
// min/max clamps; a gradation bound h(v) <= h(w) + (g - 1) |v - w| along surface edges (a discrete
// Lipschitz envelope, Borouchaki et al. 1998).  Values computed on the surface vertices are stamped into a
// sparse FloatGrid (each vertex sets the voxels around it, and large triangles their interior, keeping the
// minimum) and sampled trilinearly over the stamped voxels.
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "sizefieldimpl.h"

// Trilinear interpolation over the stamped (active) voxels only, renormalised by their weights: a plain
// BoxSampler blends in the background 0 at the edge of the band, and so returned sizes tending to 0
// between sparse input vertices (a cap of the smoothed aorta2, 22 input triangles of 0.05 cm^2 against
// a 0.09 cm voxel, got 10^5 triangles; the core's inner points near the band's edge got tiny sizes).
// No active voxel among the 8: 0 (the caller uses the far value).
static double grid_sample(void *g, const double x[3])
{
  const openvdb::FloatGrid &grid = **static_cast<openvdb::FloatGrid::Ptr *>(g);
  auto                      acc  = grid.getConstAccessor();
  openvdb::Vec3d            q    = grid.transform().worldToIndex(openvdb::Vec3d(x[0], x[1], x[2]));
  openvdb::Coord            c0(openvdb::Coord::floor(q));
  double                    f[3] = {q[0] - c0.x(), q[1] - c0.y(), q[2] - c0.z()}, sw = 0, sv = 0;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++)
      for (int k = 0; k < 2; k++) {
        float val;
        if (!acc.probeValue(c0.offsetBy(i, j, k), val)) continue;
        double w = (i ? f[0] : 1 - f[0]) * (j ? f[1] : 1 - f[1]) * (k ? f[2] : 1 - f[2]);
        sw += w, sv += w * val;
      }
  return sw > 1e-12 ? sv / sw : 0;
}

static void grid_free(void *g) { delete static_cast<openvdb::FloatGrid::Ptr *>(g); }

// Flow extensions for the radius walk.  The caps (tags inlet / outlet_k) are cuts, not walls: from a wall
// point at distance d < r of a cap, the walk along the inward normal runs parallel to the cap plane, and
// the distance to the closed surface stops growing at d, so the "radius" fell to the voxel size near every
// rim (the arch phantom: 0.3 mm edges within r of the inlet with -remesh_size_radius 0.4, 48k triangles
// instead of a few thousand, and at a -remesh_triangles budget 25 mm edges elsewhere).  As VMTK does for the
// flow, each cap is replaced by a straight tube of the rim's shape, 1.25 r_cap long along the cap's outward
// normal (r_cap = sqrt(area / pi)), closed by the translated cap: the surface stays closed (the signed
// field keeps its one-sided band) and the walk from any wall point sees the wall's continuation instead of
// the cut.  Input: cap (cap_table).  Output: the points and triangles given to OpenVDB, the cap radius of every
// point that lies on a cap only (0 elsewhere).  Caps are the tags named inlet* / outlet* (unnamed tags: >= LM_TAG_INLET).
static bool is_cap(LmSurface s, LmInt tag)
{
  const char *name = NULL; // (LmTagTableName is not exported to this module)
  for (LmInt i = 0; i < s->tags.n; i++)
    if (s->tags.id[i] == tag) name = s->tags.name[i];
  if (!name) return tag >= LM_TAG_INLET;
  return !strncmp(name, "inlet", 5) || !strncmp(name, "outlet", 6);
}

// per tag number: is it a cap (all false when not extend)
static std::vector<char> cap_table(LmSurface s, bool extend)
{
  LmInt maxtag = 0;
  for (LmInt t = 0; t < s->ntri; t++) maxtag = std::max(maxtag, s->tag[t]);
  std::vector<char> cap((size_t)maxtag + 1, 0);
  for (LmInt tag = 0; tag <= maxtag && extend; tag++) cap[tag] = is_cap(s, tag);
  return cap;
}

static void cap_extensions(LmSurface s, const std::vector<char> &cap, std::vector<openvdb::Vec3s> &pts, std::vector<openvdb::Vec3I> &tris, std::vector<double> &rcap)
{
  LmInt maxtag = (LmInt)cap.size() - 1;
  pts.resize((size_t)s->np);
  for (LmInt v = 0; v < s->np; v++) pts[v] = openvdb::Vec3s((float)s->xyz[3 * v], (float)s->xyz[3 * v + 1], (float)s->xyz[3 * v + 2]);
  rcap.assign((size_t)s->np, 0.0);
  std::vector<char> onwall((size_t)s->np, 0);
  tris.clear();
  for (LmInt t = 0; t < s->ntri; t++)
    if (!cap[s->tag[t]]) {
      tris.push_back(openvdb::Vec3I(s->tri[3 * t], s->tri[3 * t + 1], s->tri[3 * t + 2]));
      for (int k = 0; k < 3; k++) onwall[s->tri[3 * t + k]] = 1;
    }
  for (LmInt tag = 0; tag <= maxtag; tag++) {
    if (!cap[tag]) continue;
    std::vector<LmInt> ct;
    double             N[3] = {0, 0, 0};
    for (LmInt t = 0; t < s->ntri; t++)
      if (s->tag[t] == tag) {
        const LmInt *v = s->tri + 3 * t;
        double       e1[3], e2[3], c[3];
        LmSub3(s->xyz + 3 * v[1], s->xyz + 3 * v[0], e1);
        LmSub3(s->xyz + 3 * v[2], s->xyz + 3 * v[0], e2);
        LmCross3(e1, e2, c);
        for (int i = 0; i < 3; i++) N[i] += c[i];
        ct.push_back(t);
      }
    if (ct.empty()) continue;
    double area2 = LmNorm3(N), r = std::sqrt(0.5 * area2 / PETSC_PI), len = 1.25 * r;
    if (!(area2 > 0)) { // not a planar cut (a closed cap set with no net area): keep it as it is
      for (LmInt t : ct) tris.push_back(openvdb::Vec3I(s->tri[3 * t], s->tri[3 * t + 1], s->tri[3 * t + 2]));
      continue;
    }
    // the cap's directed edges (the rim: edges of one cap triangle) and translated copies of its points
    std::vector<std::pair<LmInt, LmInt>> edges;
    for (LmInt t : ct)
      for (int k = 0; k < 3; k++) edges.push_back({s->tri[3 * t + k], s->tri[3 * t + (k + 1) % 3]});
    std::vector<std::pair<LmInt, LmInt>> sorted(edges);
    std::sort(sorted.begin(), sorted.end());
    std::vector<LmInt> cv;
    for (auto &e : edges) cv.push_back(e.first);
    std::sort(cv.begin(), cv.end());
    cv.erase(std::unique(cv.begin(), cv.end()), cv.end());
    std::vector<LmInt> cid(cv.size());
    for (size_t i = 0; i < cv.size(); i++) {
      LmInt v = cv[i];
      cid[i]  = (LmInt)pts.size();
      pts.push_back(openvdb::Vec3s((float)(s->xyz[3 * v] + len * N[0] / area2), (float)(s->xyz[3 * v + 1] + len * N[1] / area2), (float)(s->xyz[3 * v + 2] + len * N[2] / area2)));
      if (!onwall[v]) rcap[v] = r;
    }
    auto id = [&](LmInt v) { return cid[std::lower_bound(cv.begin(), cv.end(), v) - cv.begin()]; };
    for (LmInt t : ct) tris.push_back(openvdb::Vec3I(id(s->tri[3 * t]), id(s->tri[3 * t + 1]), id(s->tri[3 * t + 2])));
    for (auto &e : edges) {
      if (std::binary_search(sorted.begin(), sorted.end(), std::make_pair(e.second, e.first))) continue; // interior edge
      // rim edge a->b (as in the cap triangle; the wall has b->a): the side strip keeps a->b
      LmInt a = e.first, b = e.second, a2 = id(a), b2 = id(b);
      tris.push_back(openvdb::Vec3I(a, b, b2));
      tris.push_back(openvdb::Vec3I(a, b2, a2));
    }
  }
}

// Area-weighted unit vertex normals of s into n (3 per point), over all triangles or (cap given) over the
// non-cap ones; a point with no such triangle takes fallback's normal (or 0 without one).
static void vertex_normals(LmSurface s, const std::vector<char> *cap, const std::vector<double> *fallback, std::vector<double> &n)
{
  n.assign(3 * (size_t)s->np, 0.0);
  for (LmInt t = 0; t < s->ntri; t++) {
    if (cap && (*cap)[s->tag[t]]) continue;
    const LmInt *v = s->tri + 3 * t;
    double       e1[3], e2[3], c[3];
    LmSub3(s->xyz + 3 * v[1], s->xyz + 3 * v[0], e1);
    LmSub3(s->xyz + 3 * v[2], s->xyz + 3 * v[0], e2);
    LmCross3(e1, e2, c);
    for (int k = 0; k < 3; k++)
      for (int i = 0; i < 3; i++) n[3 * v[k] + i] += c[i];
  }
  for (LmInt v = 0; v < s->np; v++) {
    double l = LmNorm3(&n[3 * v]);
    for (int i = 0; i < 3; i++) n[3 * v + i] = l > 0 ? n[3 * v + i] / l : (fallback ? (*fallback)[3 * v + i] : 0);
  }
}

extern "C" PetscErrorCode LmSizeFieldVdbBuild(LmSizeField sf, LmSurface s)
{
  PetscFunctionBegin;
  openvdb::initialize();
  double lo[3] = {PETSC_MAX_REAL, PETSC_MAX_REAL, PETSC_MAX_REAL}, hi[3] = {-PETSC_MAX_REAL, -PETSC_MAX_REAL, -PETSC_MAX_REAL}, diag;
  for (LmInt i = 0; i < s->np; i++)
    for (int d = 0; d < 3; d++) {
      lo[d] = std::min(lo[d], s->xyz[3 * (size_t)i + d]);
      hi[d] = std::max(hi[d], s->xyz[3 * (size_t)i + d]);
    }
  diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
  // vertex normals (area weighted) and vertex neighbours through triangles
  std::vector<double> nrm, hv((size_t)s->np, LmSizeFieldClampValue(sf, sf->h));
  double              elen = 0;
  vertex_normals(s, NULL, NULL, nrm);
  for (LmInt t = 0; t < s->ntri; t++) elen += LmDist3(s->xyz + 3 * s->tri[3 * t], s->xyz + 3 * s->tri[3 * t + 1]);
  elen /= s->ntri;
  double vs = sf->voxel > 0 ? sf->voxel : std::max(diag / 400, elen * 0.5);
  auto   xform = openvdb::math::Transform::createLinearTransform(vs);
  if (sf->radius > 0) {
    std::vector<openvdb::Vec3s> pts;
    std::vector<openvdb::Vec3I> tris;
    std::vector<openvdb::Vec4I> quads;
    std::vector<double>         rcap;
    std::vector<char>           cap = cap_table(s, sf->closed); // an open surface: no cap extended
    cap_extensions(s, cap, pts, tris, rcap);
    float band = (float)std::min(64.0, std::max(8.0, 0.25 * diag / vs));
    // a closed surface needs the distances inside only: a signed field with a 3-voxel outer band (its
    // magnitude is the unsigned distance inside) costs a fraction of the two-sided unsigned band (arch
    // phantom capped, 87k triangles, -remesh_size_radius 0.4: size field 14.7 -> 3.2 s CPU)
    auto udf = sf->closed ? openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(*xform, pts, tris, quads, 3.0f, band)
                          : openvdb::tools::meshToUnsignedDistanceField<openvdb::FloatGrid>(*xform, pts, tris, quads, band);
    openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> smp(*udf);
    double rmax = band * vs;
    // walk directions: the normals of the wall triangles only (a rim point's full normal leans 45 degrees
    // towards the cap's)
    std::vector<double> wn;
    vertex_normals(s, &cap, &nrm, wn);
    for (LmInt v = 0; v < s->np; v++) {
      const double *p = s->xyz + 3 * v;
      double        best = 0, prev = -1;
      if (rcap[v] > 0) { // a point inside a cap: the cap's radius (its inward normal runs along the vessel)
        hv[v] = sf->radius * rcap[v];
        continue;
      }
      for (double d = 0.5 * vs; d < rmax; d += 0.5 * vs) {
        double val = std::fabs(smp.wsSample(openvdb::Vec3d(p[0] - d * wn[3 * v], p[1] - d * wn[3 * v + 1], p[2] - d * wn[3 * v + 2])));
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
  for (LmInt v = 0; v < s->np; v++) hv[v] = LmSizeFieldClampValue(sf, hv[v]);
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
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(0.0f);
  grid->setTransform(xform);
  auto   acc = grid->getAccessor();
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
  // triangles larger than the stamps (flat caps keep a few large input triangles): their interior is
  // stamped too, at points spaced one voxel apart with the linearly interpolated value, so every surface
  // point lies in the band
  for (LmInt t = 0; t < s->ntri; t++) {
    const LmInt *v = s->tri + 3 * t;
    double       lmax = std::max({LmDist3(s->xyz + 3 * v[0], s->xyz + 3 * v[1]), LmDist3(s->xyz + 3 * v[1], s->xyz + 3 * v[2]), LmDist3(s->xyz + 3 * v[2], s->xyz + 3 * v[0])});
    if (lmax <= 2 * vs) continue;
    int m = (int)std::min(4096.0, std::ceil(lmax / vs));
    for (int a = 0; a <= m; a++)
      for (int b = 0; a + b <= m; b++) {
        double wa = (double)a / m, wb = (double)b / m, wc = 1 - wa - wb, x[3];
        for (int i = 0; i < 3; i++) x[i] = wa * s->xyz[3 * v[0] + i] + wb * s->xyz[3 * v[1] + i] + wc * s->xyz[3 * v[2] + i];
        float          h = (float)(wa * hv[v[0]] + wb * hv[v[1]] + wc * hv[v[2]]);
        openvdb::Coord c = xform->worldToIndexCellCentered(openvdb::Vec3d(x[0], x[1], x[2]));
        for (int i = -1; i <= 1; i++)
          for (int j = -1; j <= 1; j++)
            for (int k = -1; k <= 1; k++) {
              openvdb::Coord q(c.x() + i, c.y() + j, c.z() + k);
              float          old;
              if (acc.probeValue(q, old) && old <= h) continue;
              acc.setValue(q, h);
            }
      }
  }
  sf->hfar     = s->np ? hs / s->np : sf->h;
  sf->grid     = new openvdb::FloatGrid::Ptr(grid);
  sf->sample   = grid_sample;
  sf->gridfree = grid_free;
  PetscFunctionReturn(0);
}
