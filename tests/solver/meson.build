# tests of solver
solver_testgen = files('meshgen.c')
e = executable('test_mms', 'test_mms.c', solver_testgen, dependencies : lumen_dep, include_directories : test_inc)
test('solver_mms', e, env : test_env, suite : ['solver'], timeout : 300)
e = executable('test_poiseuille', 'test_poiseuille.c', solver_testgen, dependencies : lumen_dep, include_directories : test_inc)
test('solver_poiseuille', e, env : test_env, suite : ['solver'], timeout : 300)
e = executable('test_parallel', 'test_parallel.c', solver_testgen, dependencies : lumen_dep, include_directories : test_inc)
test('solver_parallel', find_program('mpiexec'), args : ['-n', '2', e], env : test_env, suite : ['solver'], timeout : 300)
executable('solver_bench_mesh', 'solver_bench_mesh.c', solver_testgen, dependencies : lumen_dep, include_directories : test_inc)
