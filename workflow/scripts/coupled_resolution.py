"""Mesh/scale check of the coupled reference (sloshride.stages.coupled_resolution); needs OpenFOAM."""

import json
import logging

import numpy as np
import xarray as xr

from sloshride import GRAVITY, runlog
from sloshride.cfd.case import settings_from_config
from sloshride.coupling.fluids import OpenFOAMFluid
from sloshride.stages import coupled_study as cs
from sloshride.stages.coupled_resolution import run_check, variants_for
from sloshride.tank import Tank
from sloshride.vehicle.halfcar import VehicleParameters

log = logging.getLogger(__name__)


def main(cases: list[str], parameters: str, output: str, *, p: dict) -> None:
    tank, vehicle = Tank(**p["tank"]), VehicleParameters.from_config(p["vehicle"])
    base = settings_from_config(dict(p["settings"]))
    rows = []
    for name, path in zip(p["names"], cases):
        case = xr.load_dataset(path)
        fill = float(case.attrs["fill"])
        liquid = cs.case_liquid(xr.open_dataset(parameters), tank=tank, fill=fill, method=p["source"]["method"],
                                allow_flagged=p["source"]["allow_flagged"], source=p["motion_source"])

        def fluid_for(variant, settings, name=name, fill=fill):
            return OpenFOAMFluid(tank_radius=tank.radius, tank_length=tank.length, density=tank.density, fill=fill,
                                 settings=settings, work_dir=f"{p['work_dir']}/{name}/{variant}", case=name,
                                 max_roll_angle=p["max_roll_angle"],
                                 run_options={"foam_bashrc": p["foam_bashrc"], "niceness": p["niceness"]})

        period = 2 * np.pi / np.sqrt(liquid.stiffness / liquid.sloshing_mass)
        case.attrs["case"] = name
        new = run_check(case, fluid_for, base, variants_for(p["resolution"], name), vehicle, liquid, dt=p["dt"],
                        g=GRAVITY, period=period)
        for row in new:
            log.info("%s", row)
        rows += new
    with open(output, "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(list(snakemake.input.cases), snakemake.input.parameters, snakemake.output[0],  # noqa: F821
         p=dict(snakemake.params))  # noqa: F821
