# `obsctl report`: the paper's claims (specs/paper_claims.toml) beside what obsctl measures
# (design, audit, sweep, firmware under simavr), as docs/paper-reproduction.md and figures.
obsctl_module(obsctl_report
  SOURCES claim.cpp section.cpp paper_claims.cpp design_claims.cpp table_claims.cpp scenario_claims.cpp
          corrections.cpp markdown.cpp report.cpp noise_claims.cpp
  DEPS obsctl_bounds obsctl_sampled_check obsctl_demo obsctl_sweep obsctl_pipeline obsctl_verify obsctl_synth obsctl_io obsctl_firmware_build obsctl_reference
       obsctl_trajectory obsctl_util obsctl_spec tomlplusplus::tomlplusplus)
