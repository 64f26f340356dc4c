/* lumen convert IN -o OUT: mesh format conversion (surfaces and volumes, all formats of lmio.h). */
#include "cli.h"
#include "lmio.h"

const char LmCmdConvertUsage[] =
  "usage: lumen convert IN -o OUT [options]\n"
  "  Converts a surface or volume mesh between STL, OBJ, PLY, VTP, VTU, VTK (read only), Gmsh MSH 4.1\n"
  "  and medit .mesh, chosen by the file extensions, keeping tags (STL solids, OBJ groups, PLY face\n"
  "  property \"tag\", VTK cell arrays \"tag\"/\"region\", MSH physical groups, medit references).\n"
  "  A volume (tetrahedra/prisms) written to a surface format (.stl .obj .ply .vtp) becomes its\n"
  "  boundary surface (quads split into two triangles).  The output is written atomically: on any\n"
  "  error no file is left behind.\n"
  "options:\n"
  "  -msh_binary      write binary MSH 4.1 (default ASCII)\n"
  "  -stl_ascii       write ASCII STL, one solid per tag (default binary, tags in attribute words)\n"
  "  -ply_binary      write binary_little_endian PLY (default ASCII)\n"
  "  -stl_merge 0     keep STL points unmerged (default: exactly equal points are merged)\n"
  "  -vtu_boundary 0  leave the boundary faces out of a VTU volume\n"
  "  -io_fsync        fsync the output before moving it into place\n";

static PetscBool surface_only(LmFormat f) { return f == LM_FORMAT_STL || f == LM_FORMAT_OBJ || f == LM_FORMAT_PLY || f == LM_FORMAT_VTP; }

PetscErrorCode LmCmdConvert(int argc, char **argv)
{
  const char *in;
  char        out[PETSC_MAX_PATH_LEN];
  LmSurface   s = NULL;
  LmVolume    v = NULL;
  PetscBool   b = PETSC_FALSE;
  LmFormat    fo;

  PetscFunctionBegin;
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "lumen convert: mesh I/O options", NULL);
  PetscCall(PetscOptionsBool("-msh_binary", "write binary MSH 4.1", NULL, b, &b, NULL));
  PetscCall(PetscOptionsBool("-stl_ascii", "write ASCII STL (one solid per tag)", NULL, b, &b, NULL));
  PetscCall(PetscOptionsBool("-ply_binary", "write binary_little_endian PLY", NULL, b, &b, NULL));
  PetscCall(PetscOptionsBool("-stl_merge", "merge exactly equal STL points on reading", NULL, PETSC_TRUE, &b, NULL));
  PetscCall(PetscOptionsBool("-vtu_boundary", "write the boundary faces into VTU volumes", NULL, PETSC_TRUE, &b, NULL));
  PetscCall(PetscOptionsBool("-io_fsync", "fsync outputs before the rename", NULL, PETSC_FALSE, &b, NULL));
  PetscOptionsEnd();
  if (LmCliWantsHelp()) PetscFunctionReturn(0);
  PetscCall(LmCliRequireInput(argc, argv, "convert", &in));
  PetscCall(LmCliRequireOutput("convert", out, sizeof(out)));
  PetscCheck(LmFormatFromPath(in) != LM_FORMAT_UNKNOWN, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "convert: %s: unknown input format (use .stl .obj .ply .vtp .vtu .vtk .msh .mesh)", in);
  fo = LmFormatFromPath(out);
  PetscCheck(fo != LM_FORMAT_UNKNOWN, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "convert: %s: unknown output format (use .stl .obj .ply .vtp .vtu .msh .mesh)", out);
  PetscCall(LmMeshRead(in, &s, &v));
  if (v && surface_only(fo)) {
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "%s: a volume; %s gets its boundary surface\n", in, out));
    PetscCall(LmVolumeBoundaryTriangulated(v, &s));
    PetscCall(LmVolumeDestroy(&v));
  }
  if (v) {
    PetscCall(LmVolumeWrite(v, out));
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "%s -> %s: %d points, %d tetrahedra, %d prisms, %d boundary triangles, %d boundary quads, %d face tags, %d regions\n", in, out, (int)v->np, (int)v->ntet, (int)v->nprism, (int)v->nbtri, (int)v->nbquad, (int)v->face_tags.n, (int)v->region_tags.n));
  } else {
    PetscCall(LmSurfaceWrite(s, out));
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "%s -> %s: %d points, %d triangles, %d tags\n", in, out, (int)s->np, (int)s->ntri, (int)s->tags.n));
  }
  PetscCall(LmSurfaceDestroy(&s));
  PetscCall(LmVolumeDestroy(&v));
  PetscFunctionReturn(0);
}
