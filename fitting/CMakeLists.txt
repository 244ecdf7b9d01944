redmill_add_module(NAME fitting PUBLIC_DEPS redmill::modal PRIVATE_DEPS Ceres::ceres fmt::fmt)
