obsctl_module(obsctl_codegen SOURCES header_writer.cpp header_model.cpp fixed_point_writer.cpp
  DEPS obsctl_sampled obsctl_polytope obsctl_spec obsctl_util)
target_compile_definitions(obsctl_codegen PRIVATE OBSCTL_VERSION="${PROJECT_VERSION}")
