obsctl_module(obsctl_solver
  SOURCES sdp.cpp csdp_solver.cpp isolation.cpp infeasibility_certificate.cpp linear_algebra_libraries.cpp
  DEPS Eigen3::Eigen csdp::csdp obsctl_verify_exact)
