obsctl_module(obsctl_io SOURCES gains_file.cpp header_writer.cpp header_model.cpp fixed_point_writer.cpp
  DEPS obsctl_pipeline obsctl_sampled obsctl_util nlohmann_json::nlohmann_json)
target_compile_definitions(obsctl_io PRIVATE OBSCTL_VERSION="${PROJECT_VERSION}")
target_include_directories(obsctl_io PRIVATE ${PROJECT_SOURCE_DIR}/common)
