obsctl_module(obsctl_solver
  SOURCES sdp.cpp csdp_solver.cpp isolation.cpp infeasibility_certificate.cpp linear_algebra_libraries.cpp blas_threads.cpp
  DEPS Eigen3::Eigen openblas::openblas csdp::csdp obsctl_verify_exact ${CMAKE_DL_LIBS})
