/* The aortic-arch phantom (the default case).  Adult dimensions (mm): ascending aorta from the root,
 * diameter 30 -> 28; the arch a circle of radius 32 about (a, z) = (0, 50) in a plane turned 27 deg
 * from the sagittal plane (from anterior-right to posterior-left), bulging 4 mm out of that plane
 * (non-planar); descending thoracic aorta diameter 24 tapering to 21, down to z = -60; from the top of
 * the arch the innominate (brachiocephalic) artery (diameter 12.4 -> 12, 40 mm beyond the wall, going
 * up and to the right), the left common carotid (7.8 -> 7.4, 45 mm, up) and the left subclavian
 * (10 -> 9.4, 40 mm, up, left and back), blended into the arch with fillets of 3, 2 and 2.5 mm.
 * Axes: x patient left, y posterior, z superior; the aortic root (inlet) is at the origin.
 * Open ends: root (inlet), descending aorta, innominate, left carotid, left subclavian. */
#include "phantom_impl.h"
#include <math.h>

typedef struct {
  double ea[3], eo[3];
} Frame;

/* (a, z, o) in the arch frame -> xyz */
static void to_xyz(const Frame *F, double a, double z, double o, double r, LmPhCtrl *c)
{
  for (int d = 0; d < 3; d++) c->x[d] = a * F->ea[d] + o * F->eo[d] + (d == 2 ? z : 0.0);
  c->r = r;
}

static double bulge(double th) { return 4.0 * sin(th); } /* out-of-plane offset along the arch, th in [0, pi] */

static PetscErrorCode branch(LmPhantomModel m, const LmPhantomOptions *o, double h, const Frame *F, double thdeg, const double dir[3], double r0, double r1, double len, double blend)
{
  const double Rc = 32, zc = 50, th = thdeg * PETSC_PI / 180;
  double       a0 = Rc * cos(th), z0 = zc + Rc * sin(th), o0 = bulge(PETSC_PI - th);
  double       ra[2] = {cos(th), sin(th)}, nd = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]), u[3];
  LmPhCtrl     c[7];
  const double wall = 13.0; /* about the arch radius there */

  PetscFunctionBegin;
  for (int d = 0; d < 3; d++) u[d] = dir[d] / nd;
  /* from inside the arch out through the wall along the radial direction, then bending to dir */
  to_xyz(F, a0, z0, o0, r0, &c[0]);
  to_xyz(F, a0 + 0.5 * wall * ra[0], z0 + 0.5 * wall * ra[1], o0, r0, &c[1]);
  to_xyz(F, a0 + (wall + 2) * ra[0], z0 + (wall + 2) * ra[1], o0 + 0.5 * u[2], r0, &c[2]);
  {
    double p[3] = {a0 + (wall + 2) * ra[0], z0 + (wall + 2) * ra[1], o0 + 0.5 * u[2]};
    double s[4] = {0.25, 0.5, 0.75, 1.0};
    for (int k = 0; k < 4; k++) {
      double l = 8 + s[k] * (len - 8);
      to_xyz(F, p[0] + l * u[0], p[1] + l * u[1], p[2] + l * u[2], r0 + s[k] * (r1 - r0), &c[3 + k]);
    }
  }
  PetscCall(LmPhAddScaledVessel(m, o, h, 7, c, blend, LM_PH_END_BURIED, LM_PH_END_OPEN));
  PetscFunctionReturn(0);
}

PetscErrorCode LmPhBuildArch(const LmPhantomOptions *o, double h, LmPhantomModel m)
{
  Frame    F;
  LmPhCtrl c[32];
  int      n = 0;

  PetscFunctionBegin;
  {
    double ea[3] = {0.5, 1.0, 0}, l = sqrt(1.25);
    for (int d = 0; d < 3; d++) F.ea[d] = ea[d] / l;
    /* eo = z x ea: towards the patient's right (and back) */
    F.eo[0] = -F.ea[1];
    F.eo[1] = F.ea[0];
    F.eo[2] = 0;
  }
  /* the aorta: root, ascending, arch, descending -- one vessel */
  to_xyz(&F, -32, 0, 0, 15.0, &c[n++]);
  to_xyz(&F, -32, 10, 0, 15.0, &c[n++]);
  to_xyz(&F, -32, 20, 0, 14.9, &c[n++]);
  to_xyz(&F, -32, 32, 0, 14.6, &c[n++]);
  to_xyz(&F, -32, 42, 0, 14.3, &c[n++]);
  {
    const double rr[9] = {14.1, 13.8, 13.4, 13.0, 12.6, 12.3, 12.1, 11.95, 11.85};
    for (int k = 0; k < 9; k++) {
      double th = PETSC_PI * (1.0 - k / 8.0);
      to_xyz(&F, 32 * cos(th), 50 + 32 * sin(th), bulge(PETSC_PI - th), rr[k], &c[n++]);
    }
  }
  to_xyz(&F, 32.3, 40, 0, 11.7, &c[n++]);
  to_xyz(&F, 32.8, 25, 0, 11.5, &c[n++]);
  to_xyz(&F, 33.0, 8, 0, 11.3, &c[n++]);
  to_xyz(&F, 32.6, -10, 0, 11.0, &c[n++]);
  to_xyz(&F, 32.0, -28, 0, 10.8, &c[n++]);
  to_xyz(&F, 32.0, -44, 0, 10.6, &c[n++]);
  to_xyz(&F, 32.0, -60, 0, 10.5, &c[n++]);
  PetscCall(LmPhAddScaledVessel(m, o, h, n, c, 0, LM_PH_END_OPEN, LM_PH_END_OPEN));
  /* supra-aortic branches: innominate, left common carotid, left subclavian */
  {
    const double d_inn[3] = {-0.15, 1.0, 0.28}, d_lcca[3] = {0.02, 1.0, -0.08}, d_lsa[3] = {0.22, 1.0, -0.22};
    PetscCall(branch(m, o, h, &F, 120, d_inn, 6.2, 6.0, 40, 3.0));
    PetscCall(branch(m, o, h, &F, 93, d_lcca, 3.9, 3.7, 45, 2.0));
    PetscCall(branch(m, o, h, &F, 66, d_lsa, 5.0, 4.7, 40, 2.5));
  }
  PetscFunctionReturn(0);
}
