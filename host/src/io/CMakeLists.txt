obsctl_module(obsctl_io SOURCES gains_file.cpp
  DEPS obsctl_firmware_file obsctl_pipeline obsctl_sampled obsctl_util nlohmann_json::nlohmann_json)
target_compile_definitions(obsctl_io PRIVATE OBSCTL_VERSION="${PROJECT_VERSION}")
# firmware.json on its own: the simavr runs, the logger and the tests read it without
# linking the solver and the proofs that gains.json's reader brings.
obsctl_module(obsctl_firmware_file SOURCES firmware_file.cpp json_text.cpp DEPS obsctl_spec obsctl_util nlohmann_json::nlohmann_json)
