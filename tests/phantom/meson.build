e = executable('test_phantom', 'test_phantom.c', dependencies : lumen_dep, include_directories : test_inc)
test('phantom_library', e, env : test_env, suite : ['phantom', 'asan'], timeout : 300)
test('phantom_cli', find_program('/usr/bin/python3'), args : [files('cli_phantom.py')], env : test_env, suite : ['phantom'], timeout : 300)
