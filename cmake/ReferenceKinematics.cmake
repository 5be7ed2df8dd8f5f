# handshape_find_reference_kinematics(): the two independent forward-kinematics
# libraries that the cross-check tests (tests/crosscheck) and the benchmarks
# (bench) compare the hand model against. Both come from Debian
# (scripts/setup.sh). Defines, in the calling directory:
#   handshape::kdl   Orocos KDL (liborocos-kdl-dev), whose CMake config sets
#                    variables but exports no target
#   mujoco::mujoco   MuJoCo (libmujoco-dev), double precision (mjtNum = double)
function(handshape_find_reference_kinematics)
  find_package(orocos_kdl 1.4 REQUIRED)
  # MuJoCo's config calls find_dependency(OpenGL): libgl-dev in setup.sh.
  find_package(mujoco 2.2 REQUIRED)

  if(NOT TARGET handshape::kdl)
    add_library(handshape::kdl INTERFACE IMPORTED)
    set(kdl_include_dirs "")
    foreach(dir IN LISTS orocos_kdl_INCLUDE_DIRS)
      if(dir AND EXISTS "${dir}")
        list(APPEND kdl_include_dirs "${dir}")
      endif()
    endforeach()
    target_include_directories(handshape::kdl SYSTEM INTERFACE ${kdl_include_dirs})
    target_link_libraries(handshape::kdl INTERFACE ${orocos_kdl_LIBRARIES})
  endif()

  # Debian's libmujoco-dev 2.2.2 lists /usr/include/libqhull_r/ among the
  # target's include directories, although MuJoCo's public headers never
  # include qhull and the package does not depend on it. CMake refuses a
  # target with a missing include directory, so keep only the ones present.
  get_target_property(mujoco_include_dirs mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(existing_dirs "")
  foreach(dir IN LISTS mujoco_include_dirs)
    if(EXISTS "${dir}")
      list(APPEND existing_dirs "${dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${existing_dirs}")
endfunction()
