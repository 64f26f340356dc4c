/* Implicit model of a phantom: union of swept spheres (round cones) with smooth unions at junctions.
 *
 * A round cone from a (radius ra) to b (radius rb) is evaluated as |x - p(t)| - r(t) with t the
 * clamped projection parameter of x on [a, b], p(t) = a + t (b - a), r(t) = ra + t (rb - ra): the
 * distance to a swept sphere, exact for constant radius and within O(taper^2) otherwise.  The union of
 * the cones of one vessel is their minimum; vessels are joined with the polynomial smooth minimum
 *   smin_k(a, b) = min(a, b) - k/4 max(k - |a - b|, 0)^2 / k^2
 * (Quilez, "Smooth minimum", 2013), which adds a fillet of width ~k at a junction and equals min(a, b)
 * exactly when |a - b| >= k.  k may fade linearly to 0 away from the junction, so that vessels running
 * close to each other further on are not bridged.  Both operations keep phi Lipschitz with the constant of its parts
 * (1 + max taper), which the sparse sampling (voxelize.c) relies on. */
#include "phantom_impl.h"
#include <math.h>

PetscErrorCode LmPhModelNew(LmPhantomModel *m)
{
  PetscFunctionBegin;
  PetscCall(PetscNew(m));
  PetscFunctionReturn(0);
}

PetscErrorCode LmPhantomModelDestroy(LmPhantomModel *m)
{
  PetscFunctionBegin;
  if (!*m) PetscFunctionReturn(0);
  PetscCall(PetscFree((*m)->prim));
  PetscCall(PetscFree((*m)->group));
  PetscCall(PetscFree(*m));
  PetscFunctionReturn(0);
}

PetscErrorCode LmPhModelAddPrim(LmPhantomModel m, const double a[3], double ra, const double b[3], double rb)
{
  LmPhPrim *p;

  PetscFunctionBegin;
  PetscCheck(ra > 0 && rb > 0 && isfinite(ra) && isfinite(rb), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "phantom model: primitive radius %g, %g must be positive", ra, rb);
  if (m->nprim == m->primcap) {
    LmPhPrim *q;
    m->primcap = m->primcap ? 2 * m->primcap : 256;
    PetscCall(PetscMalloc1(m->primcap, &q));
    if (m->nprim) PetscCall(PetscArraycpy(q, m->prim, m->nprim));
    PetscCall(PetscFree(m->prim));
    m->prim = q;
  }
  p = &m->prim[m->nprim++];
  PetscCall(PetscMemzero(p, sizeof(*p)));
  for (int d = 0; d < 3; d++) {
    p->a[d]  = a[d];
    p->b[d]  = b[d];
    p->ab[d] = b[d] - a[d];
  }
  p->ra = ra;
  p->rb = rb;
  {
    double l2 = LmDot3(p->ab, p->ab);
    p->il2    = l2 > 1e-24 ? 1.0 / l2 : 0.0;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmPhModelFinish(LmPhantomModel m)
{
  PetscFunctionBegin;
  PetscCheck(m->nprim > 0 && m->ngroup > 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "phantom model: empty");
  m->lipschitz = 1.0;
  m->maxblend  = 0.0;
  for (int d = 0; d < 3; d++) {
    m->bbox[d]     = PETSC_MAX_REAL;
    m->bbox[d + 3] = -PETSC_MAX_REAL;
  }
  for (int i = 0; i < m->nprim; i++) {
    const LmPhPrim *p = &m->prim[i];
    if (p->il2 > 0) m->lipschitz = PetscMax(m->lipschitz, 1.0 + PetscAbsReal(p->rb - p->ra) * sqrt(p->il2));
    for (int d = 0; d < 3; d++) {
      m->bbox[d]     = PetscMin(m->bbox[d], PetscMin(p->a[d] - p->ra, p->b[d] - p->rb));
      m->bbox[d + 3] = PetscMax(m->bbox[d + 3], PetscMax(p->a[d] + p->ra, p->b[d] + p->rb));
    }
  }
  for (int g = 0; g < m->ngroup; g++) {
    const LmPhGroup *G = &m->group[g];
    m->maxblend        = PetscMax(m->maxblend, G->blend);
    /* a blend width varying in space adds |d smin / dk| |grad k| <= blend / (4 (r1 - r0)) */
    if (G->jr1 > 0) m->lipschitz = PetscMax(m->lipschitz, 1.0 + 0.25 * G->blend / (G->jr1 - G->jr0));
  }
  m->lipschitz *= 1.02; /* rounding and the round-cone approximation */
  PetscFunctionReturn(0);
}

double LmPhPrimEval(const LmPhPrim *p, const double x[3])
{
  double ax[3], q[3], t = 0, r, d;

  LmSub3(x, p->a, ax);
  if (p->il2 > 0) t = LmPhClamp(LmDot3(ax, p->ab) * p->il2, 0.0, 1.0);
  for (int k = 0; k < 3; k++) q[k] = ax[k] - t * p->ab[k];
  r = p->ra + t * (p->rb - p->ra);
  d = sqrt(LmDot3(q, q)) - r;
  for (int c = 0; c < p->ncap; c++) {
    double w[3], s;
    LmSub3(x, p->capq[c], w);
    s = LmDot3(w, p->capn[c]);
    if (s > d) d = s;
  }
  return d;
}

static inline double smin(double a, double b, double k)
{
  double h;
  if (k <= 0) return PetscMin(a, b);
  h = k - PetscAbsReal(a - b);
  if (h <= 0) return PetscMin(a, b);
  h /= k;
  return PetscMin(a, b) - 0.25 * k * h * h;
}

double LmPhModelEvalList(LmPhantomModel m, const int *cand, int ncand, const double x[3])
{
  double phi = PETSC_MAX_REAL;
  int    c   = 0, started = 0;

  for (int g = 0; g < m->ngroup; g++) {
    const LmPhGroup *G    = &m->group[g];
    double           dmin = PETSC_MAX_REAL;
    int              any  = 0;
    if (cand) {
      while (c < ncand && cand[c] < G->first + G->n) {
        double d = LmPhPrimEval(&m->prim[cand[c]], x);
        if (d < dmin) dmin = d;
        any = 1;
        c++;
      }
    } else {
      for (int i = G->first; i < G->first + G->n; i++) {
        double d = LmPhPrimEval(&m->prim[i], x);
        if (d < dmin) dmin = d;
      }
      any = G->n > 0;
    }
    if (!any) continue;
    if (started) {
      double k = G->blend;
      if (G->jr1 > 0 && k > 0) {
        double w[3], r;
        LmSub3(x, G->jc, w);
        r = LmNorm3(w);
        k *= r <= G->jr0 ? 1.0 : (r >= G->jr1 ? 0.0 : (G->jr1 - r) / (G->jr1 - G->jr0));
      }
      phi = smin(phi, dmin, k);
    } else phi = dmin;
    started = 1;
  }
  return phi;
}

PetscErrorCode LmPhantomModelEvaluate(LmPhantomModel m, const double x[3], double *phi)
{
  PetscFunctionBegin;
  *phi = LmPhModelEvalList(m, NULL, 0, x);
  PetscFunctionReturn(0);
}
