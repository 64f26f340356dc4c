/* remesh: the parametrization pipeline on synthetic surfaces (hemisphere, capped tube with tagged caps,
 * torus, noisy tube): validity, topology, tags, kappa (eq. 7), triangle count and distance to the
 * exact surface, with both maps and both planar meshers. */
#include "lmremesh.h"
#include "lmtest.h"
#include "synth.h"
#include <petscviewer.h>

typedef struct {
  double kmin, kmean, ratio, tmax;
} Run;

static PetscErrorCode run(LmSurface in, const char *map, const char *mesher, LmInt ntri, const char *extra, LmSurface *out, LmRemeshReport *rep)
{
  LmRemesh r;
  PetscFunctionBegin;
  PetscCall(PetscOptionsClearValue(NULL, "-remesh_smooth"));
  PetscCall(PetscOptionsSetValue(NULL, "-remesh_map", map));
  PetscCall(PetscOptionsSetValue(NULL, "-remesh_mesher", mesher));
  {
    char buf[32];
    PetscCall(PetscSNPrintf(buf, sizeof(buf), "%d", (int)ntri));
    PetscCall(PetscOptionsSetValue(NULL, "-remesh_triangles", buf));
  }
  if (extra) PetscCall(PetscOptionsInsertString(NULL, extra));
  PetscCall(LmRemeshCreate(PETSC_COMM_SELF, &r));
  PetscCall(LmRemeshSetFromOptions(r));
  PetscCall(LmRemeshApply(r, in, out));
  PetscCall(LmRemeshGetReport(r, rep));
  if (getenv("LUMEN_TEST_VERBOSE")) PetscCall(LmRemeshView(r, PETSC_VIEWER_STDOUT_SELF));
  if (getenv("LUMEN_TEST_DUMP")) { /* for cross-checks with meshcheck.py */
    static int k = 0;
    char       p[512];
    PetscCall(PetscSNPrintf(p, sizeof(p), "%s/run%d_in.obj", getenv("LUMEN_TEST_DUMP"), k));
    PetscCall(synth_write_obj(in, p));
    PetscCall(PetscSNPrintf(p, sizeof(p), "%s/run%d_%s_%s.obj", getenv("LUMEN_TEST_DUMP"), k++, map, mesher));
    PetscCall(synth_write_obj(*out, p));
  }
  PetscCall(LmRemeshDestroy(&r));
  PetscFunctionReturn(0);
}

static int count_tag(LmSurface s, LmInt tag)
{
  int n = 0;
  for (LmInt t = 0; t < s->ntri; t++) n += s->tag[t] == tag;
  return n;
}

int main(int argc, char **argv)
{
  LmSurface         in = NULL, out = NULL;
  LmRemeshReport    rep;
  LmSurfaceTopology t;
  const char       *maps[2] = {"conformal", "harmonic"}, *meshers[2] = {"frontal", "delaunay"};

  const char       *only = getenv("LUMEN_TEST_ONLY"); /* run one section (debugging) */
  LM_TEST_BEGIN(argc, argv);
#define SECTION(k) if (!only || atoi(only) == (k))
  /* 1. hemisphere (one open boundary loop): both maps, both meshers */
  LM_TRY(synth_hemisphere(1.0, 96, 32, &in));
  SECTION(1) for (int m = 0; m < 2; m++)
    for (int me = 0; me < 2; me++) {
      LM_TRY(run(in, maps[m], meshers[me], 3000, NULL, &out, &rep));
      LM_TRY(LmSurfaceComputeTopology(out, &t));
      double rerr = 0, zmin = 1;
      for (LmInt v = 0; v < out->np; v++) {
        rerr = PetscMax(rerr, PetscAbsReal(LmNorm3(out->xyz + 3 * v) - 1));
        zmin = PetscMin(zmin, out->xyz[3 * v + 2]);
      }
      printf("hemisphere %s/%s: %d triangles, kappa min %.3f mean %.3f, patches %d, |r-1| <= %.2e, %.2f s\n", maps[m], meshers[me], (int)out->ntri, rep.kappa_min, rep.kappa_mean, (int)rep.npatches, rerr, rep.t_total);
      LM_EXPECT(t.nnonmanifold_edges == 0 && t.ninconsistent_edges == 0 && t.nboundary_loops == 1 && t.genus == 0 && t.ncomponents == 1, "hemisphere %s/%s: topology nm %d inc %d loops %d genus %d comp %d", maps[m], meshers[me], (int)t.nnonmanifold_edges, (int)t.ninconsistent_edges, (int)t.nboundary_loops, (int)t.genus, (int)t.ncomponents);
      LM_EXPECT(PetscAbsReal(out->ntri / 3000.0 - 1) <= 0.1, "hemisphere %s/%s: %d triangles for 3000", maps[m], meshers[me], (int)out->ntri);
      LM_EXPECT(rep.kappa_min >= 0.5 && rep.kappa_mean >= 0.97, "hemisphere %s/%s: kappa min %.3f mean %.3f", maps[m], meshers[me], rep.kappa_min, rep.kappa_mean);
      LM_EXPECT(rerr < 2e-3 && zmin > -1e-9, "hemisphere %s/%s: points off the sphere by %.2e, zmin %.2e", maps[m], meshers[me], rerr, zmin);
      LM_EXPECT(rep.nfolded_final == 0, "hemisphere %s/%s: %d folded triangles", maps[m], meshers[me], (int)rep.nfolded_final);
      LM_TRY(LmSurfaceDestroy(&out));
    }
  LM_TRY(LmSurfaceDestroy(&in));
  /* 2. closed tube with tagged caps: closed, manifold, tags kept, caps flat */
  LM_TRY(synth_capped_tube(1.0, 6.0, 64, 96, 8, &in));
  SECTION(2) for (int m = 0; m < 2; m++) {
    LM_TRY(run(in, maps[m], "frontal", 6000, NULL, &out, &rep));
    LM_TRY(LmSurfaceComputeTopology(out, &t));
    int    nin = count_tag(out, LM_TAG_INLET), nout = count_tag(out, LM_TAG_OUTLET0 + 1), nw = count_tag(out, LM_TAG_WALL);
    double capdev = 0;
    for (LmInt k = 0; k < out->ntri; k++) {
      if (out->tag[k] == LM_TAG_WALL) continue;
      double z = out->tag[k] == LM_TAG_INLET ? 0 : 6;
      for (int j = 0; j < 3; j++) capdev = PetscMax(capdev, PetscAbsReal(out->xyz[3 * out->tri[3 * k + j] + 2] - z));
    }
    printf("capped tube %s: %d triangles (wall %d, inlet %d, outlet %d), kappa min %.3f mean %.3f, patches %d, %.2f s\n", maps[m], (int)out->ntri, nw, nin, nout, rep.kappa_min, rep.kappa_mean, (int)rep.npatches, rep.t_total);
    LM_EXPECT(t.nboundary_edges == 0 && t.nnonmanifold_edges == 0 && t.ninconsistent_edges == 0 && t.genus == 0 && t.volume > 0, "capped tube %s: boundary %d nm %d inc %d genus %d volume %g", maps[m], (int)t.nboundary_edges, (int)t.nnonmanifold_edges, (int)t.ninconsistent_edges, (int)t.genus, t.volume);
    LM_EXPECT(nin > 0 && nout > 0 && nw > 0 && nin + nout + nw == out->ntri, "capped tube %s: tags wall %d inlet %d outlet %d", maps[m], nw, nin, nout);
    LM_EXPECT(capdev < 1e-9, "capped tube %s: cap points off their plane by %g", maps[m], capdev);
    LM_EXPECT(PetscAbsReal(out->ntri / 6000.0 - 1) <= 0.1, "capped tube %s: %d triangles for 6000", maps[m], (int)out->ntri);
    LM_EXPECT(rep.kappa_min >= 0.5 && rep.kappa_mean >= 0.97, "capped tube %s: kappa min %.3f mean %.3f", maps[m], rep.kappa_min, rep.kappa_mean);
    LM_EXPECT(PetscAbsReal(t.volume / (PETSC_PI * 6) - 1) < 0.01, "capped tube %s: volume %g vs %g", maps[m], t.volume, PETSC_PI * 6);
    LM_TRY(LmSurfaceDestroy(&out));
  }
  LM_TRY(LmSurfaceDestroy(&in));
  /* 3. torus: genus 1 is cut into discs and kept */
  LM_TRY(synth_torus(3.0, 1.0, 96, 32, &in));
  SECTION(3) {
  LM_TRY(run(in, "conformal", "frontal", 4000, NULL, &out, &rep));
  LM_TRY(LmSurfaceComputeTopology(out, &t));
  printf("torus: %d triangles, kappa min %.3f mean %.3f, patches %d\n", (int)out->ntri, rep.kappa_min, rep.kappa_mean, (int)rep.npatches);
  LM_EXPECT(t.nboundary_edges == 0 && t.nnonmanifold_edges == 0 && t.genus == 1 && t.ninconsistent_edges == 0, "torus: boundary %d nm %d genus %d", (int)t.nboundary_edges, (int)t.nnonmanifold_edges, (int)t.genus);
  LM_EXPECT(rep.npatches >= 2 && rep.npatches_genus0 == rep.npatches, "torus: %d patches, %d discs", (int)rep.npatches, (int)rep.npatches_genus0);
  LM_EXPECT(rep.kappa_min >= 0.5 && rep.kappa_mean >= 0.97, "torus: kappa min %.3f mean %.3f", rep.kappa_min, rep.kappa_mean);
  LM_TRY(LmSurfaceDestroy(&out));
  }
  LM_TRY(LmSurfaceDestroy(&in));
  /* 4. noisy open tube with Taubin denoising */
  LM_TRY(synth_tube(1.0, 4.0, 0.04, 64, 80, &in));
  SECTION(4) {
  LM_TRY(run(in, "conformal", "frontal", 3000, "-remesh_smooth 10", &out, &rep));
  LM_TRY(LmSurfaceComputeTopology(out, &t));
    double rmin = 10, rmax = 0;
    for (LmInt v = 0; v < out->np; v++) {
      double r = sqrt(out->xyz[3 * v] * out->xyz[3 * v] + out->xyz[3 * v + 1] * out->xyz[3 * v + 1]);
      rmin = PetscMin(rmin, r), rmax = PetscMax(rmax, r);
    }
    printf("noisy tube: %d triangles, kappa min %.3f mean %.3f, smoothing moved %.3g, radius [%.3f, %.3f]\n", (int)out->ntri, rep.kappa_min, rep.kappa_mean, rep.smooth_move, rmin, rmax);
    LM_EXPECT(rep.smooth_move > 0 && rep.smooth_move < 0.1, "noisy tube: smoothing moved %g", rep.smooth_move);
    LM_EXPECT(rmin > 0.93 && rmax < 1.07, "noisy tube: radius range [%g, %g]", rmin, rmax);
    LM_EXPECT(t.nboundary_loops == 2 && t.genus == 0 && t.nnonmanifold_edges == 0, "noisy tube: loops %d genus %d", (int)t.nboundary_loops, (int)t.genus);
    LM_EXPECT(rep.kappa_min >= 0.5 && rep.kappa_mean >= 0.97, "noisy tube: kappa min %.3f mean %.3f", rep.kappa_min, rep.kappa_mean);
  LM_TRY(LmSurfaceDestroy(&out));
  }
  LM_TRY(LmSurfaceDestroy(&in));
  LM_TEST_END();
}
