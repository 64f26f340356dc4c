# sources of src/sizefield (append to lumen_sources)
