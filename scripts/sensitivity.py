"""How much the ABS stops move when one fitted value moves by 0.1 % or 1 % (a developer tool).

Prints, per value, the asphalt/slippery stopping distances (m) of the paper's Table 4 stop of
the controller it belongs to (its own rider input, noise seed 1), at factors 0.99, 0.999, 1,
1.001 and 1.01.
Usage: python scripts/sensitivity.py
"""

from __future__ import annotations

from motoabs_ros.config import load_param_file
from motoabs_ros.ecu.ecu import ECU_NODE, ecu_config_from_params
from motoabs_ros.model.plant import PLANT_NODE, plant_config_from_params
from motoabs_ros.sim.closedloop import run_stop

FACTORS = (0.99, 0.999, 1.0, 1.001, 1.01)
#: value -> (lives in the plant file, controller whose stops it moves)
VALUES = {
    "smc_pwm.lambda_s": (False, "smc_pwm"),
    "smc_pwm.boundary": (False, "smc_pwm"),
    "p1r4.k1_mps2": (False, "p1r4"),
    "p1r4.release_duty": (False, "p1r4"),
    "p1r4.apply_duty": (False, "p1r4"),
    "ecu.accel_filter_s": (False, "p1r4"),
    "tyre.asphalt.mu_max": (True, "smc_pwm"),
    "tyre.slippery.mu_max": (True, "smc_pwm"),
    "modulator.cam_no_load_speed_radps": (True, "smc_pwm"),
    "lift.hold_decel_mps2": (False, "smc_pwm"),
}


def main() -> None:
    plant_flat = load_param_file("config/plant.yaml", PLANT_NODE)
    ecu_flat = load_param_file("config/ecu.yaml", ECU_NODE)
    print(f"{'value':36s} " + "  ".join(f"x{f:<10g}" for f in FACTORS))
    for name, (in_plant, controller) in VALUES.items():
        cells = []
        for f in FACTORS:
            fp, fe = dict(plant_flat), dict(ecu_flat)
            (fp if in_plant else fe)[name] *= f
            pc, ec = plant_config_from_params(fp), ecu_config_from_params(fe)
            d = [
                run_stop(
                    pc.with_scenario(
                        surface=s, v0_kmh=v, lever=f"t4_{s}_{v:.0f}_{controller}_moderate"
                    ),
                    ec.make(controller),
                    record=False,
                ).distance_m
                for s, v in (("asphalt", 65.0), ("slippery", 45.0))
            ]
            cells.append(f"{d[0]:5.2f}/{d[1]:5.2f}")
        print(f"{name + ' (' + controller + ')':36s} " + "  ".join(cells))


if __name__ == "__main__":
    main()
