# idw depends on fitting in the design (modal <- fitting <- idw); it uses only modal's data model
# today, so it links redmill::modal until the fitting module has sources.
redmill_add_module(NAME idw PUBLIC_DEPS redmill::modal PRIVATE_DEPS Ceres::ceres HDF5::HDF5)
