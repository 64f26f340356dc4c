/* Thin C interface to VTK's marching cubes (vtkFlyingEdges3D; Schroeder, Maynard, Geveci, "Flying edges:
 * a high-performance scalable isocontouring algorithm", IEEE LDAV 2015).  Private to src/phantom.
 * Not collective. */
#ifndef LUMEN_PHANTOM_MC_VTK_H
#define LUMEN_PHANTOM_MC_VTK_H

#ifdef __cplusplus
extern "C" {
#endif

/* The iso-surface of a dense block of node values.
   Input: dims[3] node counts (x fastest), values (dims[0]*dims[1]*dims[2] floats), ijk (3 doubles per
   node: any per-node coordinates, e.g. global grid indices; they are interpolated linearly onto the
   output points), iso.
   Output (malloc'd, caller frees with LmMcVtkFree): *npts points with 3 interpolated ijk doubles each in
   *pts, *ntri triangles (3 point indices each) in *tri.  Returns 0 on success, 1 when VTK failed,
   2 when out of memory. */
int  LmMcVtkExtract(const int dims[3], float *values, double *ijk, double iso, long *npts, double **pts, long *ntri, long **tri);
void LmMcVtkFree(double *pts, long *tri);

#ifdef __cplusplus
}
#endif
#endif
