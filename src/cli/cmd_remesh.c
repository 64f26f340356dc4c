/* lumen remesh IN -o OUT: repair (without capping, unless -repair_cap 1), then remesh by discrete
 * harmonic / conformal maps (src/remesh/lmremesh.h) and write the new surface with its tags. */
#include "cli.h"
#include "lmio.h"
#include "lmremesh.h"
#include "lmrepair.h"

const char LmCmdRemeshUsage[] =
  "usage: lumen remesh IN [PATCH ...] -o OUT [-remesh_* -repair_* options]\n"
  "  Repairs IN (open ends stay open unless -repair_cap 1; PATCH files are cap patches, as for repair), cuts it\n"
  "  into disc-like patches, maps each onto the plane, meshes it there with the metric of the map times the\n"
  "  size field, maps back and optimises.  Tags (caps inlet/outlet_k, wall) are kept.\n"
  "  -remesh_triangles 5000        target number of triangles (uniform size)\n"
  "  -remesh_size h                target edge length (instead of a triangle count)\n"
  "  -remesh_size_radius f         h = f * local lumen radius (scaled to -remesh_triangles unless -remesh_size)\n"
  "  -remesh_size_curvature n      at most 2 pi / (n kappa)\n"
  "  -remesh_size_min, -remesh_size_max, -remesh_gradation 1.3\n"
  "  -remesh_map conformal         conformal (LSCM) or harmonic\n"
  "  -remesh_mesher frontal        frontal (frontal-Delaunay) or delaunay (Delaunay refinement)\n"
  "  -remesh_aspect 4              largest patch aspect ratio; -remesh_max_distortion 0 area distortion bound (0: conformal 30, harmonic 300)\n"
  "  -remesh_partition_max_triangles 20000, -remesh_partition_laplace_its 40   patch size cap, cut smoothing\n"
  "  -remesh_smooth 0              Taubin denoising iterations before mapping (staircase artefacts); -remesh_smooth_max_move f bounds each move (x bbox diagonal)\n"
  "  -remesh_optimise 8            rounds of edge swaps and smoothing\n"
  "  -remesh_threads N             threads mapping and meshing the patches (0: cores up to 4 from 250k input\n"
  "                                triangles, else 1; same result); -repair_threads N the self-intersection search\n"
  "  -remesh_map_solver ksp        map solves: ksp (PETSc KSP, default, calling thread) or cholmod (CHOLMOD directly, threaded)\n"
  "  -remesh_ksp_type, -remesh_pc_type   the KSP map solver (default Cholesky; e.g. cg + gamg)\n";

PetscErrorCode LmCmdRemesh(int argc, char **argv)
{
  const char *in;
  char        out[PETSC_MAX_PATH_LEN];
  LmSurface   s = NULL, res = NULL;
  LmRepair    rp = NULL;
  LmRemesh    rm = NULL;

  PetscFunctionBegin;
  PetscCall(LmRepairCreate(&rp));
  rp->opt.cap = PETSC_FALSE; /* remesh keeps open ends open unless -repair_cap 1 */
  PetscCall(LmRepairSetFromOptions(rp));
  PetscCall(LmRemeshCreate(PETSC_COMM_SELF, &rm));
  PetscCall(LmRemeshSetFromOptions(rm));
  if (LmCliWantsHelp()) {
    PetscCall(LmRepairDestroy(&rp));
    PetscCall(LmRemeshDestroy(&rm));
    PetscFunctionReturn(0);
  }
  PetscCall(LmCliRequireInput(argc, argv, "remesh", &in));
  PetscCall(LmCliRequireOutput("remesh", out, sizeof(out)));
  PetscCall(LmSurfaceRead(in, &s));
  for (int k = 1; LmCliPositional(argc, argv, k); k++) { /* cap patches */
    LmSurface p;
    LmInt     off = s->np;
    PetscCall(LmSurfaceRead(LmCliPositional(argc, argv, k), &p));
    PetscCall(LmSurfaceReserve(s, s->np + p->np, s->ntri + p->ntri));
    for (LmInt i = 0; i < p->np; i++) PetscCall(LmSurfaceAddPoint(s, &p->xyz[3 * (size_t)i], NULL));
    for (LmInt t = 0; t < p->ntri; t++) PetscCall(LmSurfaceAddTriangle(s, off + p->tri[3 * t], off + p->tri[3 * t + 1], off + p->tri[3 * t + 2], 100 + k, NULL));
    PetscCall(LmSurfaceDestroy(&p));
  }
  PetscCall(LmRepairApply(rp, s));
  PetscCall(LmRemeshApply(rm, s, &res));
  PetscCall(LmSurfaceWrite(res, out));
  PetscCall(LmRemeshView(rm, PETSC_VIEWER_STDOUT_SELF));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "wrote %s\n", out));
  PetscCall(LmSurfaceDestroy(&res));
  PetscCall(LmSurfaceDestroy(&s));
  PetscCall(LmRemeshDestroy(&rm));
  PetscCall(LmRepairDestroy(&rp));
  PetscFunctionReturn(0);
}
