e = executable('test_quality', 'test_quality.c', dependencies : lumen_dep, include_directories : test_inc)
test('quality_meshcheck', e, env : test_env, suite : ['quality', 'geom'], timeout : 300)
