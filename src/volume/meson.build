# sources of src/volume (append to lumen_sources)
