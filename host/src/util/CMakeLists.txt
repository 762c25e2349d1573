pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
obsctl_module(obsctl_util SOURCES sha256.cpp atomic_file.cpp text.cpp phase_clock.cpp DEPS PkgConfig::NETTLE)
