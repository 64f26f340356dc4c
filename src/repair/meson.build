# sources of src/repair (append to lumen_sources)
