obsctl_module(obsctl_symbolic
  SOURCES c_expr.cpp expression.cpp parse.cpp bound.cpp print.cpp sine_terms.cpp
  DEPS PkgConfig::GINAC)
