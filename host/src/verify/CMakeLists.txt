# module verify: certificates are checked here without the solver, in exact arithmetic.
obsctl_module(obsctl_verify_exact
  SOURCES exact.cpp
  DEPS Eigen3::Eigen PkgConfig::GMPXX)

# Certificate composition: rebuilds the vertex blocks and proves their signs.
obsctl_module(obsctl_verify SOURCES certificate.cpp vertex_check.cpp DEPS obsctl_verify_exact obsctl_polytope)
