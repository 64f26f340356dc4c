# tests of repair: e = executable('test_x', 'test_x.c', dependencies : lumen_dep, include_directories : test_inc)
# test('repair_x', e, env : test_env, suite : ['repair', 'asan'])   (add 'asan' when it is quick enough to also run under ASan+UBSan)
