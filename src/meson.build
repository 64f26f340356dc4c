# Each stage's folder appends its sources to lumen_sources (one small library per stage, one header each).
lumen_cli_sources = []
foreach d : ['mesh', 'io', 'repair', 'phantom', 'remesh', 'sizefield', 'layers', 'volume', 'cli']
  subdir(d)
endforeach
