"""Gather the batches of a ride sweep into results/sweep/<name>.nc over (fill, road_class, speed, seed, slosh)."""

import json
import logging

import xarray as xr

from sloshride import results, runlog
from sloshride.stages import sweep
from sloshride.tank import Tank

log = logging.getLogger(__name__)

#: The halfcar config keys this stage reads (the rule passes each as its own param).
SETTINGS = ("vehicle", "hold", "gravity_roll_stiffness", "fixed_liquid_inertia", "settle_band")


def main(batches: list[str], parameters: list[str], output: str, *, name: str, spec: dict, sources: dict,
         settings: dict, tank: dict) -> None:
    tank_ = Tank(**tank)
    p = sweep.select_sources(parameters, spec, sources=sources, tank=tank_)
    attrs = dict(next(iter(p.values())).attrs)  # provenance of the first source
    used = ", ".join(f"{src} ({entry['method']})" for src, entry in sources.items())
    attrs.update(title=f"sloshride sweep {name}: parameter source {used}", stage="sweep", sweep=name,
                 parameter_source=used,
                 source_provenance=json.dumps({src: dict(ds.attrs) for src, ds in p.items()}, sort_keys=True,
                                              default=str),
                 settings=json.dumps({"sweep": spec, "halfcar": settings}, sort_keys=True, default=str))
    ds = sweep.gather([xr.open_dataset(b) for b in batches], spec, params=p, tank=tank_, attrs=attrs)
    log.info("sweep %s: %d scenarios from %d batches", name, ds.attrs["n_scenarios"], len(batches))
    results.write_netcdf(ds, output)


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(list(snakemake.input.batches), list(snakemake.input.parameters), snakemake.output[0],  # noqa: F821
         name=snakemake.wildcards.name, spec=snakemake.params.spec, sources=snakemake.params.sources,  # noqa: F821
         settings={k: getattr(snakemake.params, k) for k in SETTINGS}, tank=snakemake.params.tank)  # noqa: F821
