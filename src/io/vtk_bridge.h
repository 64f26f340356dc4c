/* C interface to the VTK readers and writers (implemented in vtk_bridge.cxx, C++17).  Private to
 * src/io: plain C data (malloc'ed), no PETSc; functions return 0 on success, else non-zero with a
 * message (naming the file) in err. */
#ifndef LUMEN_VTK_BRIDGE_H
#define LUMEN_VTK_BRIDGE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* VTK cell type numbers used here (vtkCellType.h) */
enum { LM_VTK_VERTEX = 1, LM_VTK_POLY_VERTEX = 2, LM_VTK_LINE = 3, LM_VTK_POLY_LINE = 4, LM_VTK_TRIANGLE = 5, LM_VTK_TRIANGLE_STRIP = 6, LM_VTK_POLYGON = 7, LM_VTK_QUAD = 9, LM_VTK_TETRA = 10, LM_VTK_WEDGE = 13 };

/* A mesh as VTK sees it: points, cells (type, offsets, connectivity), integer cell arrays. */
typedef struct {
  int64_t  np;
  double  *xyz;          /* 3*np */
  int64_t  ncell;
  uint8_t *type;         /* ncell VTK cell types */
  int64_t *off;          /* ncell+1 offsets into conn */
  int64_t *conn;
  int     *tag;          /* cell array "tag" (or CellEntityIds, gmsh:physical, medit:ref), NULL if none */
  int     *region;       /* cell array "region", NULL if none */
  char    *tag_names;    /* field data "tag_names": lines "ID:NAME\n", NULL if none */
  char    *region_names; /* field data "region_names" */
} LmVtkData;

/* kind: 0 XML PolyData (.vtp), 1 legacy (.vtk, polydata or unstructured grid), 2 XML UnstructuredGrid (.vtu) */
int  LmVtkRead(const char *path, int kind, LmVtkData *d, char *err, size_t errlen);
void LmVtkDataFree(LmVtkData *d);

/* A named array to write: ncomp values per point (or per cell when cell != 0), as doubles (d) or
   ints (i, when d is NULL). */
typedef struct {
  const char   *name;
  int           ncomp;
  const double *d;
  const int    *i;
  int           cell;
} LmVtkArray;

/* Write an XML file (kind 0 .vtp with polygons, 2 .vtu) with raw appended binary data (doubles for
   points and double arrays, 64-bit connectivity); names (may be NULL) go to string field data. */
int LmVtkWrite(const char *path, int kind, int64_t np, const double *xyz, int64_t ncell, const uint8_t *type, const int64_t *off, const int64_t *conn, int narr, const LmVtkArray *arr, const char *tag_names, const char *region_names, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
