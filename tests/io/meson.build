foreach t : ['stl', 'msh', 'medit', 'objply', 'vtk', 'malformed', 'roundtrip']
  e = executable('test_io_' + t, 'test_' + t + '.c', dependencies : lumen_dep, include_directories : test_inc)
  test('io_' + t, e, env : test_env, suite : ['io', 'asan'], timeout : 300)
endforeach
# benchmark program (bench/io_bench.sh runs it; not a test)
io_bench = executable('io_bench', 'io_bench.c', dependencies : lumen_dep, include_directories : test_inc)
