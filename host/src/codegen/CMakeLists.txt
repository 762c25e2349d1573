# The C renderers and the FirmwareBuild value (what the host loop, reference/, compiles).
obsctl_module(obsctl_codegen SOURCES header_writer.cpp header_model.cpp fixed_point_writer.cpp firmware_build.cpp
  DEPS obsctl_firmware_file obsctl_sampled obsctl_polytope obsctl_spec obsctl_util)
target_compile_definitions(obsctl_codegen PRIVATE OBSCTL_VERSION="${PROJECT_VERSION}")
# A firmware build with its fixed-point formats sized by running the double reference.
obsctl_module(obsctl_firmware_build SOURCES firmware_sizing.cpp DEPS obsctl_codegen obsctl_reference)
