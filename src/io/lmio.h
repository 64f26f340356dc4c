/* lumen I/O: surface and volume meshes in STL, OBJ, PLY, VTP/VTK/VTU (VTK bridge), Gmsh MSH 4.1, medit.
 *
 * Readers check everything (counts, sizes, NaN/Inf, index ranges, truncation) and fail with a message
 * naming the file and the problem.  Writers write to a temporary file in the same folder and rename it
 * into place, so a failure never leaves a half-written output.  Formats are chosen by the file
 * extension (case-insensitive).  None of these is collective (call on one rank). */
#ifndef LUMEN_IO_H
#define LUMEN_IO_H

#include "lmmesh.h"

typedef enum { LM_FORMAT_UNKNOWN, LM_FORMAT_STL, LM_FORMAT_OBJ, LM_FORMAT_PLY, LM_FORMAT_VTP, LM_FORMAT_VTK, LM_FORMAT_VTU, LM_FORMAT_MSH, LM_FORMAT_MEDIT } LmFormat;

/* LmFormatFromPath - format from the extension of path (LM_FORMAT_UNKNOWN if none fits). */
LmFormat LmFormatFromPath(const char *path);

/* Surfaces.  Input: path.  Output: a new surface (caller destroys), tags and tag names where the
   format carries them (STL: one solid per tag, named; VTP/VTK: cell array "tag" + field "tag_names";
   MSH: physical groups; medit: triangle references; OBJ: groups "g NAME"; PLY: face property "tag"). */
PETSC_EXTERN PetscErrorCode LmSurfaceRead(const char *path, LmSurface *s);
PETSC_EXTERN PetscErrorCode LmSurfaceWrite(LmSurface s, const char *path);

/* Volumes (MSH 4.1, VTU, medit .mesh).  Boundary faces and their tags, region tags and names. */
PETSC_EXTERN PetscErrorCode LmVolumeRead(const char *path, LmVolume *v);
PETSC_EXTERN PetscErrorCode LmVolumeWrite(LmVolume v, const char *path);

/* Write options, read from the options database by the writers: -msh_binary (MSH 4.1 binary instead
   of ASCII), -stl_ascii (ASCII STL instead of binary). */

/* Atomic output: open a temporary file beside path; LmFileCommit closes it and renames it onto path;
   LmFileAbort closes and removes it. */
typedef struct {
  FILE *fp;
  char  tmp[PETSC_MAX_PATH_LEN];
  char  path[PETSC_MAX_PATH_LEN];
} LmOutFile;
PETSC_EXTERN PetscErrorCode LmFileOpenAtomic(const char *path, const char *mode, LmOutFile *f);
PETSC_EXTERN PetscErrorCode LmFileCommit(LmOutFile *f);
PETSC_EXTERN PetscErrorCode LmFileAbort(LmOutFile *f);

#endif
