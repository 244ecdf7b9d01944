redmill_add_test_suite(fitting LIBS Ceres::ceres)
