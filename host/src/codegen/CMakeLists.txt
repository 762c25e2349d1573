# The C renderers and the FirmwareBuild value (what the host loop, reference/, compiles).
obsctl_module(obsctl_codegen SOURCES header_writer.cpp hot_path.cpp double_loop.cpp header_model.cpp fixed_point_writer.cpp
          firmware_build.cpp
  DEPS obsctl_firmware_file obsctl_sampled obsctl_polytope obsctl_spec obsctl_trajectory obsctl_util)
target_compile_definitions(obsctl_codegen PRIVATE OBSCTL_VERSION="${PROJECT_VERSION}")
# A firmware build with its fixed-point formats sized by running the double reference, and
# the host reference of any step built from codegen's header (reference/ compiles what it is given).
obsctl_module(obsctl_firmware_build SOURCES host_reference.cpp firmware_sizing.cpp DEPS obsctl_codegen obsctl_reference)
