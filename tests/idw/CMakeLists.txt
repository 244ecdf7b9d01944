redmill_add_test_suite(idw LIBS HDF5::HDF5)
