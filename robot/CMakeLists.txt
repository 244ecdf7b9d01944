redmill_add_module(NAME robot PUBLIC_DEPS redmill::modal
  PRIVATE_DEPS PkgConfig::URDFDOM tomlplusplus::tomlplusplus)
# The gamma planner composes kinematics, the modal map and stability; it sits above them all.
add_subdirectory(planner)
