/* Vessel skeletons: a Catmull-Rom spline (cubic Hermite with tangents (P[i+1] - P[i-1])/2; Catmull and
 * Rom, 1974) through control points carrying a radius, sampled into a polyline of round cones.
 * Open ends are flat: the plane through the end point, perpendicular to the end tangent, cuts every
 * cone within 2.5 radii of the end, and the tube is extended straight up to that plane. */
#include "phantom_impl.h"
#include <math.h>

static PetscErrorCode group_begin(LmPhantomModel m, double blend)
{
  PetscFunctionBegin;
  if (m->ngroup == m->groupcap) {
    LmPhGroup *g;
    m->groupcap = m->groupcap ? 2 * m->groupcap : 16;
    PetscCall(PetscMalloc1(m->groupcap, &g));
    if (m->ngroup) PetscCall(PetscArraycpy(g, m->group, m->ngroup));
    PetscCall(PetscFree(m->group));
    m->group = g;
  }
  PetscCall(PetscMemzero(&m->group[m->ngroup], sizeof(m->group[m->ngroup])));
  m->group[m->ngroup].first = m->nprim;
  m->group[m->ngroup].n     = 0;
  m->group[m->ngroup].blend = blend;
  m->ngroup++;
  PetscFunctionReturn(0);
}

void LmPhModelLocalBlend(LmPhantomModel m, const double jc[3], double r0, double r1)
{
  LmPhGroup *g = &m->group[m->ngroup - 1];
  for (int d = 0; d < 3; d++) g->jc[d] = jc[d];
  g->jr0 = r0;
  g->jr1 = r1;
}

static void group_end(LmPhantomModel m) { m->group[m->ngroup - 1].n = m->nprim - m->group[m->ngroup - 1].first; }

PetscErrorCode LmPhModelAddSphere(LmPhantomModel m, const double c[3], double r, double blend)
{
  PetscFunctionBegin;
  PetscCall(group_begin(m, blend));
  PetscCall(LmPhModelAddPrim(m, c, r, c, r));
  group_end(m);
  PetscFunctionReturn(0);
}

/* cap every primitive of [first, last) of the current vessel whose nodes lie within dist of the end
   (arc-length s[] of the nodes measured from that end) */
static void cap_prims(LmPhantomModel m, int first, const double *sfrom, int nseg, double dist, const double q[3], const double n[3])
{
  for (int j = 0; j < nseg; j++) {
    LmPhPrim *p = &m->prim[first + j];
    if (PetscMin(sfrom[j], sfrom[j + 1]) > dist || p->ncap >= 2) continue;
    for (int d = 0; d < 3; d++) {
      p->capq[p->ncap][d] = q[d];
      p->capn[p->ncap][d] = n[d];
    }
    p->ncap++;
  }
}

static PetscErrorCode add_end(LmPhantomModel m, const double e[3], const double n[3], double r, double ext)
{
  double q[3], b[3];
  int    k;

  PetscFunctionBegin;
  PetscCheck(m->nends < 8, PETSC_COMM_SELF, PETSC_ERR_SUP, "phantom model: more than 8 open ends");
  k = m->nends++;
  for (int d = 0; d < 3; d++) {
    m->end[k].center[d] = e[d];
    m->end[k].normal[d] = n[d];
    q[d]                = e[d] + ext * n[d];
    b[d]                = e[d] + (ext + 0.25 * r) * n[d]; /* past the plane, which cuts its round end */
  }
  m->end[k].radius = r;
  if (k == 0) PetscCall(PetscSNPrintf(m->end[k].name, sizeof(m->end[k].name), "inlet"));
  else PetscCall(PetscSNPrintf(m->end[k].name, sizeof(m->end[k].name), "outlet_%d", k));
  /* the straight extension up to the plane, cut by it */
  PetscCall(LmPhModelAddPrim(m, e, r, b, r));
  m->prim[m->nprim - 1].ncap = 1;
  for (int d = 0; d < 3; d++) {
    m->prim[m->nprim - 1].capq[0][d] = q[d];
    m->prim[m->nprim - 1].capn[0][d] = n[d];
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmPhModelAddVessel(LmPhantomModel m, int nctrl, const LmPhCtrl *P, double blend, LmPhEndKind start, LmPhEndKind finish, double ext, double ds)
{
  double *x = NULL, *r = NULL, *s0 = NULL, *s1 = NULL, tin[3], tout[3];
  int     nn = 0, cap = 0, first, nseg;

  PetscFunctionBegin;
  PetscCheck(nctrl >= 2 && ds > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "phantom vessel: %d control points, step %g", nctrl, ds);
  for (int i = 0; i + 1 < nctrl; i++) cap += (int)ceil(LmDist3(P[i].x, P[i + 1].x) / ds) + 1;
  cap += 1;
  PetscCall(PetscMalloc1(3 * cap, &x));
  PetscCall(PetscMalloc1(cap, &r));
  for (int i = 0; i + 1 < nctrl; i++) {
    double m0[3], m1[3], mr0, mr1;
    int    ns = (int)ceil(LmDist3(P[i].x, P[i + 1].x) / ds);
    if (ns < 1) ns = 1;
    for (int d = 0; d < 3; d++) {
      m0[d] = i == 0 ? P[1].x[d] - P[0].x[d] : 0.5 * (P[i + 1].x[d] - P[i - 1].x[d]);
      m1[d] = i + 2 == nctrl ? P[i + 1].x[d] - P[i].x[d] : 0.5 * (P[i + 2].x[d] - P[i].x[d]);
    }
    mr0 = i == 0 ? P[1].r - P[0].r : 0.5 * (P[i + 1].r - P[i - 1].r);
    mr1 = i + 2 == nctrl ? P[i + 1].r - P[i].r : 0.5 * (P[i + 2].r - P[i].r);
    for (int j = (i == 0 ? 0 : 1); j <= ns; j++) {
      double t = (double)j / ns, t2 = t * t, t3 = t2 * t;
      double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
      for (int d = 0; d < 3; d++) x[3 * nn + d] = h00 * P[i].x[d] + h10 * m0[d] + h01 * P[i + 1].x[d] + h11 * m1[d];
      r[nn] = h00 * P[i].r + h10 * mr0 + h01 * P[i + 1].r + h11 * mr1;
      PetscCheck(r[nn] > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "phantom vessel: radius %g <= 0 on the spline", r[nn]);
      nn++;
    }
  }
  nseg = nn - 1;
  /* arc length from each end */
  PetscCall(PetscMalloc2(nn, &s0, nn, &s1));
  s0[0] = 0;
  for (int j = 1; j < nn; j++) s0[j] = s0[j - 1] + LmDist3(&x[3 * j], &x[3 * (j - 1)]);
  for (int j = 0; j < nn; j++) s1[j] = s0[nn - 1] - s0[j];
  for (int d = 0; d < 3; d++) {
    tin[d]  = P[0].x[d] - P[1].x[d];
    tout[d] = P[nctrl - 1].x[d] - P[nctrl - 2].x[d];
  }
  {
    double a = LmNorm3(tin), b = LmNorm3(tout);
    for (int d = 0; d < 3; d++) {
      tin[d] /= a;
      tout[d] /= b;
    }
  }
  PetscCall(group_begin(m, blend));
  first = m->nprim;
  for (int j = 0; j < nseg; j++) PetscCall(LmPhModelAddPrim(m, &x[3 * j], r[j], &x[3 * (j + 1)], r[j + 1]));
  if (start == LM_PH_END_OPEN) {
    double q[3];
    for (int d = 0; d < 3; d++) q[d] = x[d] + ext * tin[d];
    cap_prims(m, first, s0, nseg, 2.5 * r[0], q, tin);
  }
  if (finish == LM_PH_END_OPEN) {
    double q[3];
    for (int d = 0; d < 3; d++) q[d] = x[3 * (nn - 1) + d] + ext * tout[d];
    cap_prims(m, first, s1, nseg, 2.5 * r[nn - 1], q, tout);
  }
  if (start == LM_PH_END_OPEN) PetscCall(add_end(m, x, tin, r[0], ext));
  if (finish == LM_PH_END_OPEN) PetscCall(add_end(m, &x[3 * (nn - 1)], tout, r[nn - 1], ext));
  group_end(m);
  PetscCall(PetscFree2(s0, s1));
  PetscCall(PetscFree(x));
  PetscCall(PetscFree(r));
  PetscFunctionReturn(0);
}
