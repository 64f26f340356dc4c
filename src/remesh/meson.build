# sources of src/remesh (append to lumen_sources)
