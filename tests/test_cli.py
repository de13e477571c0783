"""`sloshride inspect`: the report on each file, and a snippet that config validation accepts."""

import copy
from pathlib import Path

import pytest
import yaml

from sloshride import cli, config, config_checks, section

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = config.load_schema()


def _snippet(report: str) -> dict:
    return yaml.safe_load(report[report.index("datasets:"):])["datasets"]


def _valid(snippet: dict) -> None:
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg["datasets"].update(copy.deepcopy(snippet))
    config_checks.validate(cfg, SCHEMA)


def test_inspect_shipped_openfoam_file(capsys):
    assert cli.main(["inspect", "--name", "mine", str(ROOT / "data/raw/openfoam/step/fill_0.500.dat")]) == 0
    out = capsys.readouterr().out
    assert "format: openfoam (esi-grouped), holds moments" in out and "1517 rows" in out
    assert "CofR (centre of moments in the header): none" in out
    snippet = _snippet(out)
    assert snippet["mine"]["moments"].endswith("data/raw/openfoam/{excitation}/fill_{fill}.dat")
    assert snippet["mine"]["moment_column"] == "moment_total_x" and snippet["mine"]["resample_dt"] == 0.002
    _valid(snippet)


def test_inspect_runs_cofr_and_xy_series(tmp_path, capsys):
    dat = tmp_path / "moment.dat"
    dat.write_text("# Moment\n# CofR : (0 0 0.3)\n#\n# Time\ttotal_x\ttotal_y\ttotal_z\n"
                   + "".join(f"{t}\t{t}\t0\t0\n" for t in (0.01, 0.02, 0.03, 0.01, 0.02)))
    xy = tmp_path / "m.xy"
    xy.write_text('(title "m")\n(labels "Flow Time" "moment")\n((xy/key/label "a")\n0.1 1\n0.2 2\n)\n'
                  '((xy/key/label "b")\n0.1 3\n0.2 4\n)\n')
    assert cli.main(["inspect", str(dat), str(xy)]) == 0
    out = capsys.readouterr().out
    assert "several runs appended" in out and "runs: 2 (the snippet keeps run = 'last')" in out
    assert "CofR (centre of moments in the header): (0.0, 0.0, 0.3)" in out
    assert "Fluent XY file with 2 series: a, b" in out
    first = _snippet(out.split("== ")[1])
    assert first["mydata"]["run"] == "last" and first["mydata"]["moment_about"] == "bottom_centre"
    assert "# copy " in out  # no {fill}/{excitation} in the path: the snippet says where to put the files
    _valid(first)
    series_b = _snippet(out.split("== ")[-1])
    assert series_b["mydata"]["series"] == "b" and series_b["mydata"]["format"] == "fluent-xy"
    _valid(series_b)


def test_inspect_unreadable_file(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("time,moment\n0,1\n1,x\n")
    assert cli.main(["inspect", str(bad)]) == 1
    out = capsys.readouterr().out
    assert "cannot read: " in out and "bad.csv, line 3: cannot read numbers" in out


@pytest.mark.parametrize("argv", [["inspect"], ["nope"]])
def test_usage_errors(argv):
    with pytest.raises(SystemExit):
        cli.main(argv)


def test_inspect_postprocessing_directory(tmp_path, capsys, monkeypatch):
    head = "# Moment\n# CofR : (0 0 0.3)\n#\n# Time\ttotal_x\ttotal_y\ttotal_z\n"
    root = tmp_path / "harmonic" / "fill_0.400" / "postProcessing" / "forces"
    for start, rows in (("0", "0.01\t1\t0\t0\n0.02\t2\t0\t0\n0.03\t3\t0\t0\n"),
                        ("0.02", "0.02\t20\t0\t0\n0.03\t30\t0\t0\n")):
        (root / start).mkdir(parents=True)
        (root / start / "moment.dat").write_text(head + rows)
    monkeypatch.chdir(tmp_path)
    assert cli.main(["inspect", "harmonic/fill_0.400/postProcessing/forces"]) == 0
    out = capsys.readouterr().out
    assert "files joined: 2" in out and "replaces 2 row(s) (t = 0.02-0.03 s)" in out
    snippet = _snippet(out)
    assert snippet["mydata"]["moments"] == "{excitation}/fill_{fill}/postProcessing/forces"
    assert snippet["mydata"]["excitations"] == ["harmonic"]
    _valid(snippet)


@pytest.mark.parametrize("block", ["halfcar.vehicle", "halfcar", "validation.bench"])
def test_defaults_prints_yaml_that_parses_and_validates(block, capsys):
    assert cli.main(["defaults", block]) == 0
    printed = yaml.safe_load(capsys.readouterr().out)
    raw = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())  # read apart from sloshride
    node = raw
    for part in block.split("."):
        node = node["properties"][part]
    scalars = {k: v["default"] for k, v in node["properties"].items() if "default" in v and v["default"] != {}}
    assert {k: v for k, v in printed.items() if not isinstance(v, dict)} == scalars
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    *parents, last = block.split(".")
    target = cfg
    for part in parents:
        target = target.setdefault(part, {})
    target[last] = {**target.get(last, {}), **printed}
    config_checks.validate(cfg, SCHEMA)


def test_defaults_of_the_vehicle_are_the_table7_values(capsys):
    assert cli.main(["defaults", "halfcar.vehicle"]) == 0
    out = capsys.readouterr().out
    assert "sprung_mass: 103.7  # half-car sprung mass m_b, kg (Table 7)" in out
    assert yaml.safe_load(out)["track_width"] == 0.75


def test_defaults_of_an_unknown_block_fail_with_the_known_keys(capsys):
    assert cli.main(["defaults", "halfcar.vehicel"]) == 2
    assert "no config block 'vehicel' in halfcar; known: sources" in capsys.readouterr().err


def test_check_passes_the_shipped_config_and_names_each_bad_key(tmp_path, capsys):
    assert cli.main(["check", str(ROOT / "config.yaml")]) == 0
    assert capsys.readouterr().out == f"{ROOT / 'config.yaml'}: valid\n"
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg["fills"][0], cfg["dataset"] = 1.2, "nope"
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(cfg))
    assert cli.main(["check", str(bad)]) == 1
    assert capsys.readouterr().err.splitlines() == [f"{bad}: fills[0] = 1.2: 1.2 is greater than or equal to the "
                                                    "maximum of 1. Allowed: fill level as a fraction, liquid depth / "
                                                    "tank height (a circular tank's diameter), strictly between 0 "
                                                    "and 1"]
    cfg["fills"][0] = 0.1  # schema clean: the checks across keys run
    bad.write_text(yaml.safe_dump(cfg))
    assert cli.main(["check", str(bad)]) == 1
    assert capsys.readouterr().err == (f"{bad}: dataset = 'nope' is not a key of datasets; allowed: openfoam, "
                                       "openfoam_elliptical, paper\n")
    assert cli.main(["check", str(tmp_path / "missing.yaml")]) == 1
    assert "missing.yaml: cannot read:" in capsys.readouterr().err


def test_inspect_section_checks_and_describes_a_polygon(tmp_path, capsys):
    good = tmp_path / "sump.csv"
    good.write_text("# y z\n-0.4 0.1\n-0.1 0.1\n-0.05 0\n0.05 0\n0.1 0.1\n0.4 0.1\n0.4 0.6\n-0.4 0.6\n")
    assert cli.main(["inspect", "--section", str(good), "--name", "sump"]) == 0
    out = capsys.readouterr().out
    assert "width 0.8 m" in out and "height 0.6 m" in out and "area 0.415 m^2" in out
    assert "shape: polygon" in out and "    sump:" in out
    # the snippet is a valid config: pasted into the shipped one (with a dataset folder) it passes the checks
    snippet = yaml.safe_load(out[out.index("shapes:"):])
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg["shapes"]["sections"] = {**config.defaults("shapes")["sections"], **snippet["shapes"]["sections"]}
    cfg["shapes"]["cfd"].update(snippet["shapes"]["cfd"])
    cfg["datasets"].update(snippet["datasets"])
    assert cfg["datasets"]["sump_cfd"]["section"] == "sump" and cfg["shapes"]["cfd"]["sump"] == "sump_cfd"
    config_checks.validate(config.with_defaults(cfg, config.load_schema()), config.load_schema())
    # the commented cfd block makes the dataset's files: its section is the snippet's, its output the moments' folder
    cfd = yaml.safe_load(next(line for line in out.splitlines() if line.startswith("# cfd:"))[2:])["cfd"]
    assert cfd["section"] == "sump"
    assert cfg["datasets"]["sump_cfd"]["moments"].startswith(cfd["output_dir"].replace("results/cfd", "data/raw") + "/")
    cfg["cfd"] = {**cfg.get("cfd", {}), **cfd}
    config_checks.validate(config.with_defaults(cfg, config.load_schema()), config.load_schema())
    # the commented whole-pipeline `tank` is a valid tank block of the same polygon
    tank = yaml.safe_load(next(line for line in out.splitlines() if line.startswith("# tank:"))[2:])["tank"]
    assert section.config_problems(tank) == [] and section.from_config(tank).area == pytest.approx(0.415, rel=1e-12)
    bad = tmp_path / "bad.csv"
    bad.write_text("0 0\n1 1\n1 0\n0 1\n")
    assert cli.main(["inspect", "--section", str(bad)]) == 1
    out = capsys.readouterr().out
    assert "intersects itself" in out and "(lines 1 and 3)" in out
