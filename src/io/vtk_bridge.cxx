// Thin bridge from lumen's C I/O to VTK 9 readers (XML PolyData/UnstructuredGrid, legacy .vtk) and
// XML writers.  Only data conversion lives here; checks of indices, finiteness and tags are done by
// the C callers (vtk.c).  VTK errors are caught with an ErrorEvent observer and returned as text.
#include "vtk_bridge.h"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkGenericDataObjectReader.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

namespace {

struct Catcher {
  std::string msg;
  bool        any = false;
};

void OnError(vtkObject *, unsigned long, void *cd, void *calldata)
{
  Catcher *c = static_cast<Catcher *>(cd);
  c->any     = true;
  if (c->msg.empty() && calldata) {
    c->msg = static_cast<const char *>(calldata);
    while (!c->msg.empty() && (c->msg.back() == '\n' || c->msg.back() == ' ')) c->msg.pop_back();
    // keep the last line (VTK prefixes messages with the source file and object address)
    size_t k = c->msg.rfind('\n');
    if (k != std::string::npos) c->msg = c->msg.substr(k + 1);
    // drop the object address: "vtkXMLDataParser (0x55e0...): text" -> "vtkXMLDataParser: text"
    size_t a = c->msg.find(" (0x");
    size_t b = a == std::string::npos ? a : c->msg.find("): ", a);
    if (b != std::string::npos) c->msg.erase(a, b + 1 - a);
  }
}

// Collects what VTK objects without an observer (XML parser, executive) report, instead of printing
// it; installed while a file is read or written.
class CaptureWindow : public vtkOutputWindow {
public:
  static CaptureWindow *New();
  vtkTypeMacro(CaptureWindow, vtkOutputWindow);
  void DisplayErrorText(const char *t) override { Keep(t); }
  void DisplayText(const char *) override {}
  void DisplayWarningText(const char *) override {}
  void DisplayGenericWarningText(const char *) override {}
  void DisplayDebugText(const char *) override {}
  Catcher *sink = nullptr;

private:
  void Keep(const char *t)
  {
    if (sink) OnError(nullptr, 0, sink, const_cast<char *>(t));
  }
};
vtkStandardNewMacro(CaptureWindow);

struct WindowGuard {
  vtkSmartPointer<vtkOutputWindow> old;
  vtkNew<CaptureWindow>            win;
  vtkLogger::Verbosity             verb;
  explicit WindowGuard(Catcher *c)
  {
    old       = vtkOutputWindow::GetInstance();
    win->sink = c;
    vtkOutputWindow::SetInstance(win);
    verb = vtkLogger::GetCurrentVerbosityCutoff();
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF); // VTK's logger would print errors too
  }
  ~WindowGuard()
  {
    vtkOutputWindow::SetInstance(old);
    vtkLogger::SetStderrVerbosity(verb);
  }
};

int Fail(char *err, size_t n, const char *path, const std::string &what)
{
  std::snprintf(err, n, "%s: %s", path, what.c_str());
  return 1;
}

// integer cell array (1 component) into a malloc'ed int array; returns 0 if absent, -1 if unusable
int IntArray(vtkDataSet *ds, const char *name, int **out, std::string &why)
{
  vtkDataArray *a = ds->GetCellData()->GetArray(name);
  if (!a) return 0;
  if (a->GetNumberOfComponents() != 1 || a->GetNumberOfTuples() != ds->GetNumberOfCells()) {
    why = std::string("cell array \"") + name + "\" must have one value per cell";
    return -1;
  }
  vtkIdType n = a->GetNumberOfTuples();
  int      *v = static_cast<int *>(std::malloc(sizeof(int) * (size_t)(n + 1)));
  if (!v) {
    why = "out of memory";
    return -1;
  }
  for (vtkIdType i = 0; i < n; i++) {
    double x = a->GetTuple1(i);
    if (!std::isfinite(x) || x != std::floor(x) || x < 0 || x > 2147483647.0) {
      std::free(v);
      why = std::string("cell array \"") + name + "\" value " + std::to_string(x) + " of cell " + std::to_string((long long)i) + " is not a valid tag";
      return -1;
    }
    v[i] = (int)x;
  }
  *out = v;
  return 1;
}

char *Names(vtkDataSet *ds, const char *name)
{
  vtkStringArray *a = vtkStringArray::SafeDownCast(ds->GetFieldData()->GetAbstractArray(name));
  if (!a) return nullptr;
  std::string s;
  for (vtkIdType i = 0; i < a->GetNumberOfValues(); i++) s += a->GetValue(i) + "\n";
  char *c = static_cast<char *>(std::malloc(s.size() + 1));
  if (c) std::memcpy(c, s.c_str(), s.size() + 1);
  return c;
}

int Extract(const char *path, vtkDataSet *ds, LmVtkData *d, char *err, size_t n)
{
  std::string why;
  vtkIdType   np = ds->GetNumberOfPoints(), nc = ds->GetNumberOfCells(), tot = 0;
  vtkNew<vtkIdList> ids;

  d->np    = np;
  d->ncell = nc;
  d->xyz   = static_cast<double *>(std::malloc(sizeof(double) * 3 * (size_t)(np + 1)));
  d->type  = static_cast<uint8_t *>(std::malloc((size_t)nc + 1));
  d->off   = static_cast<int64_t *>(std::malloc(sizeof(int64_t) * (size_t)(nc + 1)));
  if (!d->xyz || !d->type || !d->off) return Fail(err, n, path, "out of memory");
  for (vtkIdType i = 0; i < np; i++) ds->GetPoint(i, &d->xyz[3 * i]);
  std::vector<int64_t> conn;
  d->off[0] = 0;
  for (vtkIdType c = 0; c < nc; c++) {
    ds->GetCellPoints(c, ids);
    d->type[c] = (uint8_t)ds->GetCellType(c);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); k++) conn.push_back(ids->GetId(k));
    d->off[c + 1] = d->off[c] + ids->GetNumberOfIds();
  }
  tot     = (vtkIdType)conn.size();
  d->conn = static_cast<int64_t *>(std::malloc(sizeof(int64_t) * (size_t)(tot + 1)));
  if (!d->conn) return Fail(err, n, path, "out of memory");
  if (tot) std::memcpy(d->conn, conn.data(), sizeof(int64_t) * (size_t)tot);
  const char *tagnames[] = {"tag", "CellEntityIds", "gmsh:physical", "medit:ref"};
  for (const char *t : tagnames) {
    int r = IntArray(ds, t, &d->tag, why);
    if (r < 0) return Fail(err, n, path, why);
    if (r > 0) break;
  }
  if (IntArray(ds, "region", &d->region, why) < 0) return Fail(err, n, path, why);
  d->tag_names    = Names(ds, "tag_names");
  d->region_names = Names(ds, "region_names");
  return 0;
}

} // namespace

extern "C" void LmVtkDataFree(LmVtkData *d)
{
  std::free(d->xyz);
  std::free(d->type);
  std::free(d->off);
  std::free(d->conn);
  std::free(d->tag);
  std::free(d->region);
  std::free(d->tag_names);
  std::free(d->region_names);
  std::memset(d, 0, sizeof(*d));
}

extern "C" int LmVtkRead(const char *path, int kind, LmVtkData *d, char *err, size_t errlen)
{
  std::memset(d, 0, sizeof(*d));
  Catcher                    catcher;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetCallback(OnError);
  cb->SetClientData(&catcher);
  WindowGuard guard(&catcher); // messages come back through the observer and the window
  int         rc = 0;
  try {
    vtkSmartPointer<vtkAlgorithm> reader;
    if (kind == 0) {
      vtkNew<vtkXMLPolyDataReader> r;
      if (!r->CanReadFile(path)) rc = Fail(err, errlen, path, "not a VTK XML PolyData (.vtp) file");
      r->SetFileName(path);
      reader = r.Get();
    } else if (kind == 2) {
      vtkNew<vtkXMLUnstructuredGridReader> r;
      if (!r->CanReadFile(path)) rc = Fail(err, errlen, path, "not a VTK XML UnstructuredGrid (.vtu) file");
      r->SetFileName(path);
      reader = r.Get();
    } else {
      vtkNew<vtkGenericDataObjectReader> r;
      r->SetFileName(path);
      if (!r->IsFilePolyData() && !r->IsFileUnstructuredGrid()) rc = Fail(err, errlen, path, "not a legacy VTK file holding POLYDATA or UNSTRUCTURED_GRID");
      reader = r.Get();
    }
    if (!rc) {
      reader->AddObserver(vtkCommand::ErrorEvent, cb);
      reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, cb);
      reader->Update();
      vtkDataSet *ds = vtkDataSet::SafeDownCast(reader->GetOutputDataObject(0));
      if (catcher.any) rc = Fail(err, errlen, path, "VTK cannot read it: " + (catcher.msg.empty() ? std::string("malformed file") : catcher.msg));
      else if (!ds) rc = Fail(err, errlen, path, "VTK read no data set");
      else rc = Extract(path, ds, d, err, errlen);
    }
  } catch (const std::bad_alloc &) {
    rc = Fail(err, errlen, path, "out of memory while VTK read it (corrupt counts?)");
  } catch (const std::exception &e) {
    rc = Fail(err, errlen, path, std::string("VTK failed: ") + e.what());
  }
  if (rc) LmVtkDataFree(d);
  return rc;
}

extern "C" int LmVtkWrite(const char *path, int kind, int64_t np, const double *xyz, int64_t ncell, const uint8_t *type, const int64_t *off, const int64_t *conn, int narr, const LmVtkArray *arr, const char *tag_names, const char *region_names, char *err, size_t errlen)
{
  Catcher                    catcher;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetCallback(OnError);
  cb->SetClientData(&catcher);
  WindowGuard guard(&catcher);
  int         rc = 0;
  try {
    vtkNew<vtkDoubleArray> pts;
    pts->SetNumberOfComponents(3);
    pts->SetNumberOfTuples(np);
    std::memcpy(pts->GetPointer(0), xyz, sizeof(double) * 3 * (size_t)np);
    vtkNew<vtkPoints> points;
    points->SetData(pts);
    vtkNew<vtkIdTypeArray> o, c;
    o->SetNumberOfValues(ncell + 1);
    for (int64_t i = 0; i <= ncell; i++) o->SetValue(i, off[i]);
    c->SetNumberOfValues(off[ncell]);
    for (int64_t i = 0; i < off[ncell]; i++) c->SetValue(i, conn[i]);
    vtkNew<vtkCellArray> cells;
    cells->SetData(o, c);
    vtkSmartPointer<vtkDataSet> ds;
    if (kind == 0) {
      vtkNew<vtkPolyData> pd;
      pd->SetPoints(points);
      pd->SetPolys(cells);
      ds = pd.Get();
    } else {
      vtkNew<vtkUnstructuredGrid> ug;
      vtkNew<vtkUnsignedCharArray> ty;
      ty->SetNumberOfValues(ncell);
      for (int64_t i = 0; i < ncell; i++) ty->SetValue(i, type[i]);
      ug->SetPoints(points);
      ug->SetCells(ty, cells);
      ds = ug.Get();
    }
    for (int k = 0; k < narr; k++) {
      int64_t                       n = arr[k].cell ? ncell : np;
      vtkSmartPointer<vtkDataArray> a;
      if (arr[k].d) {
        vtkNew<vtkDoubleArray> x;
        x->SetNumberOfComponents(arr[k].ncomp);
        x->SetNumberOfTuples(n);
        std::memcpy(x->GetPointer(0), arr[k].d, sizeof(double) * (size_t)arr[k].ncomp * (size_t)n);
        a = x.Get();
      } else {
        vtkNew<vtkIntArray> x;
        x->SetNumberOfComponents(arr[k].ncomp);
        x->SetNumberOfTuples(n);
        std::memcpy(x->GetPointer(0), arr[k].i, sizeof(int) * (size_t)arr[k].ncomp * (size_t)n);
        a = x.Get();
      }
      a->SetName(arr[k].name);
      if (arr[k].cell) ds->GetCellData()->AddArray(a);
      else ds->GetPointData()->AddArray(a);
    }
    const char *nm[2]  = {tag_names, region_names};
    const char *key[2] = {"tag_names", "region_names"};
    for (int k = 0; k < 2; k++) {
      if (!nm[k]) continue;
      vtkNew<vtkStringArray> s;
      s->SetName(key[k]);
      std::string all(nm[k]);
      size_t      b = 0, e;
      while ((e = all.find('\n', b)) != std::string::npos) {
        s->InsertNextValue(all.substr(b, e - b));
        b = e + 1;
      }
      ds->GetFieldData()->AddArray(s);
    }
    int ok;
    if (kind == 0) {
      vtkNew<vtkXMLPolyDataWriter> w;
      w->AddObserver(vtkCommand::ErrorEvent, cb);
      w->SetFileName(path);
      w->SetInputData(ds);
      w->SetDataModeToAppended();
      w->EncodeAppendedDataOff();
      w->SetCompressorTypeToNone();
      w->SetHeaderTypeToUInt64();
      ok = w->Write();
    } else {
      vtkNew<vtkXMLUnstructuredGridWriter> w;
      w->AddObserver(vtkCommand::ErrorEvent, cb);
      w->SetFileName(path);
      w->SetInputData(ds);
      w->SetDataModeToAppended();
      w->EncodeAppendedDataOff();
      w->SetCompressorTypeToNone();
      w->SetHeaderTypeToUInt64();
      ok = w->Write();
    }
    if (!ok || catcher.any) rc = Fail(err, errlen, path, "VTK could not write it: " + (catcher.msg.empty() ? std::string("write error") : catcher.msg));
  } catch (const std::bad_alloc &) {
    rc = Fail(err, errlen, path, "out of memory while writing");
  } catch (const std::exception &e) {
    rc = Fail(err, errlen, path, std::string("VTK failed: ") + e.what());
  }
  return rc;
}
