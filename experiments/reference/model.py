"""Independent Python reference implementation of MODEL.md (plant sections 1-7,
controller section 8, co-simulation of section 8/9).

Written the way the paper's authors would have: plain scalar code, one Python loop
over the 0.1 s RK4 substeps, the controller sampled every 1 s and coupled to the
plant in Gauss-Seidel order.  It shares no code with the Rust FMUs, so it serves

* as the cross-check of the FMUs (``tests/test_reference_model.py``,
  ``experiments/reference/make_reference.py``), and
* as the speed baseline of the performance requirement (``experiments/bench.py``).

Parameters use exactly the FMU variable names of INTERFACE.md (``"array.P"``,
``"bio.I_sat"``, ...), so one override dict ``{"plant": {...}, "controller": {...}}``
drives both this model and the FMUs.

Scalar arithmetic uses :mod:`math` rather than NumPy: inside a per-substep loop NumPy
scalars are an order of magnitude slower, and this module must stay an honest baseline
for the speed comparison.  NumPy is used for the recorded trajectories and for the
vectorised sun-position helper.
"""

from __future__ import annotations

import math

import numpy as np

from ..common import (
    CONFIGS,
    CONTROLLER_OUTPUTS,
    DUAL_MODE,
    EXTERNAL,
    PLANT_OUTPUTS,
    START,
    STOP,
    TRACKER,
    Result,
)

# The closed-form pieces, named here too: the tests and the bench reach them as model.X.
from .physics import (
    DEG as DEG,
    GRID_EPS as GRID_EPS,
    RAD as RAD,
    YEAR_DAYS as YEAR_DAYS,
    canyon_factor as canyon_factor,
    day_and_clock as day_and_clock,
    declination as declination,
    equation_of_time as equation_of_time,
    linkage_displacement as linkage_displacement,
    linkage_limits as linkage_limits,
    linkage_tilt as linkage_tilt,
    meinel as meinel,
    noise_value as noise_value,
    noon_transmittance as noon_transmittance,
    sgn as sgn,
    steele as steele,
    stribeck_g as stribeck_g,
    sun_position as sun_position,
    sun_position_array as sun_position_array,
)

#: Default plant parameters (INTERFACE.md, BpvPlant).
PLANT_DEFAULTS: dict[str, float | int | bool] = {
    "site.latitude": 23.5,
    "site.longitude": 120.0,
    "site.utc_offset": 8.0,
    "site.day_of_year": 172,
    "sky.source": 1,
    "sky.I_peak": 1000.0,
    "sky.I_sc": 1353.0,
    "array.D": 50.0,
    "array.P": 69.0,
    "array.area": 8.0,
    "linkage.L": 300.0,
    "linkage.stroke": 280.0,
    "linkage.e": 0.0,
    "linkage.beta_offset": 0.0,
    "linkage.beta_hw": 70.0,
    "mount.type": 1,
    "mount.fixed_tilt": 23.5,
    "mount.fixed_azimuth": 180.0,
    "bio.I_sat": 450.0,
    "bio.P_max": 7.7,
    "bio.exposure_band": 20.0,
    "mech.J": 770.0,
    "mech.K_v": 100.0,
    "mech.tau_s": 65.0,
    "mech.tau_c": 40.0,
    "mech.omega_s": 0.1,
    "mech.b": 5.0,
    "mech.eta_drive": 0.6,
    "mech.P_standby": 3.5,
    "mech.h": 0.1,
    "mech.stiction": 2,
    "mech.start_aligned": True,
    "mech.beta_start": 0.0,
    "sensor.noise_sigma": 0.0,
    "sensor.noise_seed": 7,
    "sensor.noise_start": 43200.0,
    "sensor.noise_stop": 45000.0,
    "sensor.noise_period": 1.0,
}

#: Default controller parameters (INTERFACE.md, BpvController).
CONTROLLER_DEFAULTS: dict[str, float | int] = {
    "strategy": 1,
    "I_sat": 450.0,
    "dI_hys": 20.0,
    "K_p": 1.25,
    "K_i": 0.05,
    "K_d": 0.10,
    "Ts": 1.0,
    "tau_f": 15.0,
    "omega_max": 1.4,
    "beta_min": -55.636,
    "beta_max": 55.636,
    "beta_hw": 70.0,
}


#: A time within GRID_SNAP substeps of a grid point start + k*h is that grid point.
GRID_SNAP = 1e-6

#: mech.stiction (MODEL.md section 6): 1 end-of-substep capture, 2 event-located stops.
CAPTURE, EVENT_LOCATED = 1, 2
#: Event-located rule: pieces per substep, bisection bracket (s) and halvings.
MAX_PIECES = 4
STOP_BRACKET = 1e-9
STOP_HALVINGS = 60


# --------------------------------------------------------------------------- plant (sections 3-7)


class Plant:
    """The BPV plant: sun, irradiance, biology, linkage, tilt dynamics, energy accounting.

    ``step(t, dt, u_cmd, ...)`` advances from t to t + dt with the inputs held, in
    RK4 substeps aligned to ``start + k*h``.  After construction and after every step
    :meth:`outputs` gives the FMU's outputs at the current time.
    """

    def __init__(self, params: dict | None = None, start: float = START):
        self.p = {**PLANT_DEFAULTS, **(params or {})}
        p = self.p
        self.start = start
        self.t = start
        self.beta_min, self.beta_max = linkage_limits(p)
        self.tracker = int(p["mount.type"]) == TRACKER
        # Cache frequently used parameters as attributes (dict lookups in the hot loop
        # would slow the baseline beyond what a careful scalar implementation needs).
        self.lat, self.lon = p["site.latitude"], p["site.longitude"]
        self.utc, self.doy = p["site.utc_offset"], int(p["site.day_of_year"])
        self.h = p["mech.h"]
        self.k_v, self.J = p["mech.K_v"], p["mech.J"]
        self.tau_s, self.tau_c = p["mech.tau_s"], p["mech.tau_c"]
        self.omega_s, self.b = p["mech.omega_s"], p["mech.b"]
        self.eta = p["mech.eta_drive"]
        self.p_standby = p["mech.P_standby"] if self.tracker else 0.0
        self.i_sat = p["bio.I_sat"]
        self.band = p["bio.exposure_band"]
        self.bio_gain = p["bio.P_max"] * p["array.area"]
        if p["mech.stiction"] not in (CAPTURE, EVENT_LOCATED):
            raise ValueError(
                f"mech.stiction = {p['mech.stiction']!r}: must be {CAPTURE} "
                f"(end-of-substep capture) or {EVENT_LOCATED} (event-located)"
            )
        self.stiction = int(p["mech.stiction"])
        self._noon_cache: dict[int, float] = {}
        # State.
        if self.tracker:
            if p["mech.start_aligned"]:
                beta0 = self.sun(start)[0]
            else:
                beta0 = p["mech.beta_start"]
            self.beta = min(self.beta_max, max(self.beta_min, beta0))
        else:
            self.beta = p["mount.fixed_tilt"]
        self.omega = 0.0
        self.E_bio = self.E_drive = self.E_standby = 0.0
        self.H_over = 0.0  # J/m2, integrated with the RK4 state
        self.t_over = self.t_over_band = self.t_moving = 0.0
        # Inputs (held between steps; set by step()).
        self.u_cmd, self.tau_ext, self.bio_scale, self.dni_in = 0.0, 0.0, 1.0, 0.0

    # ---- algebraic parts
    def sun(self, t: float) -> tuple[float, float, float]:
        return sun_position(t, self.lat, self.lon, self.utc, self.doy)

    def dni(self, t: float, zenith: float) -> float:
        """Direct normal irradiance (section 3)."""
        p = self.p
        if int(p["sky.source"]) == EXTERNAL:
            return self.dni_in
        if p["sky.I_peak"] <= 0.0:
            return p["sky.I_sc"] * meinel(zenith)
        n = day_and_clock(t, self.doy)[0]
        m_noon = self._noon_cache.get(n)
        if m_noon is None:
            m_noon = self._noon_cache[n] = noon_transmittance(self.lat, n)
        return p["sky.I_peak"] * meinel(zenith) / m_noon if m_noon > 0.0 else 0.0

    def irradiance(
        self, t: float, beta: float
    ) -> tuple[float, float, float, float, float, float, float]:
        """(zenith, azimuth, altitude, dni, xi, beam = xi*dni, I_eff) at time t and tilt beta."""
        zen, az, alt = self.sun(t)
        dni = self.dni(t, zen)
        xi = canyon_factor(alt, self.p["array.D"], self.p["array.P"])
        beam = xi * dni
        if self.tracker:
            cos_inc = math.cos((zen - beta) * DEG)
        else:
            bf, gf = self.p["mount.fixed_tilt"] * DEG, self.p["mount.fixed_azimuth"] * DEG
            cos_inc = math.cos(zen * DEG) * math.cos(bf) + math.sin(zen * DEG) * math.sin(
                bf
            ) * math.cos(az * DEG - gf)
        return zen, az, alt, dni, xi, beam, beam * max(0.0, cos_inc)

    def p_bio(self, t: float, beta: float) -> float:
        return self.bio_scale * self.bio_gain * steele(self.irradiance(t, beta)[6], self.i_sat)

    def rates(self, t: float, beta: float) -> tuple[float, float]:
        """(P_bio, dose rate max(0, I_eff - I_sat)) at time t and tilt beta."""
        i_eff = self.irradiance(t, beta)[6]
        return (
            self.bio_scale * self.bio_gain * steele(i_eff, self.i_sat),
            max(0.0, i_eff - self.i_sat),
        )

    def friction(self, omega: float) -> float:
        """Stribeck friction torque (eq. 10)."""
        return (
            sgn(omega)
            * (self.tau_c + (self.tau_s - self.tau_c) * math.exp(-abs(omega / self.omega_s)))
            + self.b * omega
        )

    def branch_friction(self, d: float, omega: float) -> float:
        """Friction on the slip branch d = +-1 (section 6, event-located rule)."""
        return (
            d * (self.tau_c + (self.tau_s - self.tau_c) * stribeck_g(d * omega / self.omega_s))
            + self.b * omega
        )

    def drive_enabled(self, u: float, beta: float | None = None) -> bool:
        """False while the axis (at self.beta, or beta) sits on a linkage limit and the
        command pushes further out."""
        beta = self.beta if beta is None else beta
        return not ((beta >= self.beta_max and u > 0.0) or (beta <= self.beta_min and u < 0.0))

    def derivatives(
        self, t: float, beta: float, omega: float, drive: bool
    ) -> tuple[float, float, float, float, float]:
        """d/dt of the augmented state [beta, omega, E_bio, E_drive, H_over]."""
        tau_drive = self.k_v * (self.u_cmd - omega) if drive else 0.0
        domega = (tau_drive - self.friction(omega) + self.tau_ext) / self.J * RAD
        p_drive = max(0.0, tau_drive * omega * DEG) / self.eta
        p_bio, dose = self.rates(t, beta)
        return omega, domega, p_bio, p_drive, dose

    def branch_derivatives(
        self, t: float, beta: float, omega: float, d: float, drive: bool
    ) -> tuple[float, float, float, float, float]:
        """:meth:`derivatives` with the friction of slip branch d."""
        tau_drive = self.k_v * (self.u_cmd - omega) if drive else 0.0
        domega = (tau_drive - self.branch_friction(d, omega) + self.tau_ext) / self.J * RAD
        p_drive = max(0.0, tau_drive * omega * DEG) / self.eta
        p_bio, dose = self.rates(t, beta)
        return omega, domega, p_bio, p_drive, dose

    def branch_accel(self, omega: float, d: float, drive: bool) -> float:
        """d(omega)/dt on slip branch d (deg/s2); the part of the derivative the stop
        search needs."""
        tau_drive = self.k_v * (self.u_cmd - omega) if drive else 0.0
        return (tau_drive - self.branch_friction(d, omega) + self.tau_ext) / self.J * RAD

    # ---- integration
    def substep(self, h: float) -> None:
        """One RK4 substep of length h from self.t, with the stick-slip rule of
        mech.stiction and the hard stop."""
        t, beta0, omega0 = self.t, self.beta, self.omega
        if not self.tracker:
            # Fixed mount: no actuator, only the biological energy and the dose integrate.
            k1, q1 = self.rates(t, beta0)
            k2, q2 = self.rates(t + h / 2, beta0)
            k4, q4 = self.rates(t + h, beta0)
            self._accumulate_over(t, h)
            self.E_bio += h / 6.0 * (k1 + 4.0 * k2 + k4)
            self.H_over += h / 6.0 * (q1 + 4.0 * q2 + q4)
            self.t = t + h
            return
        if self.stiction == EVENT_LOCATED:
            self._accumulate_over(t, h)
            self._substep_event_located(t, h)
            self.E_standby += self.p_standby * h
            self.t = t + h
            return
        drive = self.drive_enabled(self.u_cmd)
        drive_torque = self.k_v * self.u_cmd if drive else 0.0
        stuck = omega0 == 0.0 and abs(drive_torque + self.tau_ext) <= self.tau_s
        self._accumulate_over(t, h)
        if stuck:
            # beta and omega frozen; energies still integrate (P_drive = 0 at omega = 0).
            k1, q1 = self.rates(t, beta0)
            k2, q2 = self.rates(t + h / 2, beta0)
            k4, q4 = self.rates(t + h, beta0)
            self.E_bio += h / 6.0 * (k1 + 4.0 * k2 + k4)
            self.H_over += h / 6.0 * (q1 + 4.0 * q2 + q4)
        else:
            f = self.derivatives
            a = f(t, beta0, omega0, drive)
            b = f(t + h / 2, beta0 + h / 2 * a[0], omega0 + h / 2 * a[1], drive)
            c = f(t + h / 2, beta0 + h / 2 * b[0], omega0 + h / 2 * b[1], drive)
            d = f(t + h, beta0 + h * c[0], omega0 + h * c[1], drive)
            w = h / 6.0
            beta = beta0 + w * (a[0] + 2 * b[0] + 2 * c[0] + d[0])
            omega = omega0 + w * (a[1] + 2 * b[1] + 2 * c[1] + d[1])
            self.E_bio += w * (a[2] + 2 * b[2] + 2 * c[2] + d[2])
            self.E_drive += w * (a[3] + 2 * b[3] + 2 * c[3] + d[3])
            self.H_over += w * (a[4] + 2 * b[4] + 2 * c[4] + d[4])
            if omega0 != 0.0 and sgn(omega) != sgn(omega0):
                omega = 0.0  # stiction capture
            if beta >= self.beta_max:  # hard stop (section 5)
                beta, omega = self.beta_max, 0.0
            elif beta <= self.beta_min:
                beta, omega = self.beta_min, 0.0
            self.beta, self.omega = beta, omega
            if omega0 != 0.0 or omega != 0.0:
                self.t_moving += h
        self.E_standby += self.p_standby * h
        self.t = t + h

    # ---- event-located stick-slip (section 6, mech.stiction = 2)
    def rests(self, beta: float, tau_a: float) -> bool:
        """The rest rule: an axis at rest at beta with torque tau_a stays stuck."""
        return (
            abs(tau_a) <= self.tau_s
            or (beta >= self.beta_max and tau_a > 0.0)
            or (beta <= self.beta_min and tau_a < 0.0)
        )

    def axis_step(
        self, beta: float, omega: float, h: float, d: float, drive: bool
    ) -> tuple[float, float]:
        """One RK4 step of length h of [beta, omega] alone on slip branch d (the same
        sums as :meth:`_slip_piece`, whose beta and omega it reproduces)."""
        acc = self.branch_accel
        a = acc(omega, d, drive)
        w2 = omega + h / 2 * a
        b = acc(w2, d, drive)
        w3 = omega + h / 2 * b
        c = acc(w3, d, drive)
        w4 = omega + h * c
        e = acc(w4, d, drive)
        w = h / 6.0
        return (beta + w * (omega + 2 * w2 + 2 * w3 + w4), omega + w * (a + 2 * b + 2 * c + e))

    def stop_length(self, beta: float, omega: float, length: float, d: float, drive: bool) -> float:
        """Bisection on the length of the single RK4 step from (beta, omega) that ends
        with d*omega <= 0 at `length`: the upper end once the bracket is <= 1e-9 s or
        after 60 halvings."""
        lo, hi = 0.0, length
        for _ in range(STOP_HALVINGS):
            if hi - lo <= STOP_BRACKET:
                break
            mid = lo + 0.5 * (hi - lo)
            if d * self.axis_step(beta, omega, mid, d, drive)[1] > 0.0:
                lo = mid
            else:
                hi = mid
        return hi

    def _slip_piece(
        self, t: float, sa: float, sb: float, beta0: float, omega0: float, d: float, drive: bool
    ) -> tuple[float, float]:
        """RK4 over the piece [t + sa, t + sb] on slip branch d; adds the energies and the
        dose, returns (beta, omega) at its end."""
        h = sb - sa
        tm = t + (sa + 0.5 * (sb - sa))
        f = self.branch_derivatives
        a = f(t + sa, beta0, omega0, d, drive)
        b = f(tm, beta0 + h / 2 * a[0], omega0 + h / 2 * a[1], d, drive)
        c = f(tm, beta0 + h / 2 * b[0], omega0 + h / 2 * b[1], d, drive)
        e = f(t + sb, beta0 + h * c[0], omega0 + h * c[1], d, drive)
        w = h / 6.0
        self.E_bio += w * (a[2] + 2 * b[2] + 2 * c[2] + e[2])
        self.E_drive += w * (a[3] + 2 * b[3] + 2 * c[3] + e[3])
        self.H_over += w * (a[4] + 2 * b[4] + 2 * c[4] + e[4])
        return (
            beta0 + w * (a[0] + 2 * b[0] + 2 * c[0] + e[0]),
            omega0 + w * (a[1] + 2 * b[1] + 2 * c[1] + e[1]),
        )

    def _rest_piece(self, t: float, sa: float, sb: float, beta: float) -> None:
        """RK4 over the piece [t + sa, t + sb] of an axis at rest: only the biological
        energy and the dose integrate."""
        h = sb - sa
        k1, q1 = self.rates(t + sa, beta)
        k2, q2 = self.rates(t + (sa + 0.5 * (sb - sa)), beta)
        k4, q4 = self.rates(t + sb, beta)
        self.E_bio += h / 6.0 * (k1 + 4.0 * k2 + k4)
        self.H_over += h / 6.0 * (q1 + 4.0 * q2 + q4)

    def _substep_event_located(self, t: float, h: float) -> int:
        """Pieces of the substep [t, t + h] under the event-located rule; returns their
        count. Pieces are [t + sa, t + sb] with offsets 0 <= sa < sb <= h, so a substep
        that is one piece has exactly the length and stage times of rule 1's.

        At rest: stuck for the rest of the substep if |tau_a| <= tau_s or on a limit with
        tau_a pushing out (tau_a = K_v u + tau_ext, the drive term 0 where the drive is
        blocked), else slip with d = sgn(tau_a). Slipping: one RK4 step on branch d to
        the substep's end; if it ends with d*omega <= 0, the stop is bisected on that
        step's length, the piece ends there with omega = 0 and the rest rule goes on. The
        fourth piece runs to the end (a stop in it sets omega = 0 there). Hard stop after
        every piece.
        """
        u = self.u_cmd
        sa, beta, omega = 0.0, self.beta, self.omega
        pieces = 0
        while pieces < MAX_PIECES:
            pieces += 1
            drive = self.drive_enabled(u, beta)
            if omega == 0.0:
                tau_a = (self.k_v * u if drive else 0.0) + self.tau_ext
                if self.rests(beta, tau_a):
                    self._rest_piece(t, sa, h, beta)
                    break
                d = sgn(tau_a)
            else:
                d = sgn(omega)
            length = h - sa
            sb = h
            stopped = d * self.axis_step(beta, omega, length, d, drive)[1] <= 0.0
            if stopped and pieces < MAX_PIECES:
                tau = self.stop_length(beta, omega, length, d, drive)
                if tau < length:
                    sb = min(sa + tau, h)
            beta, omega = self._slip_piece(t, sa, sb, beta, omega, d, drive)
            if stopped:
                omega = 0.0
            if beta >= self.beta_max:  # hard stop (section 5)
                beta, omega = self.beta_max, 0.0
            elif beta <= self.beta_min:
                beta, omega = self.beta_min, 0.0
            self.t_moving += sb - sa
            sa = sb
            if sb == h:
                break
        self.beta, self.omega = beta, omega
        return pieces

    def _accumulate_over(self, t: float, h: float) -> None:
        """Over-saturation exposure (t_over) and banded exposure (t_over_band): count the
        substep if I_eff > I_sat (resp. I_sat + band) at its start."""
        i_eff = self.irradiance(t, self.beta)[6]
        if i_eff > self.i_sat:
            self.t_over += h
        if i_eff > self.i_sat + self.band:
            self.t_over_band += h

    def snap(self, t: float) -> float:
        """t itself, or the substep grid point start + k*h if t is within round-off of it.

        Snapping makes the substeps bit-identical however the master slices time (a
        communication point computed as t + dt lands within round-off of the grid, and
        the closed stick-slip loop would amplify that round-off into a different day).
        """
        x = (t - self.start) / self.h
        k = round(x)
        return self.start + k * self.h if abs(x - k) < GRID_SNAP else t

    def step(
        self,
        t: float,
        dt: float,
        u_cmd: float,
        tau_ext: float = 0.0,
        bio_scale: float = 1.0,
        dni_in: float = 0.0,
    ) -> None:
        """Advance from t to t + dt with held inputs; substeps on the grid start + k*h,
        a communication point between grid points ending (and starting) a shorter one."""
        if abs(t - self.t) > GRID_EPS * max(1.0, abs(t)):
            raise ValueError(f"step from {t} but plant is at {self.t}")
        self.u_cmd, self.tau_ext, self.bio_scale, self.dni_in = u_cmd, tau_ext, bio_scale, dni_in
        t_end = self.snap(t + dt)
        h = self.h
        while self.t < t_end:
            k = math.floor((self.t - self.start) / h + GRID_SNAP)
            step_end = min(self.start + (k + 1) * h, t_end)
            self.substep(step_end - self.t)
            self.t = step_end
        self.t = t_end

    # ---- outputs
    def outputs(self) -> dict[str, float]:
        """The FMU outputs at the current time (INTERFACE.md names)."""
        t = self.t
        zen, az, alt, dni, xi, beam, i_eff = self.irradiance(t, self.beta)
        p_bio = self.bio_scale * self.bio_gain * steele(i_eff, self.i_sat)
        if self.tracker:
            drive = self.drive_enabled(self.u_cmd)
            tau_drive = self.k_v * (self.u_cmd - self.omega) if drive else 0.0
            p_drive = max(0.0, tau_drive * self.omega * DEG) / self.eta
        else:
            p_drive = 0.0
        s = linkage_displacement(
            self.beta, self.p["linkage.L"], self.p["linkage.e"], self.p["linkage.beta_offset"]
        )
        return {
            "beta": self.beta,
            "omega": self.omega,
            "s_actuator": s,
            "at_limit": self.tracker and (self.beta >= self.beta_max or self.beta <= self.beta_min),
            "sun_zenith": zen,
            "sun_azimuth": az,
            "sun_altitude": alt,
            "dni": dni,
            "xi": xi,
            "I_av": beam + noise_value(self.p, t),
            "I_eff": i_eff,
            "f_bio": steele(i_eff, self.i_sat),
            "P_bio": p_bio,
            "P_drive": p_drive,
            "P_standby": self.p_standby,
            "P_net": p_bio - p_drive - self.p_standby,
            "E_bio": self.E_bio,
            "E_drive": self.E_drive,
            "E_standby": self.E_standby,
            "E_net": self.E_bio - self.E_drive - self.E_standby,
            "t_over": self.t_over,
            "t_moving": self.t_moving,
            "H_over": self.H_over,
            "t_over_band": self.t_over_band,
        }


# --------------------------------------------------------------------------- controller (section 8)


class Controller:
    """Dual-mode controller sampled at start + k*Ts (MODEL.md section 8)."""

    def __init__(self, params: dict | None = None, start: float = START):
        self.p = {**CONTROLLER_DEFAULTS, **(params or {})}
        self.start = start
        self.t = start
        self.k_next = 0  # index of the next sample
        self.I_f = 0.0
        self.mode = 1
        self.switches = 0
        self.integral = 0.0
        self.beta_prev = 0.0
        self.u = 0.0
        self.beta_ref = 0.0
        self.error = 0.0
        self.first = True

    def sample(self, i_av: float, beta: float, zenith: float) -> None:
        """One controller sample, steps 2-7 of section 8."""
        p = self.p
        ts = p["Ts"]
        # 2. filter
        if self.first:
            self.I_f = i_av
            self.beta_prev = beta
        else:
            a = math.exp(-ts / p["tau_f"])
            self.I_f = a * self.I_f + (1.0 - a) * i_av
        self.first = False
        # 3. mode with hysteresis
        i_sat, d_i = p["I_sat"], p["dI_hys"]
        if int(p["strategy"]) == DUAL_MODE:
            if self.mode == 1 and self.I_f > i_sat + d_i:
                self.mode, self.switches = 2, self.switches + 1
            elif self.mode == 2 and self.I_f < i_sat - d_i:
                self.mode, self.switches = 1, self.switches + 1
        # 4. target tilt
        beta_ref = zenith
        if self.mode == 2 and self.I_f > i_sat:
            beta_ref = zenith - math.acos(i_sat / self.I_f) * RAD
        beta_ref = min(p["beta_max"], max(p["beta_min"], beta_ref))
        # 5. PID, derivative on measurement, conditional anti-windup
        e = beta_ref - beta
        integral = self.integral + e * ts
        u = p["K_p"] * e + p["K_i"] * integral - p["K_d"] * (beta - self.beta_prev) / ts
        if not (abs(u) > p["omega_max"] and sgn(e) == sgn(u)):
            self.integral = integral
        u = min(p["omega_max"], max(-p["omega_max"], u))
        # 6. rigid dead zone
        hw = p["beta_hw"]
        if beta + u * ts > hw:
            u = (hw - beta) / ts
        elif beta + u * ts < -hw:
            u = (-hw - beta) / ts
        # 7. outputs
        self.beta_prev = beta
        self.u, self.beta_ref, self.error = u, beta_ref, e

    def step(self, t: float, dt: float, i_av: float, beta: float, zenith: float) -> None:
        """Advance from t to t + dt; sample at every start + k*Ts in [t, t + dt)."""
        ts = self.p["Ts"]
        t_end = t + dt
        tol = GRID_EPS * max(1.0, abs(t_end))
        while self.start + self.k_next * ts < t_end - tol:
            self.sample(i_av, beta, zenith)
            self.k_next += 1
        self.t = t_end

    def outputs(self) -> dict[str, float]:
        return {
            "u_cmd": self.u,
            "mode": self.mode,
            "beta_ref": self.beta_ref,
            "I_filt": self.I_f,
            "switches": self.switches,
            "error": self.error,
        }


# --------------------------------------------------------------------------- co-simulation

PLANT_RECORD = PLANT_OUTPUTS
CONTROLLER_RECORD = CONTROLLER_OUTPUTS


def simulate(
    config: str = "dual",
    plant: dict | None = None,
    controller: dict | None = None,
    start: float = START,
    stop: float = STOP,
    comm_step: float = 1.0,
    plant_step: float | None = None,
    record: bool = True,
) -> Result:
    """Co-simulate one configuration ("A", "B" or "dual") from start to stop.

    Gauss-Seidel at every communication point: controller inputs from the plant's
    outputs, controller step, plant input from the controller, plant step.  The plant
    may be stepped with a smaller ``plant_step`` inside each communication step.
    The controller's beta_min/beta_max default to the plant's linkage limits.
    """
    plant_cfg, ctrl_cfg = CONFIGS[config]
    pl = Plant({**(plant or {}), **plant_cfg}, start)
    ctrl = None
    if ctrl_cfg is not None:
        limits = {"beta_min": pl.beta_min, "beta_max": pl.beta_max}
        ctrl = Controller({**limits, **(controller or {}), **ctrl_cfg}, start)
    n_steps = int(round((stop - start) / comm_step))
    n_sub = 1 if plant_step is None else int(round(comm_step / plant_step))
    names = PLANT_RECORD + (CONTROLLER_RECORD if ctrl else ())
    traj = {k: np.empty(n_steps + 1) for k in ("time",) + names}
    i_eff_peak = p_drive_peak = mode2 = 0.0

    def rec(i: int, t: float, po: dict, co: dict | None) -> None:
        traj["time"][i] = t
        for k in PLANT_RECORD:
            traj[k][i] = po[k]
        if co:
            for k in CONTROLLER_RECORD:
                traj[k][i] = co[k]

    po = pl.outputs()
    co = None
    for i in range(n_steps):
        t = start + i * comm_step
        u = 0.0
        if ctrl is not None:
            ctrl.step(t, comm_step, po["I_av"], po["beta"], po["sun_zenith"])
            co = ctrl.outputs()
            u = co["u_cmd"]
            if co["mode"] == 2:
                mode2 += comm_step
        if record:
            rec(i, t, po, co)
        i_eff_peak = max(i_eff_peak, po["I_eff"])
        for j in range(n_sub):
            ts = t + j * comm_step / n_sub
            pl.step(ts, comm_step / n_sub, u)
        pl.t = start + (i + 1) * comm_step
        po = pl.outputs()
        p_drive_peak = max(p_drive_peak, po["P_drive"])
    i_eff_peak = max(i_eff_peak, po["I_eff"])
    if record:
        rec(n_steps, stop, po, co)
    else:
        traj = {}
    return Result(
        config=config,
        E_bio=pl.E_bio,
        E_drive=pl.E_drive,
        E_standby=pl.E_standby,
        E_net=po["E_net"],
        t_over=pl.t_over,
        t_moving=pl.t_moving,
        t_over_band=pl.t_over_band,
        H_over=pl.H_over,
        switches=ctrl.switches if ctrl else 0,
        mode2_time=mode2,
        I_eff_peak=i_eff_peak,
        P_drive_peak=p_drive_peak,
        run_length=stop - start,
        limits=(pl.beta_min, pl.beta_max),
        traj=traj,
    )


def design_day(
    plant: dict | None = None, controller: dict | None = None, **kw
) -> dict[str, Result]:
    """All three configurations on the design day."""
    return {c: simulate(c, plant, controller, **kw) for c in CONFIGS}


if __name__ == "__main__":  # quick look: python -m experiments.reference.model [--stiction 1|2]
    import argparse
    import time as _time

    ap = argparse.ArgumentParser(description="The reference model's nominal design day.")
    ap.add_argument(
        "--stiction",
        type=int,
        default=PLANT_DEFAULTS["mech.stiction"],
        choices=(CAPTURE, EVENT_LOCATED),
        help="mech.stiction (MODEL.md section 6)",
    )
    args = ap.parse_args()
    t0 = _time.perf_counter()
    res = design_day({"mech.stiction": args.stiction}, record=False)
    for name, r in res.items():
        print(
            f"{name:5s} E_net={r.E_net / 1e3:9.2f} kJ  E_bio={r.E_bio / 1e3:8.2f}  "
            f"E_drive={r.E_drive / 1e3:7.3f}"
            f"  E_sb={r.E_standby / 1e3:6.2f}  t_over={r.t_over / 3600:5.3f} h"
            f"  t_over_band={r.t_over_band / 3600:5.3f} h  H_over={r.H_over / 1e3:7.1f} kJ/m2"
            f"  sw={r.switches}  mode2={r.mode2_time / 3600:5.3f} h  peak={r.I_eff_peak:6.1f}"
            f"  t_mov={r.t_moving:7.1f} s  Pdrive_pk={r.P_drive_peak:5.2f} W"
        )
    a, b, d = res["A"].E_net, res["B"].E_net, res["dual"].E_net
    print(
        f"gain vs A {100 * (d / a - 1):+.2f} %  vs B {100 * (d / b - 1):+.2f} %  "
        f"({_time.perf_counter() - t0:.1f} s)"
    )
