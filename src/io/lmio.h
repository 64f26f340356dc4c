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
   format carries them (STL: one solid per tag, named; VTP/VTK: cell array "tag" (or CellEntityIds,
   gmsh:physical, medit:ref) + field "tag_names"; MSH: physical groups; medit: triangle references;
   OBJ: groups "g NAME"; PLY: face property "tag").  Formats without names get the standard names
   (wall, inlet, outlet_k, tag_N).  Points keep the file's order (STL: order of first appearance).
   Polygons are split into fans; a volume file (MSH, medit, VTU, VTK) gives its boundary triangles
   and quads (split in two), unused points dropped.  Writers: .stl .obj .ply .vtp .vtu .msh .mesh
   (legacy .vtk is read only).  Not collective. */
PETSC_EXTERN PetscErrorCode LmSurfaceRead(const char *path, LmSurface *s);
PETSC_EXTERN PetscErrorCode LmSurfaceWrite(LmSurface s, const char *path);

/* Volumes: read MSH 4.1, VTU, legacy VTK unstructured grids, medit .mesh; write MSH 4.1, VTU, .mesh.
   Tetrahedra, prisms, boundary triangles and quads with face tags, region tags, and their names
   (MSH physical names, VTK field data; medit has none: standard names are given, regions 1 fluid,
   2 fluid_layer, 3 wall_solid).  A file without tetrahedra or prisms is an error (see LmMeshRead).
   Not collective. */
PETSC_EXTERN PetscErrorCode LmVolumeRead(const char *path, LmVolume *v);
PETSC_EXTERN PetscErrorCode LmVolumeWrite(LmVolume v, const char *path);

/* LmMeshRead - read a mesh file of any format as a volume when it holds tetrahedra or prisms (MSH,
   medit, VTU, legacy VTK), else as a surface.  Output: exactly one of *s, *v is non-NULL (caller
   destroys it).  Not collective. */
PETSC_EXTERN PetscErrorCode LmMeshRead(const char *path, LmSurface *s, LmVolume *v);
/* LmVolumeBoundaryTriangulated - the boundary of v as a surface: its boundary triangles, then each
   boundary quad as two triangles (a,b,c),(a,c,d), with their tags and tag names; unused points are
   dropped (the order of the others is kept).  Not collective. */
PETSC_EXTERN PetscErrorCode LmVolumeBoundaryTriangulated(LmVolume v, LmSurface *s);

/* Options, read from the options database by the writers and readers:
     -msh_binary      MSH 4.1 binary instead of ASCII
     -stl_ascii       ASCII STL (one solid per tag) instead of binary
     -ply_binary      binary_little_endian PLY instead of ASCII (meshio 5 cannot read binary PLY
                      faces carrying a "tag", so ASCII is the default)
     -vtu_boundary 0  leave the boundary faces out of VTU volumes
     -io_fsync        fsync before the rename
     -stl_merge 0     keep the STL triangle soup unmerged (3 points per triangle)
   MSH layout: one entity and physical group per face tag (dimension 2) and per region (dimension
   3), named; tag 0 is written as a physical group named "untagged" and read back as 0. */

/* Named arrays for VTK output (the solver's velocity, pressure, WSS, ...): ncomp values per point
   (cell = PETSC_FALSE; np tuples) or per cell (cell = PETSC_TRUE; one tuple per triangle for VTP,
   per volume cell, tetrahedra then prisms, for VTU).  ncomp 1 = scalar, 3 = vector (ParaView shows
   glyphs/streamlines), up to 9.  data is not copied beyond the call. */
typedef struct {
  const char   *name;
  PetscInt      ncomp;
  const double *data;
  PetscBool     cell;
} LmField;

/* LmSurfaceWriteVTP - VTK XML PolyData: triangles, cell array "tag" (int), field data "tag_names"
   ("ID:NAME" strings), plus nfields arrays.  Raw appended binary (doubles; bitwise exact).  Atomic.
   LmSurfaceWrite(s, "x.vtp") calls this with no fields.  Not collective. */
PETSC_EXTERN PetscErrorCode LmSurfaceWriteVTP(LmSurface s, const char *path, PetscInt nfields, const LmField *fields);
/* LmVolumeWriteVTU - VTK XML UnstructuredGrid: tetrahedra, prisms (VTK wedges) and, unless
   -vtu_boundary 0, the boundary triangles and quads; cell arrays "region" (0 on faces) and "tag"
   (0 on volume cells), field data "tag_names"/"region_names"; plus nfields arrays (cell arrays are
   given per volume cell and written as 0 on faces).  Atomic.  Not collective. */
PETSC_EXTERN PetscErrorCode LmVolumeWriteVTU(LmVolume v, const char *path, PetscInt nfields, const LmField *fields);

/* Per-vertex solutions, medit .sol (SolAtVertices, one field), as mmg reads and writes them.
   ncomp = 1 (scalar, .sol type 1: e.g. an isotropic size), 3 (vector, type 2) or 6 (symmetric 3x3
   tensor, type 3: an anisotropic metric).  In memory a tensor is stored per vertex as
   xx xy xz yy yz zz (upper triangle by rows, as mmg keeps it internally); in the file it is written
   in medit order xx xy yy xz yz zz, which mmg converts back on reading.
   LmSolWrite - write np*ncomp values (finite) to path (atomic).  Not collective.
   LmSolRead  - read path: *np vertices, *ncomp values each, *data (PetscMalloc'ed, caller frees with
   PetscFree) in the memory order above.  Errors name the file and the problem.  Not collective. */
PETSC_EXTERN PetscErrorCode LmSolWrite(const char *path, LmInt np, int ncomp, const double *data);
PETSC_EXTERN PetscErrorCode LmSolRead(const char *path, LmInt *np, int *ncomp, double **data);

/* Tag numbers given by readers to names that are not standard (wall 1, inlet 2, outlet_k 2+k,
   tag_N N, untagged 0): LM_IO_TAG_CUSTOM0, LM_IO_TAG_CUSTOM0+1, ... in order of first appearance. */
#define LM_IO_TAG_CUSTOM0 1000

/* STL specifics.
   Reading: binary or ASCII is decided by size and content, not by the header: a file is binary when
   its size is 84 + 50 n (n = the count in bytes 80..83) unless it is plain text starting with "solid".
   Exactly equal points are merged (hash of the three coordinates, O(n); -stl_merge 0 keeps the raw
   triangle soup with 3 points per triangle); tolerance welding belongs to repair.
   ASCII: each "solid NAME" block becomes a tag; standard names map to their numbers, other names get
   LM_IO_TAG_CUSTOM0...; a file with a single solid whose name is not standard (e.g. "solid ascii")
   is untagged (tag 0).  Writing ASCII (-stl_ascii) writes one solid per tag, named by the tag table
   (triangles grouped by increasing tag; coordinates with %.17g so doubles survive exactly).
   Binary: lumen stores the tag of each triangle in the 16-bit attribute word and the names in the
   80-byte header as "lumen tags: 1=wall 2=inlet 3=outlet_1 ..." (as many as fit; ids whose entry does
   not fit get their standard name).  The attribute word is read as a tag only when the header starts
   with "lumen" (other programs use it for colours).  Coordinates are stored as 32-bit floats. */

/* LmMergeExactPoints - merge exactly equal points (hash of the 3 coordinates; -0 == +0), O(n).
   Input: n points xyz[3n] (finite).  Output: xyz compacted to the *nunique distinct points in order
   of first appearance, map[i] (n entries) = new index of old point i.  Not collective. */
PETSC_EXTERN PetscErrorCode LmMergeExactPoints(LmInt n, double *xyz, LmInt *map, LmInt *nunique);
/* LmSurfaceMergeExactPoints - LmMergeExactPoints on a surface, renumbering its triangles (degenerate
   triangles that result are kept).  Output: number of points removed (may be NULL). */
PETSC_EXTERN PetscErrorCode LmSurfaceMergeExactPoints(LmSurface s, LmInt *nmerged);

/* LmModuleSymbol - the address of `symbol` in the lazily loaded bridge module liblumen_<name>.so
   (name: "vtk", "vdb" or "tetgen"; see src/io/module.c for the search path), loading it on first use.
   Output: *fn.  Error (naming the module and the reason) when it cannot be loaded.  Not collective. */
PETSC_EXTERN PetscErrorCode LmModuleSymbol(const char *name, const char *symbol, void **fn);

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
