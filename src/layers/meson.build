# sources of src/layers (append to lumen_sources)
