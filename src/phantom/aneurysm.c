/* The saccular aneurysm.  A parent artery of diameter 4 comes in along +x (inlet at x = -25), turns
 * through 90 deg on a bend of centerline radius 8 mm about (0, 0, 8) and leaves along +z (outlet at
 * z = 32).  On the outer wall of the bend, at 45 deg, sits a spherical sac of diameter 9 whose centre
 * is 5.6 mm from the parent axis: the neck is about 5.4 mm along the parent and 3 mm across it
 * (~4 mm mean), blended with a 0.6 mm fillet.  Two open ends. */
#include "phantom_impl.h"
#include <math.h>

PetscErrorCode LmPhBuildAneurysm(const LmPhantomOptions *o, double h, LmPhantomModel m)
{
  LmPhCtrl c[16];
  int      n = 0;

  PetscFunctionBegin;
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
