/* WSS along a plane section of the wall: the wall triangles (quadratic ones split into 4) are cut by the plane
 * (x - x0).n = 0; crossing points on mesh edges (linear interpolation of position and WSS) are joined into
 * curves, the curve whose centroid is nearest x0 is kept and its points are ordered by the azimuthal angle
 * about that centroid, zero towards the reference point. */
#include "nsimpl.h"
#include <math.h>
#include <stdlib.h>

typedef struct {
  uint64_t key;
  LmInt    seg; /* segment index */
  double   x[3], w[3];
} Cross;

static int cmp_cross(const void *a, const void *b)
{
  const Cross *x = a, *y = b;
  return x->key < y->key ? -1 : (x->key > y->key ? 1 : (x->seg < y->seg ? -1 : x->seg > y->seg));
}

static LmInt uf_find(LmInt *p, LmInt i)
{
  while (p[i] != i) i = p[i] = p[p[i]];
  return i;
}

typedef struct {
  double ang;
  LmInt  id;
} AngId;

static int cmp_ang(const void *a, const void *b)
{
  const AngId *x = a, *y = b;
  return x->ang < y->ang ? -1 : x->ang > y->ang;
}

PetscErrorCode LmWallSection(const LmWallField *w, const double x0[3], const double nin[3], const double *ref, LmInt *npt, double **angle, double **xyz, double **wss)
{
  const int sub[4][3] = {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}, {3, 4, 5}};
  const int nsub      = w->tri_nodes == 6 ? 4 : 1;
  Cross    *cr;
  LmInt     ncr = 0, nseg = 0, np = 0, *pid, *uf, best = -1, cnt = 0;
  double    n[3], nn = LmNorm3(nin), bestd = PETSC_MAX_REAL, c[3] = {0, 0, 0}, e1[3], e2[3];
  AngId    *aid;

  PetscFunctionBegin;
  PetscCheck(nn > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-plane: the normal is zero");
  for (int d = 0; d < 3; d++) n[d] = nin[d] / nn;
  PetscCall(PetscMalloc1(2 * (size_t)w->ntri * nsub, &cr));
  for (LmInt t = 0; t < w->ntri; t++)
    for (int s = 0; s < nsub; s++) {
      LmInt  v[3];
      double sd[3];
      int    k = 0;
      for (int j = 0; j < 3; j++) {
        double d[3];
        v[j] = w->tri[w->tri_nodes * t + (nsub == 4 ? sub[s][j] : j)];
        LmSub3(&w->xyz[3 * v[j]], x0, d);
        sd[j] = LmDot3(d, n);
      }
      for (int j = 0; j < 3; j++) {
        LmInt a = v[j], b = v[(j + 1) % 3];
        double sa = sd[j], sb = sd[(j + 1) % 3], tt;
        if ((sa > 0) == (sb > 0)) continue;
        if (a > b) {
          LmInt  ti = a;
          double ts = sa;
          a = b; b = ti; sa = sb; sb = ts;
        }
        tt = sa / (sa - sb);
        if (k < 2) {
          Cross *C = &cr[ncr++];
          C->key   = ((uint64_t)(uint32_t)a << 32) | (uint32_t)b;
          C->seg   = nseg;
          for (int d = 0; d < 3; d++) {
            C->x[d] = (1 - tt) * w->xyz[3 * a + d] + tt * w->xyz[3 * b + d];
            C->w[d] = (1 - tt) * w->wss[3 * a + d] + tt * w->wss[3 * b + d];
          }
          k++;
        }
      }
      if (k == 2) nseg++;
      else ncr -= k;
    }
  PetscCheck(nseg > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "the plane through (%g %g %g) with normal (%g %g %g) does not cut the wall", x0[0], x0[1], x0[2], n[0], n[1], n[2]);
  /* points: unique edge keys; segments join their two points */
  PetscCall(PetscMalloc1(2 * (size_t)nseg, &pid));
  qsort(cr, (size_t)ncr, sizeof(Cross), cmp_cross);
  {
    LmInt *first;
    PetscCall(PetscMalloc1((size_t)ncr, &first));
    for (LmInt s = 0; s < 2 * nseg; s++) pid[s] = -1;
    np = 0;
    for (LmInt i = 0; i < ncr; i++) {
      if (i == 0 || cr[i].key != cr[i - 1].key) first[np++] = i;
      if (pid[2 * cr[i].seg] < 0) pid[2 * cr[i].seg] = np - 1;
      else pid[2 * cr[i].seg + 1] = np - 1;
    }
    PetscCall(PetscMalloc1((size_t)np, &uf));
    for (LmInt i = 0; i < np; i++) uf[i] = i;
    for (LmInt s = 0; s < nseg; s++) {
      LmInt a = uf_find(uf, pid[2 * s]), b = uf_find(uf, pid[2 * s + 1]);
      if (a != b) uf[a] = b;
    }
    /* the component nearest x0 */
    {
      double *cs;
      LmInt  *cc;
      PetscCall(PetscCalloc1(3 * (size_t)np, &cs));
      PetscCall(PetscCalloc1((size_t)np, &cc));
      for (LmInt i = 0; i < np; i++) {
        LmInt r = uf_find(uf, i);
        for (int d = 0; d < 3; d++) cs[3 * r + d] += cr[first[i]].x[d];
        cc[r]++;
      }
      for (LmInt r = 0; r < np; r++)
        if (cc[r]) {
          double cen[3] = {cs[3 * r] / cc[r], cs[3 * r + 1] / cc[r], cs[3 * r + 2] / cc[r]}, dd = LmDist3(cen, x0);
          if (dd < bestd) {
            bestd = dd;
            best  = r;
            for (int d = 0; d < 3; d++) c[d] = cen[d];
          }
        }
      cnt = cc[best];
      PetscCall(PetscFree(cs));
      PetscCall(PetscFree(cc));
    }
    /* azimuth */
    {
      double rdir[3] = {0, 0, 0}, dn;
      LmInt  k = 0;
      if (ref) LmSub3(ref, c, rdir);
      else {
        for (LmInt i = 0; i < np; i++)
          if (uf_find(uf, i) == best) {
            LmSub3(cr[first[i]].x, c, rdir);
            break;
          }
      }
      dn = LmDot3(rdir, n);
      for (int d = 0; d < 3; d++) e1[d] = rdir[d] - dn * n[d];
      dn = LmNorm3(e1);
      PetscCheck(dn > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-ref: the reference point projects onto the section centre");
      for (int d = 0; d < 3; d++) e1[d] /= dn;
      LmCross3(n, e1, e2);
      PetscCall(PetscMalloc1((size_t)cnt, &aid));
      for (LmInt i = 0; i < np; i++)
        if (uf_find(uf, i) == best) {
          double r[3], a;
          LmSub3(cr[first[i]].x, c, r);
          a = atan2(LmDot3(r, e2), LmDot3(r, e1)) * 180.0 / PETSC_PI;
          if (a < 0) a += 360.0;
          aid[k].ang = a;
          aid[k++].id = first[i];
        }
      qsort(aid, (size_t)cnt, sizeof(AngId), cmp_ang);
    }
    PetscCall(PetscFree(first));
  }
  /* a plane through mesh vertices meets them on several edges: drop coincident points */
  {
    LmInt k = 0;
    for (LmInt i = 0; i < cnt; i++) {
      PetscBool dup = PETSC_FALSE;
      for (LmInt j = k - 1; j >= 0 && j >= k - 4 && !dup; j--) dup = LmDist3(cr[aid[i].id].x, cr[aid[j].id].x) <= 1e-12 * (1 + LmNorm3(cr[aid[j].id].x));
      if (!dup) aid[k++] = aid[i];
    }
    if (k > 1 && LmDist3(cr[aid[0].id].x, cr[aid[k - 1].id].x) <= 1e-12 * (1 + LmNorm3(cr[aid[0].id].x))) k--;
    cnt = k;
  }
  *npt = cnt;
  PetscCall(PetscMalloc1((size_t)cnt, angle));
  PetscCall(PetscMalloc1(3 * (size_t)cnt, xyz));
  PetscCall(PetscMalloc1(3 * (size_t)cnt, wss));
  for (LmInt i = 0; i < cnt; i++) {
    (*angle)[i] = aid[i].ang;
    for (int d = 0; d < 3; d++) {
      (*xyz)[3 * i + d] = cr[aid[i].id].x[d];
      (*wss)[3 * i + d] = cr[aid[i].id].w[d];
    }
  }
  PetscCall(PetscFree(aid));
  PetscCall(PetscFree(uf));
  PetscCall(PetscFree(pid));
  PetscCall(PetscFree(cr));
  PetscFunctionReturn(0);
}
