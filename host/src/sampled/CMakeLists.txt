# module sampled: the sampled-data (discrete-time) certificate of the loop the firmware runs.
obsctl_module(obsctl_sampled SOURCES discrete_loop.cpp discrete_certificate.cpp discrete_lyapunov.cpp rate_range.cpp discrete_design.cpp
  relaxed_discrete.cpp relaxed_discrete_search.cpp
  DEPS obsctl_verify obsctl_lmi obsctl_solver obsctl_polytope obsctl_synth obsctl_relax_exact obsctl_relax_margin)
