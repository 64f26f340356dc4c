/* Extrusion directions of the layer stack.
 *
 * 1. Angle-weighted vertex normals (Thurmer and Wuthrich, "Computing vertex normals from polygonal
 *    facets", JGT 3(1), 1998): n_v = sum_f alpha_f(v) n_f over the wall faces around v.
 * 2. "Most normal normal" correction (Aubry and Lohner, "On the most normal normal", CNME 24, 2008):
 *    where the angle-weighted normal makes a large angle with an incident face, move it towards the
 *    worst face normal until min_f dir . n_f is (locally) maximal, so every prism has a positive
 *    volume for small enough heights.
 * 3. Constrained Laplacian smoothing: dir_v <- normalize(dir_v + sum_w dir_w), accepted only when the
 *    smallest cosine with the incident face normals stays above min(cos(max_deviation), current).
 * Cap-rim vertices keep their direction in the cap plane (projected after every step), so caps stay
 * planar and each cap gets a ring of layer faces.  A user field (-bl_directions FILE) replaces 1-3.
 */
#include "layersimpl.h"
#include <math.h>
#include <string.h>

static void normalize3(double *d)
{
  double n = LmNorm3(d);
  if (n > 0) {
    d[0] /= n;
    d[1] /= n;
    d[2] /= n;
  }
}

/* min over wall faces around v of dir . (sign n_f) */
static double min_cos(const LmBLTopo *t, int sign, LmInt v, const double *d, LmInt *worst)
{
  double m = 2;
  for (LmInt k = t->vt_off[v]; k < t->vt_off[v + 1]; k++) {
    LmInt f = t->vt[k];
    if (t->s->tag[f] != LM_TAG_WALL) continue;
    double c = sign * LmDot3(d, &t->fn[3 * f]);
    if (c < m) {
      m = c;
      if (worst) *worst = f;
    }
  }
  return m;
}

static void project_rim(const LmBLTopo *t, LmInt v, double *d)
{
  if (t->kind[v] != LM_BL_RIM) return;
  const double *c = &t->cap_n[3 * t->vcap[v]];
  double        p = LmDot3(d, c);
  d[0] -= p * c[0];
  d[1] -= p * c[1];
  d[2] -= p * c[2];
  normalize3(d);
}

/* maximise min_f d . m_f by moving d towards the worst face normal (bisection on the step) */
static void most_normal(const LmBLTopo *t, int sign, LmInt v, double *d)
{
  LmInt  worst = -1;
  double m = min_cos(t, sign, v, d, &worst), step = 0.5;
  for (int it = 0; it < 60 && step > 1e-4; it++) {
    double e[3], mf[3];
    for (int i = 0; i < 3; i++) mf[i] = sign * t->fn[3 * worst + i];
    for (int i = 0; i < 3; i++) e[i] = d[i] + step * mf[i];
    normalize3(e);
    project_rim(t, v, e);
    LmInt  w2 = -1;
    double m2 = min_cos(t, sign, v, e, &w2);
    if (m2 > m) {
      memcpy(d, e, sizeof(e));
      m     = m2;
      worst = w2;
    } else step *= 0.5;
  }
}

static PetscErrorCode read_directions(const LmBLTopo *t, const char *path, double *dir)
{
  FILE *fp;
  char  line[512];
  LmInt n = 0;

  PetscFunctionBegin;
  fp = fopen(path, "r");
  PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot open the direction file (-bl_directions)", path);
  while (fgets(line, sizeof(line), fp)) {
    double x[3];
    if (line[0] == '#' || line[strspn(line, " \t\r\n")] == 0) continue;
    if (sscanf(line, "%lf %lf %lf", &x[0], &x[1], &x[2]) != 3 || !isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2]) || LmNorm3(x) == 0) {
      fclose(fp);
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line for point %d is not three finite numbers of a non-zero vector", path, (int)n);
    }
    if (n >= t->np) {
      fclose(fp);
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: more than %d directions (one per surface point expected)", path, (int)t->np);
    }
    normalize3(x);
    PetscCall(PetscArraycpy(&dir[3 * n], x, 3));
    n++;
  }
  fclose(fp);
  PetscCheck(n == t->np, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %d directions for %d surface points", path, (int)n, (int)t->np);
  PetscFunctionReturn(0);
}

PetscErrorCode LmBLComputeDirections(const LmBLTopo *t, const LmLayersOptions *o, LmBLStack *st)
{
  const LmSurface s    = t->s;
  const int       sign = st->sign;
  const double    cbound = cos(o->max_deviation * PETSC_PI / 180.0);
  double         *dir = st->dir, *tmp;

  PetscFunctionBegin;
  if (o->directions[0]) {
    PetscCall(read_directions(t, o->directions, dir));
    /* the file gives the inward (fluid) directions; the wall stack goes the other way */
    if (sign > 0)
      for (LmInt i = 0; i < 3 * t->np; i++) dir[i] = -dir[i];
    for (LmInt v = 0; v < t->np; v++) {
      if (t->widx[v] < 0) continue;
      project_rim(t, v, &dir[3 * v]);
      st->mincos[v] = min_cos(t, sign, v, &dir[3 * v], NULL);
      PetscCheck(st->mincos[v] > 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: direction at point %d (%g %g %g) makes %.1f degrees with an incident wall face (must be < 90)", o->directions, (int)v, s->xyz[3 * v], s->xyz[3 * v + 1], s->xyz[3 * v + 2], acos(PetscMax(-1.0, st->mincos[v])) * 180 / PETSC_PI);
    }
    PetscFunctionReturn(0);
  }
  /* 1. angle-weighted normals */
  PetscCall(PetscArrayzero(dir, 3 * t->np));
  for (LmInt f = 0; f < t->nt; f++) {
    if (s->tag[f] != LM_TAG_WALL) continue;
    for (int i = 0; i < 3; i++) {
      LmInt         v = s->tri[3 * f + i];
      const double *p = &s->xyz[3 * v], *q = &s->xyz[3 * s->tri[3 * f + (i + 1) % 3]], *r = &s->xyz[3 * s->tri[3 * f + (i + 2) % 3]];
      double        a[3], b[3];
      LmSub3(q, p, a);
      LmSub3(r, p, b);
      double na = LmNorm3(a), nb = LmNorm3(b);
      if (na == 0 || nb == 0) continue;
      double ang = acos(PetscMax(-1.0, PetscMin(1.0, LmDot3(a, b) / (na * nb))));
      for (int j = 0; j < 3; j++) dir[3 * v + j] += sign * ang * t->fn[3 * f + j];
    }
  }
  /* 2. projection on the cap plane and most-normal correction */
  for (LmInt v = 0; v < t->np; v++) {
    if (t->widx[v] < 0) continue;
    normalize3(&dir[3 * v]);
    project_rim(t, v, &dir[3 * v]);
    if (min_cos(t, sign, v, &dir[3 * v], NULL) < cbound) most_normal(t, sign, v, &dir[3 * v]);
    st->mincos[v] = min_cos(t, sign, v, &dir[3 * v], NULL);
  }
  /* 3. constrained smoothing (Jacobi passes) */
  PetscCall(PetscMalloc1(3 * (size_t)t->np, &tmp));
  for (LmInt pass = 0; pass < o->smooth; pass++) {
    PetscCall(PetscArraycpy(tmp, dir, 3 * (size_t)t->np));
    for (LmInt v = 0; v < t->np; v++) {
      double e[3];
      if (t->widx[v] < 0) continue;
      PetscCall(PetscArraycpy(e, &tmp[3 * v], 3));
      for (LmInt k = t->vv_off[v]; k < t->vv_off[v + 1]; k++)
        for (int j = 0; j < 3; j++) e[j] += tmp[3 * t->vv[k] + j];
      normalize3(e);
      project_rim(t, v, e);
      double m = min_cos(t, sign, v, e, NULL);
      if (m >= PetscMin(cbound, st->mincos[v])) {
        PetscCall(PetscArraycpy(&dir[3 * v], e, 3));
        st->mincos[v] = m;
      }
    }
  }
  PetscCall(PetscFree(tmp));
  for (LmInt v = 0; v < t->np; v++) {
    if (t->widx[v] < 0) continue;
    PetscCheck(st->mincos[v] > 1e-3, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: no valid layer direction at point %d (%g %g %g): the wall folds by more than 180 degrees there", s->name, (int)v, s->xyz[3 * v], s->xyz[3 * v + 1], s->xyz[3 * v + 2]);
  }
  PetscFunctionReturn(0);
}
