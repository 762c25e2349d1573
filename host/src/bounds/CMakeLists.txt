# module bounds: what the loop the chip runs is proven to do beyond convergence: the
# fixed-point step's ultimate bound, the noise as polytope coordinates, proven regions.
obsctl_module(obsctl_bounds
  SOURCES loop_vertices.cpp decay_lyapunov.cpp ultimate_bound.cpp loop_analysis.cpp region.cpp noise_design.cpp bounds_text.cpp
  DEPS obsctl_relax obsctl_verify obsctl_lmi obsctl_solver obsctl_polytope obsctl_codegen obsctl_io)
