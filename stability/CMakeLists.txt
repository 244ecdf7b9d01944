redmill_add_module(NAME stability PUBLIC_DEPS redmill::modal PRIVATE_DEPS PkgConfig::FFTW3)
