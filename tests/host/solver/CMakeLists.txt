obsctl_test(solver_test
  SOURCES sdp_test.cpp isolation_test.cpp infeasibility_certificate_test.cpp
  DEPS obsctl_solver)
