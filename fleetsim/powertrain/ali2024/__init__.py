"""The tractor model of Ali et al. (2024) §II (issue 13, part 3; in progress): sizing (Eq. 3–5), the quasi-static
energy, fuel and NOx relations (Eq. 11–16) and the MPC's normalisations (Eq. 26–28), as pure functions. The
experiment (``kind: tco``) that uses them waits on data the paper gives only in figures (docs/economics.md)."""
