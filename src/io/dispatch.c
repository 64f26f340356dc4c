/* Format dispatch: choose a reader/writer from the file extension. */
#include "iopriv.h"
#include <ctype.h>

static int ext_is(const char *path, const char *ext)
{
  size_t n = strlen(path), m = strlen(ext);
  return n > m && !strcasecmp(path + n - m, ext);
}

LmFormat LmFormatFromPath(const char *path)
{
  if (!path) return LM_FORMAT_UNKNOWN;
  if (ext_is(path, ".stl")) return LM_FORMAT_STL;
  if (ext_is(path, ".obj")) return LM_FORMAT_OBJ;
  if (ext_is(path, ".ply")) return LM_FORMAT_PLY;
  if (ext_is(path, ".vtp")) return LM_FORMAT_VTP;
  if (ext_is(path, ".vtk")) return LM_FORMAT_VTK;
  if (ext_is(path, ".vtu")) return LM_FORMAT_VTU;
  if (ext_is(path, ".msh")) return LM_FORMAT_MSH;
  if (ext_is(path, ".mesh") || ext_is(path, ".meshb")) return LM_FORMAT_MEDIT;
  return LM_FORMAT_UNKNOWN;
}

static const char *known = ".stl .obj .ply .vtp .vtk .vtu .msh .mesh";

PetscErrorCode LmSurfaceRead(const char *path, LmSurface *s)
{
  LmFormat f = LmFormatFromPath(path);

  PetscFunctionBegin;
  *s = NULL;
  PetscCheck(path && path[0], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "input file name is empty");
  switch (f) {
  case LM_FORMAT_STL:
    PetscCall(LmSurfaceReadSTL(path, s));
    break;
  case LM_FORMAT_MSH:
    PetscCall(LmSurfaceReadMSH(path, s));
    break;
  case LM_FORMAT_OBJ:
    PetscCall(LmSurfaceReadOBJ(path, s));
    break;
  case LM_FORMAT_VTP:
  case LM_FORMAT_VTK:
  case LM_FORMAT_VTU:
    PetscCall(LmSurfaceReadVTK(path, s));
    break;
  case LM_FORMAT_PLY:
    PetscCall(LmSurfaceReadPLY(path, s));
    break;
  case LM_FORMAT_MEDIT:
    PetscCall(LmSurfaceReadMedit(path, s));
    break;
  case LM_FORMAT_UNKNOWN:
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: unknown mesh format (extension not one of %s)", path, known);
  default:
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: reading surfaces in this format is not built yet", path);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceWrite(LmSurface s, const char *path)
{
  LmFormat  f = LmFormatFromPath(path);
  PetscBool ascii = PETSC_FALSE, binary = PETSC_FALSE;

  PetscFunctionBegin;
  PetscCheck(path && path[0], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "output file name is empty");
  switch (f) {
  case LM_FORMAT_STL:
    PetscCall(PetscOptionsGetBool(NULL, NULL, "-stl_ascii", &ascii, NULL));
    PetscCall(LmSurfaceWriteSTL(s, path, ascii));
    break;
  case LM_FORMAT_MSH:
    PetscCall(PetscOptionsGetBool(NULL, NULL, "-msh_binary", &binary, NULL));
    PetscCall(LmSurfaceWriteMSH(s, path, binary));
    break;
  case LM_FORMAT_MEDIT:
    PetscCall(LmSurfaceWriteMedit(s, path));
    break;
  case LM_FORMAT_OBJ:
    PetscCall(LmSurfaceWriteOBJ(s, path));
    break;
  case LM_FORMAT_VTP:
    PetscCall(LmSurfaceWriteVTP(s, path, 0, NULL));
    break;
  case LM_FORMAT_VTU:
    PetscCall(LmSurfaceWriteVTKXML(s, path, 0, NULL));
    break;
  case LM_FORMAT_VTK:
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: lumen writes VTK XML, not legacy .vtk: use .vtp for surfaces", path);
  case LM_FORMAT_PLY:
    PetscCall(PetscOptionsGetBool(NULL, NULL, "-ply_binary", &binary, NULL));
    PetscCall(LmSurfaceWritePLY(s, path, (PetscBool)!binary));
    break;
  case LM_FORMAT_UNKNOWN:
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: unknown mesh format (extension not one of %s)", path, known);
  default:
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: writing surfaces in this format is not built yet", path);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeRead(const char *path, LmVolume *v)
{
  LmFormat f = LmFormatFromPath(path);

  PetscFunctionBegin;
  *v = NULL;
  PetscCheck(path && path[0], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "input file name is empty");
  switch (f) {
  case LM_FORMAT_MSH:
    PetscCall(LmVolumeReadMSH(path, v));
    break;
  case LM_FORMAT_MEDIT:
    PetscCall(LmVolumeReadMedit(path, v));
    break;
  case LM_FORMAT_VTU:
  case LM_FORMAT_VTK:
    PetscCall(LmVolumeReadVTK(path, v));
    break;
  case LM_FORMAT_UNKNOWN:
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: unknown mesh format (extension not one of %s)", path, known);
  default:
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: reading volume meshes in this format is not supported (yet)", path);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeWrite(LmVolume v, const char *path)
{
  LmFormat  f      = LmFormatFromPath(path);
  PetscBool binary = PETSC_FALSE;

  PetscFunctionBegin;
  PetscCheck(path && path[0], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "output file name is empty");
  switch (f) {
  case LM_FORMAT_MSH:
    PetscCall(PetscOptionsGetBool(NULL, NULL, "-msh_binary", &binary, NULL));
    PetscCall(LmVolumeWriteMSH(v, path, binary));
    break;
  case LM_FORMAT_MEDIT:
    PetscCall(LmVolumeWriteMedit(v, path));
    break;
  case LM_FORMAT_VTU:
    PetscCall(LmVolumeWriteVTU(v, path, 0, NULL));
    break;
  case LM_FORMAT_VTK:
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: lumen writes VTK XML, not legacy .vtk: use .vtu for volumes", path);
  case LM_FORMAT_UNKNOWN:
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: unknown mesh format (extension not one of %s)", path, known);
  default:
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: writing volume meshes in this format is not supported (yet)", path);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmMeshRead(const char *path, LmSurface *s, LmVolume *v)
{
  LmFormat       f = LmFormatFromPath(path);
  PetscErrorCode ierr;

  PetscFunctionBegin;
  *s = NULL;
  *v = NULL;
  if (f == LM_FORMAT_MSH || f == LM_FORMAT_MEDIT || f == LM_FORMAT_VTU || f == LM_FORMAT_VTK) {
    /* try as a volume quietly; a file without volume cells is read as a surface, any other error is
       raised again, loudly */
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    ierr = LmVolumeRead(path, v);
    PetscCall(PetscPopErrorHandler());
    if (!ierr) PetscFunctionReturn(0);
    if (ierr != LM_IO_ERR_NOT_VOLUME) {
      PetscCall(LmVolumeRead(path, v));
      PetscFunctionReturn(0);
    }
  }
  PetscCall(LmSurfaceRead(path, s));
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeBoundaryTriangulated(LmVolume v, LmSurface *out)
{
  LmSurface s;

  PetscFunctionBegin;
  PetscCall(LmSurfaceCreate(&s));
  PetscCall(PetscStrncpy(s->name, v->name, sizeof(s->name)));
  PetscCall(LmSurfaceSetSize(s, v->np, v->nbtri + 2 * v->nbquad));
  if (v->np) PetscCall(PetscArraycpy(s->xyz, v->xyz, 3 * (size_t)v->np));
  if (v->nbtri) PetscCall(PetscArraycpy(s->tri, v->btri, 3 * (size_t)v->nbtri));
  if (v->nbtri) PetscCall(PetscArraycpy(s->tag, v->btri_tag, (size_t)v->nbtri));
  for (LmInt i = 0; i < v->nbquad; i++) {
    const LmInt *q = &v->bquad[4 * (size_t)i];
    LmInt       *t = &s->tri[3 * ((size_t)v->nbtri + 2 * (size_t)i)];
    t[0] = q[0], t[1] = q[1], t[2] = q[2], t[3] = q[0], t[4] = q[2], t[5] = q[3];
    s->tag[v->nbtri + 2 * i] = s->tag[v->nbtri + 2 * i + 1] = v->bquad_tag[i];
  }
  PetscCall(LmTagTableCopy(&v->face_tags, &s->tags));
  PetscCall(LmSurfaceRemoveUnusedPoints(s, NULL));
  *out = s;
  PetscFunctionReturn(0);
}
