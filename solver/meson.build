# sources of solver/ (append to lumen_sources)
