# module relax: the D-scaled relaxation of the vertex LMIs, linear in the number of varying
# entries, and its exact proof in dyadic arithmetic.
obsctl_module(obsctl_relax_exact
  SOURCES dyadic.cpp pd_proof.cpp lft.cpp relaxed_certificate.cpp
  DEPS obsctl_verify obsctl_polytope)
# The multiplier search for fixed gains and P, shared with the sampled-data relaxation.
obsctl_module(obsctl_relax_margin
  SOURCES multiplier_margin.cpp
  DEPS obsctl_lmi obsctl_solver)
obsctl_module(obsctl_relax
  SOURCES relaxed_lmis.cpp relaxed_design.cpp
  DEPS obsctl_relax_exact obsctl_relax_margin obsctl_synth obsctl_lmi obsctl_solver)
