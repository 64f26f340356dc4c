/* LmLayers: the layer generator object (options, report) and the wall/cap topology it works on. */
#include "layersimpl.h"
#include <math.h>

PetscErrorCode LmLayersCreate(LmLayers *bl)
{
  PetscFunctionBegin;
  PetscCall(PetscNew(bl));
  (*bl)->opt.nlayers       = 5;
  (*bl)->opt.growth        = 1.2;
  (*bl)->opt.wall_layers   = 2;
  (*bl)->opt.smooth        = 10;
  (*bl)->opt.max_deviation = 70;
  (*bl)->opt.min_ratio     = 0.05;
  PetscFunctionReturn(0);
}

PetscErrorCode LmLayersDestroy(LmLayers *bl)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(*bl));
  PetscFunctionReturn(0);
}

PetscErrorCode LmLayersGetOptions(LmLayers bl, LmLayersOptions **opt)
{
  PetscFunctionBegin;
  *opt = &bl->opt;
  PetscFunctionReturn(0);
}

PetscErrorCode LmLayersSetFromOptions(LmLayers bl)
{
  LmLayersOptions *o = &bl->opt;
  PetscInt         n = o->nlayers, m = o->wall_layers, sm = o->smooth;

  PetscFunctionBegin;
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "Boundary layers", "bl");
  PetscCall(PetscOptionsInt("-bl_layers", "number of fluid layers", "LmLayersSetFromOptions", n, &n, NULL));
  PetscCall(PetscOptionsReal("-bl_first", "first layer height (0: from the thickness)", "LmLayersSetFromOptions", o->first, &o->first, NULL));
  PetscCall(PetscOptionsReal("-bl_growth", "growth ratio of layer heights", "LmLayersSetFromOptions", o->growth, &o->growth, NULL));
  PetscCall(PetscOptionsReal("-bl_thickness", "total stack thickness", "LmLayersSetFromOptions", o->thickness, &o->thickness, NULL));
  PetscCall(PetscOptionsReal("-bl_thickness_radius", "stack thickness as a fraction of the local radius (default 0.1 when no height is given)", "LmLayersSetFromOptions", o->thickness_radius, &o->thickness_radius, NULL));
  PetscCall(PetscOptionsReal("-bl_thickness_re", "stack thickness D/sqrt(Re), D the local diameter", "LmLayersSetFromOptions", o->thickness_re, &o->thickness_re, NULL));
  PetscCall(PetscOptionsReal("-bl_wall", "thickness of an outward vessel-wall stack (0: none)", "LmLayersSetFromOptions", o->wall, &o->wall, NULL));
  PetscCall(PetscOptionsInt("-bl_wall_layers", "layers of the vessel-wall stack", "LmLayersSetFromOptions", m, &m, NULL));
  PetscCall(PetscOptionsBool("-bl_keep_prisms", "keep prisms instead of splitting them in 3 tetrahedra", "LmLayersSetFromOptions", o->keep_prisms, &o->keep_prisms, NULL));
  PetscCall(PetscOptionsInt("-bl_smooth", "constrained smoothing passes of the directions", "LmLayersSetFromOptions", sm, &sm, NULL));
  PetscCall(PetscOptionsReal("-bl_max_deviation", "largest angle (degrees) between a direction and an incident face normal kept by smoothing", "LmLayersSetFromOptions", o->max_deviation, &o->max_deviation, NULL));
  PetscCall(PetscOptionsReal("-bl_min_ratio", "smallest accepted 6V/(2 A h) of a layer tetrahedron", "LmLayersSetFromOptions", o->min_ratio, &o->min_ratio, NULL));
  PetscCall(PetscOptionsString("-bl_directions", "file of extrusion directions, one 'dx dy dz' line per surface point", "LmLayersSetFromOptions", o->directions, o->directions, sizeof(o->directions), NULL));
  PetscOptionsEnd();
  o->nlayers     = (LmInt)n;
  o->wall_layers = (LmInt)m;
  o->smooth      = (LmInt)sm;
  PetscCheck(n >= 1 && n <= 100, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-bl_layers %d: must be in [1,100]", (int)n);
  PetscCheck(o->growth > 0 && o->growth <= 10, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-bl_growth %g: must be in (0,10]", o->growth);
  PetscCheck(o->first >= 0 && o->thickness >= 0 && o->thickness_radius >= 0 && o->thickness_re >= 0 && o->wall >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-bl_first, -bl_thickness, -bl_thickness_radius, -bl_thickness_re and -bl_wall must not be negative");
  PetscCheck(o->thickness_radius < 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-bl_thickness_radius %g: must be below 1 (a fraction of the local radius)", o->thickness_radius);
  PetscCheck(o->thickness_re == 0 || o->thickness_re >= 4, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-bl_thickness_re %g: D/sqrt(Re) must be below the radius (Re >= 4)", o->thickness_re);
  PetscCheck((o->first > 0) + (o->thickness > 0) + (o->thickness_radius > 0) + (o->thickness_re > 0) <= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "give one of -bl_first, -bl_thickness, -bl_thickness_radius, -bl_thickness_re");
  PetscCheck(m >= 1 && m <= 100, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-bl_wall_layers %d: must be in [1,100]", (int)m);
  PetscCheck(sm >= 0 && o->max_deviation > 0 && o->max_deviation < 90, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-bl_smooth must be >= 0 and -bl_max_deviation in (0,90)");
  PetscCheck(o->min_ratio > 0 && o->min_ratio < 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-bl_min_ratio %g: must be in (0,1)", o->min_ratio);
  PetscFunctionReturn(0);
}

PetscErrorCode LmLayersGetReport(LmLayers bl, LmLayersReport *r)
{
  PetscFunctionBegin;
  *r = bl->rep;
  PetscFunctionReturn(0);
}

PetscErrorCode LmLayersReportView(const LmLayersReport *r)
{
  PetscFunctionBegin;
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "layers: %d cells; full stack on %d of %d wall vertices (%.2f %%), thickness %.4g..%.4g, first height %.4g..%.4g\n", (int)r->ncells, (int)r->nfull, (int)r->nwall, 100 * r->full_fraction, r->thickness_min, r->thickness_max, r->first_min, r->first_max));
  if (r->nreduced)
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "  reduced stack on %d vertices in [%g %g %g] - [%g %g %g]; smallest %.3f of the stack at (%g %g %g)\n", (int)r->nreduced, r->reduced_bbox[0], r->reduced_bbox[1], r->reduced_bbox[2], r->reduced_bbox[3], r->reduced_bbox[4], r->reduced_bbox[5], r->min_scale, r->where_min[0], r->where_min[1], r->where_min[2]));
  if (r->wall_min_scale > 0) PetscCall(PetscPrintf(PETSC_COMM_SELF, "  wall stack: full on %d of %d wall vertices, smallest fraction %.3f\n", (int)r->wall_nfull, (int)r->nwall, r->wall_min_scale));
  if (r->nreduced) PetscCall(PetscPrintf(PETSC_COMM_SELF, "  causes: %d vertices limited by the reach (gap or crotch), shrink steps: %d flat cells, %d front crossings, %d folded inner caps\n", (int)r->nreach, (int)r->nshrink_flat, (int)r->nshrink_cross, (int)r->nshrink_cap));
  if (r->nflat_accepted) PetscCall(PetscPrintf(PETSC_COMM_SELF, "  %d layer cells flatter than -bl_min_ratio by their own directions at any height (a strongly folded wall): held to half their vanishing-height ratio\n", (int)r->nflat_accepted));
  if (r->cap_kappa_before < 1) PetscCall(PetscPrintf(PETSC_COMM_SELF, "  inner caps: smallest triangle quality kappa %.3f after flips and smoothing in their planes (%.3f before)\n", r->cap_kappa_after, r->cap_kappa_before));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "  worst direction-face angle %.1f deg, worst layer cell ratio 6V/(2Ah) %.3f, %d collision passes\n", acos(PetscMax(-1.0, PetscMin(1.0, r->min_direction_cos))) * 180 / PETSC_PI, r->min_cell_ratio, (int)r->iterations));
  PetscFunctionReturn(0);
}

/* CSR of vertex -> distinct neighbours along the edges of wall (wall = 1) or cap (wall = 0) triangles */
static PetscErrorCode build_vv(LmSurface s, int wall, LmInt **off_out, LmInt **adj_out)
{
  LmInt *off, *adj, *cnt;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1(s->np + 1, &off));
  for (LmInt f = 0; f < s->ntri; f++) {
    if ((s->tag[f] == LM_TAG_WALL) != wall) continue;
    for (int i = 0; i < 3; i++) off[s->tri[3 * f + i] + 1] += 2;
  }
  for (LmInt v = 0; v < s->np; v++) off[v + 1] += off[v];
  PetscCall(PetscMalloc1(PetscMax(off[s->np], 1), &adj));
  PetscCall(PetscCalloc1(s->np, &cnt));
  for (LmInt f = 0; f < s->ntri; f++) {
    if ((s->tag[f] == LM_TAG_WALL) != wall) continue;
    for (int i = 0; i < 3; i++) {
      LmInt v = s->tri[3 * f + i];
      adj[off[v] + cnt[v]++] = s->tri[3 * f + (i + 1) % 3];
      adj[off[v] + cnt[v]++] = s->tri[3 * f + (i + 2) % 3];
    }
  }
  /* dedupe in place */
  LmInt w = 0;
  for (LmInt v = 0; v < s->np; v++) {
    LmInt b = off[v], e = off[v + 1];
    PetscCall(LmSortInt(e - b, &adj[b]));
    off[v] = w;
    for (LmInt k = b; k < e; k++)
      if (k == b || adj[k] != adj[k - 1]) adj[w++] = adj[k];
  }
  off[s->np] = w;
  PetscCall(PetscFree(cnt));
  *off_out = off;
  *adj_out = adj;
  PetscFunctionReturn(0);
}

PetscErrorCode LmBLTopoBuild(LmSurface s, LmBLTopo *t)
{
  LmSurfaceTopology topo;
  LmInt            *cnt;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(t, sizeof(*t)));
  t->s  = s;
  t->np = s->np;
  t->nt = s->ntri;
  PetscCall(LmSurfaceCheck(s));
  PetscCall(LmSurfaceComputeTopology(s, &topo));
  PetscCheck(topo.nboundary_edges == 0 && topo.nnonmanifold_edges == 0 && topo.ninconsistent_edges == 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: the surface must be closed, manifold and consistently oriented (it has %d boundary, %d non-manifold and %d inconsistently oriented edges); run `lumen repair` first", s->name, (int)topo.nboundary_edges, (int)topo.nnonmanifold_edges, (int)topo.ninconsistent_edges);
  PetscCheck(topo.volume > 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: the surface encloses a negative volume %g: it is oriented inward", s->name, topo.volume);
  /* face normals and areas */
  PetscCall(PetscMalloc1(3 * (size_t)PetscMax(t->nt, 1), &t->fn));
  PetscCall(PetscMalloc1(PetscMax(t->nt, 1), &t->fa));
  for (LmInt f = 0; f < t->nt; f++) {
    const double *a = &s->xyz[3 * s->tri[3 * f]], *b = &s->xyz[3 * s->tri[3 * f + 1]], *c = &s->xyz[3 * s->tri[3 * f + 2]];
    double        u[3], w[3], n[3], l;
    LmSub3(b, a, u);
    LmSub3(c, a, w);
    LmCross3(u, w, n);
    l = LmNorm3(n);
    PetscCheck(l > 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: triangle %d is degenerate (zero area) near (%g %g %g)", s->name, (int)f, a[0], a[1], a[2]);
    for (int i = 0; i < 3; i++) t->fn[3 * f + i] = n[i] / l;
    t->fa[f] = 0.5 * l;
  }
  /* vertex -> triangles */
  PetscCall(PetscCalloc1(t->np + 1, &t->vt_off));
  for (LmInt k = 0; k < 3 * t->nt; k++) t->vt_off[s->tri[k] + 1]++;
  for (LmInt v = 0; v < t->np; v++) t->vt_off[v + 1] += t->vt_off[v];
  PetscCall(PetscMalloc1(PetscMax(3 * t->nt, 1), &t->vt));
  PetscCall(PetscCalloc1(t->np, &cnt));
  for (LmInt f = 0; f < t->nt; f++)
    for (int i = 0; i < 3; i++) {
      LmInt v                        = s->tri[3 * f + i];
      t->vt[t->vt_off[v] + cnt[v]++] = f;
    }
  PetscCall(PetscFree(cnt));
  PetscCall(build_vv(s, 1, &t->vv_off, &t->vv));
  PetscCall(build_vv(s, 0, &t->cv_off, &t->cv));
  /* caps: one per non-wall tag */
  PetscCall(PetscMalloc1(PetscMax(s->tags.n, 1) + 1, &t->cap_tag));
  t->ncap = 0;
  for (LmInt f = 0; f < t->nt; f++) {
    LmInt g = s->tag[f], k;
    if (g == LM_TAG_WALL) continue;
    for (k = 0; k < t->ncap; k++)
      if (t->cap_tag[k] == g) break;
    if (k == t->ncap) {
      if (t->ncap >= PetscMax(s->tags.n, 1) + 1) {
        LmInt *nt;
        PetscCall(PetscMalloc1(2 * t->ncap, &nt));
        PetscCall(PetscArraycpy(nt, t->cap_tag, t->ncap));
        PetscCall(PetscFree(t->cap_tag));
        t->cap_tag = nt;
      }
      t->cap_tag[t->ncap++] = g;
    }
  }
  PetscCall(PetscCalloc1(3 * (size_t)t->ncap + 1, &t->cap_n));
  PetscCall(PetscCalloc1(3 * (size_t)t->ncap + 1, &t->cap_c));
  {
    double *area;
    PetscCall(PetscCalloc1(t->ncap + 1, &area));
    for (LmInt f = 0; f < t->nt; f++) {
      LmInt g = s->tag[f], k;
      if (g == LM_TAG_WALL) continue;
      for (k = 0; t->cap_tag[k] != g; k++) {}
      for (int i = 0; i < 3; i++) {
        t->cap_n[3 * k + i] += t->fa[f] * t->fn[3 * f + i];
      }
      for (int i = 0; i < 3; i++) t->cap_c[3 * k + i] += t->fa[f] * (s->xyz[3 * s->tri[3 * f] + i] + s->xyz[3 * s->tri[3 * f + 1] + i] + s->xyz[3 * s->tri[3 * f + 2] + i]) / 3;
      area[k] += t->fa[f];
    }
    for (LmInt k = 0; k < t->ncap; k++) {
      double l = LmNorm3(&t->cap_n[3 * k]);
      PetscCheck(l > 0.5 * area[k], PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: cap '%s' (tag %d) is not planar (its normals cancel out)", s->name, LmTagTableName(&s->tags, t->cap_tag[k]), (int)t->cap_tag[k]);
      for (int i = 0; i < 3; i++) {
        t->cap_n[3 * k + i] /= l;
        t->cap_c[3 * k + i] /= area[k];
      }
    }
    PetscCall(PetscFree(area));
  }
  /* vertex kinds */
  PetscCall(PetscCalloc1(t->np, &t->kind));
  PetscCall(PetscMalloc1(t->np, &t->vcap));
  PetscCall(PetscMalloc1(t->np, &t->widx));
  PetscCall(PetscCalloc1(t->np, &t->elen));
  t->nw = 0;
  for (LmInt v = 0; v < t->np; v++) {
    int   wall = 0, cap = 0;
    LmInt c = -1;
    for (LmInt k = t->vt_off[v]; k < t->vt_off[v + 1]; k++) {
      LmInt f = t->vt[k], g = s->tag[f];
      if (g == LM_TAG_WALL) wall = 1;
      else {
        LmInt j;
        for (j = 0; t->cap_tag[j] != g; j++) {}
        PetscCheck(c < 0 || c == j, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: point %d (%g %g %g) touches two caps ('%s' and '%s'); caps must be separated by wall", s->name, (int)v, s->xyz[3 * v], s->xyz[3 * v + 1], s->xyz[3 * v + 2], LmTagTableName(&s->tags, t->cap_tag[c]), LmTagTableName(&s->tags, g));
        c   = j;
        cap = 1;
      }
    }
    t->kind[v] = wall && cap ? LM_BL_RIM : wall ? LM_BL_WALL : cap ? LM_BL_CAP : LM_BL_UNUSED;
    t->vcap[v] = c;
    t->widx[v] = wall ? t->nw++ : -1;
    {
      double sum = 0;
      LmInt  n   = 0;
      for (LmInt k = t->vt_off[v]; k < t->vt_off[v + 1]; k++) {
        LmInt f = t->vt[k];
        for (int i = 0; i < 3; i++)
          if (s->tri[3 * f + i] == v) {
            sum += LmDist3(&s->xyz[3 * v], &s->xyz[3 * s->tri[3 * f + (i + 1) % 3]]);
            n++;
          }
      }
      t->elen[v] = n ? sum / n : 0;
    }
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmBLTopoFree(LmBLTopo *t)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(t->vt_off));
  PetscCall(PetscFree(t->vt));
  PetscCall(PetscFree(t->vv_off));
  PetscCall(PetscFree(t->vv));
  PetscCall(PetscFree(t->cv_off));
  PetscCall(PetscFree(t->cv));
  PetscCall(PetscFree(t->kind));
  PetscCall(PetscFree(t->vcap));
  PetscCall(PetscFree(t->cap_tag));
  PetscCall(PetscFree(t->cap_n));
  PetscCall(PetscFree(t->cap_c));
  PetscCall(PetscFree(t->fn));
  PetscCall(PetscFree(t->fa));
  PetscCall(PetscFree(t->elen));
  PetscCall(PetscFree(t->widx));
  PetscFunctionReturn(0);
}

PetscErrorCode LmBLStackFree(LmBLStack *st)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(st->dir));
  PetscCall(PetscFree(st->mincos));
  PetscCall(PetscFree(st->T));
  PetscCall(PetscFree(st->scale));
  PetscCall(PetscFree(st->reach));
  PetscFunctionReturn(0);
}
