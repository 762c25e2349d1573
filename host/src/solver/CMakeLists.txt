obsctl_module(obsctl_solver
  SOURCES sdp.cpp csdp_solver.cpp isolation.cpp
  DEPS Eigen3::Eigen csdp::csdp)
