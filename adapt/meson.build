# sources of adapt/ (append to lumen_sources)
