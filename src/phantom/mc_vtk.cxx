/* Marching cubes through VTK (vtkFlyingEdges3D), behind the C header mc_vtk.h.  The input arrays are
 * wrapped, not copied; the per-node ijk array is an extra point-data array that flying edges
 * interpolates onto each output point (InterpolateAttributes), which identifies the grid edge of every
 * output vertex exactly and in double precision. */
#include "mc_vtk.h"
#include <cstdlib>
#include <new>
#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

extern "C" int LmMcVtkExtract(const int dims[3], float *values, double *ijk, double iso, long *npts, double **pts, long *ntri, long **tri)
{
  *npts = *ntri = 0;
  *pts = nullptr;
  *tri = nullptr;
  try {
    const vtkIdType n   = (vtkIdType)dims[0] * dims[1] * dims[2];
    auto            img = vtkSmartPointer<vtkImageData>::New();
    img->SetDimensions(dims[0], dims[1], dims[2]);
    auto v = vtkSmartPointer<vtkFloatArray>::New();
    v->SetName("v");
    v->SetArray(values, n, 1); /* 1: VTK does not free it */
    auto c = vtkSmartPointer<vtkDoubleArray>::New();
    c->SetName("ijk");
    c->SetNumberOfComponents(3);
    c->SetArray(ijk, 3 * n, 1);
    img->GetPointData()->SetScalars(v);
    img->GetPointData()->AddArray(c);
    auto fe = vtkSmartPointer<vtkFlyingEdges3D>::New();
    fe->SetInputData(img);
    fe->SetValue(0, iso);
    fe->ComputeNormalsOff();
    fe->ComputeGradientsOff();
    fe->ComputeScalarsOff();
    fe->InterpolateAttributesOn();
    fe->Update();
    vtkPolyData  *out = fe->GetOutput();
    vtkDataArray *oc  = out->GetPointData()->GetArray("ijk");
    const long    np  = (long)out->GetNumberOfPoints();
    if (np == 0) return 0;
    if (!oc || oc->GetNumberOfTuples() != np || oc->GetNumberOfComponents() != 3) return 1;
    vtkCellArray *polys = out->GetPolys();
    const long    nt    = (long)polys->GetNumberOfCells();
    double       *p     = (double *)malloc(sizeof(double) * 3 * (size_t)np);
    long         *t     = (long *)malloc(sizeof(long) * 3 * (size_t)(nt ? nt : 1));
    if (!p || !t) {
      free(p);
      free(t);
      return 2;
    }
    for (long i = 0; i < np; i++) oc->GetTuple(i, &p[3 * i]);
    long               k  = 0;
    vtkIdType          nc = 0;
    const vtkIdType   *cp = nullptr;
    auto               it = vtk::TakeSmartPointer(polys->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell()) {
      it->GetCurrentCell(nc, cp);
      if (nc != 3) continue; /* flying edges emits triangles only */
      for (int j = 0; j < 3; j++) t[3 * k + j] = (long)cp[j];
      k++;
    }
    *npts = np;
    *ntri = k;
    *pts  = p;
    *tri  = t;
    return 0;
  } catch (const std::bad_alloc &) {
    return 2;
  } catch (...) {
    return 1;
  }
}

extern "C" void LmMcVtkFree(double *pts, long *tri)
{
  free(pts);
  free(tri);
}
