/* lumen phantom NAME -o OUT: a synthetic segmentation-like vessel surface (src/phantom). */
#include "cli.h"
#include "lmio.h"
#include "lmphantom.h"
#include <string.h>

const char LmCmdPhantomUsage[] = "usage: lumen phantom arch|pipe|bifurcation|aneurysm -o OUT.stl [-phantom_* options]\n"
                                 "  Writes a synthetic vessel surface made like a segmentation: an implicit model voxelised at CT-like\n"
                                 "  spacing (with seeded noise and partial volume) and extracted with marching cubes, so it has the\n"
                                 "  staircase artefacts, oversampling and slivers of real data.  Lengths in mm.\n"
                                 "  arch         aortic arch, ascending/descending aorta, innominate, left carotid, left subclavian (5 ends)\n"
                                 "  pipe         straight pipe, diameter 10, length 60 (2 ends); -phantom_exact 1: exact cylinder\n"
                                 "  bifurcation  carotid bifurcation with bulb (3 ends); -phantom_crotch sharp|round, -phantom_gap G\n"
                                 "  aneurysm     saccular aneurysm on a bend of a 4 mm artery (2 ends)\n"
                                 "options:\n"
                                 "  -phantom_spacing H   voxel spacing (default arch 0.5, pipe 0.5, bifurcation 0.25, aneurysm 0.2)\n"
                                 "  -phantom_noise A     smooth wall noise, fraction of the spacing (default 0.25)\n"
                                 "  -phantom_blur B      partial-volume ramp in voxels (default 0.6; 0 = binary label map)\n"
                                 "  -phantom_seed N      noise seed (default 1); -phantom_open 1|0 open ends or MC caps (default 1)\n"
                                 "  -phantom_scale S     multiply all lengths; -phantom_diameter D, -phantom_length L (pipe)\n"
                                 "See docs/phantoms.md.\n";

PetscErrorCode LmCmdPhantom(int argc, char **argv)
{
  const char       *name = LmCliPositional(argc, argv, 0);
  char              out[PETSC_MAX_PATH_LEN];
  LmPhantomType     type = LM_PHANTOM_ARCH;
  LmPhantomOptions  o;
  LmPhantomInfo     info;
  LmSurface         s = NULL;
  LmSurfaceTopology t;

  PetscFunctionBegin;
  if (LmCliWantsHelp()) { /* the defaults of the named phantom (arch if none or unknown) */
    for (int k = 0; k < 4; k++)
      if (name && !strcmp(name, LmPhantomTypeName((LmPhantomType)k))) type = (LmPhantomType)k;
    PetscCall(LmPhantomOptionsDefault(type, &o));
    PetscCall(LmPhantomOptionsFromCommandLine(&o));
    PetscFunctionReturn(0);
  }
  PetscCheck(name, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "phantom: no phantom named (arch, pipe, bifurcation or aneurysm; see `lumen phantom -h`)");
  PetscCall(LmPhantomTypeFromName(name, &type));
  PetscCall(LmCliRequireOutput("phantom", out, sizeof(out)));
  PetscCall(LmPhantomOptionsDefault(type, &o));
  PetscCall(LmPhantomOptionsFromCommandLine(&o));
  PetscCall(LmPhantomGenerate(&o, &s, &info));
  PetscCall(LmSurfaceComputeTopology(s, &t));
  PetscCall(LmSurfaceWrite(s, out));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "phantom %s: %d points, %d triangles, spacing %g mm, seed %d, %s; %.2f s\n", name, (int)s->np, (int)s->ntri, o.spacing * o.scale, (int)o.seed, o.open ? "open ends" : "closed", info.time_total));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "  grid %d x %d x %d nodes, %d of %d bricks sampled (%d nodes); sampling %.2f s, marching cubes %.2f s; %d triangles dropped in small pieces\n", (int)info.grid[0], (int)info.grid[1], (int)info.grid[2], (int)info.nmixed, (int)info.nbricks, (int)info.nsampled, info.time_sample, info.time_mc, (int)info.ndropped));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "  boundary loops %d, non-manifold edges %d, components %d, genus %d, area %.6g mm^2\n", (int)t.nboundary_loops, (int)t.nnonmanifold_edges, (int)t.ncomponents, (int)t.genus, t.area));
  for (int k = 0; k < info.nends; k++)
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "  end %-9s centre (%.3f %.3f %.3f) normal (%.3f %.3f %.3f) radius %.3f\n", info.end[k].name, info.end[k].center[0], info.end[k].center[1], info.end[k].center[2], info.end[k].normal[0], info.end[k].normal[1], info.end[k].normal[2], info.end[k].radius));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "  wrote %s\n", out));
  PetscCall(LmSurfaceDestroy(&s));
  PetscFunctionReturn(0);
}
