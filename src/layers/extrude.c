/* Advancing-layer extrusion of the wall (Garimella and Shephard, "Boundary layer mesh generation for
 * viscous flow simulations", IJNME 49, 2000; the paper's section on boundary layers).
 *
 * Heights: layer k of N at vertex v is at offset H_k = s_v T_v (g^k - 1)/(g^N - 1) along the direction
 * d_v (H_k = s_v T_v k/N when g = 1), with T_v the requested total thickness (-bl_thickness, or from
 * -bl_first h0: T = h0 (g^N - 1)/(g - 1), or f R_v, or D_v/sqrt(Re) with D_v the local diameter measured
 * by a ray cast along -n_v, bounded by twice the radius of the largest ball tangent at v that holds no
 * wall vertex (collide.c: a ray running along a vessel or out of a bend overestimates D, the ball does
 * not), and smoothed), and s_v in (0,1] the stack fraction left by the collision
 * handling: s_v starts at min(1, 0.45 reach_v / T_v) and is multiplied by 0.6 at vertices of layer cells
 * that are too flat or inverted (6V/(2 A h) < -bl_min_ratio for a tet of the split or a prism corner),
 * of front triangles that cross another one, or of inner cap triangles that fold; a gradient limit keeps
 * the reduced zone smooth.  The cap-interior vertices follow the cap rim by a harmonic (graph-Laplacian)
 * extension of the rim displacement, in the cap plane, so the inner cap stays planar and conforming.
 */
#include "layersimpl.h"
#include <math.h>
#include <string.h>

#define BL_REACH_FRACTION 0.45
#define BL_SHRINK 0.6
#define BL_SLOPE 0.3
#define BL_FULL 0.999

double LmBLLayerOffset(const LmBLStack *st, LmInt v, LmInt k)
{
  double w;
  if (PetscAbsReal(st->growth - 1) < 1e-12) w = (double)k / st->nl;
  else w = (pow(st->growth, k) - 1) / (pow(st->growth, st->nl) - 1);
  return st->scale[v] * st->T[v] * w;
}

PetscErrorCode LmBLComputeThickness(const LmBLTopo *t, const LmLayersOptions *o, LmBLStack *st)
{
  double bbox[6], diag, *D, *tmp;
  double g = st->growth, N = st->nl, sum = PetscAbsReal(g - 1) < 1e-12 ? N : (pow(g, N) - 1) / (g - 1);

  PetscFunctionBegin;
  if (st->sign > 0) {
    for (LmInt v = 0; v < t->np; v++) st->T[v] = o->wall;
    PetscFunctionReturn(0);
  }
  if (o->thickness > 0 || o->first > 0) {
    for (LmInt v = 0; v < t->np; v++) st->T[v] = o->thickness > 0 ? o->thickness : o->first * sum;
    PetscFunctionReturn(0);
  }
  PetscCall(LmSurfaceBoundingBox(t->s, bbox, &diag));
  PetscCall(PetscMalloc1(t->np, &D));
  PetscCall(PetscMalloc1(t->np, &tmp));
  /* local diameter: the smallest reach over the vertex and its wall neighbours (a ray grazing a cap
     plane or leaving through a rim may miss the opposite wall), then smoothed */
  for (LmInt v = 0; v < t->np; v++) {
    D[v] = PetscMin(st->reach[v], diag);
    if (t->widx[v] < 0) continue;
    for (LmInt k = t->vv_off[v]; k < t->vv_off[v + 1]; k++) D[v] = PetscMin(D[v], st->reach[t->vv[k]]);
  }
  for (LmInt v = 0; v < t->np; v++) tmp[v] = 0.5 * D[v];
  PetscCall(LmBLBallRadius(t, st, tmp, tmp));
  for (LmInt v = 0; v < t->np; v++)
    if (t->widx[v] >= 0) D[v] = PetscMin(D[v], 2 * tmp[v]);
  for (int pass = 0; pass < 5; pass++) {
    PetscCall(PetscArraycpy(tmp, D, t->np));
    for (LmInt v = 0; v < t->np; v++) {
      double m = 0;
      LmInt  n = 0;
      if (t->widx[v] < 0) continue;
      for (LmInt k = t->vv_off[v]; k < t->vv_off[v + 1]; k++) {
        m += tmp[t->vv[k]];
        n++;
      }
      if (n) D[v] = 0.5 * tmp[v] + 0.5 * m / n;
    }
  }
  for (LmInt v = 0; v < t->np; v++) {
    if (o->thickness_re > 0) st->T[v] = D[v] / sqrt(o->thickness_re);
    else st->T[v] = (o->thickness_radius > 0 ? o->thickness_radius : 0.1) * 0.5 * D[v];
  }
  PetscCall(PetscFree(D));
  PetscCall(PetscFree(tmp));
  PetscFunctionReturn(0);
}

static PetscErrorCode stack_init(const LmBLTopo *t, const LmLayersOptions *o, int sign, LmBLStack *st)
{
  PetscFunctionBegin;
  st->sign   = sign;
  st->nl     = sign < 0 ? o->nlayers : o->wall_layers;
  st->growth = sign < 0 ? o->growth : 1.0;
  PetscCall(PetscCalloc1(3 * (size_t)t->np, &st->dir));
  PetscCall(PetscCalloc1(t->np, &st->mincos));
  PetscCall(PetscCalloc1(t->np, &st->T));
  PetscCall(PetscCalloc1(t->np, &st->scale));
  PetscCall(PetscCalloc1(t->np, &st->reach));
  PetscCall(LmBLComputeDirections(t, o, st));
  PetscCall(LmBLRayReach(t, st));
  PetscCall(LmBLComputeThickness(t, o, st));
  for (LmInt v = 0; v < t->np; v++) {
    if (t->widx[v] < 0) continue;
    PetscCheck(st->T[v] > 0 && isfinite(st->T[v]), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: layer thickness %g at point %d is not positive", t->s->name, st->T[v], (int)v);
    st->scale[v] = PetscMin(1.0, BL_REACH_FRACTION * st->reach[v] / st->T[v]);
    st->nreach += st->scale[v] < BL_FULL;
  }
  PetscFunctionReturn(0);
}

/* point id of vertex v at layer k of stack 0 (inward) or 1 (outward) */
static inline LmInt pid(const LmBLTopo *t, const LmBLStack *st, int which, LmInt v, LmInt k)
{
  if (k == 0) return v;
  return t->np + (which ? st[0].nl * t->nw : 0) + (k - 1) * t->nw + t->widx[v];
}

static void positions(const LmBLTopo *t, const LmBLStack *st, int nst, double *P)
{
  for (LmInt v = 0; v < t->np; v++) {
    memcpy(&P[3 * v], &t->s->xyz[3 * v], 3 * sizeof(double));
    if (t->widx[v] < 0) continue;
    for (int w = 0; w < nst; w++)
      for (LmInt k = 1; k <= st[w].nl; k++) {
        double h = LmBLLayerOffset(&st[w], v, k);
        LmInt  q = pid(t, st, w, v, k);
        for (int i = 0; i < 3; i++) P[3 * q + i] = t->s->xyz[3 * v + i] + h * st[w].dir[3 * v + i];
      }
  }
}

/* harmonic extension of the rim displacement into the cap interiors (Gauss-Seidel), u warm-started */
static void cap_displacement(const LmBLTopo *t, const LmBLStack *st, double *u, double *P)
{
  double umax = 0;
  for (LmInt v = 0; v < t->np; v++)
    if (t->kind[v] == LM_BL_RIM) {
      LmInt q = pid(t, st, 0, v, st[0].nl);
      LmSub3(&P[3 * q], &t->s->xyz[3 * v], &u[3 * v]);
      umax = PetscMax(umax, LmNorm3(&u[3 * v]));
    }
  for (int sweep = 0; sweep < 20000; sweep++) {
    double change = 0;
    for (LmInt v = 0; v < t->np; v++) {
      double m[3] = {0, 0, 0};
      LmInt  n    = 0;
      if (t->kind[v] != LM_BL_CAP) continue;
      for (LmInt k = t->cv_off[v]; k < t->cv_off[v + 1]; k++, n++)
        for (int i = 0; i < 3; i++) m[i] += u[3 * t->cv[k] + i];
      for (int i = 0; i < 3; i++) {
        double x = m[i] / n;
        change   = PetscMax(change, PetscAbsReal(x - u[3 * v + i]));
        u[3 * v + i] = x;
      }
    }
    if (change <= 1e-10 * umax) break;
  }
  for (LmInt v = 0; v < t->np; v++)
    if (t->kind[v] == LM_BL_CAP) {
      /* keep exactly in the cap plane */
      const double *c = &t->cap_n[3 * t->vcap[v]];
      double        p = LmDot3(&u[3 * v], c);
      for (int i = 0; i < 3; i++) P[3 * v + i] = t->s->xyz[3 * v + i] + (u[3 * v + i] - p * c[i]);
    }
}

/* corner Jacobians of prism ids q (lmmesh.h order), and the three tets of its split: min ratio to 2 A h */
static double prism_ratio(const double *P, const LmInt q[6], double A, double h)
{
  static const int cor[6][4] = {{0, 1, 2, 3}, {1, 2, 0, 4}, {2, 0, 1, 5}, {3, 5, 4, 0}, {4, 3, 5, 1}, {5, 4, 3, 2}};
  LmInt            tt[12];
  double           r = PETSC_MAX_REAL, den = 2 * A * h;
  for (int c = 0; c < 6; c++) r = PetscMin(r, LmBLOrient3d(&P[3 * q[cor[c][0]]], &P[3 * q[cor[c][1]]], &P[3 * q[cor[c][2]]], &P[3 * q[cor[c][3]]]) / den);
  LmPrismSplit(q, tt);
  for (int k = 0; k < 3; k++) r = PetscMin(r, LmBLOrient3d(&P[3 * tt[4 * k]], &P[3 * tt[4 * k + 1]], &P[3 * tt[4 * k + 2]], &P[3 * tt[4 * k + 3]]) / den);
  return r;
}

/* prism of wall triangle f, layer k (0-based), stack w */
static void prism_ids(const LmBLTopo *t, const LmBLStack *st, int w, LmInt f, LmInt k, LmInt q[6])
{
  const LmInt *v = &t->s->tri[3 * f];
  LmInt        a = v[0], b = w ? v[1] : v[2], c = w ? v[2] : v[1];
  q[0] = pid(t, st, w, a, k);
  q[1] = pid(t, st, w, b, k);
  q[2] = pid(t, st, w, c, k);
  q[3] = pid(t, st, w, a, k + 1);
  q[4] = pid(t, st, w, b, k + 1);
  q[5] = pid(t, st, w, c, k + 1);
}

static double layer_height(const LmBLStack *st, LmInt v, LmInt k) { return LmBLLayerOffset(st, v, k + 1) - LmBLLayerOffset(st, v, k); }

/* The acceptance threshold of each layer cell.  A cell's ratio 6V/(2 A h) does not change when its three
   heights shrink together: it is set by its triangle and its three directions.  Where the directions already
   make the vanishing-height ratio smaller than -bl_min_ratio (a strongly folded point of a coarse surface,
   after the most-normal correction), shrinking cannot help; such a cell is held to half that ratio, which
   still rejects what the neighbours' heights make worse.  Cells whose vanishing-height ratio is not positive
   keep -bl_min_ratio, so they shrink until the stack stops with an error. */
static PetscErrorCode intrinsic_thresholds(const LmBLTopo *t, const LmBLStack *st, int nst, const LmLayersOptions *o, double *P, double *thr, LmInt *naccepted)
{
  const LmSurface s = t->s;
  double          emin = PETSC_MAX_REAL;

  PetscFunctionBegin;
  *naccepted = 0;
  for (LmInt f = 0; f < s->ntri; f++) {
    const LmInt *v = &s->tri[3 * f];
    if (s->tag[f] != LM_TAG_WALL) continue;
    for (int i = 0; i < 3; i++) {
      double e[3];
      LmSub3(&s->xyz[3 * v[(i + 1) % 3]], &s->xyz[3 * v[i]], e);
      emin = PetscMin(emin, LmNorm3(e));
    }
  }
  if (emin == PETSC_MAX_REAL) PetscFunctionReturn(0);
  double eps = 1e-4 * emin;
  for (LmInt v = 0; v < t->np; v++) {
    PetscCall(PetscArraycpy(&P[3 * v], &s->xyz[3 * v], 3));
    if (t->widx[v] < 0) continue;
    for (int w = 0; w < nst; w++) {
      LmInt q = pid(t, st, w, v, 1);
      for (int i = 0; i < 3; i++) P[3 * q + i] = s->xyz[3 * v + i] + eps * st[w].dir[3 * v + i];
    }
  }
  for (int w = 0; w < nst; w++)
    for (LmInt f = 0; f < s->ntri; f++) {
      LmInt  q[6];
      double rr;
      thr[(size_t)w * s->ntri + f] = o->min_ratio;
      if (s->tag[f] != LM_TAG_WALL) continue;
      prism_ids(t, st, w, f, 0, q);
      rr = prism_ratio(P, q, t->fa[f], eps);
      if (rr > 0 && rr < o->min_ratio) {
        thr[(size_t)w * s->ntri + f] = 0.5 * rr;
        (*naccepted)++;
      }
    }
  PetscFunctionReturn(0);
}

/* the surface made of the original wall, the fronts and the inner caps, for the crossing test */
static PetscErrorCode check_surface(const LmBLTopo *t, const LmBLStack *st, int nst, const double *P, LmInt ntot, LmSurface chk, LmInt *base, LmInt *owner)
{
  const LmSurface s = t->s;

  PetscFunctionBegin;
  PetscCall(LmSurfaceSetSize(chk, ntot, 0));
  PetscCall(PetscArraycpy(chk->xyz, P, 3 * (size_t)ntot));
  for (LmInt v = 0; v < t->np; v++) {
    base[v] = v;
    if (t->widx[v] < 0) continue;
    for (int w = 0; w < nst; w++)
      for (LmInt k = 1; k <= st[w].nl; k++) base[pid(t, st, w, v, k)] = v;
  }
  for (LmInt f = 0; f < s->ntri; f++) {
    const LmInt *v = &s->tri[3 * f];
    LmInt        id;
    if (s->tag[f] == LM_TAG_WALL) {
      PetscCall(LmSurfaceAddTriangle(chk, v[0], v[1], v[2], LM_TAG_WALL, &id));
      owner[id] = -1;
      for (int w = 0; w < nst; w++) {
        LmInt n = st[w].nl;
        PetscCall(LmSurfaceAddTriangle(chk, pid(t, st, w, v[0], n), pid(t, st, w, v[1], n), pid(t, st, w, v[2], n), LM_TAG_WALL, &id));
        owner[id] = w;
      }
    } else {
      LmInt q[3];
      for (int i = 0; i < 3; i++) q[i] = t->kind[v[i]] == LM_BL_RIM ? pid(t, st, 0, v[i], st[0].nl) : v[i];
      PetscCall(LmSurfaceAddTriangle(chk, q[0], q[1], q[2], s->tag[f], &id));
      owner[id] = 0;
    }
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmLayersApply(LmLayers bl, LmSurface s, LmVolume *vol_out, LmSurface *core_out)
{
  const LmLayersOptions *o = &bl->opt;
  LmLayersReport        *r = &bl->rep;
  LmBLTopo               t;
  LmBLStack              st[2];
  int                    nst = o->wall > 0 ? 2 : 1;
  LmInt                  ntot, *base, *owner, iter, *captri, *captag;
  double                *P, *u;
  char                  *bad;
  double                *thr;
  LmSurface              chk;
  LmVolume               vol;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(r, sizeof(*r)));
  PetscCall(PetscMemzero(st, sizeof(st)));
  PetscCall(LmBLTopoBuild(s, &t));
  {
    LmInt  t1, t2;
    double where[3];
    PetscCall(LmSurfaceFindIntersection(s, NULL, &t1, &t2, where));
    PetscCheck(t1 < 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: triangles %d and %d intersect near (%g %g %g): the surface must not self-intersect", s->name, (int)t1, (int)t2, where[0], where[1], where[2]);
  }
  for (int w = 0; w < nst; w++) PetscCall(stack_init(&t, o, w ? 1 : -1, &st[w]));
  ntot = t.np + st[0].nl * t.nw + (nst > 1 ? st[1].nl * t.nw : 0);
  PetscCall(PetscMalloc1(3 * (size_t)ntot, &P));
  PetscCall(PetscCalloc1(3 * (size_t)t.np, &u));
  PetscCall(PetscMalloc1(2 * (size_t)t.np, &bad));
  PetscCall(PetscMalloc1(ntot, &base));
  PetscCall(PetscMalloc1((size_t)s->ntri * (1 + nst), &owner));
  PetscCall(LmSurfaceCreate(&chk));
  PetscCall(PetscMalloc1((size_t)nst * s->ntri, &thr));
  PetscCall(intrinsic_thresholds(&t, st, nst, o, P, thr, &r->nflat_accepted));
  r->min_cell_ratio = PETSC_MAX_REAL;
  for (iter = 0;; iter++) {
    LmInt  nbad = 0, npairs, t1, t2;
    double where[3], minr = PETSC_MAX_REAL;

    for (int w = 0; w < nst; w++) PetscCall(LmBLLimitGradient(&t, &st[w], BL_SLOPE));
    positions(&t, st, nst, P);
    cap_displacement(&t, st, u, P);
    PetscCall(PetscArrayzero(bad, 2 * (size_t)t.np));
    /* layer cells */
    for (LmInt f = 0; f < s->ntri; f++) {
      const LmInt *v = &s->tri[3 * f];
      if (s->tag[f] != LM_TAG_WALL) continue;
      for (int w = 0; w < nst; w++)
        for (LmInt k = 0; k < st[w].nl; k++) {
          LmInt  q[6];
          double h = PetscMin(layer_height(&st[w], v[0], k), PetscMin(layer_height(&st[w], v[1], k), layer_height(&st[w], v[2], k)));
          prism_ids(&t, st, w, f, k, q);
          double rr = prism_ratio(P, q, t.fa[f], h);
          minr      = PetscMin(minr, rr);
          if (rr < thr[(size_t)w * s->ntri + f])
            for (int i = 0; i < 3; i++) {
              if (!w && !bad[v[i]]) r->nshrink_flat++;
              bad[w * t.np + v[i]] = 1;
            }
        }
    }
    /* inner caps */
    for (LmInt f = 0; f < s->ntri; f++) {
      const LmInt *v = &s->tri[3 * f];
      LmInt        q[3];
      double       e1[3], e2[3], n[3];
      if (s->tag[f] == LM_TAG_WALL) continue;
      for (int i = 0; i < 3; i++) q[i] = t.kind[v[i]] == LM_BL_RIM ? pid(&t, st, 0, v[i], st[0].nl) : v[i];
      LmSub3(&P[3 * q[1]], &P[3 * q[0]], e1);
      LmSub3(&P[3 * q[2]], &P[3 * q[0]], e2);
      LmCross3(e1, e2, n);
      if (0.5 * LmDot3(n, &t.fn[3 * f]) < 0.1 * t.fa[f]) {
        LmInt nr = 0;
        for (int i = 0; i < 3; i++)
          if (t.kind[v[i]] == LM_BL_RIM) r->nshrink_cap += !bad[v[i]], bad[v[i]] = 1, nr++;
        if (!nr) /* shrink the whole rim of this cap */
          for (LmInt x = 0; x < t.np; x++)
            if (t.kind[x] == LM_BL_RIM && t.vcap[x] == t.vcap[v[0]]) bad[x] = 1;
      }
    }
    /* crossings of fronts, inner caps and wall */
    PetscCall(check_surface(&t, st, nst, P, ntot, chk, base, owner));
    {
      char *mark;
      PetscCall(PetscCalloc1(chk->ntri, &mark));
      PetscCall(LmBLMarkIntersections(chk, base, mark, &npairs, &t1, &t2, where));
      for (LmInt f = 0; f < chk->ntri; f++)
        if (mark[f] && owner[f] >= 0)
          for (int i = 0; i < 3; i++) {
            LmInt b = base[chk->tri[3 * f + i]];
            if (t.widx[b] >= 0) {
              if (!owner[f] && !bad[b]) r->nshrink_cross++;
              bad[owner[f] * t.np + b] = 1;
            }
          }
      PetscCall(PetscFree(mark));
    }
    for (int w = 0; w < nst; w++)
      for (LmInt v = 0; v < t.np; v++) nbad += bad[w * t.np + v];
    r->min_cell_ratio = minr;
    if (!nbad) break;
    for (int w = 0; w < nst; w++)
      for (LmInt v = 0; v < t.np; v++)
        if (bad[w * t.np + v]) {
          st[w].scale[v] *= BL_SHRINK;
          PetscCheck(st[w].scale[v] > 1e-3, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: no valid %s layer stack at point %d (%g %g %g): the layers fold or collide there even at 1/1000 of the thickness (%d front crossings, first near (%g %g %g); smallest cell ratio %g)", s->name, w ? "wall" : "fluid", (int)v, s->xyz[3 * v], s->xyz[3 * v + 1], s->xyz[3 * v + 2], (int)npairs, npairs ? where[0] : 0, npairs ? where[1] : 0, npairs ? where[2] : 0, minr);
        }
  }
  r->iterations = iter + 1;
  r->nreach     = st[0].nreach;
  /* ---- the inner caps: flips and smoothing in their planes (capsmooth.c) ---- */
  {
    LmInt nct = 0, k = 0, nf, nm;
    double k0, k1;
    char  *mov;
    for (LmInt f = 0; f < s->ntri; f++) nct += s->tag[f] != LM_TAG_WALL;
    PetscCall(PetscMalloc2(3 * (size_t)nct + 1, &captri, (size_t)nct + 1, &captag));
    PetscCall(PetscCalloc1((size_t)ntot, &mov));
    for (LmInt v = 0; v < t.np; v++) mov[v] = t.kind[v] == LM_BL_CAP;
    for (LmInt f = 0; f < s->ntri; f++) {
      const LmInt *v = &s->tri[3 * f];
      if (s->tag[f] == LM_TAG_WALL) continue;
      for (int i = 0; i < 3; i++) captri[3 * k + i] = t.widx[v[i]] >= 0 ? pid(&t, st, 0, v[i], st[0].nl) : v[i];
      captag[k++] = s->tag[f];
    }
    PetscCall(LmBLImproveInnerCaps(&t, P, ntot, mov, nct, captri, captag, &nf, &nm, &k0, &k1));
    r->cap_kappa_before = k0;
    r->cap_kappa_after  = k1;
    PetscCall(PetscInfo(NULL, "%s: inner caps: %d triangles, %d flips, %d point moves; smallest kappa %.3f -> %.3f\n", s->name, (int)nct, (int)nf, (int)nm, k0, k1));
    PetscCall(PetscFree(mov));
  }
  /* ---- the volume: points, cells, boundary faces ---- */
  PetscCall(LmVolumeCreate(&vol));
  PetscCall(PetscSNPrintf(vol->name, sizeof(vol->name), "%s", s->name));
  PetscCall(LmVolumeReserve(vol, ntot, 0, s->ntri * (st[0].nl + (nst > 1 ? st[1].nl : 0)), s->ntri * (nst > 1 ? 2 : 1), 0));
  for (LmInt i = 0; i < ntot; i++) PetscCall(LmVolumeAddPoint(vol, &P[3 * i], NULL));
  PetscCall(LmTagTableCopy(&s->tags, &vol->face_tags));
  PetscCall(LmTagTableSet(&vol->region_tags, LM_REGION_FLUID_LAYER, "fluid_layer"));
  if (nst > 1) {
    PetscCall(LmTagTableSet(&vol->region_tags, LM_REGION_WALL_SOLID, "wall_solid"));
    PetscCall(LmTagTableSet(&vol->face_tags, LM_TAG_WALL_OUTER, "wall_outer"));
    for (LmInt c = 0; c < t.ncap; c++) {
      char nm[LM_TAG_NAME_LEN];
      PetscCall(PetscSNPrintf(nm, sizeof(nm), "%s_solid", LmTagTableName(&s->tags, t.cap_tag[c])));
      PetscCall(LmTagTableSet(&vol->face_tags, LM_TAG_SOLID_CAP0 + t.cap_tag[c], nm));
    }
  }
  for (LmInt f = 0; f < s->ntri; f++) {
    const LmInt *v = &s->tri[3 * f];
    if (s->tag[f] != LM_TAG_WALL) continue;
    for (int w = 0; w < nst; w++)
      for (LmInt k = 0; k < st[w].nl; k++) {
        LmInt q[6];
        prism_ids(&t, st, w, f, k, q);
        PetscCall(LmVolumeAddPrism(vol, q, w ? LM_REGION_WALL_SOLID : LM_REGION_FLUID_LAYER, NULL));
      }
    PetscCall(LmVolumeAddBoundaryTri(vol, v, LM_TAG_WALL, NULL));
    if (nst > 1) {
      LmInt q[3];
      for (int i = 0; i < 3; i++) q[i] = pid(&t, st, 1, v[i], st[1].nl);
      PetscCall(LmVolumeAddBoundaryTri(vol, q, LM_TAG_WALL_OUTER, NULL));
    }
    /* rim edges: a ring of layer faces on the cap */
    for (int e = 0; e < 3; e++) {
      LmInt a = v[e], b = v[(e + 1) % 3], cap = -1;
      if (t.kind[a] != LM_BL_RIM || t.kind[b] != LM_BL_RIM) continue;
      for (LmInt k = t.vt_off[a]; k < t.vt_off[a + 1]; k++) {
        LmInt g = t.vt[k];
        if (s->tag[g] != LM_TAG_WALL && (s->tri[3 * g] == b || s->tri[3 * g + 1] == b || s->tri[3 * g + 2] == b)) cap = g;
      }
      if (cap < 0) continue;
      for (int w = 0; w < nst; w++)
        for (LmInt k = 0; k < st[w].nl; k++) {
          LmInt         q[4] = {pid(&t, st, w, a, k), pid(&t, st, w, b, k), pid(&t, st, w, b, k + 1), pid(&t, st, w, a, k + 1)};
          double        d1[3], d2[3], n[3];
          const double *cn = &t.cap_n[3 * t.vcap[a]];
          LmSub3(&P[3 * q[2]], &P[3 * q[0]], d1);
          LmSub3(&P[3 * q[3]], &P[3 * q[1]], d2);
          LmCross3(d1, d2, n);
          if (LmDot3(n, cn) < 0) {
            LmInt x = q[1];
            q[1]    = q[3];
            q[3]    = x;
          }
          PetscCall(LmVolumeAddBoundaryQuad(vol, q, w ? LM_TAG_SOLID_CAP0 + s->tag[cap] : s->tag[cap], NULL));
        }
    }
  }
  /* ---- the core boundary: innermost front + inner caps ---- */
  PetscCall(LmSurfaceCreate(core_out));
  PetscCall(LmSurfaceSetSize(*core_out, ntot, 0));
  PetscCall(PetscArraycpy((*core_out)->xyz, P, 3 * (size_t)ntot));
  PetscCall(LmTagTableCopy(&s->tags, &(*core_out)->tags));
  PetscCall(PetscSNPrintf((*core_out)->name, sizeof((*core_out)->name), "%s (core boundary)", s->name));
  for (LmInt f = 0, k = 0; f < s->ntri; f++) {
    const LmInt *v = &s->tri[3 * f];
    LmInt        q[3];
    if (s->tag[f] != LM_TAG_WALL) { /* inner cap part (improved above) */
      PetscCall(LmSurfaceAddTriangle(*core_out, captri[3 * k], captri[3 * k + 1], captri[3 * k + 2], captag[k], NULL));
      PetscCall(LmVolumeAddBoundaryTri(vol, &captri[3 * k], captag[k], NULL));
      k++;
      continue;
    }
    for (int i = 0; i < 3; i++) q[i] = t.widx[v[i]] >= 0 ? pid(&t, st, 0, v[i], st[0].nl) : v[i];
    PetscCall(LmSurfaceAddTriangle(*core_out, q[0], q[1], q[2], s->tag[f], NULL));
  }
  PetscCall(PetscFree2(captri, captag));
  /* ---- report ---- */
  r->nwall     = t.nw;
  r->min_scale = 1;
  r->thickness_min = r->first_min = r->min_direction_cos = PETSC_MAX_REAL;
  r->thickness_max = r->first_max = 0;
  for (int i = 0; i < 3; i++) {
    r->reduced_bbox[i]     = PETSC_MAX_REAL;
    r->reduced_bbox[i + 3] = -PETSC_MAX_REAL;
  }
  for (LmInt v = 0; v < t.np; v++) {
    if (t.widx[v] < 0) continue;
    double sc = st[0].scale[v];
    r->thickness_min     = PetscMin(r->thickness_min, st[0].T[v]);
    r->thickness_max     = PetscMax(r->thickness_max, st[0].T[v]);
    r->first_min         = PetscMin(r->first_min, LmBLLayerOffset(&st[0], v, 1));
    r->first_max         = PetscMax(r->first_max, LmBLLayerOffset(&st[0], v, 1));
    r->min_direction_cos = PetscMin(r->min_direction_cos, st[0].mincos[v]);
    if (sc >= BL_FULL) r->nfull++;
    else {
      r->nreduced++;
      for (int i = 0; i < 3; i++) {
        r->reduced_bbox[i]     = PetscMin(r->reduced_bbox[i], s->xyz[3 * v + i]);
        r->reduced_bbox[i + 3] = PetscMax(r->reduced_bbox[i + 3], s->xyz[3 * v + i]);
      }
    }
    if (sc < r->min_scale) {
      r->min_scale = sc;
      PetscCall(PetscArraycpy(r->where_min, &s->xyz[3 * v], 3));
    }
  }
  if (!r->nreduced) PetscCall(PetscArrayzero(r->reduced_bbox, 6));
  r->wall_min_scale = nst > 1 ? 1 : 0;
  for (LmInt v = 0; v < t.np && nst > 1; v++) {
    if (t.widx[v] < 0) continue;
    r->wall_nfull += st[1].scale[v] >= BL_FULL;
    r->wall_min_scale = PetscMin(r->wall_min_scale, st[1].scale[v]);
  }
  r->full_fraction = t.nw ? (double)r->nfull / t.nw : 1;
  if (!o->keep_prisms) PetscCall(LmVolumeSplitPrisms(vol));
  r->ncells = vol->ntet + vol->nprism;
  *vol_out  = vol;
  PetscCall(LmSurfaceDestroy(&chk));
  PetscCall(PetscFree(P));
  PetscCall(PetscFree(u));
  PetscCall(PetscFree(bad));
  PetscCall(PetscFree(thr));
  PetscCall(PetscFree(base));
  PetscCall(PetscFree(owner));
  for (int w = 0; w < nst; w++) PetscCall(LmBLStackFree(&st[w]));
  PetscCall(LmBLTopoFree(&t));
  PetscFunctionReturn(0);
}
