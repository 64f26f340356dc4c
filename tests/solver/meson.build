# tests of solver: e = executable('test_x', 'test_x.c', dependencies : lumen_dep, include_directories : test_inc)
# test('solver_x', e, env : test_env, suite : ['solver', 'asan'])   (add 'asan' when it is quick enough to also run under ASan+UBSan)
