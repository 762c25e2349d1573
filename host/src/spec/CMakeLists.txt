obsctl_module(obsctl_spec SOURCES spec_loader.cpp spec_edits.cpp input_file.cpp noise_scenarios.cpp run_length.cpp
  DEPS obsctl_symbolic obsctl_util Eigen3::Eigen tomlplusplus::tomlplusplus)
target_include_directories(obsctl_spec PUBLIC ${PROJECT_SOURCE_DIR}/common)
