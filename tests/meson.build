# Each module's tests live in tests/<module>/ and are added with lumen_test().
test_env = environment()
test_env.set('LUMEN_SOURCE_ROOT', meson.project_source_root())
test_env.set('LUMEN_EXE', lumen_exe.full_path())
test_env.set('OMPI_ALLOW_RUN_AS_ROOT', '1')
test_env.set('OMPI_ALLOW_RUN_AS_ROOT_CONFIRM', '1')
test_env.set('OMPI_MCA_rmaps_base_oversubscribe', '1')
test_inc = include_directories('.')
foreach d : ['mesh', 'io', 'repair', 'phantom', 'quality', 'cli', 'remesh', 'sizefield', 'layers', 'volume', 'solver', 'adapt']
  subdir(d)
endforeach
