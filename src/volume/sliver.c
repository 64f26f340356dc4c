/* Sliver removal by optimisation-based vertex relocation (Freitag and Ollivier-Gooch, "Tetrahedral mesh
 * improvement using swapping and smoothing", IJNME 40, 1997: move a free vertex to maximise the worst
 * quality of the tetrahedra around it).  For each tet whose smallest dihedral angle is below the
 * target, each of its movable vertices is tried at a few candidate positions (the centroid of its star,
 * points between, and small deterministic perturbations of the size of the local edges); the best one
 * is kept when it raises the star's smallest dihedral angle and every tet of the star stays positive.
 * Tets whose four points are all fixed (boundary slivers) are then handled by 2-3 and 3-2 flips, and by
 * inserting a Steiner point beside them (Bowyer-Watson cavity). */
#include "lmvolume.h"
#include "predicates.h"
#include <math.h>

static double tet_min_dihedral(const double *a, const double *b, const double *c, const double *d)
{
  const double *p[4] = {a, b, c, d};
  static const int fc[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  double           n[4][3], m = 180, u[3], v[3], w[3], x[3];
  LmSub3(b, a, u);
  LmSub3(c, a, v);
  LmSub3(d, a, w);
  LmCross3(v, w, x);
  if (!(LmDot3(u, x) > 0)) return -1; /* inverted or flat */
  for (int f = 0; f < 4; f++) {
    double e1[3], e2[3], o[3];
    LmSub3(p[fc[f][1]], p[fc[f][0]], e1);
    LmSub3(p[fc[f][2]], p[fc[f][0]], e2);
    LmCross3(e1, e2, n[f]);
    LmSub3(p[f], p[fc[f][0]], o);
    double l = LmNorm3(n[f]);
    if (LmDot3(o, n[f]) > 0) l = -l;
    for (int i = 0; i < 3; i++) n[f][i] /= l;
  }
  for (int i = 0; i < 4; i++)
    for (int j = i + 1; j < 4; j++) m = PetscMin(m, 180 - acos(PetscMax(-1.0, PetscMin(1.0, LmDot3(n[i], n[j])))) * 180 / PETSC_PI);
  return m;
}

static double star_quality(const LmVolume v, const LmInt *off, const LmInt *adj, LmInt p)
{
  double q = 180;
  for (LmInt k = off[p]; k < off[p + 1]; k++) {
    const LmInt *t = &v->tet[4 * adj[k]];
    q              = PetscMin(q, tet_min_dihedral(&v->xyz[3 * t[0]], &v->xyz[3 * t[1]], &v->xyz[3 * t[2]], &v->xyz[3 * t[3]]));
    if (q < 0) return q;
  }
  return q;
}

static PetscErrorCode build_adj(LmVolume v, LmInt region, LmInt **off_out, LmInt **adj_out)
{
  LmInt *off, *adj, *cnt;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1(v->np + 1, &off));
  for (LmInt t = 0; t < v->ntet; t++)
    if (v->tet_region[t] == region)
      for (int i = 0; i < 4; i++) off[v->tet[4 * t + i] + 1]++;
  for (LmInt i = 0; i < v->np; i++) off[i + 1] += off[i];
  PetscCall(PetscMalloc1(off[v->np] + 1, &adj));
  PetscCall(PetscCalloc1(v->np, &cnt));
  for (LmInt t = 0; t < v->ntet; t++)
    if (v->tet_region[t] == region)
      for (int i = 0; i < 4; i++) {
        LmInt p                 = v->tet[4 * t + i];
        adj[off[p] + cnt[p]++] = t;
      }
  PetscCall(PetscFree(cnt));
  *off_out = off;
  *adj_out = adj;
  PetscFunctionReturn(0);
}

static int has(const LmInt *c, LmInt x) { return c[0] == x || c[1] == x || c[2] == x || c[3] == x; }

static double q_of(const LmVolume v, const LmInt *c) { return tet_min_dihedral(&v->xyz[3 * c[0]], &v->xyz[3 * c[1]], &v->xyz[3 * c[2]], &v->xyz[3 * c[3]]); }

static double orient(const LmVolume v, const LmInt *c) { return LmOrient3d(&v->xyz[3 * c[0]], &v->xyz[3 * c[1]], &v->xyz[3 * c[2]], &v->xyz[3 * c[3]]); }

/* the tets n[k] must all have orientation sign `sign` (exact); they are then made positive (a swap when
   sign < 0) and the smallest quality is returned, else -1 */
static double orient_set(const LmVolume v, int m, LmInt (*n)[4], int *sign)
{
  double q = 180;
  for (int k = 0; k < m; k++) {
    double o = orient(v, n[k]);
    if (!(o * sign[k] > 0)) return -1;
  }
  for (int k = 0; k < m; k++) {
    if (sign[k] < 0) {
      LmInt x = n[k][2];
      n[k][2] = n[k][3];
      n[k][3] = x;
    }
    q = PetscMin(q, q_of(v, n[k]));
  }
  return q;
}

/* Topological improvement of the tets below target (Joe, "Construction of three-dimensional improved-
   quality triangulations using local transformations", SISC 16, 1995): 2-3 flips through an interior
   face and 3-2 flips removing an edge of degree three, kept when they raise the local worst dihedral.
   A tet or vertex touched by a flip is left alone for the rest of the pass.  Deleted tets get region -1. */
static PetscErrorCode flip_pass(LmVolume v, LmInt region, double target, LmInt *nflips)
{
  LmInt *off, *adj;
  char  *touched;

  PetscFunctionBegin;
  *nflips = 0;
  PetscCall(build_adj(v, region, &off, &adj));
  PetscCall(PetscCalloc1(v->np, &touched));
  for (LmInt t = 0, nt0 = v->ntet; t < nt0; t++) {
    LmInt *c = &v->tet[4 * t];
    int    skip = 0, done = 0;
    if (v->tet_region[t] != region) continue;
    for (int i = 0; i < 4; i++) skip |= touched[c[i]];
    if (skip || q_of(v, c) >= target) continue;
    double q0 = q_of(v, c);
    /* 2-3 through each face */
    for (int f = 0; f < 4 && !done; f++) {
      LmInt a = c[(f + 1) % 4], b = c[(f + 2) % 4], cc = c[(f + 3) % 4], d = c[f], u = -1;
      for (LmInt k = off[a]; k < off[a + 1]; k++) {
        LmInt w = adj[k];
        if (w != t && v->tet_region[w] == region && has(&v->tet[4 * w], b) && has(&v->tet[4 * w], cc)) u = w;
      }
      if (u < 0) continue;
      LmInt *cu = &v->tet[4 * u], e = -1;
      for (int i = 0; i < 4; i++)
        if (cu[i] != a && cu[i] != b && cu[i] != cc) e = cu[i];
      if (touched[e]) continue;
      double qold = PetscMin(q0, q_of(v, cu));
      /* segment de must cross triangle abc: the three new tets have one orientation sign */
      LmInt  n[3][4] = {{d, e, a, b}, {d, e, b, cc}, {d, e, cc, a}};
      int    sg      = orient(v, n[0]) > 0 ? 1 : -1, sgn[3] = {sg, sg, sg};
      double qn      = orient_set(v, 3, n, sgn);
      if (qn < 0 || qn <= qold) continue;
      PetscCall(PetscArraycpy(&v->tet[4 * t], n[0], 4));
      PetscCall(PetscArraycpy(&v->tet[4 * u], n[1], 4));
      PetscCall(LmVolumeAddTet(v, n[2], region, NULL));
      c = &v->tet[4 * t];
      touched[a] = touched[b] = touched[cc] = touched[d] = touched[e] = 1;
      done = 1;
    }
    /* 3-2 removing each edge of degree three */
    for (int i = 0; i < 4 && !done; i++)
      for (int j = i + 1; j < 4 && !done; j++) {
        LmInt p = c[i], q = c[j], ring[8], nr = 0, ov[8], no = 0;
        for (LmInt k = off[p]; k < off[p + 1] && nr < 8; k++) {
          LmInt w = adj[k];
          if (v->tet_region[w] == region && has(&v->tet[4 * w], q)) ring[nr++] = w;
        }
        if (nr != 3) continue;
        for (int r = 0; r < 3; r++)
          for (int k = 0; k < 4; k++) {
            LmInt x = v->tet[4 * ring[r] + k];
            int   seen = 0;
            if (x == p || x == q) continue;
            for (int z = 0; z < no; z++) seen |= ov[z] == x;
            if (!seen && no < 8) ov[no++] = x;
          }
        if (no != 3 || touched[ov[0]] || touched[ov[1]] || touched[ov[2]]) continue;
        double qold = 180, vold = 0;
        for (int r = 0; r < 3; r++) {
          const LmInt *cr = &v->tet[4 * ring[r]];
          qold = PetscMin(qold, q_of(v, cr));
          vold += orient(v, cr);
        }
        /* p and q on opposite sides of xyz, and pq through the triangle xyz (the two tile the three) */
        LmInt  n[2][4] = {{ov[0], ov[1], ov[2], p}, {ov[0], ov[1], ov[2], q}};
        int    sg      = orient(v, n[0]) > 0 ? 1 : -1, sgn[2] = {sg, -sg};
        double qn      = orient_set(v, 2, n, sgn);
        if (qn < 0 || qn <= qold) continue;
        double vnew = orient(v, n[0]) + orient(v, n[1]);
        if (PetscAbsReal(vnew - vold) > 1e-10 * PetscAbsReal(vold)) continue;
        PetscCall(PetscArraycpy(&v->tet[4 * ring[0]], n[0], 4));
        PetscCall(PetscArraycpy(&v->tet[4 * ring[1]], n[1], 4));
        v->tet_region[ring[2]] = -1;
        touched[p] = touched[q] = touched[ov[0]] = touched[ov[1]] = touched[ov[2]] = 1;
        done = 1;
      }
    *nflips += done;
  }
  PetscCall(PetscFree(touched));
  PetscCall(PetscFree(off));
  PetscCall(PetscFree(adj));
  PetscFunctionReturn(0);
}

/* the region tet across face i (opposite vertex i) of tet t, or -1 */
static LmInt face_nbr(const LmVolume v, LmInt region, const LmInt *off, const LmInt *adj, LmInt t, int i)
{
  const LmInt *c = &v->tet[4 * t];
  LmInt        a = c[(i + 1) % 4], b = c[(i + 2) % 4], d = c[(i + 3) % 4];
  for (LmInt k = off[a]; k < off[a + 1]; k++) {
    LmInt w = adj[k];
    if (w != t && v->tet_region[w] == region && has(&v->tet[4 * w], b) && has(&v->tet[4 * w], d)) return w;
  }
  return -1;
}

/* Steiner point insertion for slivers whose four points are fixed (boundary slivers): a point x near the
   sliver, pushed into the domain through its interior faces, is inserted by Bowyer and Watson's cavity
   (the connected tets whose circumsphere holds x, never crossing the region's boundary); kept when x
   sees every cavity face (all new tets positive) and the worst dihedral improves. */
static PetscErrorCode insert_pass(LmVolume v, LmInt region, LmInt nfixed, double target, LmInt *ninserted)
{
  LmInt *off, *adj, np0 = v->np;
  char  *dirty; /* points of the tets replaced in this pass: a cavity must avoid them (stale adjacency) */

  PetscFunctionBegin;
  *ninserted = 0;
  PetscCall(build_adj(v, region, &off, &adj));
  PetscCall(PetscCalloc1(np0, &dirty));
  for (LmInt t = 0, nt0 = v->ntet; t < nt0; t++) {
    const LmInt *c = &v->tet[4 * t];
    if (v->tet_region[t] != region || q_of(v, c) >= target) continue;
    if (c[0] >= nfixed || c[1] >= nfixed || c[2] >= nfixed || c[3] >= nfixed) continue;
    if (dirty[c[0]] || dirty[c[1]] || dirty[c[2]] || dirty[c[3]]) continue;
    double g[3] = {0, 0, 0}, h = 0, bestq = q_of(v, c), bx[3];
    LmInt  cav[64], ncav = 0, best = 0, bcav[64], nb = 0;
    for (int i = 0; i < 4; i++)
      for (int d = 0; d < 3; d++) g[d] += 0.25 * v->xyz[3 * c[i] + d];
    for (int i = 0; i < 4; i++)
      for (int j = i + 1; j < 4; j++) h += LmDist3(&v->xyz[3 * c[i]], &v->xyz[3 * c[j]]) / 6;
    for (int f = 0; f < 4; f++) {
      LmInt u = face_nbr(v, region, off, adj, t, f);
      if (u < 0) continue;
      /* outward normal of face f of t */
      const double *a = &v->xyz[3 * c[(f + 1) % 4]], *b = &v->xyz[3 * c[(f + 2) % 4]], *e = &v->xyz[3 * c[(f + 3) % 4]];
      double        n1[3], n2[3], nn[3], w[3], l;
      LmSub3(b, a, n1);
      LmSub3(e, a, n2);
      LmCross3(n1, n2, nn);
      LmSub3(&v->xyz[3 * c[f]], a, w);
      l = LmNorm3(nn);
      if (l == 0) continue;
      if (LmDot3(nn, w) > 0) l = -l;
      for (int si = 1; si <= 4; si++) {
        double x[3], qmin = 180, qold = 180;
        int    ok = 1;
        for (int d = 0; d < 3; d++) x[d] = g[d] + 0.2 * si * h * nn[d] / l;
        /* cavity by breadth-first search from t */
        ncav      = 0;
        cav[ncav++] = t;
        for (LmInt k = 0; k < ncav && ok; k++)
          for (int i = 0; i < 4 && ok; i++) {
            LmInt w2 = face_nbr(v, region, off, adj, cav[k], i), seen = 0;
            if (w2 < 0) continue;
            for (LmInt z = 0; z < ncav; z++) seen |= cav[z] == w2;
            if (seen) continue;
            const LmInt *cw = &v->tet[4 * w2];
            if (LmInsphere(&v->xyz[3 * cw[0]], &v->xyz[3 * cw[1]], &v->xyz[3 * cw[2]], &v->xyz[3 * cw[3]], x) > 0) {
              if (ncav == 64 || dirty[cw[0]] || dirty[cw[1]] || dirty[cw[2]] || dirty[cw[3]]) ok = 0;
              else cav[ncav++] = w2;
            }
          }
        if (!ok) continue;
        /* new tets: x with each cavity face not shared by two cavity tets */
        for (LmInt k = 0; k < ncav && ok; k++) {
          const LmInt *ck = &v->tet[4 * cav[k]];
          qold = PetscMin(qold, q_of(v, ck));
          for (int i = 0; i < 4 && ok; i++) {
            LmInt w2 = face_nbr(v, region, off, adj, cav[k], i), inside = 0;
            for (LmInt z = 0; z < ncav; z++) inside |= cav[z] == w2;
            if (inside) continue;
            double P4[4][3];
            for (int j = 0; j < 4; j++)
              for (int d = 0; d < 3; d++) P4[j][d] = j == i ? x[d] : v->xyz[3 * ck[j] + d];
            if (!(LmOrient3d(P4[0], P4[1], P4[2], P4[3]) > 0)) ok = 0;
            else qmin = PetscMin(qmin, tet_min_dihedral(P4[0], P4[1], P4[2], P4[3]));
          }
        }
        if (ok && qmin > bestq && qmin > qold) {
          bestq = qmin;
          best  = 1;
          for (int d = 0; d < 3; d++) bx[d] = x[d];
          nb = ncav;
          for (LmInt z = 0; z < ncav; z++) bcav[z] = cav[z];
        }
      }
    }
    if (!best) continue;
    {
      LmInt xid, newt[4 * 256], nnew = 0;
      PetscCall(LmVolumeAddPoint(v, bx, &xid));
      for (LmInt k = 0; k < nb; k++) {
        const LmInt *ck = &v->tet[4 * bcav[k]];
        for (int i = 0; i < 4; i++) {
          LmInt w2 = face_nbr(v, region, off, adj, bcav[k], i), inside = 0;
          for (LmInt z = 0; z < nb; z++) inside |= bcav[z] == w2;
          if (inside || nnew == 256) continue;
          for (int j = 0; j < 4; j++) newt[4 * nnew + j] = j == i ? xid : ck[j];
          nnew++;
        }
      }
      for (LmInt k = 0; k < nb; k++) {
        v->tet_region[bcav[k]] = -1;
        for (int i = 0; i < 4; i++) dirty[v->tet[4 * bcav[k] + i]] = 1;
      }
      for (LmInt k = 0; k < nnew; k++) PetscCall(LmVolumeAddTet(v, &newt[4 * k], region, NULL));
      (*ninserted)++;
      /* the adjacency is stale only around the cavity, whose points are now dirty: go on elsewhere */
      c = &v->tet[4 * t];
    }
  }
  PetscCall(PetscFree(dirty));
  PetscCall(PetscFree(off));
  PetscCall(PetscFree(adj));
  PetscFunctionReturn(0);
}

static PetscErrorCode compact(LmVolume v)
{
  LmInt n = 0;

  PetscFunctionBegin;
  for (LmInt t = 0; t < v->ntet; t++) {
    if (v->tet_region[t] < 0) continue;
    if (n != t) {
      PetscCall(PetscArraycpy(&v->tet[4 * n], &v->tet[4 * t], 4));
      v->tet_region[n] = v->tet_region[t];
    }
    n++;
  }
  v->ntet = n;
  PetscFunctionReturn(0);
}

/* LmVolumeImproveSlivers - relocates the points with index >= nfixed (the others stay: boundary and
   layer points) to raise the smallest dihedral angle of the tets of `region` above target degrees.
   Output: *nleft tets of the region still below target (may be NULL), *worst their smallest angle. */
PetscErrorCode LmVolumeImproveSlivers(LmVolume v, LmInt region, LmInt nfixed, double target, LmInt *nleft, double *worst)
{
  LmInt *off, *adj, left = 0;
  double wmin = 180;

  PetscFunctionBegin;
  for (int round = 0; round < 4; round++) {
  LmInt nflips = 0;
  PetscCall(build_adj(v, region, &off, &adj));
  for (int pass = 0; pass < 8; pass++) {
    LmInt nbad = 0;
    for (LmInt t = 0; t < v->ntet; t++) {
      const LmInt *c = &v->tet[4 * t];
      if (v->tet_region[t] != region) continue;
      if (tet_min_dihedral(&v->xyz[3 * c[0]], &v->xyz[3 * c[1]], &v->xyz[3 * c[2]], &v->xyz[3 * c[3]]) >= target) continue;
      nbad++;
      for (int i = 0; i < 4; i++) {
        LmInt   p = c[i];
        double *x = &v->xyz[3 * p], x0[3], best[3], cen[3] = {0, 0, 0}, h = 0, q0, qb;
        LmInt   n = 0;
        if (p < nfixed) continue;
        q0 = qb = star_quality(v, off, adj, p);
        for (int k = 0; k < 3; k++) x0[k] = best[k] = x[k];
        for (LmInt k = off[p]; k < off[p + 1]; k++)
          for (int j = 0; j < 4; j++) {
            LmInt r = v->tet[4 * adj[k] + j];
            if (r == p) continue;
            for (int d = 0; d < 3; d++) cen[d] += v->xyz[3 * r + d];
            h += LmDist3(&v->xyz[3 * r], x0);
            n++;
          }
        for (int d = 0; d < 3; d++) cen[d] /= n;
        h /= n;
        for (int cand = 0; cand < 40; cand++) {
          double y[3];
          if (cand < 4) {
            double a = 1.0 / (1 << cand);
            for (int d = 0; d < 3; d++) y[d] = x0[d] + a * (cen[d] - x0[d]);
          } else {
            /* deterministic perturbations around the best so far, shrinking */
            double s = 0.25 * h / (1 + (cand - 4) / 6);
            for (int d = 0; d < 3; d++) y[d] = best[d] + s * sin(12.9898 * (cand + 1) * (d + 1) + 78.233 * p);
          }
          for (int d = 0; d < 3; d++) x[d] = y[d];
          double q = star_quality(v, off, adj, p);
          if (q > qb) {
            qb = q;
            for (int d = 0; d < 3; d++) best[d] = y[d];
          }
        }
        for (int d = 0; d < 3; d++) x[d] = qb > q0 ? best[d] : x0[d];
      }
    }
    if (!nbad) break;
  }
  PetscCall(PetscFree(off));
  PetscCall(PetscFree(adj));
  PetscCall(flip_pass(v, region, target, &nflips));
  PetscCall(compact(v));
  {
    LmInt nf = nflips, ni = 0;
    for (int k = 0; k < 16; k++) { /* insertions away from each other per pass (the adjacency is rebuilt in between) */
      LmInt nins;
      PetscCall(insert_pass(v, region, nfixed, target, &nins));
      PetscCall(compact(v));
      if (!nins) break;
      ni += nins;
    }
    nflips += ni;
    PetscCall(PetscInfo(NULL, "sliver round %d: %d flips, %d Steiner points\n", round, (int)nf, (int)ni));
  }
  if (!nflips) break;
  }
  for (LmInt t = 0; t < v->ntet; t++) {
    const LmInt *c = &v->tet[4 * t];
    if (v->tet_region[t] != region) continue;
    double q = tet_min_dihedral(&v->xyz[3 * c[0]], &v->xyz[3 * c[1]], &v->xyz[3 * c[2]], &v->xyz[3 * c[3]]);
    if (q < target) {
      left++;
      PetscCall(PetscInfo(NULL, "sliver %.2f deg left, %d fixed vertices, at (%g %g %g)\n", q, (int)((c[0] < nfixed) + (c[1] < nfixed) + (c[2] < nfixed) + (c[3] < nfixed)), v->xyz[3 * c[0]], v->xyz[3 * c[0] + 1], v->xyz[3 * c[0] + 2]));
    }
    wmin = PetscMin(wmin, q);
  }
  if (nleft) *nleft = left;
  if (worst) *worst = wmin;
  PetscFunctionReturn(0);
}
