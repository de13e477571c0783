"""One draining pass: results/drain/<scenario>.nc (histories, window and frozen-fill indicators) and its figure."""

import numpy as np
import xarray as xr

from sloshride import results, runlog
from sloshride.plotting import drain as plots
from sloshride.stages import drain, ride
from sloshride.tank import Tank
from sloshride.vehicle import halfcar

#: The drain and halfcar config keys this stage reads (rule simulate_drain passes each as its own param).
DRAIN_SETTINGS = ("window", "segment", "output_dt")
HALFCAR_SETTINGS = ("vehicle", "dt", "hold", "gravity_roll_stiffness", "fixed_liquid_inertia", "tyre_contact")


def main(parameters: str, output: str, figure: str, *, name: str, scenario: dict, road: dict, source: dict,
         source_name: str, settings: dict, halfcar_settings: dict, tank: dict) -> None:
    tank_ = Tank(**tank)
    params = xr.open_dataset(parameters)
    known = params.fill.values
    final = scenario.get("final_fill", known.min())
    covered = known[(known >= final - 1e-9) & (known <= scenario["initial_fill"] + 1e-9)]
    ride.select_parameters(params, method=source["method"],
                           fills=np.unique([final, *covered, scenario["initial_fill"]]),
                           tank=tank_, allow_flagged=source["allow_flagged"], source=source_name)
    out = drain.run_scenario(
        params, method=source["method"], scenario=scenario, road_spec=road, road_name=scenario["road"], tank=tank_,
        vehicle=halfcar.VehicleParameters.from_config(halfcar_settings["vehicle"]), dt=halfcar_settings["dt"],
        window=settings["window"], segment=settings["segment"], output_dt=settings["output_dt"],
        hold=halfcar_settings["hold"], gravity_roll_stiffness=halfcar_settings["gravity_roll_stiffness"],
        tyre_contact=halfcar_settings["tyre_contact"], fixed_liquid_inertia=halfcar_settings["fixed_liquid_inertia"])
    out.attrs.update(results.provenance(dataset=source_name, stage="drain", settings={"scenario": scenario, **settings,
                                                                                   **halfcar_settings},
                                        dataset_config={"provenance": params.attrs.get("data_provenance", "?"),
                                                        "description": params.attrs.get("data_description", "")}))
    out.attrs["scenario"] = name
    results.write_netcdf(out, output)
    windows = out[["window_fill"] + [f"window_{k}" for k in drain.WINDOW_METRICS]]
    w = xr.Dataset({k: windows[f"window_{k}"] for k in drain.WINDOW_METRICS}).assign(fill=windows.window_fill)
    f = xr.Dataset({k: out[f"frozen_{k}"] for k in drain.WINDOW_METRICS}).assign(fill=windows.window_fill)
    title = (f"Draining pass {name}: {scenario['initial_fill']:.2f} -> {float(out.fill[-1]):.2f} fill at "
             f"{scenario['flow_rate']:g} L/min in {out.attrs['duration_s']:.0f} s on {scenario['road']} - "
             f"parameters: {source_name} ({source['method']})")
    plots.drain_vs_frozen(w, f, title=title).savefig(figure, dpi=110)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input.parameters, snakemake.output.result, snakemake.output.figure,  # noqa: F821
         name=snakemake.wildcards.scenario, scenario=snakemake.params.scenario, road=snakemake.params.road,  # noqa: F821
         source=snakemake.params.source, source_name=snakemake.params.source_name,  # noqa: F821
         settings={k: getattr(snakemake.params, k) for k in DRAIN_SETTINGS},  # noqa: F821
         halfcar_settings={k: getattr(snakemake.params, k) for k in HALFCAR_SETTINGS},  # noqa: F821
         tank=snakemake.params.tank)  # noqa: F821
