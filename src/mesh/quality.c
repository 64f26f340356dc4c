/* Element quality measures and their statistics.
 *
 *  - Triangle kappa = 2 r_in / R_circ.  With r_in = Area/s (s the half perimeter) and
 *    R = abc/(4 Area), Heron's formula gives 2 r/R = (-a+b+c)(a-b+c)(a+b-c)/(abc), which needs no
 *    area and no square root of a difference, so it is stable for needles and caps (each factor is
 *    clipped at 0 as meshcheck.py does).
 *  - Tetrahedron radius ratio eta = 3 r_in / R_circ with r_in = 3V / (sum of face areas) and the
 *    circumradius from Crelle's formula 24 V R = sqrt((x+y+z)(-x+y+z)(x-y+z)(x+y-z)), x, y, z the
 *    products of opposite edge lengths (as meshcheck.py's tet_measures).
 *  - Dihedral angle at edge e = q - p of a tetrahedron with other vertices r, s: the angle between
 *    n1 = e x (r-p) and n2 = e x (s-p), atan2(|e| |det(e, r-p, s-p)|, n1.n2), using
 *    (e x u) x (e x w) = (e.(u x w)) e; it lies in [0, 180] degrees and needs no normalisation.
 *  - Prism corner Jacobians as meshcheck.py's prism_min_jacobian, signs by LmOrient3d.
 *  - Percentiles with linear interpolation between order statistics (numpy's default). */
#include "quality.h"
#include "predicates.h"

#include <math.h>
#include <string.h>

static inline double Len(const double *a, const double *b) { return LmDist3(a, b); }

double LmTriangleKappa(const double a[3], const double b[3], const double c[3])
{
  double la = Len(b, c), lb = Len(c, a), lc = Len(a, b);
  double f1 = PetscMax(-la + lb + lc, 0.0), f2 = PetscMax(la - lb + lc, 0.0), f3 = PetscMax(la + lb - lc, 0.0);
  double den = la * lb * lc;
  return den > 0 ? f1 * f2 * f3 / den : 0.0;
}

double LmTetVolume6(const double a[3], const double b[3], const double c[3], const double d[3]) { return LmOrient3d(a, b, c, d); }

static double TriArea(const double *a, const double *b, const double *c)
{
  double u[3], v[3], n[3];
  LmSub3(b, a, u);
  LmSub3(c, a, v);
  LmCross3(u, v, n);
  return 0.5 * LmNorm3(n);
}

double LmTetRadiusRatio(const double a[3], const double b[3], const double c[3], const double d[3])
{
  double vol = fabs(LmOrient3d(a, b, c, d)) / 6.0, area, rin, x, y, z, s, R;
  if (!(vol > 0)) return 0.0;
  area = TriArea(b, c, d) + TriArea(a, c, d) + TriArea(a, b, d) + TriArea(a, b, c);
  rin  = 3.0 * vol / (area > 0 ? area : 1.0);
  x    = Len(a, b) * Len(c, d);
  y    = Len(a, c) * Len(b, d);
  z    = Len(a, d) * Len(b, c);
  s    = (x + y + z) * (-x + y + z) * (x - y + z) * (x + y - z);
  R    = sqrt(PetscMax(s, 0.0)) / (24.0 * vol);
  return 3.0 * rin / (R > 0 ? R : 1.0);
}

void LmTetDihedralAngles(const double a[3], const double b[3], const double c[3], const double d[3], double ang[6])
{
  const double *p[4]     = {a, b, c, d};
  static const int e[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}, {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  for (int k = 0; k < 6; k++) {
    double ev[3], u[3], w[3], n1[3], n2[3], uw[3];
    LmSub3(p[e[k][1]], p[e[k][0]], ev);
    LmSub3(p[e[k][2]], p[e[k][0]], u);
    LmSub3(p[e[k][3]], p[e[k][0]], w);
    LmCross3(ev, u, n1);
    LmCross3(ev, w, n2);
    LmCross3(u, w, uw);
    ang[k] = atan2(LmNorm3(ev) * fabs(LmDot3(ev, uw)), LmDot3(n1, n2)) * (180.0 / PETSC_PI);
  }
}

double LmPrismMinJacobian(const double *const p[6], double *scaled)
{
  static const int cr[6][4] = {{0, 1, 2, 3}, {1, 2, 0, 4}, {2, 0, 1, 5}, {3, 5, 4, 0}, {4, 3, 5, 1}, {5, 4, 3, 2}};
  double           jmin = PETSC_MAX_REAL, smin = PETSC_MAX_REAL;
  for (int k = 0; k < 6; k++) {
    const double *x = p[cr[k][0]], *y = p[cr[k][1]], *z = p[cr[k][2]], *w = p[cr[k][3]];
    double        j = LmOrient3d(x, y, z, w), l = Len(x, y) * Len(x, z) * Len(x, w);
    jmin            = PetscMin(jmin, j);
    smin            = PetscMin(smin, l > 0 ? j / l : 0.0);
  }
  if (scaled) *scaled = smin;
  return jmin;
}

/* ---------------------------------------------------------------------------------------------- */
/* statistics                                                                                      */
/* ---------------------------------------------------------------------------------------------- */
/* stats of v[0..n) (sorted in place) with bins on [lo,hi] */
static PetscErrorCode Stats(LmInt n, double *v, double lo, double hi, LmStats *st)
{
  double sum = 0, rank, f;
  LmInt  i;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(st, sizeof(*st)));
  st->lo = lo;
  st->hi = hi;
  st->n  = n;
  if (n == 0) PetscFunctionReturn(0);
  PetscCall(PetscSortReal((PetscInt)n, v));
  for (LmInt k = 0; k < n; k++) {
    int b = (int)floor((v[k] - lo) / (hi - lo) * LM_QUALITY_NBINS);
    sum += v[k];
    b = b < 0 ? 0 : (b >= LM_QUALITY_NBINS ? LM_QUALITY_NBINS - 1 : b);
    st->hist[b]++;
  }
  st->min  = v[0];
  st->max  = v[n - 1];
  st->mean = sum / n;
  rank     = 0.01 * (double)(n - 1);
  i        = (LmInt)floor(rank);
  f        = rank - i;
  st->p01  = i + 1 < n ? v[i] + f * (v[i + 1] - v[i]) : v[i];
  PetscFunctionReturn(0);
}

/* stats of the values val[k] with grp[k] == g (g < 0: all) */
static PetscErrorCode GroupStats(LmInt n, const double *val, const LmInt *grp, LmInt g, double lo, double hi, double *work, LmStats *st)
{
  LmInt m = 0;

  PetscFunctionBegin;
  for (LmInt k = 0; k < n; k++)
    if (g < 0 || grp[k] == g) work[m++] = val[k];
  PetscCall(Stats(m, work, lo, hi, st));
  PetscFunctionReturn(0);
}

/* distinct ids of a[0..n) (and b[0..m)), ascending */
static PetscErrorCode DistinctIds(LmInt n, const LmInt *a, LmInt m, const LmInt *b, LmInt *nid, LmInt **ids)
{
  LmInt *w, k = 0;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1((size_t)n + m + 1, &w));
  for (LmInt i = 0; i < n; i++) w[i] = a[i];
  for (LmInt i = 0; i < m; i++) w[n + i] = b[i];
  PetscCall(LmSortInt(n + m, w));
  for (LmInt i = 0; i < n + m; i++)
    if (i == 0 || w[i] != w[i - 1]) w[k++] = w[i];
  *nid = k;
  *ids = w;
  PetscFunctionReturn(0);
}

static LmInt IdIndex(LmInt nid, const LmInt *ids, LmInt id)
{
  LmInt lo = 0, hi = nid - 1;
  while (lo <= hi) {
    LmInt mid = (lo + hi) / 2;
    if (ids[mid] == id) return mid;
    if (ids[mid] < id) lo = mid + 1;
    else hi = mid - 1;
  }
  return -1;
}

static void SetName(LmQualityStats *g, const LmTagTable *t, LmInt id)
{
  const char *nm = t ? LmTagTableName(t, id) : NULL;
  g->id          = id;
  if (nm) PetscStrncpy(g->name, nm, sizeof(g->name));
  else g->name[0] = 0;
}

PetscErrorCode LmSurfaceQuality(LmSurface s, LmQuality *q)
{
  double *kap, *work;
  LmInt   nid = 0, *ids = NULL, *grp;

  PetscFunctionBegin;
  PetscCall(LmSurfaceCheck(s));
  PetscCall(PetscMemzero(q, sizeof(*q)));
  q->np = s->np;
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &kap));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &work));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &grp));
  PetscCall(DistinctIds(s->ntri, s->tag, 0, NULL, &nid, &ids));
  for (LmInt t = 0; t < s->ntri; t++) {
    const LmInt *v = &s->tri[3 * (size_t)t];
    kap[t]         = LmTriangleKappa(&s->xyz[3 * (size_t)v[0]], &s->xyz[3 * (size_t)v[1]], &s->xyz[3 * (size_t)v[2]]);
    grp[t]         = IdIndex(nid, ids, s->tag[t]);
  }
  q->ngroups = nid;
  PetscCall(PetscCalloc1((size_t)nid + 1, &q->group));
  for (LmInt g = -1; g < nid; g++) {
    LmQualityStats *G = g < 0 ? &q->all : &q->group[g];
    if (g < 0) {
      G->id      = -1;
      G->name[0] = 0;
    } else SetName(G, &s->tags, ids[g]);
    PetscCall(GroupStats(s->ntri, kap, grp, g, 0, 1, work, &G->kappa));
    G->ntri = G->kappa.n;
    for (LmInt t = 0; t < s->ntri; t++)
      if ((g < 0 || grp[t] == g) && kap[t] < 0.3) G->kappa_below_0_3++;
  }
  PetscCall(PetscFree(kap));
  PetscCall(PetscFree(work));
  PetscCall(PetscFree(grp));
  PetscCall(PetscFree(ids));
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeQuality(LmVolume v, LmQuality *q)
{
  double *kap, *eta, *dmin, *dmax, *vol6, *pj, *pjs, *work;
  LmInt   nid = 0, *ids = NULL, *tg, *pg, nmax;

  PetscFunctionBegin;
  PetscCall(LmVolumeCheck(v));
  PetscCall(PetscMemzero(q, sizeof(*q)));
  q->np = v->np;
  nmax  = PetscMax(v->nbtri, PetscMax(v->ntet, v->nprism)) + 1;
  PetscCall(PetscMalloc1((size_t)v->nbtri + 1, &kap));
  PetscCall(PetscMalloc1((size_t)v->ntet + 1, &eta));
  PetscCall(PetscMalloc1((size_t)v->ntet + 1, &dmin));
  PetscCall(PetscMalloc1((size_t)v->ntet + 1, &dmax));
  PetscCall(PetscMalloc1((size_t)v->ntet + 1, &vol6));
  PetscCall(PetscMalloc1((size_t)v->ntet + 1, &tg));
  PetscCall(PetscMalloc1((size_t)v->nprism + 1, &pj));
  PetscCall(PetscMalloc1((size_t)v->nprism + 1, &pjs));
  PetscCall(PetscMalloc1((size_t)v->nprism + 1, &pg));
  PetscCall(PetscMalloc1((size_t)nmax, &work));
  PetscCall(DistinctIds(v->ntet, v->tet_region, v->nprism, v->prism_region, &nid, &ids));
  for (LmInt t = 0; t < v->nbtri; t++) {
    const LmInt *c = &v->btri[3 * (size_t)t];
    kap[t]         = LmTriangleKappa(&v->xyz[3 * (size_t)c[0]], &v->xyz[3 * (size_t)c[1]], &v->xyz[3 * (size_t)c[2]]);
  }
  for (LmInt t = 0; t < v->ntet; t++) {
    const LmInt  *c = &v->tet[4 * (size_t)t];
    const double *a = &v->xyz[3 * (size_t)c[0]], *b = &v->xyz[3 * (size_t)c[1]], *cc = &v->xyz[3 * (size_t)c[2]], *d = &v->xyz[3 * (size_t)c[3]];
    double        ang[6];
    vol6[t] = LmOrient3d(a, b, cc, d);
    eta[t]  = LmTetRadiusRatio(a, b, cc, d);
    LmTetDihedralAngles(a, b, cc, d, ang);
    dmin[t] = 180, dmax[t] = 0;
    for (int k = 0; k < 6; k++) {
      dmin[t] = PetscMin(dmin[t], ang[k]);
      dmax[t] = PetscMax(dmax[t], ang[k]);
    }
    tg[t] = IdIndex(nid, ids, v->tet_region[t]);
  }
  for (LmInt t = 0; t < v->nprism; t++) {
    const LmInt  *c = &v->prism[6 * (size_t)t];
    const double *p[6];
    for (int k = 0; k < 6; k++) p[k] = &v->xyz[3 * (size_t)c[k]];
    pj[t] = LmPrismMinJacobian(p, &pjs[t]);
    pg[t] = IdIndex(nid, ids, v->prism_region[t]);
  }
  q->ngroups = nid;
  PetscCall(PetscCalloc1((size_t)nid + 1, &q->group));
  for (LmInt g = -1; g < nid; g++) {
    LmQualityStats *G = g < 0 ? &q->all : &q->group[g];
    if (g < 0) {
      G->id      = -1;
      G->name[0] = 0;
      PetscCall(GroupStats(v->nbtri, kap, NULL, -1, 0, 1, work, &G->kappa));
      G->ntri = v->nbtri;
      for (LmInt t = 0; t < v->nbtri; t++) G->kappa_below_0_3 += kap[t] < 0.3;
    } else {
      SetName(G, &v->region_tags, ids[g]);
      G->kappa.lo = 0, G->kappa.hi = 1;
    }
    PetscCall(GroupStats(v->ntet, eta, tg, g, 0, 1, work, &G->eta));
    PetscCall(GroupStats(v->ntet, dmin, tg, g, 0, 180, work, &G->dihedral_min));
    PetscCall(GroupStats(v->ntet, dmax, tg, g, 0, 180, work, &G->dihedral_max));
    PetscCall(GroupStats(v->nprism, pjs, pg, g, -1, 1, work, &G->prism_jacobian));
    G->ntet   = G->eta.n;
    G->nprism = G->prism_jacobian.n;
    for (LmInt t = 0; t < v->ntet; t++) {
      if (g >= 0 && tg[t] != g) continue;
      G->tet_nonpositive += vol6[t] <= 0;
      G->tet_negative += vol6[t] < 0;
      G->tet_dihedral_below_5 += dmin[t] < 5;
    }
    for (LmInt t = 0; t < v->nprism; t++)
      if ((g < 0 || pg[t] == g) && pj[t] <= 0) G->prism_invalid++;
  }
  PetscCall(PetscFree(kap));
  PetscCall(PetscFree(eta));
  PetscCall(PetscFree(dmin));
  PetscCall(PetscFree(dmax));
  PetscCall(PetscFree(vol6));
  PetscCall(PetscFree(tg));
  PetscCall(PetscFree(pj));
  PetscCall(PetscFree(pjs));
  PetscCall(PetscFree(pg));
  PetscCall(PetscFree(work));
  PetscCall(PetscFree(ids));
  PetscFunctionReturn(0);
}

PetscErrorCode LmQualityDestroy(LmQuality *q)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(q->group));
  q->ngroups = 0;
  PetscFunctionReturn(0);
}

/* ---------------------------------------------------------------------------------------------- */
/* printing                                                                                        */
/* ---------------------------------------------------------------------------------------------- */
static PetscErrorCode JsonString(FILE *fp, const char *s)
{
  PetscFunctionBegin;
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "\""));
  for (const char *c = s; *c; c++) {
    if (*c == '"' || *c == '\\') PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "\\%c", *c));
    else if ((unsigned char)*c < 0x20) PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "\\u%04x", (unsigned)(unsigned char)*c));
    else PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "%c", *c));
  }
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "\""));
  PetscFunctionReturn(0);
}

static PetscErrorCode JsonStats(FILE *fp, const char *key, const LmStats *st)
{
  PetscFunctionBegin;
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, ", \"%s\": {\"n\": %d, \"min\": %.17g, \"mean\": %.17g, \"p01\": %.17g, \"max\": %.17g, \"hist_range\": [%.17g, %.17g], \"hist\": [", key, (int)st->n, st->min, st->mean, st->p01, st->max, st->lo, st->hi));
  for (int k = 0; k < LM_QUALITY_NBINS; k++) PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "%s%d", k ? ", " : "", (int)st->hist[k]));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "]}"));
  PetscFunctionReturn(0);
}

static PetscErrorCode JsonGroup(FILE *fp, const LmQualityStats *G)
{
  PetscFunctionBegin;
  if (G->ntri) {
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, ", \"triangles\": %d", (int)G->ntri));
    PetscCall(JsonStats(fp, "kappa", &G->kappa));
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, ", \"kappa_below_0.3\": %d", (int)G->kappa_below_0_3));
  }
  if (G->ntet) {
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, ", \"tetrahedra\": %d, \"tet_nonpositive_volume\": %d, \"tet_negative_volume\": %d", (int)G->ntet, (int)G->tet_nonpositive, (int)G->tet_negative));
    PetscCall(JsonStats(fp, "eta", &G->eta));
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, ", \"dihedral_min_deg\": %.17g, \"dihedral_max_deg\": %.17g, \"tets_dihedral_below_5deg\": %d", G->dihedral_min.min, G->dihedral_max.max, (int)G->tet_dihedral_below_5));
    PetscCall(JsonStats(fp, "dihedral_min", &G->dihedral_min));
    PetscCall(JsonStats(fp, "dihedral_max", &G->dihedral_max));
  }
  if (G->nprism) {
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, ", \"prisms\": %d, \"prism_invalid\": %d", (int)G->nprism, (int)G->prism_invalid));
    PetscCall(JsonStats(fp, "prism_scaled_jacobian", &G->prism_jacobian));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode TextStats(FILE *fp, const char *indent, const char *what, const LmStats *st, const char *fmt)
{
  char line[256];

  PetscFunctionBegin;
  PetscCall(PetscSNPrintf(line, sizeof(line), "%s%s: min %s  mean %s  1%%%% %s  max %s\n", indent, what, fmt, fmt, fmt, fmt));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, line, st->min, st->mean, st->p01, st->max));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "%s  histogram [%.1f, %.1f] in %d bins:", indent, st->lo, st->hi, LM_QUALITY_NBINS));
  for (int k = 0; k < LM_QUALITY_NBINS; k++) PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, " %d", (int)st->hist[k]));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "\n"));
  PetscFunctionReturn(0);
}

static PetscErrorCode TextGroup(FILE *fp, const char *ind, const LmQualityStats *G)
{
  PetscFunctionBegin;
  if (G->ntri) {
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "%striangles %d, kappa < 0.3: %d\n", ind, (int)G->ntri, (int)G->kappa_below_0_3));
    PetscCall(TextStats(fp, ind, "  kappa (2 r_in/R_circ)", &G->kappa, "%.4f"));
  }
  if (G->ntet) {
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "%stetrahedra %d, volume <= 0: %d (< 0: %d), min dihedral < 5 deg: %d\n", ind, (int)G->ntet, (int)G->tet_nonpositive, (int)G->tet_negative, (int)G->tet_dihedral_below_5));
    PetscCall(TextStats(fp, ind, "  radius ratio (3 r_in/R_circ)", &G->eta, "%.4f"));
    PetscCall(TextStats(fp, ind, "  min dihedral (deg)", &G->dihedral_min, "%.2f"));
    PetscCall(TextStats(fp, ind, "  max dihedral (deg)", &G->dihedral_max, "%.2f"));
  }
  if (G->nprism) {
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "%sprisms %d, invalid (min corner Jacobian <= 0): %d\n", ind, (int)G->nprism, (int)G->prism_invalid));
    PetscCall(TextStats(fp, ind, "  min scaled corner Jacobian", &G->prism_jacobian, "%.4f"));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmQualityPrint(const LmQuality *q, const char *name, PetscBool json, FILE *fp)
{
  PetscFunctionBegin;
  if (json) {
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "{\"file\": "));
    PetscCall(JsonString(fp, name ? name : ""));
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, ", \"points\": %d", (int)q->np));
    PetscCall(JsonGroup(fp, &q->all));
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, ", \"groups\": ["));
    for (LmInt g = 0; g < q->ngroups; g++) {
      PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "%s{\"id\": %d, \"name\": ", g ? ", " : "", (int)q->group[g].id));
      PetscCall(JsonString(fp, q->group[g].name));
      PetscCall(JsonGroup(fp, &q->group[g]));
      PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "}"));
    }
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "]}\n"));
  } else {
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "%s: %d points\n", name ? name : "mesh", (int)q->np));
    PetscCall(TextGroup(fp, "  ", &q->all));
    if (q->ngroups > 1 || (q->ngroups == 1 && (q->all.ntet || q->all.nprism))) {
      for (LmInt g = 0; g < q->ngroups; g++) {
        PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "  %s %d%s%s:\n", q->all.ntet || q->all.nprism ? "region" : "tag", (int)q->group[g].id, q->group[g].name[0] ? " " : "", q->group[g].name));
        PetscCall(TextGroup(fp, "    ", &q->group[g]));
      }
    }
  }
  PetscFunctionReturn(0);
}
