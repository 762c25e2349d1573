# The audit of gains from any source (obsctl verify): the parts, the closed loop, the sampled
# verdict and the spec's gain bounds, and its text.
obsctl_module(obsctl_audit SOURCES gains_audit.cpp audit_text.cpp
  DEPS obsctl_sampled_check obsctl_pipeline obsctl_relax obsctl_io obsctl_verify obsctl_synth)
