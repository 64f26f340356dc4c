/* Quality figures against the independent checker ../shared/tools/meshcheck.py (to 1e-6): a surface
 * written as STL (through the library and through `lumen quality -json`), a volume of tetrahedra and
 * prisms with inverted cells written as medit .mesh (whole mesh and each region), and real cases.
 * Dihedral angles: meshcheck.py mixes inward and outward face normals, so for 4 of the 6 edges it
 * reports 180 - angle; the true angles are checked against an independent computation here, and
 * meshcheck's figures are reproduced from lumen's per-edge angles with that convention. */
#include "lmio.h"
#include "lmtest.h"
#include "quality.h"

#include <math.h>
#include <string.h>
#include <unistd.h>

static double Rand01(uint64_t *s)
{
  *s ^= *s >> 12;
  *s ^= *s << 25;
  *s ^= *s >> 27;
  return (double)((*s * 2685821657736338717ull) >> 11) * 0x1.0p-53;
}

/* run a command, capture its stdout (malloc'd, NUL-terminated) */
static char *RunCapture(const char *cmd)
{
  FILE  *p = popen(cmd, "r");
  size_t n = 0, cap = 1 << 16;
  char  *buf;
  if (!p) return NULL;
  buf = (char *)malloc(cap);
  while (buf) {
    size_t r = fread(buf + n, 1, cap - n - 1, p);
    n += r;
    if (r == 0) break;
    if (n + 1 >= cap) {
      char *nb = (char *)realloc(buf, 2 * cap);
      if (!nb) {
        free(buf);
        buf = NULL;
        break;
      }
      buf = nb;
      cap *= 2;
    }
  }
  if (pclose(p) != 0 && buf) {
    free(buf);
    return NULL;
  }
  if (buf) buf[n] = 0;
  return buf;
}

/* the number after "key": (or "obj": {... "key": ...}) at its first occurrence; NAN when absent */
static double JNum(const char *js, const char *obj, const char *key)
{
  char        pat[128];
  const char *p = js;
  if (!js) return NAN;
  if (obj) {
    snprintf(pat, sizeof(pat), "\"%s\":", obj);
    p = strstr(js, pat);
    if (!p) return NAN;
  }
  snprintf(pat, sizeof(pat), "\"%s\":", key);
  p = strstr(p, pat);
  if (!p) return NAN;
  return strtod(p + strlen(pat), NULL);
}

static int Close(double a, double b) { return fabs(a - b) <= 1e-6 * PetscMax(1.0, fabs(b)); }

static char *Meshcheck(const char *file)
{
  char cmd[4096];
  snprintf(cmd, sizeof(cmd), "/usr/bin/python3 %s/../shared/tools/meshcheck.py '%s' --json", LmTestSourceRoot(), file);
  return RunCapture(cmd);
}

/* compare the kappa figures of G with meshcheck's JSON */
static int SameKappa(const LmQualityStats *G, const char *mc)
{
  return JNum(mc, NULL, "triangles") == G->ntri && Close(G->kappa.min, JNum(mc, "kappa", "min")) && Close(G->kappa.mean, JNum(mc, "kappa", "mean")) && Close(G->kappa.p01, JNum(mc, "kappa", "p01")) &&
         Close(G->kappa.max, JNum(mc, "kappa", "max")) && JNum(mc, NULL, "kappa_below_0.3") == G->kappa_below_0_3;
}

/* independent dihedral angles: outward unit normals of the four faces, angle = pi - acos(ni.nj) */
static void RefDihedral(const double *p[4], double *mn, double *mx)
{
  double n[4][3];
  *mn = 180, *mx = 0;
  for (int f = 0; f < 4; f++) {
    const double *a = p[(f + 1) % 4], *b = p[(f + 2) % 4], *c = p[(f + 3) % 4];
    double        u[3], v[3], w[3], l;
    LmSub3(b, a, u);
    LmSub3(c, a, v);
    LmCross3(u, v, n[f]);
    LmSub3(p[f], a, w);
    if (LmDot3(n[f], w) > 0)
      for (int k = 0; k < 3; k++) n[f][k] = -n[f][k];
    l = LmNorm3(n[f]);
    for (int k = 0; k < 3; k++) n[f][k] /= l;
  }
  for (int i = 0; i < 4; i++)
    for (int j = i + 1; j < 4; j++) {
      double c = PetscMax(-1.0, PetscMin(1.0, LmDot3(n[i], n[j]))), a = 180 - acos(c) * 180 / PETSC_PI;
      *mn = PetscMin(*mn, a);
      *mx = PetscMax(*mx, a);
    }
}

/* medit .mesh of the cells of v in region reg (-1: all), with all points and boundary triangles */
static PetscErrorCode WriteMedit(LmVolume v, LmInt reg, const char *path)
{
  FILE *fp;
  LmInt nt = 0, nw = 0;

  PetscFunctionBegin;
  fp = fopen(path, "w");
  PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s", path);
  fprintf(fp, "MeshVersionFormatted 2\nDimension 3\nVertices\n%d\n", (int)v->np);
  for (LmInt i = 0; i < v->np; i++) fprintf(fp, "%.17g %.17g %.17g 0\n", v->xyz[3 * i], v->xyz[3 * i + 1], v->xyz[3 * i + 2]);
  if (reg < 0) {
    fprintf(fp, "Triangles\n%d\n", (int)v->nbtri);
    for (LmInt i = 0; i < v->nbtri; i++) fprintf(fp, "%d %d %d %d\n", (int)v->btri[3 * i] + 1, (int)v->btri[3 * i + 1] + 1, (int)v->btri[3 * i + 2] + 1, (int)v->btri_tag[i]);
  }
  for (LmInt i = 0; i < v->ntet; i++) nt += reg < 0 || v->tet_region[i] == reg;
  for (LmInt i = 0; i < v->nprism; i++) nw += reg < 0 || v->prism_region[i] == reg;
  if (nt) {
    fprintf(fp, "Tetrahedra\n%d\n", (int)nt);
    for (LmInt i = 0; i < v->ntet; i++)
      if (reg < 0 || v->tet_region[i] == reg) fprintf(fp, "%d %d %d %d %d\n", (int)v->tet[4 * i] + 1, (int)v->tet[4 * i + 1] + 1, (int)v->tet[4 * i + 2] + 1, (int)v->tet[4 * i + 3] + 1, (int)v->tet_region[i]);
  }
  if (nw) {
    fprintf(fp, "Prisms\n%d\n", (int)nw);
    for (LmInt i = 0; i < v->nprism; i++) {
      const LmInt *c = &v->prism[6 * i];
      if (reg < 0 || v->prism_region[i] == reg) fprintf(fp, "%d %d %d %d %d %d %d\n", (int)c[0] + 1, (int)c[1] + 1, (int)c[2] + 1, (int)c[3] + 1, (int)c[4] + 1, (int)c[5] + 1, (int)v->prism_region[i]);
    }
  }
  fprintf(fp, "End\n");
  fclose(fp);
  PetscFunctionReturn(0);
}

/* a block of n^3 cubes, each split into 6 tetrahedra (region 1), with a layer of prisms on top
   (region 2) from the top faces' triangles; interior points jittered; boundary triangles of the
   bottom; one tetrahedron and one prism inverted */
static PetscErrorCode BuildVolume(LmVolume *vout, uint64_t *seed)
{
  const int n = 6;
  LmVolume  v;
#define ID(i, j, k) ((LmInt)(((k) * (n + 1) + (j)) * (n + 1) + (i)))

  PetscFunctionBegin;
  PetscCall(LmVolumeCreate(&v));
  for (int k = 0; k <= n + 1; k++)
    for (int j = 0; j <= n; j++)
      for (int i = 0; i <= n; i++) {
        double x[3] = {i, j, k <= n ? k : n + 0.3};
        if (i > 0 && i < n && j > 0 && j < n && k > 0 && k < n)
          for (int d = 0; d < 3; d++) x[d] += 0.3 * (Rand01(seed) - 0.5);
        PetscCall(LmVolumeAddPoint(v, x, NULL));
      }
  for (int k = 0; k < n; k++)
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n; i++) {
        /* Kuhn split of the cube along its main diagonal v0-v7 */
        LmInt            c[8] = {ID(i, j, k), ID(i + 1, j, k), ID(i, j + 1, k), ID(i + 1, j + 1, k), ID(i, j, k + 1), ID(i + 1, j, k + 1), ID(i, j + 1, k + 1), ID(i + 1, j + 1, k + 1)};
        static const int path[6][2] = {{1, 3}, {1, 5}, {2, 3}, {2, 6}, {4, 5}, {4, 6}};
        for (int t = 0; t < 6; t++) {
          LmInt  tet[4] = {c[0], c[path[t][0]], c[path[t][0] | path[t][1]], c[7]};
          double vol;
          vol = LmTetVolume6(&v->xyz[3 * tet[0]], &v->xyz[3 * tet[1]], &v->xyz[3 * tet[2]], &v->xyz[3 * tet[3]]);
          if (vol < 0) {
            LmInt tmp = tet[1];
            tet[1]    = tet[2];
            tet[2]    = tmp;
          }
          PetscCall(LmVolumeAddTet(v, tet, 1, NULL));
        }
      }
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      LmInt a = ID(i, j, n), b = ID(i + 1, j, n), c = ID(i + 1, j + 1, n), d = ID(i, j + 1, n), up = (n + 1) * (n + 1);
      LmInt w1[6] = {a, b, c, a + up, b + up, c + up}, w2[6] = {a, c, d, a + up, c + up, d + up};
      LmInt b1[3] = {ID(i, j, 0), ID(i + 1, j + 1, 0), ID(i + 1, j, 0)}, b2[3] = {ID(i, j, 0), ID(i, j + 1, 0), ID(i + 1, j + 1, 0)};
      PetscCall(LmVolumeAddPrism(v, w1, 2, NULL));
      PetscCall(LmVolumeAddPrism(v, w2, 2, NULL));
      PetscCall(LmVolumeAddBoundaryTri(v, b1, LM_TAG_WALL, NULL));
      PetscCall(LmVolumeAddBoundaryTri(v, b2, LM_TAG_WALL, NULL));
    }
  { /* invert tetrahedron 17 and prism 5 */
    LmInt tmp       = v->tet[4 * 17 + 1];
    v->tet[4 * 17 + 1] = v->tet[4 * 17 + 2];
    v->tet[4 * 17 + 2] = tmp;
    for (int k = 0; k < 3; k++) { /* bottom and top exchanged */
      tmp                     = v->prism[6 * 5 + k];
      v->prism[6 * 5 + k]     = v->prism[6 * 5 + k + 3];
      v->prism[6 * 5 + k + 3] = tmp;
    }
  }
#undef ID
  *vout = v;
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  uint64_t  seed = 2024;
  char      dir[] = "/tmp/lumen_quality_XXXXXX", path[4096], *mc = NULL, *ours = NULL;
  LmSurface s = NULL, r = NULL;
  LmVolume  v = NULL;
  LmQuality q;

  LM_TEST_BEGIN(argc, argv);
  LM_EXPECT(mkdtemp(dir) != NULL, "temporary folder");

  /* per-element measures on known shapes */
  {
    double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0.5, sqrt(3.0) / 2, 0}, d[3] = {0.5, sqrt(3.0) / 6, sqrt(2.0 / 3.0)}, ang[6];
    LM_EXPECT(fabs(LmTriangleKappa(a, b, c) - 1) < 1e-14, "equilateral kappa 1");
    LM_EXPECT(LmTriangleKappa(a, b, b) == 0, "degenerate kappa 0");
    LM_EXPECT(fabs(LmTetRadiusRatio(a, b, c, d) - 1) < 1e-12, "regular tet eta 1: %g", LmTetRadiusRatio(a, b, c, d));
    LmTetDihedralAngles(a, b, c, d, ang);
    for (int k = 0; k < 6; k++) LM_EXPECT(fabs(ang[k] - acos(1.0 / 3) * 180 / PETSC_PI) < 1e-9, "regular tet dihedral %g", ang[k]);
    LM_EXPECT(LmTetVolume6(a, b, c, d) > 0 && LmTetVolume6(b, a, c, d) < 0, "signed volume");
  }

  /* a surface with good, poor and degenerate triangles, as STL */
  LM_TRY(LmSurfaceCreate(&s));
  for (int i = 0; i < 3000; i++) {
    double x[3], y[3], z[3];
    LmInt  ia, ib, ic;
    for (int k = 0; k < 3; k++) {
      x[k] = 10 * Rand01(&seed);
      y[k] = x[k] + (Rand01(&seed) - 0.5);
      z[k] = x[k] + (i % 10 == 0 ? 0.01 : 1) * (Rand01(&seed) - 0.5);
    }
    if (i % 97 == 0)
      for (int k = 0; k < 3; k++) z[k] = 0.5 * (x[k] + y[k]); /* flat */
    LM_TRY(LmSurfaceAddPoint(s, x, &ia));
    LM_TRY(LmSurfaceAddPoint(s, y, &ib));
    LM_TRY(LmSurfaceAddPoint(s, z, &ic));
    LM_TRY(LmSurfaceAddTriangle(s, ia, ib, ic, i < 2000 ? LM_TAG_WALL : LM_TAG_INLET, NULL));
  }
  snprintf(path, sizeof(path), "%s/soup.stl", dir);
  LM_TRY(LmSurfaceWrite(s, path));
  LM_TRY(LmSurfaceRead(path, &r));
  LM_TRY(LmSurfaceQuality(r, &q));
  mc = Meshcheck(path);
  LM_EXPECT(mc != NULL, "meshcheck.py ran on %s", path);
  LM_EXPECT(SameKappa(&q.all, mc), "surface kappa vs meshcheck: ours min %.9g mean %.9g p01 %.9g max %.9g below %d; meshcheck %s", q.all.kappa.min, q.all.kappa.mean, q.all.kappa.p01, q.all.kappa.max, (int)q.all.kappa_below_0_3, mc ? mc : "");
  LM_EXPECT(q.all.kappa.min == 0 && q.all.kappa_below_0_3 > 300, "flat and thin triangles seen (%d below 0.3)", (int)q.all.kappa_below_0_3);
  {
    LmInt tot = 0;
    for (int k = 0; k < LM_QUALITY_NBINS; k++) tot += q.all.kappa.hist[k];
    LM_EXPECT(tot == r->ntri && q.ngroups == 2 && q.group[0].ntri + q.group[1].ntri == r->ntri, "histogram and per-tag groups cover every triangle");
  }
  LM_TRY(LmQualityDestroy(&q));
  free(mc);
  mc = NULL;
  /* the command: lumen quality FILE -json */
  {
    char cmd[8192];
    snprintf(cmd, sizeof(cmd), "%s quality '%s' -json", getenv("LUMEN_EXE") ? getenv("LUMEN_EXE") : "build/lumen", path);
    ours = RunCapture(cmd);
    mc   = Meshcheck(path);
    LM_EXPECT(ours && mc, "lumen quality -json and meshcheck ran");
    LM_EXPECT(JNum(ours, NULL, "triangles") == JNum(mc, NULL, "triangles") && Close(JNum(ours, "kappa", "min"), JNum(mc, "kappa", "min")) && Close(JNum(ours, "kappa", "mean"), JNum(mc, "kappa", "mean")) &&
                Close(JNum(ours, "kappa", "p01"), JNum(mc, "kappa", "p01")) && Close(JNum(ours, "kappa", "max"), JNum(mc, "kappa", "max")) && JNum(ours, NULL, "kappa_below_0.3") == JNum(mc, NULL, "kappa_below_0.3"),
              "lumen quality -json agrees with meshcheck:\n  %s\n  %s", ours ? ours : "", mc ? mc : "");
    free(ours);
    free(mc);
    ours = mc = NULL;
  }

  /* volume: tets + prisms, whole and per region */
  LM_TRY(BuildVolume(&v, &seed));
  LM_TRY(LmVolumeQuality(v, &q));
  snprintf(path, sizeof(path), "%s/block.mesh", dir);
  LM_TRY(WriteMedit(v, -1, path));
  mc = Meshcheck(path);
  LM_EXPECT(mc != NULL, "meshcheck.py ran on %s", path);
  LM_EXPECT(SameKappa(&q.all, mc), "boundary triangles' kappa vs meshcheck");
  LM_EXPECT(JNum(mc, NULL, "tetrahedra") == q.all.ntet && JNum(mc, NULL, "tet_nonpositive_volume") == q.all.tet_nonpositive && JNum(mc, NULL, "tet_negative_volume") == q.all.tet_negative, "tet counts/validity vs meshcheck: ours %d tets, %d nonpositive, %d negative; meshcheck %s", (int)q.all.ntet, (int)q.all.tet_nonpositive, (int)q.all.tet_negative, mc ? mc : "");
  LM_EXPECT(q.all.tet_negative == 1 && q.all.prism_invalid == 1, "one inverted tet (%d) and one invalid prism (%d)", (int)q.all.tet_negative, (int)q.all.prism_invalid);
  LM_EXPECT(Close(q.all.eta.min, JNum(mc, "eta", "min")) && Close(q.all.eta.mean, JNum(mc, "eta", "mean")) && Close(q.all.eta.p01, JNum(mc, "eta", "p01")) && Close(q.all.eta.max, JNum(mc, "eta", "max")), "eta vs meshcheck: ours %.9g %.9g %.9g %.9g", q.all.eta.min, q.all.eta.mean, q.all.eta.p01, q.all.eta.max);
  LM_EXPECT(JNum(mc, NULL, "prisms") == q.all.nprism && JNum(mc, NULL, "prism_invalid") == q.all.prism_invalid, "prisms vs meshcheck: ours %d, %d invalid", (int)q.all.nprism, (int)q.all.prism_invalid);
  {
    /* dihedral angles: true ones vs an independent computation; meshcheck's convention reproduced */
    double mn = 180, mx = 0, mcmn = 180, mcmx = 0, worst = 0;
    LmInt  below5 = 0, mcbelow5 = 0;
    for (LmInt t = 0; t < v->ntet; t++) {
      const double *p[4];
      double        ang[6], rmn, rmx, tmn = 180, tmx = 0, cmn = 180, cmx = 0;
      for (int k = 0; k < 4; k++) p[k] = &v->xyz[3 * v->tet[4 * t + k]];
      LmTetDihedralAngles(p[0], p[1], p[2], p[3], ang);
      RefDihedral(p, &rmn, &rmx);
      for (int k = 0; k < 6; k++) {
        double m = (k == 1 || k == 4) ? ang[k] : 180 - ang[k]; /* meshcheck: edges ac, bd right, the others 180 - angle */
        tmn      = PetscMin(tmn, ang[k]);
        tmx      = PetscMax(tmx, ang[k]);
        cmn      = PetscMin(cmn, m);
        cmx      = PetscMax(cmx, m);
      }
      worst = PetscMax(worst, PetscMax(fabs(tmn - rmn), fabs(tmx - rmx)));
      mn    = PetscMin(mn, tmn);
      mx    = PetscMax(mx, tmx);
      mcmn  = PetscMin(mcmn, cmn);
      mcmx  = PetscMax(mcmx, cmx);
      below5 += tmn < 5;
      mcbelow5 += cmn < 5;
    }
    LM_EXPECT(worst < 1e-9, "dihedral angles vs independent computation: worst difference %g deg", worst);
    LM_EXPECT(Close(q.all.dihedral_min.min, mn) && Close(q.all.dihedral_max.max, mx) && below5 == q.all.tet_dihedral_below_5, "reported dihedral extremes");
    LM_EXPECT(Close(mcmn, JNum(mc, NULL, "dihedral_min_deg")) && Close(mcmx, JNum(mc, NULL, "dihedral_max_deg")) && mcbelow5 == JNum(mc, NULL, "tets_dihedral_below_5deg"),
              "meshcheck's dihedral figures reproduced from lumen's angles: %.9g %.9g vs %s", mcmn, mcmx, mc ? mc : "");
  }
  /* the command on the volume file, and the file read back gives the same figures */
  {
    char     cmd[8192];
    LmVolume w = NULL;
    snprintf(cmd, sizeof(cmd), "%s quality '%s' -json", getenv("LUMEN_EXE") ? getenv("LUMEN_EXE") : "build/lumen", path);
    ours = RunCapture(cmd);
    LM_EXPECT(ours && JNum(ours, NULL, "tetrahedra") == JNum(mc, NULL, "tetrahedra") && JNum(ours, NULL, "tet_negative_volume") == JNum(mc, NULL, "tet_negative_volume") &&
                JNum(ours, NULL, "prisms") == JNum(mc, NULL, "prisms") && JNum(ours, NULL, "prism_invalid") == JNum(mc, NULL, "prism_invalid") && Close(JNum(ours, "eta", "min"), JNum(mc, "eta", "min")) &&
                Close(JNum(ours, "eta", "mean"), JNum(mc, "eta", "mean")) && Close(JNum(ours, "eta", "p01"), JNum(mc, "eta", "p01")) && Close(JNum(ours, "kappa", "mean"), JNum(mc, "kappa", "mean")) && strstr(ours, "\"groups\": [{\"id\": 1"),
              "lumen quality -json on the volume agrees with meshcheck:\n  %s\n  %s", ours ? ours : "", mc ? mc : "");
    free(ours);
    ours = NULL;
    LM_TRY(LmVolumeRead(path, &w));
    {
      LmQuality q2;
      LM_TRY(LmVolumeQuality(w, &q2));
      LM_EXPECT(q2.all.ntet == q.all.ntet && q2.all.nprism == q.all.nprism && q2.all.eta.mean == q.all.eta.mean && q2.all.prism_invalid == q.all.prism_invalid && q2.ngroups == q.ngroups, "volume read back from %s: same figures", path);
      LM_TRY(LmQualityDestroy(&q2));
    }
    LM_TRY(LmVolumeDestroy(&w));
  }
  free(mc);
  mc = NULL;
  LM_EXPECT(q.ngroups == 2 && q.group[0].id == 1 && q.group[1].id == 2 && q.group[0].ntet == v->ntet && q.group[1].nprism == v->nprism, "two regions");
  for (LmInt g = 0; g < q.ngroups; g++) {
    const LmQualityStats *G = &q.group[g];
    snprintf(path, sizeof(path), "%s/region%d.mesh", dir, (int)G->id);
    LM_TRY(WriteMedit(v, G->id, path));
    mc = Meshcheck(path);
    if (G->ntet)
      LM_EXPECT(mc && JNum(mc, NULL, "tetrahedra") == G->ntet && JNum(mc, NULL, "tet_negative_volume") == G->tet_negative && Close(G->eta.min, JNum(mc, "eta", "min")) && Close(G->eta.mean, JNum(mc, "eta", "mean")) &&
                  Close(G->eta.p01, JNum(mc, "eta", "p01")) && Close(G->eta.max, JNum(mc, "eta", "max")),
                "region %d vs meshcheck", (int)G->id);
    if (G->nprism) LM_EXPECT(mc && JNum(mc, NULL, "prisms") == G->nprism && JNum(mc, NULL, "prism_invalid") == G->prism_invalid, "region %d prisms vs meshcheck", (int)G->id);
    free(mc);
    mc = NULL;
  }
  LM_EXPECT(q.group[1].prism_jacobian.min <= 0 && fabs(q.group[1].prism_jacobian.max - sqrt(0.5)) < 1e-12, "scaled prism Jacobian: invalid one <= 0, right prisms on right-angled triangles sin 45 deg (%g, %g)", q.group[1].prism_jacobian.min, q.group[1].prism_jacobian.max);
  LM_TRY(LmQualityDestroy(&q));

  /* real anatomy */
  {
    const char *cases[] = {"aortic_arch/aorta2.stl", "carotid_bifurcation/bifurcation.stl"};
    for (int c = 0; c < 2; c++) {
      LmSurface a = NULL;
      const char *f = LmTestSharedCase(cases[c]);
      if (access(f, R_OK) != 0) {
        LM_EXPECT(0, "shared case %s missing", f);
        continue;
      }
      LM_TRY(LmSurfaceRead(f, &a));
      LM_TRY(LmSurfaceQuality(a, &q));
      mc = Meshcheck(f);
      LM_EXPECT(mc && SameKappa(&q.all, mc), "%s: kappa vs meshcheck (ours %.9g %.9g %.9g %.9g)", cases[c], q.all.kappa.min, q.all.kappa.mean, q.all.kappa.p01, q.all.kappa.max);
      free(mc);
      mc = NULL;
      LM_TRY(LmQualityDestroy(&q));
      LM_TRY(LmSurfaceDestroy(&a));
    }
  }
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TRY(LmSurfaceDestroy(&r));
  LM_TRY(LmVolumeDestroy(&v));
  {
    char cmd[4200];
    snprintf(cmd, sizeof(cmd), "rm -rf '%s'", dir);
    LM_EXPECT(system(cmd) == 0, "cleanup");
  }
  LM_TEST_END();
}
