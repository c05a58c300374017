# MuJoCo (Debian's libmujoco-dev 2.2.2), for plant.type: mujoco: the imported target
# MuJoCo::mujoco, which dlc_plants links. Found by hand, not with MuJoCo's mujocoConfig.cmake:
# that one does find_dependency(OpenGL) and puts /usr/include/libqhull_r/ (only there with
# libqhull-dev) on the include path, yet dlc only loads and steps models, and libmujoco.so needs
# neither GL nor qhull's headers for that. Shared by dlc's build and its installed dlcConfig.cmake.
if(NOT TARGET MuJoCo::mujoco)
  find_path(DLC_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(DLC_MUJOCO_LIBRARY mujoco)
  if(DLC_MUJOCO_INCLUDE_DIR AND DLC_MUJOCO_LIBRARY)
    add_library(MuJoCo::mujoco UNKNOWN IMPORTED)
    set_target_properties(MuJoCo::mujoco PROPERTIES
      IMPORTED_LOCATION "${DLC_MUJOCO_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${DLC_MUJOCO_INCLUDE_DIR}")
  endif()
endif()
