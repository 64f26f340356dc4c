/* Repair on lumen's own phantoms (segmentation-like marching-cubes surfaces with open ends): the caps
 * are found where the phantom's ends are (centre within 10% of the radius, area close to pi r^2), the
 * inlet follows -repair_inlet_point, and the output is closed, outward, genus 0. */
#include "lmphantom.h"
#include "lmrepair.h"
#include "lmtest.h"
#include <math.h>

int main(int argc, char **argv)
{
  const char *names[] = {"pipe", "aneurysm"};

  LM_TEST_BEGIN(argc, argv);
  for (int k = 0; k < 2; k++) {
    LmPhantomOptions  o;
    LmPhantomType     ty;
    LmSurface         s = NULL;
    LmPhantomInfo     info;
    LmRepair          r = NULL;
    LmSurfaceTopology t;

    LM_TRY(LmPhantomTypeFromName(names[k], &ty));
    LM_TRY(LmPhantomOptionsDefault(ty, &o));
    LM_TRY(LmPhantomGenerate(&o, &s, &info));
    LM_TRY(LmRepairCreate(&r));
    r->opt.inlet_point_set = PETSC_TRUE; /* the phantom's end 0 is its inlet */
    for (int d = 0; d < 3; d++) r->opt.inlet_point[d] = info.end[0].center[d];
    LM_TRY(LmRepairApply(r, s));
    LM_TRY(LmSurfaceComputeTopology(s, &t));
    printf("%s: %d -> %d triangles, %d caps, %.3f s\n", names[k], (int)r->report.ntri_in, (int)s->ntri, (int)r->report.ncaps, r->report.time);
    LM_EXPECT(t.nboundary_edges == 0 && t.nnonmanifold_edges == 0 && t.ninconsistent_edges == 0 && t.volume > 0 && t.genus == 0, "%s: closed outward genus 0 (%d boundary, %d non-manifold, genus %d)", names[k], (int)t.nboundary_edges, (int)t.nnonmanifold_edges, (int)t.genus);
    LM_EXPECT(r->report.ncaps == info.nends, "%s: %d caps for %d ends", names[k], (int)r->report.ncaps, (int)info.nends);
    for (LmInt c = 0; c < r->report.ncaps && r->report.ncaps == info.nends; c++) {
      const LmRepairCap *cp = &r->report.caps[c];
      int                best = 0;
      double             dbest = PETSC_MAX_REAL;
      for (int e = 0; e < info.nends; e++) {
        double dd = LmDist3(cp->center, info.end[e].center);
        if (dd < dbest) {
          dbest = dd;
          best  = e;
        }
      }
      double rr = info.end[best].radius;
      LM_EXPECT(dbest < 0.1 * rr, "%s: cap %d centre %g from end %d (radius %g)", names[k], (int)c, dbest, best, rr);
      LM_EXPECT(fabs(cp->area - PETSC_PI * rr * rr) < 0.15 * PETSC_PI * rr * rr, "%s: cap %d area %g vs pi r^2 %g", names[k], (int)c, cp->area, PETSC_PI * rr * rr);
      LM_EXPECT(LmDot3(cp->normal, info.end[best].normal) > 0.98, "%s: cap %d normal along the end's outward normal", names[k], (int)c);
      if (c == 0) LM_EXPECT(best == 0 && cp->tag == LM_TAG_INLET, "%s: the inlet is the cap at the inlet point", names[k]);
    }
    LM_TRY(LmRepairDestroy(&r));
    LM_TRY(LmSurfaceDestroy(&s));
  }
  LM_TEST_END();
}
