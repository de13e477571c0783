"""results/summary/findings.md: the findings blocks the README quotes, from the result NetCDFs."""

import json
from pathlib import Path

import xarray as xr

from sloshride import runlog
from sloshride.stages import extraction, findings


def main(inputs, output: str, *, dataset: str, provenance: str, sources: list[str], scenarios: list[str],
         method: str, thresholds: dict, road_source: str, roads: dict, track_width: float,
         coupled_sources: list[str] | None, agreement_roll_rms: float | None, agreement_peak_ltr: float | None,
         coupled_tolerance: float | None, rollover_fills: list[float], equivalent_tolerance: float,
         section_datasets: list[str]) -> None:
    text = findings.findings_markdown(
        dataset=dataset, provenance=provenance,
        halfcar={s: xr.open_dataset(p) for s, p in zip(sources, inputs.halfcar, strict=True)},
        params=xr.open_dataset(inputs.parameters), theory=xr.open_dataset(inputs.theory), method=method,
        equivalent=xr.open_dataset(inputs.equivalent),
        bench=xr.open_dataset(inputs.bench[0]) if inputs.bench else None, settings=thresholds,
        drains={s: xr.open_dataset(p) for s, p in zip(scenarios, inputs.drains, strict=True)},
        moments=xr.open_dataset(inputs.moments),
        table3=extraction.paper_table(inputs.table3[0]) if inputs.table3 else None,
        table4=_optional(inputs.table4), road_source=road_source,
        road_histories=xr.open_dataset(inputs.road_histories), roads=roads, track_width=track_width,
        coupled=xr.open_dataset(inputs.coupled[0]) if inputs.coupled else None,
        coupled_settings={"sources": coupled_sources, "agreement_roll_rms": agreement_roll_rms,
                          "agreement_peak_ltr": agreement_peak_ltr, "tolerance": coupled_tolerance},
        resolution=json.loads(Path(inputs.resolution[0]).read_text()) if inputs.resolution else None,
        rollover={s: xr.open_dataset(p) for s, p in zip(sources, inputs.rollover, strict=True)},
        rollover_fills=rollover_fills, equivalent_tolerance=equivalent_tolerance,
        expected=_optional(inputs.expected), ensemble=_optional(inputs.ensemble),
        shapes=xr.open_dataset(inputs.shapes), rollover_cfd=_optional(inputs.rollover_cfd),
        section_validation={n: (xr.open_dataset(p), _optional([b for b in inputs.section_bench
                                                               if Path(b).name == f"bench_{n}.nc"]))
                            for n, p in zip(section_datasets, inputs.section_validation, strict=True)})
    Path(output).write_text(text)


def _optional(paths) -> xr.Dataset | None:
    """The one file of an input that may be absent (no ISO 8608 road configured, a non-circular tank)."""
    paths = [paths] if isinstance(paths, str) else list(paths)
    return xr.open_dataset(paths[0]) if paths else None


if __name__ == "__main__":
    runlog.configure(snakemake.log[0])  # noqa: F821
    main(snakemake.input, snakemake.output[0], **snakemake.params)  # noqa: F821
