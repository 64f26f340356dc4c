/* The repair pipeline object: options, the sequence of passes, the report. */
#include "repair_impl.h"
#include "lmtasks.h"
#include <math.h>

PetscErrorCode LmRepairCreate(LmRepair *r)
{
  PetscFunctionBegin;
  PetscCall(PetscNew(r));
  (*r)->opt.weld_tol      = 1e-7;
  (*r)->opt.min_component = 0.01;
  (*r)->opt.max_hole      = 0.1;
  (*r)->opt.cap           = PETSC_TRUE;
  (*r)->opt.cap_refine    = PETSC_TRUE;
  (*r)->opt.max_handle    = 0;
  (*r)->opt.flat_caps     = PETSC_TRUE;
  (*r)->opt.flat_angle    = 60;
  (*r)->opt.selfint       = PETSC_TRUE;
  (*r)->opt.threads       = 0; /* auto: the cores for 250k triangles or more */
  PetscFunctionReturn(0);
}

static PetscErrorCode report_clear(LmRepairReport *rep)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(rep->caps));
  PetscCall(PetscFree(rep->handles));
  PetscCall(PetscFree(rep->intersections));
  PetscCall(PetscMemzero(rep, sizeof(*rep)));
  PetscFunctionReturn(0);
}

PetscErrorCode LmRepairDestroy(LmRepair *r)
{
  PetscFunctionBegin;
  if (!*r) PetscFunctionReturn(0);
  PetscCall(report_clear(&(*r)->report));
  PetscCall(PetscFree(*r));
  PetscFunctionReturn(0);
}

PetscErrorCode LmRepairSetFromOptions(LmRepair r)
{
  LmRepairOptions *o = &r->opt;
  PetscInt         n = 3;
  PetscBool        set;

  PetscFunctionBegin;
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "lumen repair options", "repair");
  PetscCall(PetscOptionsReal("-repair_weld_tol", "weld distance relative to the bounding-box diagonal", "LmRepairWeld", o->weld_tol, &o->weld_tol, NULL));
  PetscCall(PetscOptionsReal("-repair_min_component", "drop pieces with area below this fraction of the total", "LmRepairRemoveSmallComponents", o->min_component, &o->min_component, NULL));
  PetscCall(PetscOptionsReal("-repair_max_hole", "loops shorter than this fraction of the longest loop are holes (filled), others open ends (capped)", "LmRepairFillHoles", o->max_hole, &o->max_hole, NULL));
  PetscCall(PetscOptionsBool("-repair_cap", "cap the open ends (0 leaves them open)", "LmRepairCapOpenEnds", o->cap, &o->cap, NULL));
  PetscCall(PetscOptionsBool("-repair_cap_refine", "interior points in the caps, spaced like the rim edges", "LmRepairTriangulateLoop", o->cap_refine, &o->cap_refine, NULL));
  PetscCall(PetscOptionsRealArray("-repair_inlet_point", "x,y,z: the cap nearest this point is the inlet (default: the largest cap)", "LmRepairCapOpenEnds", o->inlet_point, &n, &set));
  PetscCall(PetscOptionsReal("-repair_max_handle", "remove handles whose shortest loop is shorter than this length (0: keep all)", "LmRepairRemoveHandles", o->max_handle, &o->max_handle, NULL));
  PetscCall(PetscOptionsBool("-repair_flat_caps", "on closed input, tag flat end faces bounded by sharp edges as caps", "LmRepairCapOpenEnds", o->flat_caps, &o->flat_caps, NULL));
  PetscCall(PetscOptionsReal("-repair_flat_angle", "sharp-edge angle (degrees) bounding flat end faces", "LmRepairCapOpenEnds", o->flat_angle, &o->flat_angle, NULL));
  PetscCall(PetscOptionsBool("-repair_selfintersections", "detect and report self-intersections", "LmRepairFindSelfIntersections", o->selfint, &o->selfint, NULL));
  PetscCall(PetscOptionsInt("-repair_threads", "threads of the self-intersection search (0: the cores, at most 4, for 250k triangles or more, else 1; the result does not depend on it)", "LmRepairFindSelfIntersections", o->threads, &o->threads, NULL));
  PetscCheck(o->threads >= 0 && o->threads <= 16, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-repair_threads %d: must be in [0, 16]", (int)o->threads);
  PetscOptionsEnd();
  if (set) {
    PetscCheck(n == 3, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-repair_inlet_point needs three numbers x,y,z, got %d", (int)n);
    o->inlet_point_set = PETSC_TRUE;
  }
  PetscCheck(isfinite(o->weld_tol) && o->weld_tol >= 0 && o->weld_tol < 0.1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-repair_weld_tol %g: must be in [0, 0.1) (a fraction of the bounding-box diagonal)", o->weld_tol);
  PetscCheck(isfinite(o->min_component) && o->min_component >= 0 && o->min_component < 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-repair_min_component %g: must be in [0, 1)", o->min_component);
  PetscCheck(isfinite(o->max_hole) && o->max_hole >= 0 && o->max_hole <= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-repair_max_hole %g: must be in [0, 1]", o->max_hole);
  PetscCheck(isfinite(o->max_handle) && o->max_handle >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-repair_max_handle %g: must be a length >= 0", o->max_handle);
  PetscCheck(isfinite(o->flat_angle) && o->flat_angle > 0 && o->flat_angle < 180, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-repair_flat_angle %g: must be in (0, 180) degrees", o->flat_angle);
  for (int d = 0; d < 3 && o->inlet_point_set; d++) PetscCheck(isfinite(o->inlet_point[d]), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-repair_inlet_point: coordinates must be finite");
  PetscFunctionReturn(0);
}

static const char *nm(LmSurface s) { return s->name[0] ? s->name : "surface"; }

PetscErrorCode LmRepairApply(LmRepair r, LmSurface s)
{
  LmRepairReport   *rep = &r->report;
  const LmRepairOptions *o = &r->opt;
  double            t0 = LmRepairWallTime(), diag, bbox[6];
  LmRepairTopo      topo;
  LmInt             n1, n2, n3;

  PetscFunctionBegin;
  PetscCall(report_clear(rep));
  rep->np_in   = s->np;
  rep->ntri_in = s->ntri;
  rep->nselfintersections = -1;
  PetscCall(LmSurfaceCheck(s));
  PetscCheck(s->ntri > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: no triangles to repair", nm(s));
  PetscCall(LmSurfaceRemoveUnusedPoints(s, NULL));
  PetscCall(LmSurfaceBoundingBox(s, bbox, &diag));
  PetscCall(LmRepairWeld(s, o->weld_tol * diag, &rep->nwelded));
  PetscCall(PetscInfo(NULL, "LmRepairWeld: %d points, %d triangles, %.3f s\n", (int)s->np, (int)s->ntri, LmRepairWallTime() - t0));
  PetscCall(LmRepairRemoveDegenerate(s, &rep->nrepeated, &rep->ncollinear_fixed, &rep->ncollinear_dropped, &rep->nduplicate));
  PetscCall(PetscInfo(NULL, "LmRepairRemoveDegenerate: %d points, %d triangles, %.3f s\n", (int)s->np, (int)s->ntri, LmRepairWallTime() - t0));
  PetscCheck(s->ntri > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: nothing is left after removing degenerate triangles (all %d were degenerate)", nm(s), (int)rep->ntri_in);
  PetscCall(LmRepairSplitNonManifold(s, &rep->nnonmanifold_edges, &rep->nsplit_vertices));
  PetscCall(PetscInfo(NULL, "LmRepairSplitNonManifold: %d points, %d triangles, %.3f s\n", (int)s->np, (int)s->ntri, LmRepairWallTime() - t0));
  PetscCall(LmRepairRemoveSmallComponents(s, o->min_component, &rep->ncomponents_removed, &rep->ntri_components_removed));
  PetscCall(PetscInfo(NULL, "LmRepairRemoveSmallComponents: %d points, %d triangles, %.3f s\n", (int)s->np, (int)s->ntri, LmRepairWallTime() - t0));
  PetscCheck(s->ntri > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: nothing is left after removing small components", nm(s));
  PetscCall(LmRepairOrient(s, &rep->nflipped, &rep->nflipped_components, &rep->nnonorientable));
  PetscCall(PetscInfo(NULL, "LmRepairOrient: %d points, %d triangles, %.3f s\n", (int)s->np, (int)s->ntri, LmRepairWallTime() - t0));
  if (rep->nnonorientable) { /* cut where the orientation conflicts, then orient again */
    PetscCall(LmRepairSplitEdges(s, PETSC_TRUE, &n1, &n2));
    rep->nsplit_vertices += n2;
    PetscCall(LmRepairOrient(s, &n1, &n2, &n3));
    PetscCall(PetscInfo(NULL, "non-orientable: %d conflicting edges cut, %d left\n", (int)rep->nnonorientable, (int)n3));
  }
  PetscCall(LmRepairFillHoles(s, o->max_hole, PETSC_FALSE, &rep->nholes, &rep->nhole_triangles));
  PetscCall(PetscInfo(NULL, "LmRepairFillHoles: %d points, %d triangles, %.3f s\n", (int)s->np, (int)s->ntri, LmRepairWallTime() - t0));
  PetscCall(LmRepairCapOpenEnds(s, o, &rep->caps, &rep->ncaps));
  PetscCall(PetscInfo(NULL, "LmRepairCapOpenEnds: %d points, %d triangles, %.3f s\n", (int)s->np, (int)s->ntri, LmRepairWallTime() - t0));
  /* safety net: whatever is still open or non-manifold is split and filled (caps only) */
  PetscCall(LmRepairTopology(s, &topo));
  for (int it = 0; it < 3 && o->cap && (topo.nboundary || topo.nnonmanifold); it++) {
    PetscCall(PetscInfo(NULL, "repair pass %d: %d boundary, %d non-manifold edges left; splitting and filling\n", it, (int)topo.nboundary, (int)topo.nnonmanifold));
    PetscCall(LmRepairSplitNonManifold(s, &n1, &n2));
    rep->nnonmanifold_edges += n1;
    rep->nsplit_vertices += n2;
    PetscCall(LmRepairOrient(s, &n1, &n2, &n3));
    PetscCall(LmRepairFillHoles(s, 1, PETSC_TRUE, &n1, &n2));
    rep->nholes += n1;
    rep->nhole_triangles += n2;
    PetscCall(LmRepairTopology(s, &topo));
  }
  rep->genus_in = topo.genus;
  if (o->max_handle > 0) {
    PetscCall(LmRepairRemoveHandles(s, o->max_handle, &rep->handles, &rep->nhandles));
    if (rep->nhandles) PetscCall(LmRepairTopology(s, &topo));
  }
  {
    LmInt nunused;
    PetscCall(LmSurfaceRemoveUnusedPoints(s, &nunused));
    if (nunused) PetscCall(LmRepairTopology(s, &topo));
  }
  rep->genus_out       = topo.genus;
  rep->euler_out       = topo.euler;
  rep->ncomponents_out = topo.ncomponents;
  rep->volume_out      = topo.volume;
  rep->area_out        = topo.area;
  rep->np_out          = s->np;
  rep->ntri_out        = s->ntri;
  if (o->selfint) {
    LmInt *skip, nskip = 0;
    PetscCall(PetscMalloc1(rep->ncaps + 1, &skip));
    for (LmInt k = 0; k < rep->ncaps; k++)
      if (!rep->caps[k].from_input) skip[nskip++] = rep->caps[k].tag;
    PetscCall(PetscMalloc1(20, &rep->intersections));
    PetscCall(LmRepairFindSelfIntersections(s, nskip, skip, o->threads ? o->threads : (s->ntri >= 250000 ? LmTasksDefaultThreads() : 1), 20, &rep->nselfintersections, rep->intersections));
    PetscCall(PetscFree(skip));
    rep->nintersections_listed = PetscMax(0, PetscMin(20, rep->nselfintersections));
  }
  rep->time = LmRepairWallTime() - t0;
  PetscFunctionReturn(0);
}

PetscErrorCode LmRepairReportView(LmRepair r, FILE *fp)
{
  const LmRepairReport *p = &r->report;

  PetscFunctionBegin;
  if (!fp) fp = PETSC_STDOUT;
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "repair: %d points, %d triangles in -> %d points, %d triangles out (%.3f s)\n", (int)p->np_in, (int)p->ntri_in, (int)p->np_out, (int)p->ntri_out, p->time));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "  welded points %d; dropped triangles: %d repeated-vertex, %d collinear (+%d fixed by flips), %d duplicate\n", (int)p->nwelded, (int)p->nrepeated, (int)p->ncollinear_dropped, (int)p->ncollinear_fixed, (int)p->nduplicate));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "  non-manifold edges cut %d, points split %d; small components removed %d (%d triangles)\n", (int)p->nnonmanifold_edges, (int)p->nsplit_vertices, (int)p->ncomponents_removed, (int)p->ntri_components_removed));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "  flipped triangles %d (%d whole components turned outward)%s; holes filled %d (%d triangles)\n", (int)p->nflipped, (int)p->nflipped_components, p->nnonorientable ? " (non-orientable input: conflicting edges cut)" : "", (int)p->nholes, (int)p->nhole_triangles));
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "  caps %d\n", (int)p->ncaps));
  for (LmInt k = 0; k < p->ncaps; k++) {
    const LmRepairCap *c = &p->caps[k];
    char               name[LM_TAG_NAME_LEN];
    if (c->tag == LM_TAG_INLET) PetscCall(PetscStrncpy(name, "inlet", sizeof(name)));
    else PetscCall(PetscSNPrintf(name, sizeof(name), "outlet_%d", (int)(c->tag - LM_TAG_OUTLET0)));
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "    %-10s area %-10.4g %4d triangles, %4d rim edges, centre (%.4g, %.4g, %.4g), normal (%.3f, %.3f, %.3f)%s\n", name, c->area, (int)c->ntri, (int)c->nrim, c->center[0], c->center[1], c->center[2], c->normal[0], c->normal[1], c->normal[2], c->from_input ? " [from input]" : ""));
  }
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "  genus %d before handle removal, handles removed %d\n", (int)p->genus_in, (int)p->nhandles));
  for (LmInt k = 0; k < p->nhandles; k++) PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "    handle %d: loop length %.4g (%d edges) at (%.4g, %.4g, %.4g)\n", (int)k + 1, p->handles[k].length, (int)p->handles[k].nedges, p->handles[k].center[0], p->handles[k].center[1], p->handles[k].center[2]));
  if (p->nselfintersections < 0) PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "  self-intersections: not checked\n"));
  else {
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "  self-intersections %d\n", (int)p->nselfintersections));
    for (LmInt k = 0; k < p->nintersections_listed; k++) PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "    triangles %d and %d at (%.4g, %.4g, %.4g)\n", (int)p->intersections[k].ta, (int)p->intersections[k].tb, p->intersections[k].x[0], p->intersections[k].x[1], p->intersections[k].x[2]));
  }
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp, "  output: genus %d, Euler characteristic %d, %d component(s), area %.6g, volume %.6g\n", (int)p->genus_out, (int)p->euler_out, (int)p->ncomponents_out, p->area_out, p->volume_out));
  PetscFunctionReturn(0);
}
