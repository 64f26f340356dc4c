# tests of repair: synthetic cases per operation (quick, also under ASan) and every shared case with
# lumen's own topology and the independent meshcheck.py
e = executable('test_repair_ops', 'test_repair_ops.c', dependencies : lumen_dep, include_directories : test_inc)
test('repair_ops', e, env : test_env, suite : ['repair', 'asan'], timeout : 300)
e = executable('test_repair_cases', 'test_repair_cases.c', dependencies : lumen_dep, include_directories : test_inc)
test('repair_cases', e, env : test_env, suite : ['repair'], timeout : 300)
# benchmark program (bench/repair_bench.sh runs it; not a test)
repair_bench = executable('repair_bench', 'repair_bench.c', dependencies : lumen_dep, include_directories : test_inc)
e = executable('test_repair_phantom', 'test_repair_phantom.c', dependencies : lumen_dep, include_directories : test_inc)
test('repair_phantom', e, env : test_env, suite : ['repair', 'asan'], timeout : 300)
test('repair_cli', find_program('test_repair_cli.sh'), env : test_env, suite : ['repair'], timeout : 300)
