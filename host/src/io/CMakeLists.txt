obsctl_module(obsctl_io SOURCES gains_file.cpp
  DEPS obsctl_pipeline obsctl_sampled obsctl_util nlohmann_json::nlohmann_json)
