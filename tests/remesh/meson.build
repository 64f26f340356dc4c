e = executable('test_remesh', 'test_remesh.c', dependencies : lumen_dep, include_directories : test_inc)
test('remesh_pipeline', e, env : test_env, suite : ['remesh', 'asan'], timeout : 300)
