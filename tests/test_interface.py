"""The NumPy reference model keeps its own constants (it is an independent implementation);
here they are compared with what the FMUs declare, so that a changed default fails a test
instead of leaving two models that silently disagree.

Every reference parameter with an FMU counterpart must have the same default; the name
mapping is written out below.  Parameters that exist on one side only are listed as known
exceptions, and the lists must be exactly what is missing: adding a parameter to one side
fails here until the other side has it too or it is listed.  (The controller's inputs
have no reference counterpart: the reference controller is handed its inputs at every
sample.)
"""

from __future__ import annotations

import pytest

from experiments import common
from experiments.engine import interface
from experiments.engine.master import Options, instance
from experiments.reference import make_reference, model as reference

#: Reference parameter -> plant variable.
PLANT_MAP = {
    "site.latitude": "site.latitude",
    "site.longitude": "site.longitude",
    "site.utc_offset": "site.utc_offset",
    "site.day_of_year": "site.day_of_year",
    "sky.source": "sky.source",
    "sky.I_peak": "sky.I_peak",
    "sky.I_sc": "sky.I_sc",
    "array.D": "array.D",
    "array.P": "array.P",
    "array.area": "array.area",
    "linkage.L": "linkage.L",
    "linkage.stroke": "linkage.stroke",
    "linkage.e": "linkage.e",
    "linkage.beta_offset": "linkage.beta_offset",
    "linkage.beta_hw": "linkage.beta_hw",
    "mount.type": "mount.type",
    "mount.fixed_tilt": "mount.fixed_tilt",
    "mount.fixed_azimuth": "mount.fixed_azimuth",
    "bio.I_sat": "bio.I_sat",
    "bio.P_max": "bio.P_max",
    "bio.exposure_band": "bio.exposure_band",
    "mech.J": "mech.J",
    "mech.K_v": "mech.K_v",
    "mech.tau_s": "mech.tau_s",
    "mech.tau_c": "mech.tau_c",
    "mech.omega_s": "mech.omega_s",
    "mech.b": "mech.b",
    "mech.eta_drive": "mech.eta_drive",
    "mech.P_standby": "mech.P_standby",
    "mech.h": "mech.h",
    "mech.start_aligned": "mech.start_aligned",
    "mech.beta_start": "mech.beta_start",
    "mech.stiction": "mech.stiction",
    "sensor.noise_sigma": "sensor.noise_sigma",
    "sensor.noise_seed": "sensor.noise_seed",
    "sensor.noise_start": "sensor.noise_start",
    "sensor.noise_stop": "sensor.noise_stop",
    "sensor.noise_period": "sensor.noise_period",
}
#: Reference parameter -> controller variable.
CONTROLLER_MAP = {
    "strategy": "strategy",
    "I_sat": "I_sat",
    "dI_hys": "dI_hys",
    "K_p": "K_p",
    "K_i": "K_i",
    "K_d": "K_d",
    "Ts": "Ts",
    "tau_f": "tau_f",
    "omega_max": "omega_max",
    "beta_min": "beta_min",
    "beta_max": "beta_max",
    "beta_hw": "beta_hw",
}
#: Reference plant input (held by reference.Plant between steps) -> plant input.
INPUT_MAP = {"u_cmd": "u_cmd", "dni_in": "dni_in", "tau_ext": "tau_ext", "bio_scale": "bio_scale"}

#: Known exceptions: parameters (and plant inputs) on one side only, name -> why.
ONLY_IN_REFERENCE: dict[str, dict[str, str]] = {"plant": {}, "controller": {}, "inputs": {}}
ONLY_IN_FMU: dict[str, dict[str, str]] = {
    "plant": {
        "sky.diffuse_factor": "diffuse light is not in the reference model",
        "array.glass_transmittance": "not in the reference model; its default 1 is no loss",
        "bio.eta_ext": "not in the reference model; its default 1 is the paper's numbers",
        "mech.standby_mode": "not in the reference model; its default 1 is the paper's "
        "standby over the whole run",
        "mech.P_sleep": "only used by mech.standby_mode = 3, which the reference model lacks",
        "mech.sleep_delay": "only used by mech.standby_mode = 3, which the reference model lacks",
    },
    "controller": {"deadband": "not in the reference model; its default 0 is the paper's PID"},
    "inputs": {
        "dhi_in": "diffuse light (MODEL.md section 3) is not in the reference model; "
        "at its default 0 the FMU's equations are the reference's"
    },
}

#: The reference model's choice values (experiments/common.py) -> (FMU, parameter, item).
REFERENCE_CHOICES = {
    "TRACKER": ("plant", "mount.type", "tracker"),
    "FIXED": ("plant", "mount.type", "fixed"),
    "CLEAR_SKY": ("plant", "sky.source", "clear_sky"),
    "EXTERNAL": ("plant", "sky.source", "input"),
    "DUAL_MODE": ("controller", "strategy", "dual_mode"),
    "TRACKING": ("controller", "strategy", "tracking"),
}


#: The reference model's stick-slip rules (experiments/reference/model.py) -> mech.stiction item.
REFERENCE_STICTION = {"CAPTURE": "capture", "EVENT_LOCATED": "event_located"}


def reference_inputs() -> dict:
    """The plant inputs as a fresh reference plant holds them."""
    plant = reference.Plant()
    return {"u_cmd": plant.u_cmd, **make_reference.INPUT_DEFAULTS}


def same(a, b) -> bool:
    """Equal values of the same kind (a Boolean is not the number 1)."""
    return isinstance(a, bool) == isinstance(b, bool) and a == b


@pytest.mark.parametrize(
    "fmu, ref_values, mapping, causality",
    [
        ("plant", reference.PLANT_DEFAULTS, PLANT_MAP, "parameter"),
        ("controller", reference.CONTROLLER_DEFAULTS, CONTROLLER_MAP, "parameter"),
        ("inputs", None, INPUT_MAP, "input"),
    ],
)
def test_reference_defaults_are_the_fmus(
    plant_fmu, controller_fmu, fmu, ref_values, mapping, causality
):
    ref_values = reference_inputs() if ref_values is None else ref_values
    declared = interface.of("plant" if fmu == "inputs" else fmu).defaults(causality)
    # The map names only what exists; what it leaves out on either side is exactly the
    # listed exceptions.
    assert set(mapping) <= set(ref_values), set(mapping) - set(ref_values)
    assert set(mapping.values()) <= set(declared), set(mapping.values()) - set(declared)
    only_ref, only_fmu = set(ref_values) - set(mapping), set(declared) - set(mapping.values())
    assert only_ref == set(ONLY_IN_REFERENCE[fmu]), f"only in the reference: {sorted(only_ref)}"
    assert only_fmu == set(ONLY_IN_FMU[fmu]), f"only in the FMU: {sorted(only_fmu)}"
    differ = {
        k: (ref_values[k], declared[v])
        for k, v in mapping.items()
        if not same(ref_values[k], declared[v])
    }
    assert not differ, f"reference vs FMU default: {differ}"


def test_reference_choice_values_are_the_fmus(plant_fmu, controller_fmu):
    for constant, (fmu, name, item) in REFERENCE_CHOICES.items():
        assert getattr(common, constant) == interface.choice(fmu, name, item), constant
    for constant, item in REFERENCE_STICTION.items():
        assert getattr(reference, constant) == interface.choice("plant", "mech.stiction", item), (
            constant
        )
    assert set(REFERENCE_STICTION.values()) == set(interface.choices("plant", "mech.stiction"))
    # The reference's configurations are the master's, value for value (the paper's
    # three: strategy 3 is beyond the paper and not in the reference model).
    assert set(common.CONFIGS) == set(common.PAPER_CONFIGS)
    for config, (plant, ctrl) in common.CONFIGURATIONS.items():
        if config not in common.PAPER_CONFIGS:
            continue
        ref_plant, ref_ctrl = common.CONFIGS[config]
        assert ref_plant == {k: interface.choice("plant", k, v) for k, v in plant.items()}
        assert ref_ctrl == (
            None
            if ctrl is None
            else {k: interface.choice("controller", k, v) for k, v in ctrl.items()}
        )


def test_reference_design_day_is_the_default_experiment(plant_fmu, controller_fmu):
    for fmu in ("plant", "controller"):
        start, stop, _ = interface.experiment(fmu)
        assert (common.START, common.STOP) == (start, stop), fmu


def test_the_two_fmus_defaults_agree(fmu_files):
    """Where the controller repeats a plant parameter, the defaults match: the setpoint,
    the hardware limit, and the target clamp is the plant's default linkage range (to
    the three decimals the controller declares)."""
    assert interface.default("controller", "I_sat") == interface.default("plant", "bio.I_sat")
    assert interface.default("controller", "beta_hw") == interface.default(
        "plant", "linkage.beta_hw"
    )
    with instance(fmu_files.plant, "limits", {}, Options()) as plant:
        pf = fmu_files.plant
        lo, hi = plant.getReal([pf.vr("linkage.beta_min"), pf.vr("linkage.beta_max")])
    assert interface.default("controller", "beta_min") == pytest.approx(lo, abs=5e-4)
    assert interface.default("controller", "beta_max") == pytest.approx(hi, abs=5e-4)
    # The reference computes the same range from its own constants.
    assert reference.linkage_limits(reference.PLANT_DEFAULTS) == pytest.approx((lo, hi), abs=1e-9)
