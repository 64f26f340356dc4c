e = executable('test_phantom', 'test_phantom.c', dependencies : lumen_dep, include_directories : test_inc)
test('phantom_library', e, env : test_env, suite : ['phantom', 'asan'], timeout : 300)
