# Unit tests, mirrored by module (src/<module> -> tests/unit/<module>).
add_subdirectory(fitting)
