/* lumen phantoms: synthetic segmentation-like vessel surfaces made by the project itself.
 *
 * A phantom is a union of tubes swept along smooth centerlines (and, for the aneurysm, a sac), given as
 * an implicit function phi(x) (approximately the signed distance, negative inside; tubes are blended
 * with a polynomial smooth minimum at junctions).  phi plus a deterministic seeded smooth noise is
 * sampled at voxel nodes of spacing h as a partial-volume "intensity" v = clamp(1/2 - phi/(b h), 0, 1)
 * (b = blur width in voxels; b = 0 gives a binary label map), and the 1/2 iso-surface of v is extracted
 * with VTK's marching cubes (vtkFlyingEdges3D) on a sparse set of bricks.  The result therefore has the
 * staircase artefacts, oversampling and slivers of a real segmentation.  Vessel ends are cut by planes
 * perpendicular to the centerline (open boundary loops) or closed by the marching-cubes caps.
 *
 * Lengths are in mm.  Everything here is deterministic: the same options give the same bytes.
 * None of these functions is collective (they act on one rank's data). */
#ifndef LUMEN_PHANTOM_H
#define LUMEN_PHANTOM_H

#include "lmmesh.h"

typedef enum { LM_PHANTOM_ARCH, LM_PHANTOM_PIPE, LM_PHANTOM_BIFURCATION, LM_PHANTOM_ANEURYSM } LmPhantomType;

/* Options of a phantom (all lengths in mm, before -phantom_scale).  Fill with LmPhantomOptionsDefault()
   and change fields, or read them with LmPhantomOptionsFromCommandLine(). */
typedef struct {
  LmPhantomType type;
  double        spacing;      /* voxel spacing h (-phantom_spacing); default per type, see docs/phantoms.md */
  double        noise;        /* amplitude of the smooth random perturbation of phi, fraction of h (-phantom_noise) */
  double        blur;         /* partial-volume ramp width b in voxels (-phantom_blur); 0 = binary label map */
  PetscInt      seed;         /* noise seed (-phantom_seed) */
  PetscBool     open;         /* open ends cut by planes (-phantom_open 1, default) or closed MC caps (0) */
  double        scale;        /* multiplies all lengths, spacing included (-phantom_scale) */
  PetscBool     exact;        /* pipe only: analytic structured cylinder instead of voxels (-phantom_exact) */
  double        pipe_diameter, pipe_length; /* pipe (-phantom_diameter, -phantom_length) */
  PetscBool     crotch_round; /* bifurcation: rounded (smooth-union) crotch, else sharp (-phantom_crotch) */
  double        gap;          /* bifurcation: wall-to-wall gap of the daughters (-phantom_gap, 0 = anatomical) */
  PetscInt      site;         /* aneurysm: 0 on a bend (2 ends), 1 at a bifurcation apex (3 ends) (-phantom_site bend|bifurcation) */
} LmPhantomOptions;

/* An open end of the phantom: the cut plane through center with outward unit normal, and the tube
   radius there.  End 0 is the inlet (aortic root, pipe start z = 0, common carotid, parent artery). */
typedef struct {
  double center[3], normal[3], radius;
  char   name[LM_TAG_NAME_LEN]; /* "inlet", "outlet_1", ... */
} LmPhantomEnd;

/* Figures of one generation. */
typedef struct {
  PetscInt     grid[3];       /* voxel nodes per axis of the (virtual) grid */
  PetscInt     nbricks, nmixed;/* bricks of the grid, bricks near the surface (sampled) */
  PetscInt     nsampled;      /* voxel nodes where phi was evaluated */
  PetscInt     ndropped;      /* triangles dropped as small disconnected pieces */
  double       time_sample, time_mc, time_total; /* seconds */
  PetscInt     nends;
  LmPhantomEnd end[8];
} LmPhantomInfo;

/* LmPhantomTypeFromName - "arch", "pipe", "bifurcation", "aneurysm" -> type; error naming the bad name. */
PETSC_EXTERN PetscErrorCode LmPhantomTypeFromName(const char *name, LmPhantomType *type);
/* LmPhantomTypeName - the name of a type. */
PETSC_EXTERN const char *LmPhantomTypeName(LmPhantomType type);
/* LmPhantomOptionsDefault - defaults for a type (spacing: arch 0.5, pipe 0.5, bifurcation 0.25,
   aneurysm 0.2; noise 0.25; blur 0.6; seed 1; open; scale 1; pipe 10 x 60; round crotch; gap 0;
   aneurysm on a bend). */
PETSC_EXTERN PetscErrorCode LmPhantomOptionsDefault(LmPhantomType type, LmPhantomOptions *o);
/* LmPhantomOptionsFromCommandLine - overrides o (already defaulted for its type) with the -phantom_*
   options of the options database, inside PetscOptionsBegin/End so -help lists them; checks ranges
   (error naming the option and the bad value). */
PETSC_EXTERN PetscErrorCode LmPhantomOptionsFromCommandLine(LmPhantomOptions *o);
/* LmPhantomGenerate - builds the phantom surface.  Input: options.  Output: *s, a new surface (caller
   destroys; one edge-connected 2-manifold, outward oriented, tag LM_TAG_WALL, plus inlet/outlet tags
   on the caps of the exact capped pipe) and, if info != NULL, figures and the ends.  Fails (with *s
   NULL) on bad options and when the spacing is too coarse to keep every end open. */
PETSC_EXTERN PetscErrorCode LmPhantomGenerate(const LmPhantomOptions *o, LmSurface *s, LmPhantomInfo *info);

/* The noise-free implicit model of a phantom (the "true" surface a segmentation approximates). */
typedef struct _p_LmPhantomModel *LmPhantomModel;
/* LmPhantomModelCreate - the implicit model for the options (spacing is used for the end extensions). */
PETSC_EXTERN PetscErrorCode LmPhantomModelCreate(const LmPhantomOptions *o, LmPhantomModel *m);
/* LmPhantomModelEvaluate - phi at x (approximately signed distance in mm, < 0 inside), noise-free. */
PETSC_EXTERN PetscErrorCode LmPhantomModelEvaluate(LmPhantomModel m, const double x[3], double *phi);
PETSC_EXTERN PetscErrorCode LmPhantomModelDestroy(LmPhantomModel *m);

#endif
