add_subdirectory(tessera-render)
