e = executable('test_volume', 'test_volume.c', dependencies : lumen_dep, include_directories : test_inc)
test('volume_fill_pipeline', e, env : test_env, suite : ['volume'], timeout : 300)
e = executable('test_volume_cases', 'test_volume_cases.c', dependencies : lumen_dep, include_directories : test_inc)
test('volume_cases', e, env : test_env, suite : ['volume'], timeout : 300)
