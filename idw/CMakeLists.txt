redmill_add_module(NAME idw PUBLIC_DEPS redmill::fitting PRIVATE_DEPS Ceres::ceres HDF5::HDF5)
