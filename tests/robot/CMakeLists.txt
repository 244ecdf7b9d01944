# Orocos KDL (and urdfdom, to build its chains from the URDFs) are test-only references.
redmill_add_test_suite(robot LIBS ${orocos_kdl_LIBRARIES} PkgConfig::URDFDOM)
