/* The saccular aneurysm.  A parent artery of diameter 4 comes in along +x (inlet at x = -25), turns
 * through 90 deg on a bend of centerline radius 8 mm about (0, 0, 8) and leaves along +z (outlet at
 * z = 32).  On the outer wall of the bend, at 45 deg, sits a spherical sac of diameter 9 whose centre
 * is 5.6 mm from the parent axis: the neck is about 5.4 mm along the parent and 3 mm across it
 * (~4 mm mean), blended with a 0.6 mm fillet.  Two open ends.  -phantom_site bifurcation puts a sac of
 * the same size on the apex of a bifurcation instead (three open ends). */
#include "phantom_impl.h"
#include <math.h>

/* at a bifurcation apex (basilar-tip like): parent of diameter 4 up the z axis from z = -25 (inlet),
   two daughters of diameter 3.2 leaving at about 70 deg to each side, a sac of diameter 9 centred 5.5 mm
   above the apex, taking in the daughters' origins (neck ~5 mm), 0.6 mm fillets */
static PetscErrorCode tip(const LmPhantomOptions *o, double h, LmPhantomModel m)
{
  LmPhCtrl     parent[4] = {
    {{0, 0, -25}, 2.0},
    {{0, 0, -17}, 2.0},
    {{0, 0, -9},  2.0},
    {{0, 0, 0},   1.95}
  };
  const double jc[3] = {0, 0, 0};

  PetscFunctionBegin;
  PetscCall(LmPhAddScaledVessel(m, o, h, 4, parent, 0, LM_PH_END_OPEN, LM_PH_END_BURIED));
  for (int side = -1; side <= 1; side += 2) {
    LmPhCtrl d[6] = {
      {{0, 0, -2},           1.9 },
      {{2.5 * side, 0, 0.5}, 1.7 },
      {{6.0 * side, 0, 2.5}, 1.6 },
      {{12 * side, 0, 5.5},  1.6 },
      {{20 * side, 0, 8},    1.55},
      {{28 * side, 0, 10.5}, 1.55}
    };
    PetscCall(LmPhAddScaledVessel(m, o, h, 6, d, 1.0, LM_PH_END_BURIED, LM_PH_END_OPEN));
    LmPhModelLocalBlend(m, jc, 6 * o->scale, 9 * o->scale);
  }
  {
    const double x[3] = {0, 0, 5.5 * o->scale};
    PetscCall(LmPhModelAddSphere(m, x, 4.5 * o->scale, 0.6 * o->scale));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmPhBuildAneurysm(const LmPhantomOptions *o, double h, LmPhantomModel m)
{
  LmPhCtrl c[16];
  int      n = 0;

  PetscFunctionBegin;
  if (o->site == 1) {
    PetscCall(tip(o, h, m));
    PetscFunctionReturn(0);
  }
  for (int k = 0; k < 3; k++) {
    c[n].x[0] = -25 + 8.0 * k;
    c[n].x[1] = 0;
    c[n].x[2] = 0;
    c[n++].r  = 2.05 - 0.01 * k;
  }
  for (int k = 0; k <= 4; k++) {
    double th = 0.5 * PETSC_PI * k / 4;
    c[n].x[0] = 8 * sin(th);
    c[n].x[1] = 0;
    c[n].x[2] = 8 - 8 * cos(th);
    c[n++].r  = 2.0 - 0.02 * k;
  }
  for (int k = 1; k <= 3; k++) {
    c[n].x[0] = 8;
    c[n].x[1] = 0;
    c[n].x[2] = 8 + 8.0 * k;
    c[n++].r  = 1.92 - 0.01 * k;
  }
  PetscCall(LmPhAddScaledVessel(m, o, h, n, c, 0, LM_PH_END_OPEN, LM_PH_END_OPEN));
  {
    const double s = sqrt(0.5), D = 5.6, R = 4.5;
    double       x[3] = {(8 * s + D * s) * o->scale, 0, (8 - 8 * s - D * s) * o->scale};
    PetscCall(LmPhModelAddSphere(m, x, R * o->scale, 0.6 * o->scale));
  }
  PetscFunctionReturn(0);
}
