project('lumen', ['c', 'cpp'],
  version : '0.1.0',
  meson_version : '>=1.0',
  license : 'BSD-2-Clause',
  default_options : ['c_std=c11', 'cpp_std=c++17', 'warning_level=2',
                     'buildtype=release', 'b_ndebug=if-release'])

cc = meson.get_compiler('c')
cxx = meson.get_compiler('cpp')
add_project_arguments('-D_POSIX_C_SOURCE=200809L', language : 'c')
add_project_arguments('-Wno-unused-parameter', language : ['c', 'cpp'])

# --- dependencies (Debian 12 packages; see scripts/setup.sh) -------------------------------
mpi = dependency('mpi', language : 'c')
petsc = dependency('PETSc')
m = cc.find_library('m')
vtk_libs = []
foreach n : ['CommonCore', 'CommonDataModel', 'CommonExecutionModel', 'IOXML', 'IOLegacy',
             'IOCore', 'FiltersCore', 'FiltersGeneral', 'ImagingCore', 'CommonMisc', 'CommonSystem', 'IOXMLParser']
  vtk_libs += cxx.find_library('vtk' + n + '-9.1')
endforeach
vtk = declare_dependency(include_directories : include_directories('/usr/include/vtk-9.1', is_system : true),
                         dependencies : vtk_libs)
openvdb = declare_dependency(dependencies : [cxx.find_library('openvdb'), dependency('tbb')])
tetgen = declare_dependency(dependencies : cxx.find_library('tet'), compile_args : ['-DTETLIBRARY'])
# VTK, OpenVDB and TetGen are used only through the bridge modules below, loaded with dlopen on first
# use (src/io/module.c): linking them into lumen cost every process ~0.12 s CPU of start-up.
dl = dependency('dl')
# CHOLMOD (already linked by PETSc) called directly by the remesher's map solves in worker threads;
# pthreads for those threads (src/remesh/remesh.c, -remesh_threads)
cholmod = declare_dependency(dependencies : cc.find_library('cholmod'), include_directories : include_directories('/usr/include/suitesparse', is_system : true))
# LAPACK (already linked by PETSc) for the dense patch factorisations of the star smoother (solver/star_smoother.c)
lapack = cc.find_library('lapack')
deps = [petsc, mpi, m, dl, cholmod, lapack, dependency('threads')]
lumen_vtk_sources = []
lumen_vdb_sources = []
lumen_tetgen_sources = []
module_dir = get_option('prefix') / get_option('libdir') / 'lumen'
conf = configuration_data()
conf.set_quoted('LUMEN_BUILD_MODULE_DIR', meson.project_build_root())
conf.set_quoted('LUMEN_INSTALL_MODULE_DIR', module_dir)
configure_file(output : 'lumen_modules.h', configuration : conf)

# --- the library: every stage appends its sources ----------------------------------------
lumen_sources = []
lumen_inc = [include_directories('.', 'src/mesh', 'src/io', 'src/repair', 'src/phantom', 'src/remesh',
                                 'src/sizefield', 'src/layers', 'src/volume', 'src/cli', 'solver', 'adapt')]
subdir('src')
subdir('solver')
subdir('adapt')

liblumen = static_library('lumen', lumen_sources, include_directories : lumen_inc, dependencies : deps)
# the bridge modules: -Bsymbolic so that their entry points bind inside the module, not to the
# forwarding functions of the same names in lumen (module.c)
module_args = {'include_directories' : lumen_inc, 'link_args' : ['-Wl,-Bsymbolic'], 'install' : true, 'install_dir' : module_dir}
lumen_vtk_module = shared_module('lumen_vtk', lumen_vtk_sources, dependencies : [petsc, mpi, vtk], kwargs : module_args)
lumen_vdb_module = shared_module('lumen_vdb', lumen_vdb_sources, dependencies : [petsc, mpi, openvdb, dependency('Imath')], kwargs : module_args)
lumen_tetgen_module = shared_module('lumen_tetgen', lumen_tetgen_sources, dependencies : [petsc, mpi, tetgen], kwargs : module_args)
lumen_modules = [lumen_vtk_module, lumen_vdb_module, lumen_tetgen_module]
lumen_dep = declare_dependency(link_with : liblumen, include_directories : lumen_inc, dependencies : deps)

# link_depends: 'ninja lumen' also builds the modules lumen loads at run time
lumen_exe = executable('lumen', lumen_cli_sources, dependencies : lumen_dep, link_depends : lumen_modules, install : true)

subdir('tests')
