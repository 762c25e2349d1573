obsctl_test(budget_test SOURCES step_budget_test.cpp DEPS obsctl_budget)
