obsctl_module(obsctl_cli SOURCES synth_command.cpp verify_command.cpp demo_command.cpp sweep_command.cpp
  simulate_command.cpp
  simavr_command.cpp compare_command.cpp hil_command.cpp log_command.cpp port_errors.cpp
  report_command.cpp plot_command.cpp campaign_command.cpp
  rate_check_command.cpp step_budget_command.cpp memory_budget_command.cpp board_command.cpp
  DEPS obsctl_synth_run obsctl_host_trajectory obsctl_audit obsctl_scope obsctl_board obsctl_campaign obsctl_sampled_check obsctl_report obsctl_hil obsctl_log obsctl_demo obsctl_run obsctl_reference obsctl_sweep obsctl_io obsctl_firmware_build obsctl_pipeline
       obsctl_verify obsctl_synth obsctl_budget obsctl_spec)
add_executable(obsctl main.cpp)
target_link_libraries(obsctl PRIVATE obsctl_cli CLI11::CLI11 obsctl_warnings obsctl_program)
set_target_properties(obsctl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
