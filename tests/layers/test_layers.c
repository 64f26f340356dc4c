/* Boundary layers on synthetic capped vessels: a straight tube, a tight bend (torus section), a sharp
 * ridge in the lumen (a crotch-like crest), a narrow outward slot (a strongly folded wall), a flattened lumen with a stack too thick for it (narrow gap:
 * the stack must shrink locally), and the outward wall stack.  Every mesh is checked for positivity,
 * conformity, exact tagged boundary, no overlap, planar caps; the figures are printed. */
#include "lmvolume.h"
#include "lmtest.h"
#include "synth.h"
#include "vcheck.h"

typedef struct {
  double R, depth, width;
} Notch;

/* circle with a V notch of relative depth `depth` sin^2(pi s) (full in the middle, none at the caps) and
   half-width `width` (radians) at theta = 0: a sharp crest along the lumen, like a bifurcation's crotch */
static double notch_section(double th, double s, void *ctx)
{
  Notch *n = (Notch *)ctx;
  double a = atan2(sin(th), cos(th)), d = n->depth * PetscMin(1.0, 2 * PetscSqr(sin(PETSC_PI * s)));
  return n->R * (1 - d * PetscMax(0.0, 1 - PetscAbsReal(a) / n->width));
}

/* ellipse with semi-axes a (theta = 0) and b */
static double ellipse_section(double th, double s, void *ctx)
{
  double *ab = (double *)ctx, c = cos(th) / ab[0], q = sin(th) / ab[1];
  return 1 / sqrt(c * c + q * q);
}

static PetscErrorCode mesh_case(const char *what, LmSurface s, int nlayers, double re, double thickness, double wall, PetscBool keep, LmVolume *v, LmVolumeReport *rep)
{
  LmVolumeMesher   vm;
  LmLayersOptions *lo;

  PetscFunctionBegin;
  PetscCall(LmVolumeMesherCreate(&vm));
  PetscCall(LmVolumeMesherSetFromOptions(vm));
  PetscCall(LmVolumeMesherGetOptions(vm, NULL, &lo));
  lo->nlayers      = nlayers;
  lo->thickness_re = re;
  lo->thickness    = thickness;
  lo->wall         = wall;
  lo->keep_prisms  = keep;
  PetscCall(LmVolumeMesherApply(vm, s, v));
  PetscCall(LmVolumeMesherGetReport(vm, rep));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "--- %s\n", what));
  PetscCall(LmVolumeMesherReportView(vm));
  PetscCall(LmVolumeMesherDestroy(&vm));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  LmSurface      s = NULL;
  LmVolume       v = NULL;
  LmVolumeReport rep;
  VCheck         ck;
  double         R = 1;

  LM_TEST_BEGIN(argc, argv);
  /* 1. straight tube, 5 layers, delta = D/sqrt(450) */
  LM_TRY(synth_tube(48, 46, 6.0, 0, 0, synth_circle, &R, &s));
  LM_TRY(mesh_case("straight tube, 5 layers, D/sqrt(450)", s, 5, 450, 0, 0, PETSC_FALSE, &v, &rep));
  LM_TRY(vcheck(v, s, &ck));
  VCHECK_EXPECT(v, ck, "tube");
  LM_EXPECT(rep.layers.full_fraction >= 0.99, "tube: full stack on %.4f of the wall", rep.layers.full_fraction);
  LM_EXPECT(PetscAbsReal(rep.layers.thickness_max - 2 / sqrt(450.0)) < 0.05 * 2 / sqrt(450.0), "tube: thickness %g, expected D/sqrt(450) = %g", rep.layers.thickness_max, 2 / sqrt(450.0));
  LM_EXPECT(rep.core_min_dihedral >= 10, "tube: core min dihedral %.2f", rep.core_min_dihedral);
  LM_EXPECT(rep.nlayer == 3 * 5 * (2 * 48 * 46), "tube: %d layer tets, expected %d", (int)rep.nlayer, 3 * 5 * 2 * 48 * 46);
  LM_TRY(LmVolumeDestroy(&v));
  /* the same with prisms kept */
  LM_TRY(mesh_case("straight tube, prisms kept", s, 5, 450, 0, 0, PETSC_TRUE, &v, &rep));
  LM_TRY(vcheck(v, s, &ck));
  VCHECK_EXPECT(v, ck, "tube (prisms)");
  LM_EXPECT(v->nprism == 5 * 2 * 48 * 46 && v->nbquad == 2 * 5 * 48, "prisms %d, cap quads %d", (int)v->nprism, (int)v->nbquad);
  LM_TRY(LmVolumeDestroy(&v));
  /* 2. outward wall stack as its own region */
  LM_TRY(mesh_case("straight tube with a wall stack (-bl_wall 0.1)", s, 3, 450, 0, 0.1, PETSC_FALSE, &v, &rep));
  {
    LmVolumeConformity cf;
    LM_TRY(LmVolumeComputeConformity(v, LM_REGION_FLUID_CORE, &cf));
    LM_EXPECT(cf.nnonpositive == 0 && cf.nfaces_overshared == 0 && cf.nboundary_untagged == 0, "wall stack: %d non-positive, %d over-shared, %d untagged", (int)cf.nnonpositive, (int)cf.nfaces_overshared, (int)cf.nboundary_untagged);
    LM_EXPECT(rep.nsolid == 3 * 2 * 2 * 48 * 46, "wall solid cells %d", (int)rep.nsolid);
  }
  LM_TRY(LmVolumeDestroy(&v));
  LM_TRY(LmSurfaceDestroy(&s));
  /* 3. tight bend: torus section, bend radius 2.5 R, 120 degrees */
  LM_TRY(synth_tube(48, 40, 0, 2.5, 2 * PETSC_PI / 3, synth_circle, &R, &s));
  LM_TRY(mesh_case("tight bend (bend radius 2.5 R)", s, 5, 450, 0, 0, PETSC_FALSE, &v, &rep));
  LM_TRY(vcheck(v, s, &ck));
  VCHECK_EXPECT(v, ck, "bend");
  LM_EXPECT(rep.layers.full_fraction >= 0.99, "bend: full stack on %.4f", rep.layers.full_fraction);
  LM_EXPECT(rep.core_min_dihedral >= 10, "bend: core min dihedral %.2f", rep.core_min_dihedral);
  LM_TRY(LmVolumeDestroy(&v));
  LM_TRY(LmSurfaceDestroy(&s));
  /* 4. sharp crest in the lumen (notch 50 % deep, 0.25 rad wide): valid */
  {
    Notch nt = {1, 0.5, 0.25};
    LM_TRY(synth_tube(96, 60, 3.0, 0, 0, notch_section, &nt, &s));
    LM_TRY(mesh_case("sharp crest", s, 5, 450, 0, 0, PETSC_FALSE, &v, &rep));
    LM_TRY(vcheck(v, s, &ck));
    VCHECK_EXPECT(v, ck, "crest");
    LM_EXPECT(rep.layers.min_direction_cos > 0.2, "crest: worst direction cosine %g", rep.layers.min_direction_cos);
    LM_TRY(LmVolumeDestroy(&v));
    LM_TRY(LmSurfaceDestroy(&s));
  }
  /* 5. narrow gap: flattened lumen (semi-axes 1 x 0.25) with a stack of 0.3: must shrink where the walls are close */
  {
    double ab[2] = {1, 0.25};
    LM_TRY(synth_tube(96, 30, 1.5, 0, 0, ellipse_section, ab, &s));
    LM_TRY(mesh_case("narrow gap (flattened lumen 1 x 0.25, thickness 0.3)", s, 5, 0, 0.3, 0, PETSC_FALSE, &v, &rep));
    LM_TRY(vcheck(v, s, &ck));
    VCHECK_EXPECT(v, ck, "gap");
    LM_EXPECT(rep.layers.nreduced > 0 && rep.layers.min_scale < 0.9, "gap: %d reduced vertices, min scale %g", (int)rep.layers.nreduced, rep.layers.min_scale);
    LM_EXPECT(rep.layers.min_scale > 0.2, "gap: the stack kept at least %g of its thickness", rep.layers.min_scale);
    /* the squeezed inner caps (harmonic extension of a 45 % rim shift) are flipped and smoothed in their
       planes: before that their worst triangle was flat (kappa 0.004) and the core's min dihedral 0.52 deg */
    LM_EXPECT(rep.layers.cap_kappa_after > 0.3 && rep.layers.cap_kappa_after > rep.layers.cap_kappa_before, "gap: inner cap kappa %.3f after, %.3f before", rep.layers.cap_kappa_after, rep.layers.cap_kappa_before);
    LM_EXPECT(rep.core_min_dihedral >= 10, "gap: core min dihedral %.2f", rep.core_min_dihedral);
    LM_TRY(LmVolumeDestroy(&v));
    LM_TRY(LmSurfaceDestroy(&s));
  }
  /* 6. narrow gap between two vessels (0.15 apart) with a wall stack of 0.2: the outward stacks shrink */
  {
    LmSurface s2;
    LM_TRY(synth_tube(32, 20, 3.0, 0, 0, synth_circle, &R, &s));
    LM_TRY(synth_tube(32, 20, 3.0, 0, 0, synth_circle, &R, &s2));
    {
      LmInt off = s->np;
      for (LmInt i = 0; i < s2->np; i++) {
        double x[3] = {s2->xyz[3 * i] + 2 * R + 0.15, s2->xyz[3 * i + 1], s2->xyz[3 * i + 2]};
        LM_TRY(LmSurfaceAddPoint(s, x, NULL));
      }
      for (LmInt f = 0; f < s2->ntri; f++) LM_TRY(LmSurfaceAddTriangle(s, off + s2->tri[3 * f], off + s2->tri[3 * f + 1], off + s2->tri[3 * f + 2], s2->tag[f] == LM_TAG_WALL ? LM_TAG_WALL : s2->tag[f] + 2, NULL));
      LM_TRY(LmTagTableSetStandard(&s->tags, LM_TAG_OUTLET0 + 2));
      LM_TRY(LmTagTableSetStandard(&s->tags, LM_TAG_OUTLET0 + 3));
    }
    LM_TRY(mesh_case("two vessels 0.15 apart, wall stack 0.2", s, 3, 450, 0, 0.2, PETSC_FALSE, &v, &rep));
    {
      LmVolumeConformity cf;
      LM_TRY(LmVolumeComputeConformity(v, LM_REGION_FLUID_CORE, &cf));
      LM_EXPECT(cf.nnonpositive == 0 && cf.nfaces_overshared == 0 && cf.nboundary_untagged == 0, "two vessels: %d non-positive, %d over-shared, %d untagged", (int)cf.nnonpositive, (int)cf.nfaces_overshared, (int)cf.nboundary_untagged);
      LM_EXPECT(rep.layers.wall_min_scale < 0.5 && rep.layers.wall_min_scale > 0.1 && rep.layers.wall_nfull < rep.layers.nwall && rep.layers.wall_nfull > rep.layers.nwall / 2, "two vessels: wall stack full on %d of %d, min fraction %g", (int)rep.layers.wall_nfull, (int)rep.layers.nwall, rep.layers.wall_min_scale);
      LM_EXPECT(rep.layers.full_fraction >= 0.99, "two vessels: fluid stack full on %.4f", rep.layers.full_fraction);
    }
    LM_TRY(LmVolumeDestroy(&v));
    LM_TRY(LmSurfaceDestroy(&s));
    LM_TRY(LmSurfaceDestroy(&s2));
  }
  /* 7. a narrow outward slot (a crevice of the lumen a few points wide, half-angle ~2 degrees): no direction
     keeps the cells at its bottom above -bl_min_ratio at any height, since a cell's ratio does not change
     when its heights shrink together; the stack must stay valid (those cells are held to half their
     vanishing-height ratio, and counted) instead of shrinking to nothing and failing */
  {
    Notch nt = {1, -1.5, 0.035};
    LM_TRY(synth_tube(96, 30, 3.0, 0, 0, notch_section, &nt, &s));
    LM_TRY(mesh_case("narrow outward slot", s, 5, 450, 0, 0, PETSC_FALSE, &v, &rep));
    LM_TRY(vcheck(v, s, &ck));
    VCHECK_EXPECT(v, ck, "slot");
    LM_EXPECT(rep.layers.nflat_accepted > 0, "slot: %d cells held to their own ratio (the case must exercise it)", (int)rep.layers.nflat_accepted);
    LM_EXPECT(rep.layers.full_fraction >= 0.99, "slot: full stack on %.4f", rep.layers.full_fraction);
    LM_TRY(LmVolumeDestroy(&v));
    LM_TRY(LmSurfaceDestroy(&s));
  }
  LM_TEST_END();
}
