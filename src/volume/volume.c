/* LmVolumeMesher: boundary layers (LmLayersApply) then the TetGen core (LmCoreFill) on the layers'
 * inner boundary, assembled into one tagged volume; and the conformity check used by its report and
 * the tests (faces matched by sorted vertex lists). */
#include "lmvolume.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct _p_LmVolumeMesher {
  LmVolumeOptions opt;
  LmLayers        bl;
  LmVolumeReport  rep;
  LmSizeField     sf;     /* the core's target size field (-volume_size*), used when use_sf */
  PetscBool       use_sf, match;
  double          sf_scale; /* scale applied by -volume_size_match (undone before the next apply) */
};

PetscErrorCode LmVolumeMesherCreate(LmVolumeMesher *vm)
{
  PetscFunctionBegin;
  PetscCall(PetscNew(vm));
  (*vm)->opt.ratio       = 1.3;
  (*vm)->opt.mindihedral = 12;
  (*vm)->opt.maxdihedral = 150;
  (*vm)->opt.grading     = 1.3;
  (*vm)->opt.check_dihedral = 10;
  (*vm)->sf_scale        = 1;
  PetscCall(LmSizeFieldCreate(&(*vm)->sf));
  PetscCall(LmLayersCreate(&(*vm)->bl));
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeMesherDestroy(LmVolumeMesher *vm)
{
  PetscFunctionBegin;
  if (!*vm) PetscFunctionReturn(0);
  PetscCall(LmLayersDestroy(&(*vm)->bl));
  PetscCall(LmSizeFieldDestroy(&(*vm)->sf));
  PetscCall(PetscFree(*vm));
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeMesherGetOptions(LmVolumeMesher vm, LmVolumeOptions **vo, LmLayersOptions **lo)
{
  PetscFunctionBegin;
  if (vo) *vo = &vm->opt;
  if (lo) PetscCall(LmLayersGetOptions(vm->bl, lo));
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeMesherSetFromOptions(LmVolumeMesher vm)
{
  LmVolumeOptions *o = &vm->opt;

  PetscFunctionBegin;
  {
    PetscBool a, b, c;
    /* the core's target sizes: the size field of src/sizefield with the prefix volume_ (-volume_size h,
       -volume_size_radius f, -volume_size_curvature n, -volume_size_min/max, -volume_gradation) */
    const char *pos[] = {"-volume_size", "-volume_size_radius", "-volume_size_curvature"};
    for (int k = 0; k < 3; k++) {
      PetscReal x;
      PetscBool set;
      PetscCall(PetscOptionsGetReal(NULL, NULL, pos[k], &x, &set));
      PetscCheck(!set || (x > 0 && x < PETSC_INFINITY), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "%s %g: must be positive", pos[k], x);
    }
    PetscCall(LmSizeFieldSetFromOptions(vm->sf, "volume_"));
    PetscCall(PetscOptionsHasName(NULL, NULL, "-volume_size", &a));
    PetscCall(PetscOptionsHasName(NULL, NULL, "-volume_size_radius", &b));
    PetscCall(PetscOptionsHasName(NULL, NULL, "-volume_size_curvature", &c));
    vm->use_sf = a || b || c ? PETSC_TRUE : PETSC_FALSE;
  }
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "Volume meshing", "volume");
  PetscCall(PetscOptionsReal("-volume_grading", "core sizes grow by at most (g-1) per unit distance from the core boundary's edge length to the -volume_size* target", "LmVolumeMesherSetFromOptions", o->grading, &o->grading, NULL));
  PetscCall(PetscOptionsBool("-volume_size_match", "scale the -volume_size* field so that it matches the surface's edge lengths at the wall (the remesher's scaling)", "LmVolumeMesherSetFromOptions", vm->match, &vm->match, NULL));
  PetscCall(PetscOptionsReal("-volume_quality", "TetGen radius-edge ratio bound", "LmVolumeMesherSetFromOptions", o->ratio, &o->ratio, NULL));
  PetscCall(PetscOptionsReal("-volume_min_dihedral", "TetGen dihedral angle bound (degrees)", "LmVolumeMesherSetFromOptions", o->mindihedral, &o->mindihedral, NULL));
  PetscCall(PetscOptionsReal("-volume_max_dihedral", "TetGen optimisation: largest dihedral angle to remove (degrees)", "LmVolumeMesherSetFromOptions", o->maxdihedral, &o->maxdihedral, NULL));
  PetscCall(PetscOptionsBool("-volume_no_layers", "no boundary layers: fill the surface directly", "LmVolumeMesherSetFromOptions", o->no_layers, &o->no_layers, NULL));
  PetscCall(PetscOptionsString("-volume_tetgen", "extra TetGen switches appended to the defaults", "LmVolumeMesherSetFromOptions", o->tetgen, o->tetgen, sizeof(o->tetgen), NULL));
  PetscCall(PetscOptionsReal("-volume_check_dihedral", "fail when the core's smallest dihedral angle is below this (degrees; 0: no check)", "LmVolumeMesherSetFromOptions", o->check_dihedral, &o->check_dihedral, NULL));
  PetscCall(PetscOptionsBool("-volume_verbose", "print TetGen's statistics", "LmVolumeMesherSetFromOptions", o->verbose, &o->verbose, NULL));
  PetscOptionsEnd();
  PetscCheck(o->grading >= 1 && o->grading <= 10, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-volume_grading %g: must be in [1,10]", o->grading);
  PetscCheck(o->ratio >= 1.0 && o->ratio <= 10, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-volume_quality %g: must be in [1,10] (TetGen cannot reach below about 1.1)", o->ratio);
  PetscCheck(o->maxdihedral == 0 || (o->maxdihedral >= 120 && o->maxdihedral < 180), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-volume_max_dihedral %g: must be 0 (default) or in [120,180)", o->maxdihedral);
  PetscCheck(o->check_dihedral >= 0 && o->check_dihedral <= 30, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-volume_check_dihedral %g: must be in [0,30] degrees", o->check_dihedral);
  PetscCheck(o->mindihedral >= 0 && o->mindihedral <= 18, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-volume_min_dihedral %g: must be in [0,18] degrees", o->mindihedral);
  PetscCall(LmLayersSetFromOptions(vm->bl));
  PetscFunctionReturn(0);
}

static double now(void)
{
  PetscLogDouble t;
  PetscTime(&t);
  return (double)t;
}

/* Project every point of each cap (rim included) on the cap's plane (area-weighted normal through the
   area-weighted centroid), so that caps are planar to rounding whatever the input; returns the largest
   move.  A point on two caps is left alone (the layer stage rejects it). */
static PetscErrorCode flatten_caps(LmSurface s, double *maxmove)
{
  LmInt *cap;

  PetscFunctionBegin;
  *maxmove = 0;
  PetscCall(PetscMalloc1(s->np, &cap));
  for (LmInt k = 0; k < s->tags.n; k++) {
    LmInt  g = s->tags.id[k];
    double n[3] = {0, 0, 0}, c[3] = {0, 0, 0}, A = 0, l;
    if (g == LM_TAG_WALL) continue;
    for (LmInt i = 0; i < s->np; i++) cap[i] = 0;
    for (LmInt f = 0; f < s->ntri; f++) {
      const LmInt *q = &s->tri[3 * f];
      double       u[3], w[3], x[3], a;
      if (s->tag[f] != g) continue;
      LmSub3(&s->xyz[3 * q[1]], &s->xyz[3 * q[0]], u);
      LmSub3(&s->xyz[3 * q[2]], &s->xyz[3 * q[0]], w);
      LmCross3(u, w, x);
      a = 0.5 * LmNorm3(x);
      for (int i = 0; i < 3; i++) {
        n[i] += x[i];
        c[i] += a * (s->xyz[3 * q[0] + i] + s->xyz[3 * q[1] + i] + s->xyz[3 * q[2] + i]) / 3;
        cap[q[i]] = 1;
      }
      A += a;
    }
    l = LmNorm3(n);
    if (A == 0 || l == 0) continue;
    for (int i = 0; i < 3; i++) {
      n[i] /= l;
      c[i] /= A;
    }
    for (LmInt p = 0; p < s->np; p++) {
      double d[3], h;
      if (!cap[p]) continue;
      LmSub3(&s->xyz[3 * p], c, d);
      h = LmDot3(d, n);
      for (int i = 0; i < 3; i++) s->xyz[3 * p + i] -= h * n[i];
      *maxmove = PetscMax(*maxmove, PetscAbsReal(h));
    }
  }
  PetscCall(PetscFree(cap));
  PetscFunctionReturn(0);
}

/* -volume_size_match: scale the field by the median over wall points of (mean incident edge length / h) */
static PetscErrorCode match_field(LmVolumeMesher vm, LmSurface s)
{
  double *len, *cnt, *r;
  LmInt   n = 0;

  PetscFunctionBegin;
  PetscCall(LmSizeFieldScale(vm->sf, 1 / vm->sf_scale));
  vm->sf_scale = 1;
  PetscCall(PetscCalloc1(s->np, &len));
  PetscCall(PetscCalloc1(s->np, &cnt));
  PetscCall(PetscMalloc1(s->np, &r));
  for (LmInt f = 0; f < s->ntri; f++) {
    if (s->tag[f] != LM_TAG_WALL) continue;
    for (int i = 0; i < 3; i++) {
      LmInt a = s->tri[3 * f + i], b = s->tri[3 * f + (i + 1) % 3];
      double l = LmDist3(&s->xyz[3 * a], &s->xyz[3 * b]);
      len[a] += l, cnt[a] += 1, len[b] += l, cnt[b] += 1;
    }
  }
  for (LmInt v = 0; v < s->np; v++)
    if (cnt[v] > 0) r[n++] = len[v] / cnt[v] / LmSizeFieldEvaluate(vm->sf, &s->xyz[3 * v]);
  if (n) {
    PetscCall(PetscSortReal(n, r));
    vm->sf_scale = r[n / 2];
    PetscCheck(vm->sf_scale > 0 && isfinite(vm->sf_scale), PETSC_COMM_SELF, PETSC_ERR_PLIB, "%s: -volume_size_match: bad scale %g", s->name, vm->sf_scale);
    PetscCall(LmSizeFieldScale(vm->sf, vm->sf_scale));
  }
  PetscCall(PetscFree(len));
  PetscCall(PetscFree(cnt));
  PetscCall(PetscFree(r));
  PetscFunctionReturn(0);
}

static void tet_dihedrals(const double *P, const LmInt *c, double *dmin, double *dmax);

/* triangle quality kappa = 2 r_in / R_circ = (-a+b+c)(a-b+c)(a+b-c)/(abc) */
static double tri_kappa(const double *a, const double *b, const double *c)
{
  double x = LmDist3(b, c), y = LmDist3(c, a), z = LmDist3(a, b);
  if (!(x > 0 && y > 0 && z > 0)) return 0;
  return PetscMax(0.0, (-x + y + z) * (x - y + z) * (x + y - z) / (x * y * z));
}

static void tri_unit_normal(const double *P, const LmInt *t, double n[3])
{
  double u[3], w[3], l;
  LmSub3(&P[3 * t[1]], &P[3 * t[0]], u);
  LmSub3(&P[3 * t[2]], &P[3 * t[0]], w);
  LmCross3(u, w, n);
  l = LmNorm3(n);
  for (int i = 0; i < 3; i++) n[i] /= l > 0 ? l : 1;
}

/* What the check found, for its error: the worst core tet (where, how many below the bound), its faces and
   points on the core boundary b (b's points are v's), the smallest quality of those boundary faces and the
   largest turn of b's normal across their edges (a fold of the layer's inner surface). */
static PetscErrorCode core_diagnose(LmVolume v, LmSurface b, double bound, char *what, size_t len)
{
  static const int tf[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  LmInt            worst = -1, nbelow = 0, nbf = 0, nbp = 0;
  double           wq = 180, kmin = 1, turn = 0, g[3] = {0, 0, 0};
  char            *onb;

  PetscFunctionBegin;
  for (LmInt t = 0; t < v->ntet; t++) {
    double dmin = 180, dmax = 0;
    if (v->tet_region[t] != LM_REGION_FLUID_CORE) continue;
    tet_dihedrals(v->xyz, &v->tet[4 * t], &dmin, &dmax);
    nbelow += dmin < bound;
    if (dmin < wq) wq = dmin, worst = t;
  }
  if (worst < 0) {
    PetscCall(PetscSNPrintf(what, len, "no core tet"));
    PetscFunctionReturn(0);
  }
  const LmInt *c = &v->tet[4 * worst];
  PetscCall(PetscCalloc1(v->np, &onb));
  for (LmInt k = 0; k < 3 * b->ntri; k++) onb[b->tri[k]] = 1;
  for (int i = 0; i < 4; i++) {
    nbp += onb[c[i]];
    for (int d = 0; d < 3; d++) g[d] += 0.25 * v->xyz[3 * c[i] + d];
  }
  for (LmInt f = 0; f < b->ntri; f++) {
    const LmInt *q = &b->tri[3 * f];
    for (int k = 0; k < 4; k++) {
      LmInt a = c[tf[k][0]], e = c[tf[k][1]], h = c[tf[k][2]];
      if (!((q[0] == a || q[1] == a || q[2] == a) && (q[0] == e || q[1] == e || q[2] == e) && (q[0] == h || q[1] == h || q[2] == h))) continue;
      double n0[3];
      nbf++;
      kmin = PetscMin(kmin, tri_kappa(&v->xyz[3 * q[0]], &v->xyz[3 * q[1]], &v->xyz[3 * q[2]]));
      tri_unit_normal(v->xyz, q, n0);
      /* b's triangles across the edges of this face */
      for (LmInt u = 0; u < b->ntri; u++) {
        const LmInt *r = &b->tri[3 * u];
        int          shared = 0;
        double       n1[3];
        if (u == f) continue;
        for (int i = 0; i < 3; i++) shared += r[i] == q[0] || r[i] == q[1] || r[i] == q[2];
        if (shared != 2) continue;
        tri_unit_normal(v->xyz, r, n1);
        turn = PetscMax(turn, acos(PetscMax(-1.0, PetscMin(1.0, LmDot3(n0, n1)))) * 180 / PETSC_PI);
      }
    }
  }
  PetscCall(PetscFree(onb));
  if (nbf) PetscCall(PetscSNPrintf(what, len, "%d core tets below it, the worst at (%g %g %g) with %d of its faces on the core's boundary (the layer's inner surface or a cap, kept exactly), the worst of them of quality kappa %.3f, the boundary's normal turning by up to %.0f degrees across their edges", (int)nbelow, g[0], g[1], g[2], (int)nbf, kmin, turn));
  else PetscCall(PetscSNPrintf(what, len, "%d core tets below it, the worst at (%g %g %g) with %d of its points on the core's boundary", (int)nbelow, g[0], g[1], g[2], (int)nbp));
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeMesherApply(LmVolumeMesher vm, LmSurface s_in, LmVolume *vout)
{
  LmVolume           v;
  LmSurface          core, s;
  LmVolumeConformity cf;
  double             t0 = now();

  PetscFunctionBegin;
  PetscCall(PetscMemzero(&vm->rep, sizeof(vm->rep)));
  PetscCall(LmSurfaceDuplicate(s_in, &s));
  PetscCall(PetscSNPrintf(s->name, sizeof(s->name), "%s", s_in->name));
  PetscCall(flatten_caps(s, &vm->rep.cap_flatten));
  if (vm->opt.no_layers) {
    PetscCall(LmVolumeCreate(&v));
    PetscCall(PetscSNPrintf(v->name, sizeof(v->name), "%s", s->name));
    PetscCall(LmVolumeReserve(v, s->np, 0, 0, s->ntri, 0));
    for (LmInt i = 0; i < s->np; i++) PetscCall(LmVolumeAddPoint(v, &s->xyz[3 * i], NULL));
    for (LmInt f = 0; f < s->ntri; f++) PetscCall(LmVolumeAddBoundaryTri(v, &s->tri[3 * f], s->tag[f], NULL));
    PetscCall(LmTagTableCopy(&s->tags, &v->face_tags));
    PetscCall(LmSurfaceDuplicate(s, &core));
  } else {
    PetscCall(LmLayersApply(vm->bl, s, &v, &core));
    PetscCall(LmLayersGetReport(vm->bl, &vm->rep.layers));
  }
  vm->rep.time_layers = now() - t0;
  t0                  = now();
  PetscCall(LmTagTableSet(&v->region_tags, LM_REGION_FLUID_CORE, "fluid_core"));
  {
    LmVolumeOptions o = vm->opt;
    if (vm->use_sf) {
      /* the grid at the surface's mean edge length (twice the remesher's default spacing: the core
         sizes need the radius to a fraction of it, and the band is 8 times cheaper) */
      double e = 0, bb[6], diag;
      for (LmInt f = 0; f < s->ntri; f++) e += LmDist3(&s->xyz[3 * s->tri[3 * f]], &s->xyz[3 * s->tri[3 * f + 1]]);
      PetscCall(LmSurfaceBoundingBox(s, bb, &diag));
      PetscCall(LmSizeFieldSetVoxelSize(vm->sf, PetscMax(diag / 400, s->ntri ? e / s->ntri : 0)));
      PetscCall(LmSizeFieldBuild(vm->sf, s));
      if (vm->match) PetscCall(match_field(vm, s));
      o.size_field = vm->sf;
    }
    PetscCall(LmCoreFill(core, &o, LM_REGION_FLUID_CORE, v));
  }
  vm->rep.time_core = now() - t0;
  for (LmInt i = 0; i < v->ntet; i++) {
    vm->rep.ncore += v->tet_region[i] == LM_REGION_FLUID_CORE;
    vm->rep.nlayer += v->tet_region[i] == LM_REGION_FLUID_LAYER;
    vm->rep.nsolid += v->tet_region[i] == LM_REGION_WALL_SOLID;
  }
  for (LmInt i = 0; i < v->nprism; i++) {
    vm->rep.nlayer += v->prism_region[i] == LM_REGION_FLUID_LAYER;
    vm->rep.nsolid += v->prism_region[i] == LM_REGION_WALL_SOLID;
  }
  vm->rep.np = v->np;
  PetscCall(LmVolumeComputeConformity(v, LM_REGION_FLUID_CORE, &cf));
  vm->rep.core_min_dihedral = cf.min_dihedral;
  vm->rep.core_max_dihedral = cf.max_dihedral;
  vm->rep.nnonpositive      = cf.nnonpositive;
  PetscCheck(cf.nnonpositive == 0 && cf.nfaces_overshared == 0 && cf.nboundary_untagged == 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "%s: the volume mesh is invalid (%d non-positive cells, %d over-shared faces, %d untagged boundary faces)", s->name, (int)cf.nnonpositive, (int)cf.nfaces_overshared, (int)cf.nboundary_untagged);
  if (vm->opt.check_dihedral > 0 && vm->rep.core_min_dihedral < vm->opt.check_dihedral) {
    char what[512], name[sizeof(s->name)];
    PetscCall(core_diagnose(v, core, vm->opt.check_dihedral, what, sizeof(what)));
    PetscCall(PetscStrncpy(name, s->name, sizeof(name)));
    PetscCall(LmVolumeDestroy(&v));
    PetscCall(LmSurfaceDestroy(&core));
    PetscCall(LmSurfaceDestroy(&s));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: the core's smallest dihedral angle is %.2f degrees, below -volume_check_dihedral %g: %s; the surface is too coarse or folded there (remesh it finer or smoother; -volume_check_dihedral 0 accepts the mesh)", name, vm->rep.core_min_dihedral, vm->opt.check_dihedral, what);
  }
  PetscCall(LmSurfaceDestroy(&core));
  PetscCall(LmSurfaceDestroy(&s));
  *vout = v;
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeMesherGetReport(LmVolumeMesher vm, LmVolumeReport *r)
{
  PetscFunctionBegin;
  *r = vm->rep;
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeMesherReportView(LmVolumeMesher vm)
{
  const LmVolumeReport *r = &vm->rep;

  PetscFunctionBegin;
  if (!vm->opt.no_layers) PetscCall(LmLayersReportView(&r->layers));
  if (r->cap_flatten > 0) PetscCall(PetscPrintf(PETSC_COMM_SELF, "caps flattened onto their planes: largest move %.3g\n", r->cap_flatten));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "volume: %d points, %d core tets, %d layer cells%s; core dihedral %.2f..%.2f deg; %d non-positive cells; layers %.2f s, core %.2f s\n", (int)r->np, (int)r->ncore, (int)r->nlayer, r->nsolid ? " (+ wall solid)" : "", r->core_min_dihedral, r->core_max_dihedral, (int)r->nnonpositive, r->time_layers, r->time_core));
  if (r->nsolid) PetscCall(PetscPrintf(PETSC_COMM_SELF, "  wall solid: %d cells\n", (int)r->nsolid));
  PetscFunctionReturn(0);
}

/* ---- conformity ---------------------------------------------------------------------------- */
typedef struct {
  LmInt k[4]; /* sorted vertices; a triangle has -1 first */
} FaceKey;

static int cmp_key(const void *a, const void *b)
{
  const LmInt *x = ((const FaceKey *)a)->k, *y = ((const FaceKey *)b)->k;
  for (int i = 0; i < 4; i++)
    if (x[i] != y[i]) return x[i] < y[i] ? -1 : 1;
  return 0;
}

static void make_key(const LmInt *c, int n, FaceKey *f)
{
  LmInt t[4] = {-1, -1, -1, -1};
  for (int i = 0; i < n; i++) t[i] = c[i];
  /* insertion sort of 4 */
  for (int i = 1; i < 4; i++)
    for (int j = i; j > 0 && t[j] < t[j - 1]; j--) {
      LmInt x  = t[j];
      t[j]     = t[j - 1];
      t[j - 1] = x;
    }
  memcpy(f->k, t, sizeof(t));
}

static double orient(const double *P, LmInt a, LmInt b, LmInt c, LmInt d)
{
  double u[3], v[3], w[3], x[3];
  LmSub3(&P[3 * b], &P[3 * a], u);
  LmSub3(&P[3 * c], &P[3 * a], v);
  LmSub3(&P[3 * d], &P[3 * a], w);
  LmCross3(v, w, x);
  return LmDot3(u, x);
}

static void tet_dihedrals(const double *P, const LmInt *c, double *dmin, double *dmax)
{
  static const int fc[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  double           n[4][3];
  for (int f = 0; f < 4; f++) {
    double u[3], v[3];
    LmSub3(&P[3 * c[fc[f][1]]], &P[3 * c[fc[f][0]]], u);
    LmSub3(&P[3 * c[fc[f][2]]], &P[3 * c[fc[f][0]]], v);
    LmCross3(u, v, n[f]);
    double l = LmNorm3(n[f]), w[3];
    LmSub3(&P[3 * c[f]], &P[3 * c[fc[f][0]]], w);
    if (LmDot3(w, n[f]) > 0) l = -l; /* outward: away from the opposite vertex */
    for (int i = 0; i < 3; i++) n[f][i] /= l != 0 ? l : 1;
  }
  for (int i = 0; i < 4; i++)
    for (int j = i + 1; j < 4; j++) {
      double cs  = PetscMax(-1.0, PetscMin(1.0, LmDot3(n[i], n[j])));
      double ang = 180 - acos(cs) * 180 / PETSC_PI;
      /* the dihedral is pi minus the angle between the two outward normals */
      *dmin = PetscMin(*dmin, ang);
      *dmax = PetscMax(*dmax, ang);
    }
}

PetscErrorCode LmVolumeComputeConformity(LmVolume v, LmInt region, LmVolumeConformity *c)
{
  static const int tf[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  static const int pf[5][4] = {{0, 1, 2, -1}, {3, 4, 5, -1}, {0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}};
  static const int cor[6][4] = {{0, 1, 2, 3}, {1, 2, 0, 4}, {2, 0, 1, 5}, {3, 5, 4, 0}, {4, 3, 5, 1}, {5, 4, 3, 2}};
  FaceKey         *F, *B;
  size_t           nf = 0, nb = 0;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(c, sizeof(*c)));
  c->min_dihedral = 180;
  PetscCall(PetscMalloc1(4 * (size_t)v->ntet + 5 * (size_t)v->nprism + 1, &F));
  PetscCall(PetscMalloc1((size_t)v->nbtri + v->nbquad + 1, &B));
  for (LmInt t = 0; t < v->ntet; t++) {
    const LmInt *q = &v->tet[4 * t];
    for (int f = 0; f < 4; f++) {
      LmInt x[3] = {q[tf[f][0]], q[tf[f][1]], q[tf[f][2]]};
      make_key(x, 3, &F[nf++]);
    }
    if (!(orient(v->xyz, q[0], q[1], q[2], q[3]) > 0)) c->nnonpositive++;
    if (region < 0 || v->tet_region[t] == region) tet_dihedrals(v->xyz, q, &c->min_dihedral, &c->max_dihedral);
  }
  for (LmInt p = 0; p < v->nprism; p++) {
    const LmInt *q = &v->prism[6 * p];
    for (int f = 0; f < 5; f++) {
      LmInt x[4], n = pf[f][3] < 0 ? 3 : 4;
      for (int i = 0; i < n; i++) x[i] = q[pf[f][i]];
      make_key(x, n, &F[nf++]);
    }
    int ok = 1;
    for (int k = 0; k < 6; k++) ok &= orient(v->xyz, q[cor[k][0]], q[cor[k][1]], q[cor[k][2]], q[cor[k][3]]) > 0;
    if (!ok) c->nnonpositive++;
  }
  for (LmInt t = 0; t < v->nbtri; t++) make_key(&v->btri[3 * t], 3, &B[nb++]);
  for (LmInt t = 0; t < v->nbquad; t++) make_key(&v->bquad[4 * t], 4, &B[nb++]);
  qsort(F, nf, sizeof(FaceKey), cmp_key);
  qsort(B, nb, sizeof(FaceKey), cmp_key);
  for (size_t i = 0; i < nf;) {
    size_t j = i + 1;
    while (j < nf && !cmp_key(&F[i], &F[j])) j++;
    if (j - i == 1) {
      c->nfaces_boundary++;
      if (!bsearch(&F[i], B, nb, sizeof(FaceKey), cmp_key)) c->nboundary_untagged++;
    } else if (j - i == 2) {
      c->nfaces_interior++;
      if (bsearch(&F[i], B, nb, sizeof(FaceKey), cmp_key)) c->ntagged_interior++;
    } else c->nfaces_overshared++;
    i = j;
  }
  PetscCall(PetscFree(F));
  PetscCall(PetscFree(B));
  PetscFunctionReturn(0);
}
