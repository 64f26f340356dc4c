e = executable('test_layers', 'test_layers.c', dependencies : lumen_dep, include_directories : test_inc)
test('layers_synthetic', e, env : test_env, suite : ['layers', 'asan'], timeout : 300)
e = executable('test_prism_split', 'test_prism_split.c', dependencies : lumen_dep, include_directories : test_inc)
test('layers_prism_split', e, env : test_env, suite : ['layers', 'asan'], timeout : 300)
