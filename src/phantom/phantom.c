/* Phantom options and the generation driver: model -> voxels -> marching cubes -> open ends ->
 * largest piece.  See lmphantom.h and docs/phantoms.md. */
#include "phantom_impl.h"
#include <math.h>
#include <string.h>

static const char *const type_names[] = {"arch", "pipe", "bifurcation", "aneurysm"};

const char *LmPhantomTypeName(LmPhantomType type) { return (int)type >= 0 && (int)type < 4 ? type_names[type] : "unknown"; }

PetscErrorCode LmPhantomTypeFromName(const char *name, LmPhantomType *type)
{
  PetscFunctionBegin;
  for (int k = 0; k < 4; k++)
    if (name && !strcmp(name, type_names[k])) {
      *type = (LmPhantomType)k;
      PetscFunctionReturn(0);
    }
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "phantom: unknown phantom '%s' (expected arch, pipe, bifurcation or aneurysm)", name ? name : "(none)");
}

PetscErrorCode LmPhantomOptionsDefault(LmPhantomType type, LmPhantomOptions *o)
{
  const double spacing[4] = {0.5, 0.5, 0.25, 0.2};

  PetscFunctionBegin;
  PetscCheck((int)type >= 0 && (int)type < 4, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "phantom: bad type %d", (int)type);
  PetscCall(PetscMemzero(o, sizeof(*o)));
  o->type          = type;
  o->spacing       = spacing[type];
  o->noise         = 0.25;
  o->blur          = 0.6;
  o->seed          = 1;
  o->open          = PETSC_TRUE;
  o->scale         = 1.0;
  o->exact         = PETSC_FALSE;
  o->pipe_diameter = 10.0;
  o->pipe_length   = 60.0;
  o->crotch_round  = PETSC_TRUE;
  o->gap           = 0.0;
  PetscFunctionReturn(0);
}

PetscErrorCode LmPhantomOptionsFromCommandLine(LmPhantomOptions *o)
{
  const char *crotch[] = {"sharp", "round", "LmPhantomCrotch", "", NULL};
  PetscInt    cr       = o->crotch_round ? 1 : 0;

  PetscFunctionBegin;
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "lumen phantom options", "phantom");
  PetscCall(PetscOptionsReal("-phantom_spacing", "voxel spacing h (mm, before -phantom_scale)", "", o->spacing, &o->spacing, NULL));
  PetscCall(PetscOptionsReal("-phantom_noise", "amplitude of the smooth random perturbation of the wall, fraction of the spacing", "", o->noise, &o->noise, NULL));
  PetscCall(PetscOptionsReal("-phantom_blur", "partial-volume ramp width in voxels (0: binary label map, full staircase)", "", o->blur, &o->blur, NULL));
  PetscCall(PetscOptionsInt("-phantom_seed", "noise seed (same seed, same bytes)", "", o->seed, &o->seed, NULL));
  PetscCall(PetscOptionsBool("-phantom_open", "open ends cut by planes (1) or closed marching-cubes caps (0)", "", o->open, &o->open, NULL));
  PetscCall(PetscOptionsReal("-phantom_scale", "multiply all lengths (spacing included)", "", o->scale, &o->scale, NULL));
  PetscCall(PetscOptionsBool("-phantom_exact", "pipe: analytic structured cylinder with the exact radius instead of voxels", "", o->exact, &o->exact, NULL));
  PetscCall(PetscOptionsReal("-phantom_diameter", "pipe diameter (mm)", "", o->pipe_diameter, &o->pipe_diameter, NULL));
  PetscCall(PetscOptionsReal("-phantom_length", "pipe length (mm)", "", o->pipe_length, &o->pipe_length, NULL));
  PetscCall(PetscOptionsEList("-phantom_crotch", "bifurcation flow divider", "", crotch, 2, crotch[cr], &cr, NULL));
  PetscCall(PetscOptionsReal("-phantom_gap", "bifurcation: wall-to-wall gap between the daughters (mm; 0 = anatomical)", "", o->gap, &o->gap, NULL));
  PetscOptionsEnd();
  o->crotch_round = cr ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(0);
}

static PetscErrorCode check_options(const LmPhantomOptions *o)
{
  PetscFunctionBegin;
  PetscCheck((int)o->type >= 0 && (int)o->type < 4, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "phantom: bad type %d", (int)o->type);
  PetscCheck(isfinite(o->scale) && o->scale > 0 && o->scale <= 1e3, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-phantom_scale %g: must be in (0, 1000]", o->scale);
  PetscCheck(isfinite(o->spacing) && o->spacing >= 0.02 && o->spacing <= 5, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-phantom_spacing %g: must be in [0.02, 5] mm", o->spacing);
  PetscCheck(isfinite(o->noise) && o->noise >= 0 && o->noise <= 2, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-phantom_noise %g: must be in [0, 2] (fraction of the spacing)", o->noise);
  PetscCheck(isfinite(o->blur) && o->blur >= 0 && o->blur <= 4, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-phantom_blur %g: must be in [0, 4] voxels", o->blur);
  PetscCheck(o->seed >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-phantom_seed %d: must be >= 0", (int)o->seed);
  if (o->type == LM_PHANTOM_PIPE) {
    PetscCheck(isfinite(o->pipe_diameter) && o->pipe_diameter > 0 && o->pipe_diameter <= 1e3, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-phantom_diameter %g: must be in (0, 1000] mm", o->pipe_diameter);
    PetscCheck(isfinite(o->pipe_length) && o->pipe_length > 0 && o->pipe_length <= 1e4, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-phantom_length %g: must be in (0, 10000] mm", o->pipe_length);
    PetscCheck(o->pipe_diameter >= 4 * o->spacing, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-phantom_diameter %g: needs at least 4 voxels across (spacing %g)", o->pipe_diameter, o->spacing);
  } else PetscCheck(!o->exact, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-phantom_exact: only the pipe has an exact variant");
  if (o->type == LM_PHANTOM_BIFURCATION) PetscCheck(isfinite(o->gap) && o->gap >= 0 && o->gap <= 5, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-phantom_gap %g: must be in [0, 5] mm", o->gap);
  PetscFunctionReturn(0);
}

double LmPhEndExtension(const LmPhantomOptions *o, double h) { return o->open ? PetscMax(2.0 * o->scale, 4 * h) : 0.0; }

PetscErrorCode LmPhAddScaledVessel(LmPhantomModel m, const LmPhantomOptions *o, double h, int n, const LmPhCtrl *c, double blend, LmPhEndKind start, LmPhEndKind finish)
{
  LmPhCtrl *d;
  double    rmin = PETSC_MAX_REAL, ds;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1(n, &d));
  for (int i = 0; i < n; i++) {
    for (int k = 0; k < 3; k++) d[i].x[k] = c[i].x[k] * o->scale;
    d[i].r = c[i].r * o->scale;
    rmin   = PetscMin(rmin, d[i].r);
  }
  /* spline step: a quarter of the smallest radius, within [0.1, 2] mm: the chord error and the crease
     between consecutive cones stay far below a voxel (curvature radii are >= 8 mm) */
  ds = PetscMin(2.0 * o->scale, PetscMax(0.25 * rmin, 0.1 * o->scale));
  PetscCall(LmPhModelAddVessel(m, n, d, blend * o->scale, start, finish, LmPhEndExtension(o, h), ds));
  PetscCall(PetscFree(d));
  PetscFunctionReturn(0);
}

PetscErrorCode LmPhantomModelCreate(const LmPhantomOptions *o, LmPhantomModel *m)
{
  double h;

  PetscFunctionBegin;
  PetscCall(check_options(o));
  h = o->spacing * o->scale;
  PetscCall(LmPhModelNew(m));
  switch (o->type) {
  case LM_PHANTOM_ARCH: PetscCall(LmPhBuildArch(o, h, *m)); break;
  case LM_PHANTOM_PIPE: PetscCall(LmPhBuildPipe(o, h, *m)); break;
  case LM_PHANTOM_BIFURCATION: PetscCall(LmPhBuildBifurcation(o, h, *m)); break;
  case LM_PHANTOM_ANEURYSM: PetscCall(LmPhBuildAneurysm(o, h, *m)); break;
  }
  PetscCall(LmPhModelFinish(*m));
  PetscFunctionReturn(0);
}

PetscErrorCode LmPhantomGenerate(const LmPhantomOptions *o, LmSurface *s, LmPhantomInfo *info)
{
  LmPhantomModel m = NULL;
  LmPhantomInfo  inf;
  PetscLogDouble t0, t1;
  double         h;

  PetscFunctionBegin;
  PetscCall(PetscTime(&t0));
  PetscCall(check_options(o));
  PetscCall(PetscMemzero(&inf, sizeof(inf)));
  h = o->spacing * o->scale;
  PetscCall(LmSurfaceCreate(s));
  PetscCall(PetscSNPrintf((*s)->name, sizeof((*s)->name), "phantom %s", LmPhantomTypeName(o->type)));
  PetscCall(LmTagTableSetStandard(&(*s)->tags, LM_TAG_WALL));
  if (o->type == LM_PHANTOM_PIPE && o->exact) PetscCall(LmPhExactPipe(o, h, *s, &inf));
  else {
    PetscCall(LmPhantomModelCreate(o, &m));
    PetscCall(LmPhVoxelize(m, o, h, *s, &inf));
    PetscCheck((*s)->ntri > 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "phantom %s: marching cubes found no surface", LmPhantomTypeName(o->type));
    if (o->open) PetscCall(LmPhClipEnds(*s, m->end, m->nends, h, LmPhEndExtension(o, h), o->noise));
    PetscCall(LmPhKeepLargestComponent(*s, &inf.ndropped));
    {
      /* a spacing too coarse for the smallest vessel loses or merges ends: refuse rather than mislead */
      LmSurfaceTopology t;
      double            rmin = PETSC_MAX_REAL;
      PetscCall(LmSurfaceComputeTopology(*s, &t));
      for (int k = 0; k < m->nends; k++) rmin = PetscMin(rmin, m->end[k].radius);
      PetscCheck(t.nnonmanifold_edges == 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "phantom %s: %d non-manifold edges in the marching-cubes surface", LmPhantomTypeName(o->type), (int)t.nnonmanifold_edges);
      PetscCheck(t.nboundary_loops == (o->open ? m->nends : 0), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "phantom %s: -phantom_spacing %g is too coarse: the surface has %d open ends instead of %d (the smallest end radius is %g mm; use a spacing below about %g)", LmPhantomTypeName(o->type), o->spacing, (int)t.nboundary_loops, o->open ? m->nends : 0, rmin / o->scale, 0.5 * rmin / o->scale);
    }
    inf.nends = m->nends;
    for (int k = 0; k < m->nends; k++) inf.end[k] = m->end[k];
    PetscCall(LmPhantomModelDestroy(&m));
  }
  PetscCall(LmSurfaceInvalidate(*s));
  PetscCall(PetscTime(&t1));
  inf.time_total = t1 - t0;
  if (info) *info = inf;
  PetscFunctionReturn(0);
}
