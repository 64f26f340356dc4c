/* remesh patch partition (partition.c): on a long open tube, a capped tube with tagged caps, a torus
 * (genus 1) and the shared raw aorta, every part is an edge-connected disc (genus 0 from chi, one
 * boundary loop), no vertex is pinched between parts, no part crosses a tag boundary, every part large
 * enough to be split has a geometric aspect ratio within the bound, a tighter bound gives more parts,
 * no part is bag-like (isoperimetric ratio 4 pi A / L^2 <= 2.5, the criterion that spares maps that
 * would be rejected for their distortion), the cuts are smoothed (no triangle with two neighbours in
 * one other part), and the part lists agree
 * with part[]. */
#include "remeshimpl.h"
#include "lmio.h"
#include "lmtest.h"
#include "synth.h"
#include <time.h>

typedef struct {
  LmInt  nparts, ndisc, npinched, nspikes, ncross, nlist_bad, nover, nempty, ntri_max;
  double aspect_max; /* over the parts that the bound applies to */
  double iso_max;    /* largest isoperimetric ratio 4 pi A / L^2 of those parts */
} Check;

static double cpu_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double tri_area(LmSurface s, LmInt t)
{
  double e1[3], e2[3], c[3];
  LmSub3(s->xyz + 3 * s->tri[3 * t + 1], s->xyz + 3 * s->tri[3 * t], e1);
  LmSub3(s->xyz + 3 * s->tri[3 * t + 2], s->xyz + 3 * s->tri[3 * t], e2);
  LmCross3(e1, e2, c);
  return 0.5 * LmNorm3(c);
}

/* partition s and measure the invariants */
static PetscErrorCode partition_check(LmSurface s, double maxaspect, double minarea, LmInt maxtri, Check *c, double *cpu)
{
  LmInt      *part, npart, *vs, *vt, *fill, *changes;
  LmPartLists L;
  unsigned char *bd;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(c, sizeof(*c)));
  PetscCall(LmSurfaceBuildAdjacency(s));
  PetscCall(PetscMalloc1(s->ntri, &part));
  double t0 = cpu_now();
  PetscCall(LmPartitionSurface(s, maxaspect, minarea, maxtri, 40, 1, part, &npart, &L));
  *cpu = cpu_now() - t0;
  /* lists agree with part[] */
  {
    LmInt tot = 0;
    for (LmInt q = 0; q < npart; q++) {
      tot += L.cnt[q];
      for (LmInt i = 0; i < L.cnt[q]; i++) c->nlist_bad += part[L.tri[q][i]] != q;
    }
    c->nlist_bad += tot != s->ntri;
  }
  for (LmInt q = 0; q < npart; q++) {
    LmPatch p;
    LmInt   chi, genus, tag;
    double  area = 0, asp;
    if (!L.cnt[q]) {
      c->nempty++;
      continue;
    }
    c->nparts++;
    c->ntri_max = PetscMax(c->ntri_max, L.cnt[q]);
    tag = s->tag[L.tri[q][0]];
    for (LmInt i = 0; i < L.cnt[q]; i++) {
      area += tri_area(s, L.tri[q][i]);
      if (s->tag[L.tri[q][i]] != tag) {
        c->ncross++;
        break;
      }
    }
    PetscCall(LmPatchBuild(s, L.cnt[q], L.tri[q], &p));
    LmPatchGenus(&p, &chi, &genus);
    c->ndisc += genus == 0 && p.nloops == 1;
    double blen = 0;
    for (LmInt l = 0; l < p.nloops; l++)
      for (LmInt i = p.loopstart[l]; i < p.loopstart[l + 1]; i++) blen += LmDist3(p.xyz + 3 * p.loopv[i], p.xyz + 3 * p.loopv[i + 1 < p.loopstart[l + 1] ? i + 1 : p.loopstart[l]]);
    PetscCall(LmPatchFree(&p));
    if (area > minarea && L.cnt[q] >= 16) {
      c->iso_max = PetscMax(c->iso_max, 4 * PETSC_PI * area / PetscMax(blen * blen, 1e-300));
      PetscCall(LmPartitionAspect(s, L.cnt[q], L.tri[q], &asp));
      c->aspect_max = PetscMax(c->aspect_max, asp);
      c->nover += asp > maxaspect;
    }
  }
  /* pinched vertices: around a vertex each part must form one contiguous fan, i.e. the part changes
     across the edges at v number (parts touching v) at an interior vertex, one less on the boundary */
  PetscCall(PetscCalloc1((size_t)s->np + 1, &vs));
  PetscCall(PetscCalloc1((size_t)s->np + 1, &changes));
  PetscCall(PetscCalloc1((size_t)s->np + 1, &bd));
  PetscCall(PetscMalloc2(3 * (size_t)s->ntri, &vt, (size_t)s->np + 1, &fill));
  for (LmInt t = 0; t < 3 * s->ntri; t++) vs[s->tri[t] + 1]++;
  for (LmInt v = 0; v < s->np; v++) vs[v + 1] += vs[v];
  PetscCall(PetscArraycpy(fill, vs, s->np));
  for (LmInt t = 0; t < 3 * s->ntri; t++) vt[fill[s->tri[t]]++] = t / 3;
  for (LmInt t = 0; t < s->ntri; t++)
    for (int e = 0; e < 3; e++) {
      LmInt u = s->nbr[3 * t + e], a = s->tri[3 * t + e], b = s->tri[3 * t + (e + 1) % 3];
      if (u < 0) bd[a] = bd[b] = 1;
      else if (u > t && part[u] != part[t]) changes[a]++, changes[b]++;
    }
  for (LmInt v = 0; v < s->np; v++) {
    LmInt ntouch = 0;
    for (LmInt j = vs[v]; j < vs[v + 1]; j++) {
      PetscBool seen = PETSC_FALSE;
      for (LmInt k = vs[v]; k < j; k++) seen = seen || part[vt[k]] == part[vt[j]];
      ntouch += !seen;
    }
    LmInt expect = ntouch <= 1 ? 0 : (bd[v] ? ntouch - 1 : ntouch);
    c->npinched += changes[v] > expect;
  }
  /* spikes: a triangle with two neighbours in one other part of its tag */
  for (LmInt t = 0; t < s->ntri; t++) {
    LmInt n[3];
    for (int e = 0; e < 3; e++) {
      LmInt u = s->nbr[3 * t + e];
      n[e]    = (u >= 0 && part[u] != part[t] && s->tag[u] == s->tag[t]) ? part[u] : -1 - e;
    }
    c->nspikes += n[0] == n[1] || n[1] == n[2] || n[0] == n[2];
  }
  PetscCall(PetscFree2(vt, fill));
  PetscCall(PetscFree(bd));
  PetscCall(PetscFree(changes));
  PetscCall(PetscFree(vs));
  PetscCall(LmPartListsFree(&L));
  PetscCall(PetscFree(part));
  PetscFunctionReturn(0);
}

#define EXPECT_VALID(name, c, bound) \
  do { \
    LM_EXPECT((c).ndisc == (c).nparts, "%s: %d of %d parts are discs", name, (int)(c).ndisc, (int)(c).nparts); \
    LM_EXPECT((c).npinched == 0, "%s: %d pinched vertices", name, (int)(c).npinched); \
    LM_EXPECT((c).ncross == 0, "%s: %d parts cross a tag boundary", name, (int)(c).ncross); \
    LM_EXPECT((c).nlist_bad == 0, "%s: part lists disagree with part[] (%d)", name, (int)(c).nlist_bad); \
    LM_EXPECT((c).nover == 0 && (c).aspect_max <= (bound), "%s: %d parts above the aspect bound %g (largest %.2f)", name, (int)(c).nover, (double)(bound), (c).aspect_max); \
    LM_EXPECT((c).nspikes == 0, "%s: %d spike triangles on the cuts", name, (int)(c).nspikes); \
    LM_EXPECT((c).iso_max <= 2.5, "%s: a bag-like part (isoperimetric ratio %.2f > 2.5)", name, (c).iso_max); \
  } while (0)

int main(int argc, char **argv)
{
  LmSurface in = NULL;
  Check     c4, c2;
  double    cpu;

  LM_TEST_BEGIN(argc, argv);
  /* 1. a long open tube (an annulus): cut into discs within the bound */
  LM_TRY(synth_tube(1.0, 24.0, 0, 48, 288, &in));
  LM_TRY(partition_check(in, 4, 0.05, 20000, &c4, &cpu));
  printf("open tube R 1 L 24 (%d triangles), bound 4: %d parts, largest aspect %.2f, %.3f s CPU\n", (int)in->ntri, (int)c4.nparts, c4.aspect_max, cpu);
  EXPECT_VALID("open tube", c4, 4);
  LM_EXPECT(c4.nparts >= 2, "open tube: %d parts", (int)c4.nparts);
  /* ... and with a size cap of 1000 triangles (for fine inputs: the map's Cholesky grows as n^1.5) */
  LM_TRY(partition_check(in, 4, 0.05, 1000, &c2, &cpu));
  printf("open tube, at most 1000 triangles a part: %d parts, largest %d triangles\n", (int)c2.nparts, (int)c2.ntri_max);
  EXPECT_VALID("open tube / 1000 triangles", c2, 4);
  LM_EXPECT(c2.ntri_max <= 1000 && c2.nparts >= 28, "open tube: %d parts, largest %d triangles for the cap 1000", (int)c2.nparts, (int)c2.ntri_max);
  LM_TRY(LmSurfaceDestroy(&in));
  /* 1b. a long strip (already a disc, aspect pi (W^2 + L^2) / (4 W L) = 9.6): split under the bound 4,
         kept whole under the bound 12.  (A bound below pi cannot be guaranteed: a right-angled
         triangular piece has aspect pi, and bisection would then go down to the minimum area.) */
  LM_TRY(synth_strip(3.0, 2.0, 24.0, 24, 288, &in));
  LM_TRY(partition_check(in, 4, 0.05, 20000, &c4, &cpu));
  printf("strip 2 x 24 (%d triangles), bound 4: %d parts, largest aspect %.2f, %.3f s CPU\n", (int)in->ntri, (int)c4.nparts, c4.aspect_max, cpu);
  EXPECT_VALID("strip / 4", c4, 4);
  LM_EXPECT(c4.nparts >= 3, "strip / 4: %d parts", (int)c4.nparts);
  LM_TRY(partition_check(in, 12, 0.05, 20000, &c2, &cpu));
  printf("strip 2 x 24, bound 12: %d parts, largest aspect %.2f\n", (int)c2.nparts, c2.aspect_max);
  EXPECT_VALID("strip / 12", c2, 12);
  LM_EXPECT(c2.nparts == 1 && c2.aspect_max > 8, "strip / 12: %d parts, aspect %.2f (one part of aspect ~9.6 expected)", (int)c2.nparts, c2.aspect_max);
  LM_TRY(LmSurfaceDestroy(&in));
  /* 2. capped tube: caps (tags inlet / outlet_1) are separate parts */
  LM_TRY(synth_capped_tube(1.0, 6.0, 64, 96, 8, &in));
  LM_TRY(partition_check(in, 4, 0.05, 20000, &c4, &cpu));
  printf("capped tube (%d triangles): %d parts, largest aspect %.2f, %.3f s CPU\n", (int)in->ntri, (int)c4.nparts, c4.aspect_max, cpu);
  EXPECT_VALID("capped tube", c4, 4);
  LM_EXPECT(c4.nparts >= 3, "capped tube: %d parts (two caps and the wall at least)", (int)c4.nparts);
  LM_TRY(LmSurfaceDestroy(&in));
  /* 3. torus (genus 1): cut until every part is a disc */
  LM_TRY(synth_torus(3.0, 1.0, 96, 32, &in));
  LM_TRY(partition_check(in, 4, 0.05, 20000, &c4, &cpu));
  printf("torus (%d triangles): %d parts, largest aspect %.2f, %.3f s CPU\n", (int)in->ntri, (int)c4.nparts, c4.aspect_max, cpu);
  EXPECT_VALID("torus", c4, 4);
  LM_EXPECT(c4.nparts >= 2, "torus: %d parts", (int)c4.nparts);
  LM_TRY(LmSurfaceDestroy(&in));
  /* 4. the shared raw aorta (closed, marching cubes), with the minimum area remesh uses at 9400
        output triangles (8 h^2) */
  {
    const char *path = LmTestSharedCase("aorta_vmtk_raw/aorta-surface.stl");
    LmSurfaceTopology topo;
    LmInt             nm;
    LM_TRY(LmSurfaceRead(path, &in));
    LM_TRY(LmSurfaceWeldExact(in, &nm));
    LM_TRY(LmSurfaceComputeTopology(in, &topo));
    double h = sqrt(4 * topo.area / (sqrt(3.0) * 9400));
    LM_TRY(partition_check(in, 4, 8 * h * h, 20000, &c4, &cpu));
    printf("aorta (%d triangles): %d parts, largest aspect %.2f, largest isoperimetric ratio %.2f, %.3f s CPU\n", (int)in->ntri, (int)c4.nparts, c4.aspect_max, c4.iso_max, cpu);
    LM_EXPECT(c4.nparts >= 4, "aorta: %d parts (its two halves are bags: isoperimetric ratio 8.7)", (int)c4.nparts);
    EXPECT_VALID("aorta", c4, 4);
    LM_TRY(LmSurfaceDestroy(&in));
  }
  LM_TEST_END();
}
