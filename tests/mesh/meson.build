e = executable('test_surface', 'test_surface.c', dependencies : lumen_dep, include_directories : test_inc)
test('mesh_surface', e, env : test_env, suite : ['mesh', 'asan'])
e = executable('test_predicates', 'test_predicates.c', dependencies : lumen_dep, include_directories : test_inc)
test('geom_predicates', e, env : test_env, suite : ['geom', 'mesh', 'asan'])
