# sources of src/phantom (append to lumen_sources)
