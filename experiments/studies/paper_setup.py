"""What the paper study runs (MODEL.md section 10): the (P, L) grid, the Monte Carlo
and noise runs, the stick-slip versions, the conditioning and convergence studies.
Shared by its tasks and summary (``paper``) and its report (``paper_report``)."""

from __future__ import annotations

from .practitioner import P_MAX_EXPERIMENTAL

GRID_P = [63.0, 65.0, 67.0, 69.0, 71.0, 73.0, 75.0]
GRID_L = [200.0, 225.0, 250.0, 275.0, 300.0, 325.0, 350.0, 375.0, 400.0]
FIG9_P = [63.0, 69.0, 75.0]
MC_N, MC_SEED, MC_SPREAD = 100, 42, 0.10
NOISE = {
    "sensor.noise_sigma": 50.0,
    "sensor.noise_seed": 7,
    "sensor.noise_start": 43200.0,
    "sensor.noise_stop": 45000.0,
}
PMAX_LOW = P_MAX_EXPERIMENTAL
#: "Flat for L <= 275": spread of E_net over L in {200..275} at each P, relative to its
#: mean, no larger than the +-1 % that MODEL.md allows on the grid optimum itself.
FLAT_L, FLAT_REL = 275.0, 0.01
#: Round-off-sized perturbations (relative) of K_v, J and tau_s to measure how well
#: conditioned each nominal dual-mode figure is, under both stick-slip rules.
SENSITIVITY_EPS = (-1e-8, -1e-10, -1e-12, 1e-12, 1e-10, 1e-8)
COND_PARAMS = ("mech.K_v", "mech.J", "mech.tau_s")
#: The two stick-slip rules of MODEL.md section 6 (mech.stiction), by the FMU's choice names.
VERSIONS = {"v1": "capture", "v2": "event_located"}
SYMBOLS = {"mech.K_v": "K_v", "mech.J": "J", "mech.tau_s": "τ_s"}
#: Substeps of the convergence study (mech.h), s.
CONV_H = (0.1, 0.05, 0.025)
#: The figures the conditioning and convergence tables show.
COND_FIGURES = ("E_net_kJ", "t_over_h", "t_over_band_h", "H_over_kJm2", "t_moving_s")
