lumen_sources += files('atomic.c', 'ioutil.c', 'dispatch.c', 'stl.c', 'msh.c', 'medit.c', 'obj.c', 'ply.c', 'vtk.c', 'module.c')
lumen_vtk_sources += files('vtk_bridge.cxx') # the lazily loaded VTK module (module.c)
