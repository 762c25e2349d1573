obsctl_module(obsctl_lmi SOURCES lmi_builder.cpp DEPS obsctl_solver Eigen3::Eigen)
