/* The carotid-like bifurcation.  Common carotid (CCA) diameter 8 along z from z = -40 (inlet) to the
 * bifurcation at the origin; internal carotid (ICA, x > 0) with the carotid bulb (diameter 9 about
 * 7 mm above the apex, displaced outwards) narrowing to 5.5 and running to z = 50; external carotid
 * (ECA, x < 0, slightly anterior) diameter 4.5, 45 mm long; about 50 deg between the two.
 * -phantom_crotch round blends the daughters with 2 mm fillets; sharp joins the ECA with a hard union
 * (a crease at the flow divider).  -phantom_gap G > 0 bends the ICA back after the bulb so that from
 * z = 22 to z = 38 the two daughters run parallel with a wall-to-wall gap of G mm (then the ECA turns
 * away, so that the ends are far apart) (boundary-layer stress test); the fillets fade out between 8 and 12 mm from the apex so
 * they do not bridge the gap, which the voxels resolve when G is above about 2 h. */
#include "phantom_impl.h"

PetscErrorCode LmPhBuildBifurcation(const LmPhantomOptions *o, double h, LmPhantomModel m)
{
  const double blend_ica = o->crotch_round ? 2.0 : 1.0, blend_eca = o->crotch_round ? 2.0 : 0.0, jc[3] = {0, 0, 0};
  LmPhCtrl     cca[5] = {
    {{0, 0, -40}, 4.0},
    {{0, 0, -30}, 4.0},
    {{0, 0, -20}, 4.0},
    {{0, 0, -10}, 4.0},
    {{0, 0, 0},   3.9}
  };

  PetscFunctionBegin;
  PetscCall(LmPhAddScaledVessel(m, o, h, 5, cca, 0, LM_PH_END_OPEN, LM_PH_END_BURIED));
  if (o->gap <= 0) {
    LmPhCtrl ica[9] = {
      {{0, 0, -3},     3.6 },
      {{1.9, 0, 2},    4.0 },
      {{4.0, 0.6, 7},  4.5 },
      {{5.4, 0.8, 12}, 4.3 },
      {{6.2, 0.8, 17}, 3.4 },
      {{6.6, 0.4, 23}, 2.85},
      {{6.8, 0, 30},   2.75},
      {{6.9, 0, 40},   2.75},
      {{7.0, 0, 50},   2.75}
    };
    LmPhCtrl eca[8] = {
      {{0, 0, -3},        3.0 },
      {{-2.2, 0, 2},      2.6 },
      {{-5.2, -0.3, 7},   2.35},
      {{-8.8, -0.6, 13},  2.25},
      {{-12.5, -1.0, 20}, 2.2 },
      {{-16.2, -1.4, 27}, 2.2 },
      {{-20.0, -1.8, 34}, 2.2 },
      {{-23.8, -2.2, 41}, 2.2 }
    };
    PetscCall(LmPhAddScaledVessel(m, o, h, 9, ica, blend_ica, LM_PH_END_BURIED, LM_PH_END_OPEN));
    LmPhModelLocalBlend(m, jc, 8 * o->scale, 12 * o->scale);
    PetscCall(LmPhAddScaledVessel(m, o, h, 8, eca, blend_eca, LM_PH_END_BURIED, LM_PH_END_OPEN));
    LmPhModelLocalBlend(m, jc, 8 * o->scale, 12 * o->scale);
  } else {
    const double xe = -6.0, xi = xe + 2.75 + 2.25 + o->gap;
    LmPhCtrl     ica[9] = {
      {{0, 0, -3},         3.6 },
      {{1.6, 0, 2},        4.0 },
      {{3.4, 0, 7},        4.5 },
      {{3.2, 0, 12},       3.9 },
      {{xi + 0.8, 0, 17},  3.0 },
      {{xi, 0, 22},        2.75},
      {{xi, 0, 32},        2.75},
      {{xi, 0, 42},        2.75},
      {{xi, 0, 50},        2.75}
    };
    LmPhCtrl eca[10] = {
      {{0, 0, -3},     3.0 },
      {{-1.8, 0, 2},   2.6 },
      {{-4.2, 0, 7},   2.35},
      {{-5.6, 0, 13},  2.25},
      {{xe, 0, 20},    2.25},
      {{xe, 0, 30},    2.25},
      {{xe, 0, 37},    2.25},
      {{xe - 1.0, 0, 42}, 2.25},
      {{xe - 3.5, 0, 47}, 2.25},
      {{xe - 6.0, 0, 52}, 2.25}
    };
    PetscCall(LmPhAddScaledVessel(m, o, h, 9, ica, blend_ica, LM_PH_END_BURIED, LM_PH_END_OPEN));
    LmPhModelLocalBlend(m, jc, 8 * o->scale, 12 * o->scale);
    PetscCall(LmPhAddScaledVessel(m, o, h, 10, eca, blend_eca, LM_PH_END_BURIED, LM_PH_END_OPEN));
    LmPhModelLocalBlend(m, jc, 8 * o->scale, 12 * o->scale);
  }
  PetscFunctionReturn(0);
}
