# Composition roots: the only code that links every layer.
add_subdirectory(irbnav)
