"""The parallel hybrid of Beligoj et al. (2022) (issue 14, step 11): components and rule-based control (Eq. 1–6),
the simulation of a torque–speed trace and the threshold and battery sizing of §V (docs/parallel_hybrid.md)."""
