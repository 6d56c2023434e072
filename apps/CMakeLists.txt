add_subdirectory(jb)
