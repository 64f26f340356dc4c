/* Repair on every shared real case: the output is a closed, consistently outward 2-manifold (lumen's own
 * LmSurfaceComputeTopology and the independent meshcheck.py on the written STL agree), with the expected
 * number of caps (open ends, or the coronary tree's cap patches / flat end faces), and the airway tree's
 * genus 10 is reported and removed with -repair_max_handle. */
#include "lmio.h"
#include "lmrepair.h"
#include "lmtest.h"
#include <string.h>
#include <unistd.h>

typedef struct {
  const char *files[8]; /* the first is the surface, the others cap patches */
  LmInt       ncaps;    /* expected caps */
  LmInt       genus;    /* expected output genus */
  double      max_handle;
} Case;

/* the value of "key": N in meshcheck's JSON (first occurrence), or -999 */
static int json_int(const char *js, const char *key)
{
  char        pat[64];
  const char *p;
  snprintf(pat, sizeof(pat), "\"%s\": ", key);
  p = strstr(js, pat);
  return p ? atoi(p + strlen(pat)) : -999;
}

int main(int argc, char **argv)
{
  const Case cases[] = {
    {{"aorta_vmtk_raw/aorta-surface.stl"}, 0, 0, 0},
    {{"aorta_vmtk_raw/aorta-surface-open-ends.stl"}, 3, 0, 0},
    {{"aortic_arch/aorta2.stl"}, 5, 0, 0},
    {{"aortic_arch/aorta2_smoothed.stl"}, 5, 0, 0},
    {{"carotid_bifurcation/bifurcation.stl"}, 3, 0, 0},
    {{"cerebral_aneurysm/aneurysm.stl"}, 3, 0, 0},
    {{"thoracic_aorta_raw/aorta.stl"}, 1, 0, 0},
    {{"airway_tree_raw/airways.stl"}, 0, 10, 0},
    {{"airway_tree_raw/airways.stl"}, 0, 0, 20},
    {{"coronary_tree/m1_fluid.stl"}, 7, 0, 0},
    {{"coronary_tree/m1_fluid.stl", "coronary_tree/BC0.stl", "coronary_tree/BC1.stl", "coronary_tree/BC2.stl", "coronary_tree/BC3.stl", "coronary_tree/BC4.stl", "coronary_tree/BC5.stl", "coronary_tree/BC6.stl"}, 7, 0, 0},
  };
  char dir[] = "/tmp/lumen_repair_cases_XXXXXX";

  LM_TEST_BEGIN(argc, argv);
  LM_EXPECT(mkdtemp(dir) != NULL, "temporary folder");
  for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); c++) {
    LmSurface         s = NULL;
    LmRepair          r = NULL;
    LmSurfaceTopology t;
    char              out[4096], cmd[8192], js[8192] = "";
    FILE             *fp;
    size_t            nr;
    LmInt             ntri_in;

    LM_TRY(LmSurfaceRead(LmTestSharedCase(cases[c].files[0]), &s));
    for (int k = 1; k < 8 && cases[c].files[k]; k++) { /* cap patches, as `lumen repair IN PATCH...` does */
      LmSurface p;
      LmInt     off = s->np;
      LM_TRY(LmSurfaceRead(LmTestSharedCase(cases[c].files[k]), &p));
      for (LmInt i = 0; i < p->np; i++) LM_TRY(LmSurfaceAddPoint(s, &p->xyz[3 * (size_t)i], NULL));
      for (LmInt q = 0; q < p->ntri; q++) LM_TRY(LmSurfaceAddTriangle(s, off + p->tri[3 * q], off + p->tri[3 * q + 1], off + p->tri[3 * q + 2], 100 + k, NULL));
      LM_TRY(LmSurfaceDestroy(&p));
    }
    ntri_in = s->ntri;
    LM_TRY(LmRepairCreate(&r));
    r->opt.max_handle = cases[c].max_handle;
    LM_TRY(LmRepairApply(r, s));
    LM_TRY(LmSurfaceComputeTopology(s, &t));
    printf("%-45s %s tri %6d -> %6d, caps %d, genus %d -> %d, handles %d, %.3f s\n", cases[c].files[0], cases[c].files[1] ? "+BC0..6" : "       ", (int)ntri_in, (int)s->ntri, (int)r->report.ncaps, (int)r->report.genus_in, (int)r->report.genus_out, (int)r->report.nhandles, r->report.time);
    LM_EXPECT(t.nboundary_edges == 0 && t.nnonmanifold_edges == 0 && t.ninconsistent_edges == 0, "%s: %d boundary, %d non-manifold, %d inconsistent edges", cases[c].files[0], (int)t.nboundary_edges, (int)t.nnonmanifold_edges, (int)t.ninconsistent_edges);
    LM_EXPECT(t.volume > 0 && t.ncomponents == 1, "%s: volume %g, %d components", cases[c].files[0], t.volume, (int)t.ncomponents);
    LM_EXPECT(r->report.ncaps == cases[c].ncaps, "%s: %d caps, expected %d", cases[c].files[0], (int)r->report.ncaps, (int)cases[c].ncaps);
    LM_EXPECT(t.genus == cases[c].genus && r->report.genus_out == t.genus, "%s: genus %d (report %d), expected %d", cases[c].files[0], (int)t.genus, (int)r->report.genus_out, (int)cases[c].genus);
    if (cases[c].max_handle > 0) LM_EXPECT(r->report.genus_in == 10 && r->report.nhandles == 10, "%s: genus %d in, %d handles removed", cases[c].files[0], (int)r->report.genus_in, (int)r->report.nhandles);
    for (LmInt k = 0; k < r->report.ncaps; k++) {
      const char *name = LmTagTableName(&s->tags, r->report.caps[k].tag);
      LmInt       cnt  = 0;
      char        want[32];
      if (k == 0) snprintf(want, sizeof(want), "inlet");
      else snprintf(want, sizeof(want), "outlet_%d", (int)k);
      for (LmInt q = 0; q < s->ntri; q++) cnt += s->tag[q] == r->report.caps[k].tag;
      LM_EXPECT(name && !strcmp(name, want) && cnt == r->report.caps[k].ntri && r->report.caps[k].area > 0, "%s: cap %d tagged %s with %d triangles", cases[c].files[0], (int)k, name ? name : "(none)", (int)cnt);
    }
    /* the written file, checked independently */
    snprintf(out, sizeof(out), "%s/case%d.stl", dir, (int)c);
    LM_TRY(LmSurfaceWrite(s, out));
    snprintf(cmd, sizeof(cmd), "/usr/bin/python3 %s/../shared/tools/meshcheck.py %s --json", LmTestSourceRoot(), out);
    fp = popen(cmd, "r");
    LM_EXPECT(fp != NULL, "meshcheck runs");
    if (fp) {
      nr     = fread(js, 1, sizeof(js) - 1, fp);
      js[nr] = 0;
      pclose(fp);
    }
    LM_EXPECT(json_int(js, "boundary_edges") == 0 && json_int(js, "nonmanifold_edges") == 0, "%s: meshcheck %s", cases[c].files[0], js);
    LM_EXPECT(json_int(js, "euler_characteristic") == t.euler && json_int(js, "triangles") == s->ntri, "%s: meshcheck Euler %d triangles %d, lumen %d %d", cases[c].files[0], json_int(js, "euler_characteristic"), json_int(js, "triangles"), (int)t.euler, (int)s->ntri);
    unlink(out);
    LM_TRY(LmRepairDestroy(&r));
    LM_TRY(LmSurfaceDestroy(&s));
  }
  /* the smoothed aortic arch damaged: every 20th triangle deleted (holes next to each other and to the
     ends), 30% flipped, 3% duplicated, as an unwelded soup with 1e-9 noise: still 5 caps, closed */
  {
    LmSurface         s = NULL, d = NULL;
    LmRepair          r = NULL;
    LmSurfaceTopology t;
    LM_TRY(LmSurfaceRead(LmTestSharedCase("aortic_arch/aorta2_smoothed.stl"), &s));
    LM_TRY(LmSurfaceCreate(&d));
    for (LmInt q = 0; q < s->ntri; q++) {
      if (q % 20 == 7) continue;
      int reps = q % 33 == 5 ? 2 : 1;
      for (int rep = 0; rep < reps; rep++) {
        LmInt id[3];
        for (int i = 0; i < 3; i++) {
          double x[3];
          for (int k = 0; k < 3; k++) x[k] = s->xyz[3 * (size_t)s->tri[3 * q + i] + k] + 1e-9 * sin(1.0 * q + i + k);
          LM_TRY(LmSurfaceAddPoint(d, x, &id[i]));
        }
        if (q % 10 < 3) LM_TRY(LmSurfaceAddTriangle(d, id[0], id[2], id[1], 0, NULL));
        else LM_TRY(LmSurfaceAddTriangle(d, id[0], id[1], id[2], 0, NULL));
      }
    }
    LM_TRY(LmRepairCreate(&r));
    LM_TRY(LmRepairApply(r, d));
    LM_TRY(LmSurfaceComputeTopology(d, &t));
    printf("damaged aorta2_smoothed: %d -> %d triangles, welded %d, duplicates %d, flipped %d, holes %d, caps %d\n", (int)r->report.ntri_in, (int)d->ntri, (int)r->report.nwelded, (int)r->report.nduplicate, (int)r->report.nflipped, (int)r->report.nholes, (int)r->report.ncaps);
    LM_EXPECT(t.nboundary_edges == 0 && t.nnonmanifold_edges == 0 && t.ninconsistent_edges == 0 && t.volume > 0 && t.genus == 0, "damaged: closed outward genus 0 (%d boundary, %d non-manifold, genus %d)", (int)t.nboundary_edges, (int)t.nnonmanifold_edges, (int)t.genus);
    LM_EXPECT(r->report.ncaps == 5 && r->report.nholes > 400 && r->report.nduplicate > 300, "damaged: %d caps (5 expected), %d holes, %d duplicates", (int)r->report.ncaps, (int)r->report.nholes, (int)r->report.nduplicate);
    LM_TRY(LmRepairDestroy(&r));
    LM_TRY(LmSurfaceDestroy(&s));
    LM_TRY(LmSurfaceDestroy(&d));
  }
  rmdir(dir);
  LM_TEST_END();
}
