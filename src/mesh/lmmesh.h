/* lumen mesh core: surfaces, volumes, tags.
 *
 * Meshes are flat index arrays (struct of arrays).  Indices are 32-bit (LmInt).  Every
 * function returns a PetscErrorCode and is called through PetscCall(); memory comes from
 * PetscMalloc/PetscFree.  All functions here are not collective (they act on one rank's data).
 *
 * Orientation conventions (stated once, checked by lumen's quality tools):
 *  - a closed surface's triangles are ordered counter-clockwise seen from outside, so the
 *    enclosed (signed) volume sum_t (a . (b x c))/6 is positive;
 *  - a tetrahedron (a,b,c,d) has positive volume (b-a).((c-a)x(d-a)) > 0;
 *  - a prism (a,b,c,d,e,f) has bottom a,b,c and top d,e,f above a,b,c respectively (Gmsh/VTK node
 *    order), positive when (b-a)x(c-a) points from the bottom towards the top.
 */
#ifndef LUMEN_MESH_H
#define LUMEN_MESH_H

#include <petscsys.h>
#include <stdint.h>

typedef int32_t LmInt;
#define LM_INT_MAX INT32_MAX

/* Standard tag numbers.  Tag 0 is "untagged"; outlets are LM_TAG_OUTLET0 + k for outlet_k (k >= 1). */
#define LM_TAG_NONE 0
#define LM_TAG_WALL 1
#define LM_TAG_INLET 2
#define LM_TAG_OUTLET0 2
/* Standard region numbers for volume cells. */
#define LM_REGION_FLUID_CORE 1
#define LM_REGION_FLUID_LAYER 2
#define LM_REGION_WALL_SOLID 3

#define LM_TAG_NAME_LEN 64

/* A table mapping integer tags to names ("wall", "inlet", "outlet_1", ...). */
typedef struct {
  LmInt  n, cap;
  LmInt *id;                        /* n tag numbers, distinct, > 0 */
  char (*name)[LM_TAG_NAME_LEN];    /* n names */
} LmTagTable;

PETSC_EXTERN PetscErrorCode LmTagTableClear(LmTagTable *t);
PETSC_EXTERN PetscErrorCode LmTagTableCopy(const LmTagTable *src, LmTagTable *dst);
PETSC_EXTERN PetscErrorCode LmTagTableSet(LmTagTable *t, LmInt id, const char *name);
PETSC_EXTERN const char    *LmTagTableName(const LmTagTable *t, LmInt id);
PETSC_EXTERN LmInt          LmTagTableFind(const LmTagTable *t, const char *name);
PETSC_EXTERN PetscErrorCode LmTagTableSetStandard(LmTagTable *t, LmInt id);

/* ------------------------------------------------------------------------------------------ */
/* Surface triangulation.                                                                      */
/* ------------------------------------------------------------------------------------------ */
typedef struct _p_LmSurface *LmSurface;
struct _p_LmSurface {
  LmInt       np, ntri;      /* number of points and triangles */
  LmInt       pcap, tcap;    /* allocated capacity (points, triangles) */
  double     *xyz;           /* 3*np coordinates */
  LmInt      *tri;           /* 3*ntri vertex indices */
  LmInt      *tag;           /* ntri surface tags (LM_TAG_*) */
  LmTagTable  tags;          /* names of the tags */
  /* Adjacency, built by LmSurfaceBuildAdjacency() and dropped by any topological change
     (LmSurfaceInvalidate()).  Edge e of triangle t is (tri[3t+e], tri[3t+(e+1)%3]).  Two triangles
     sharing an edge are neighbours whatever their orientation (compare directions to check it). */
  LmInt      *nbr;           /* 3*ntri: triangle across edge e, -1 on the boundary, -2 if non-manifold */
  PetscBool   adjacency;     /* nbr valid */
  char        name[PETSC_MAX_PATH_LEN]; /* where it came from (for messages) */
};

/* LmSurfaceCreate - empty surface.  Output: s.  Not collective. */
PETSC_EXTERN PetscErrorCode LmSurfaceCreate(LmSurface *s);
/* LmSurfaceDestroy - frees s and sets it to NULL.  Not collective. */
PETSC_EXTERN PetscErrorCode LmSurfaceDestroy(LmSurface *s);
/* LmSurfaceDuplicate - deep copy (without adjacency).  Not collective. */
PETSC_EXTERN PetscErrorCode LmSurfaceDuplicate(LmSurface s, LmSurface *copy);
/* LmSurfaceReserve - grow capacity to at least np points and ntri triangles (contents kept). */
PETSC_EXTERN PetscErrorCode LmSurfaceReserve(LmSurface s, LmInt np, LmInt ntri);
/* LmSurfaceSetSize - set counts (reserving as needed); new entries are uninitialised, tags 0. */
PETSC_EXTERN PetscErrorCode LmSurfaceSetSize(LmSurface s, LmInt np, LmInt ntri);
/* LmSurfaceAddPoint - append a point; output its index in *id (may be NULL). */
PETSC_EXTERN PetscErrorCode LmSurfaceAddPoint(LmSurface s, const double x[3], LmInt *id);
/* LmSurfaceAddTriangle - append triangle (a,b,c) with tag; output its index in *id (may be NULL). */
PETSC_EXTERN PetscErrorCode LmSurfaceAddTriangle(LmSurface s, LmInt a, LmInt b, LmInt c, LmInt tag, LmInt *id);
/* LmSurfaceInvalidate - mark derived data (adjacency) stale after editing tri/xyz directly. */
PETSC_EXTERN PetscErrorCode LmSurfaceInvalidate(LmSurface s);
/* LmSurfaceBuildAdjacency - fill s->nbr (O(n), edges bucketed by vertex).  Non-manifold edges
   (shared by more than two triangles) get -2. */
PETSC_EXTERN PetscErrorCode LmSurfaceBuildAdjacency(LmSurface s);
/* LmSurfaceRemoveUnusedPoints - drop points no triangle uses, renumbering triangles. Output: number removed (may be NULL). */
PETSC_EXTERN PetscErrorCode LmSurfaceRemoveUnusedPoints(LmSurface s, LmInt *nremoved);
/* LmSurfaceCheck - validates indices in range and finite coordinates; error names s->name. */
PETSC_EXTERN PetscErrorCode LmSurfaceCheck(LmSurface s);

/* Topology and measures. */
typedef struct {
  LmInt  nboundary_edges;    /* edges used by one triangle */
  LmInt  nnonmanifold_edges; /* edges used by more than two triangles */
  LmInt  ninconsistent_edges;/* manifold edges whose two triangles run the same direction */
  LmInt  nedges;             /* distinct undirected edges */
  LmInt  nused_points;       /* points referenced by a triangle */
  LmInt  ncomponents;        /* edge-connected components */
  LmInt  nboundary_loops;    /* boundary loops (when the boundary is manifold) */
  LmInt  euler;              /* V - E + F over used points */
  LmInt  genus;              /* (2*C - euler - loops)/2 when manifold (summed over components), else -1 */
  double area, volume;       /* total area, enclosed signed volume (meaningful when closed) */
  double bbox[6];            /* xmin,ymin,zmin,xmax,ymax,zmax of used points */
} LmSurfaceTopology;
PETSC_EXTERN PetscErrorCode LmSurfaceComputeTopology(LmSurface s, LmSurfaceTopology *topo);
/* LmSurfaceBoundingBox - box of all points (bbox[6]) and its diagonal (may be NULL). */
PETSC_EXTERN PetscErrorCode LmSurfaceBoundingBox(LmSurface s, double bbox[6], double *diag);

/* ------------------------------------------------------------------------------------------ */
/* Volume mesh: tetrahedra and prisms, boundary triangles and quads with face tags.            */
/* ------------------------------------------------------------------------------------------ */
typedef struct _p_LmVolume *LmVolume;
struct _p_LmVolume {
  LmInt       np, pcap;
  double     *xyz;                 /* 3*np */
  LmInt       ntet, tetcap;
  LmInt      *tet;                 /* 4*ntet */
  LmInt      *tet_region;          /* ntet region tags (LM_REGION_*) */
  LmInt       nprism, prismcap;
  LmInt      *prism;               /* 6*nprism */
  LmInt      *prism_region;        /* nprism */
  LmInt       nbtri, btricap;
  LmInt      *btri;                /* 3*nbtri boundary triangles, oriented outward */
  LmInt      *btri_tag;            /* nbtri face tags (LM_TAG_*) */
  LmInt       nbquad, bquadcap;
  LmInt      *bquad;               /* 4*nbquad boundary quads (prism sides on caps), outward */
  LmInt      *bquad_tag;           /* nbquad */
  LmTagTable  face_tags;           /* names of face tags */
  LmTagTable  region_tags;         /* names of region tags */
  char        name[PETSC_MAX_PATH_LEN];
};

PETSC_EXTERN PetscErrorCode LmVolumeCreate(LmVolume *v);
PETSC_EXTERN PetscErrorCode LmVolumeDestroy(LmVolume *v);
PETSC_EXTERN PetscErrorCode LmVolumeDuplicate(LmVolume v, LmVolume *copy);
/* LmVolumeReserve - capacities for points, tets, prisms, boundary triangles, boundary quads. */
PETSC_EXTERN PetscErrorCode LmVolumeReserve(LmVolume v, LmInt np, LmInt ntet, LmInt nprism, LmInt nbtri, LmInt nbquad);
PETSC_EXTERN PetscErrorCode LmVolumeAddPoint(LmVolume v, const double x[3], LmInt *id);
PETSC_EXTERN PetscErrorCode LmVolumeAddTet(LmVolume v, const LmInt c[4], LmInt region, LmInt *id);
PETSC_EXTERN PetscErrorCode LmVolumeAddPrism(LmVolume v, const LmInt c[6], LmInt region, LmInt *id);
PETSC_EXTERN PetscErrorCode LmVolumeAddBoundaryTri(LmVolume v, const LmInt c[3], LmInt tag, LmInt *id);
PETSC_EXTERN PetscErrorCode LmVolumeAddBoundaryQuad(LmVolume v, const LmInt c[4], LmInt tag, LmInt *id);
/* LmVolumeCheck - indices in range, finite coordinates; error names v->name. */
PETSC_EXTERN PetscErrorCode LmVolumeCheck(LmVolume v);
/* LmVolumeBoundarySurface - the boundary triangles as a surface (same point numbering, all points copied). */
PETSC_EXTERN PetscErrorCode LmVolumeBoundarySurface(LmVolume v, LmSurface *s);

/* Small geometry helpers (inline). */
static inline void LmSub3(const double *a, const double *b, double *c) { c[0] = a[0] - b[0]; c[1] = a[1] - b[1]; c[2] = a[2] - b[2]; }
static inline double LmDot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline void LmCross3(const double *a, const double *b, double *c)
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
/* inline: on the hot paths of projection, partition and optimisation (petscsys.h brings math.h) */
static inline double LmNorm3(const double *a) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
static inline double LmDist3(const double *a, const double *b)
{
  double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  return sqrt(x * x + y * y + z * z);
}

/* LmSortInt - sort an LmInt array ascending (n small or large).  Not collective. */
PETSC_EXTERN PetscErrorCode LmSortInt(LmInt n, LmInt *a);

#endif
