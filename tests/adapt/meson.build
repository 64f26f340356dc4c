# tests of adapt (suite 'adapt')
e = executable('test_adapt_cube', 'test_adapt_cube.c', dependencies : lumen_dep, include_directories : test_inc)
test('adapt_cube', e, env : test_env, suite : ['adapt'], timeout : 300)
