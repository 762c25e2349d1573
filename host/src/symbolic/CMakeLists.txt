obsctl_module(obsctl_symbolic
  SOURCES expression.cpp parse.cpp bound.cpp print.cpp
  DEPS PkgConfig::GINAC)
