e = executable('test_surface', 'test_surface.c', dependencies : lumen_dep, include_directories : test_inc)
test('mesh_surface', e, env : test_env, suite : ['mesh', 'asan'])
