# Unit tests, mirrored by module (src/<module> -> tests/unit/<module>).
add_subdirectory(mesh)
add_subdirectory(skinning)
add_subdirectory(render)
