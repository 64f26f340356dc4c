e = executable('test_sizefield', 'test_sizefield.c', dependencies : lumen_dep, include_directories : test_inc)
test('sizefield', e, env : test_env, suite : ['sizefield', 'asan'], timeout : 300)
