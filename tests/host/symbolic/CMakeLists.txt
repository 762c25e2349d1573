obsctl_test(symbolic_test
  SOURCES parse_test.cpp bound_test.cpp codegen_test.cpp c_expr_test.cpp
  DEPS obsctl_symbolic)
