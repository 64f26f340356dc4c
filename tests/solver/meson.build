# tests of solver
solver_testgen = files('meshgen.c')
e = executable('test_mms', 'test_mms.c', solver_testgen, dependencies : lumen_dep, include_directories : test_inc)
test('solver_mms', e, env : test_env, suite : ['solver'], timeout : 300)
e = executable('test_poiseuille', 'test_poiseuille.c', solver_testgen, dependencies : lumen_dep, include_directories : test_inc)
test('solver_poiseuille', e, env : test_env, suite : ['solver'], timeout : 300)
e = executable('test_parallel', 'test_parallel.c', solver_testgen, dependencies : lumen_dep, include_directories : test_inc)
test('solver_parallel', find_program('mpiexec'), args : ['-n', '2', e], env : test_env, suite : ['solver'], timeout : 300)
test('solver_parallel_graddiv_weak', find_program('mpiexec'), args : ['-n', '2', e, '-ns_graddiv', 'weak'], env : test_env, suite : ['solver'], timeout : 300)
# the block preconditioner with the vertex-star smoother (star_smoother.c: additive across the ranks)
test('solver_parallel_star', find_program('mpiexec'), args : ['-n', '2', e, '-ns_direct', '0', '-ns_graddiv', 'weak', '-fieldsplit_0_p2mg_mg_levels_pc_type', 'lmstar'], env : test_env, suite : ['solver'], timeout : 600)
executable('solver_bench_mesh', 'solver_bench_mesh.c', solver_testgen, dependencies : lumen_dep, include_directories : test_inc)
# the aortic-arch phantom at Re 450 with the default iterative solver on three pipeline boundary-layer meshes
# (docs/solver.md, 'Arch at Re 450 on sane meshes'): the 1500-triangle mesh (~1 CPU minute for the solve since the
# size-field fix) in the default suite, the 2450 (also against -ns_direct) and 3000 meshes (2-4 CPU minutes) in
# suite 'long' (scripts/setup.sh longtest)
foreach tri : ['1500', '2450', '3000']
  test('solver_arch_iterative_' + tri, find_program('bash'), args : [files('test_arch_iterative.sh'), tri] + (tri == '2450' ? ['direct'] : []), env : test_env, suite : tri == '1500' ? ['solver'] : ['solver', 'long'], timeout : 3600)
endforeach
e = executable('test_poiseuille_volume', 'test_poiseuille_volume.c', dependencies : lumen_dep, include_directories : test_inc)
test('solver_poiseuille_volume', e, env : test_env, suite : ['solver'], timeout : 300)
e = executable('test_inlet_profile', 'test_inlet_profile.c', solver_testgen, dependencies : lumen_dep, include_directories : test_inc)
test('solver_inlet_profile', e, env : test_env, suite : ['solver', 'asan'], timeout : 300)
e = executable('test_graddiv_weak', 'test_graddiv_weak.c', 'nsrun.c', solver_testgen, dependencies : lumen_dep, include_directories : test_inc)
test('solver_graddiv_weak', e, env : test_env, suite : ['solver', 'asan'], timeout : 300)
e = executable('test_pcd', 'test_pcd.c', 'nsrun.c', solver_testgen, dependencies : lumen_dep, include_directories : test_inc)
test('solver_pcd', e, env : test_env, suite : ['solver', 'asan'], timeout : 300)
e = executable('test_star_smoother', 'test_star_smoother.c', 'nsrun.c', solver_testgen, dependencies : lumen_dep, include_directories : test_inc)
test('solver_star_smoother', e, env : test_env, suite : ['solver', 'asan'], timeout : 300)
e = executable('test_supg', 'test_supg.c', 'nsrun.c', solver_testgen, dependencies : lumen_dep, include_directories : test_inc)
test('solver_supg', e, env : test_env, suite : ['solver', 'asan'], timeout : 300)
