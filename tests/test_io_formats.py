"""Every supported format on small excerpts written here from the formats' header lines, restarts, runs,
postProcessing directories, and round trips of random tables through every writer (hypothesis)."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshride import io
from sloshride.stages import extraction

ESI_TABBED = """# Moment
# CofR                : (0.000000e+00 1.000000e-01 3.000000e-01)
#
# Time          \ttotal_x\ttotal_y\ttotal_z\tpressure_x\tpressure_y\tpressure_z\tviscous_x\tviscous_y\tviscous_z
0.01\t3.5\t0\t0\t3\t0\t0\t0.5\t0\t0
0.02\t4.5\t0\t0\t4\t0\t0\t0.5\t0\t0
0.03\t5.5\t0\t0\t5\t0\t0\t0.5\t0\t0
"""

ESI_FORCE = ESI_TABBED.replace("# Moment", "# Force")

ORG_V10 = """# Forces
# CofR                : (0 0 0.3)
# Time                forces(pressure viscous) moments(pressure viscous)
0.01\t((1 2 3) (0.1 0.2 0.3)) ((4 5 6) (0.25 0.5 0.75))
0.02\t((2 3 4) (0.1 0.2 0.3)) ((5 6 7) (0.25 0.5 0.75))
0.03\t((3 4 5) (0.1 0.2 0.3)) ((6 7 8) (0.25 0.5 0.75))
"""

ORG_POROUS = """# Forces
# CofR                : (0 0 0)
# Time                forces(pressure viscous porous) moment(pressure viscous porous)
0.01\t((1 2 3) (0.5 0.5 0.5) (0 0 1)) ((4 5 6) (0.5 0.5 0.5) (2 0 0))
0.02\t((1 2 3) (0.5 0.5 0.5) (0 0 1)) ((8 5 6) (0.5 0.5 0.5) (2 0 0))
"""

MONITOR = '"Drag Convergence"\r\n"Flow Time" "cd"\r\n0.01 0.5\r\n0.02 0.6\r\n0.03 0.7\r\n'

XY_TWO = '''(title "Moment")
(labels "Flow Time" "moment")

((xy/key/label "wall-left")
0.01\t1.0
0.02\t2.0
)

((xy/key/label "wall-right")
0.01\t10.0
0.02\t20.0
0.03\t30.0
)
'''


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, newline="")
    return path


def test_esi_tabbed_moment_centre_and_old_names(tmp_path):
    p = write(tmp_path / "moment.dat", ESI_TABBED)
    s = io.read_series(p)
    assert s.column == "moment_total_x" and s.centre == (0.0, 0.1, 0.3)
    np.testing.assert_array_equal(s.value, [3.5, 4.5, 5.5])
    np.testing.assert_array_equal(io.read_series(p, value_column="total_x").value, s.value)
    np.testing.assert_array_equal(io.read_series(p, value_column="moment_pressure_x").value, [3, 4, 5])


def test_org_v10_total_is_pressure_plus_viscous(tmp_path):
    s = io.read_series(write(tmp_path / "forces.dat", ORG_V10))
    assert s.column == "moment_total_x" and s.centre == (0.0, 0.0, 0.3)
    np.testing.assert_array_equal(s.value, [4.25, 5.25, 6.25])
    assert any("sum of the parts" in n for n in s.notes)
    h = io.read_history(tmp_path / "forces.dat")
    np.testing.assert_array_equal(h.data[:, h.columns.index("force_total_y")], [2.2, 3.2, 4.2])
    np.testing.assert_array_equal(io.read_series(tmp_path / "forces.dat", value_column="moment_viscous_z").value,
                                  [0.75] * 3)


def test_org_porous(tmp_path):
    s = io.read_series(write(tmp_path / "forces.dat", ORG_POROUS))
    np.testing.assert_array_equal(s.value, [6.5, 10.5])  # 4 + 0.5 + 2, 8 + 0.5 + 2
    assert s.centre == (0.0, 0.0, 0.0)


def test_force_file_for_a_moment_is_an_error(tmp_path):
    p = write(tmp_path / "post" / "force.dat", ESI_FORCE)
    with pytest.raises(io.InputError, match=r"force.dat, line 4: this is a force file.*`moments`"):
        io.read_series(p, value_column="total_x")
    np.testing.assert_array_equal(io.read_series(p, quantity="force").value, [3.5, 4.5, 5.5])
    with pytest.raises(io.InputError, match=r"forces.dat, line 3: column 'force_total_y' is a force.*moment_column"):
        io.read_series(write(tmp_path / "forces.dat", ORG_V10), value_column="force_total_y")


def test_fluent_monitor_crlf(tmp_path):
    s = io.read_series(write(tmp_path / "cd-history", MONITOR), value_column="cd")
    np.testing.assert_array_equal(s.time, [0.01, 0.02, 0.03])
    np.testing.assert_array_equal(s.value, [0.5, 0.6, 0.7])
    assert s.fmt == "fluent-monitor"


def test_fluent_report_with_two_quoted_header_lines(tmp_path):
    text = '"report-def-0-rfile"\n"Time Step" "moment-1" "flow-time"\n("Time Step" "moment-1" "flow-time")\n' \
           "1 0.5 0.01\n2 0.6 0.02\n"
    s = io.read_series(write(tmp_path / "r.out", text))
    np.testing.assert_array_equal(s.value, [0.5, 0.6])


def test_two_runs_appended_need_the_run_setting(tmp_path):
    text = '"m"\n"Flow Time" "moment-1"\n0.01 1\n0.02 2\n0.03 3\n0.01 10\n0.02 20\n'
    p = write(tmp_path / "m.out", text)
    with pytest.raises(io.InputError, match=r"m.out, line 6: .*second run.*`run: last \| first \| <index>`"):
        io.read_series(p)
    np.testing.assert_array_equal(io.read_series(p, run="first").value, [1, 2, 3])
    s = io.read_series(p, run="last")
    np.testing.assert_array_equal(s.value, [10, 20])
    assert "run = 'last' kept run 1" in s.notes[0]
    np.testing.assert_array_equal(io.read_series(p, run=0).value, [1, 2, 3])
    with pytest.raises(io.InputError, match="run = 5 is not one of the 2 runs"):
        io.read_series(p, run=5)


def test_restart_is_logged(tmp_path):
    text = '"m"\n"Flow Time" "moment-1"\n0.01 1\n0.02 2\n0.03 3\n0.02 20\n0.03 30\n0.04 40\n'
    s = io.read_series(write(tmp_path / "m.out", text))
    np.testing.assert_array_equal(s.value, [1, 20, 30, 40])
    note = "restart at line 6 (t = 0.02 s): 2 earlier row(s) on lines 4-5 (t = 0.02-0.03 s) replaced by the later rows"
    assert s.notes == (note,)


def test_multi_series_xy(tmp_path):
    p = write(tmp_path / "m.xy", XY_TWO)
    with pytest.raises(io.InputError, match=r"m.xy, line 9: 2 series .*'wall-left', 'wall-right'.*`series: <label>`"):
        io.read_series(p)
    np.testing.assert_array_equal(io.read_series(p, series="wall-right").value, [10, 20, 30])
    np.testing.assert_array_equal(io.read_series(p, series="wall-left").value, [1, 2])
    with pytest.raises(io.InputError, match=r"m.xy, line 4: no series 'wall' in the XY file.*`series`"):
        io.read_series(p, series="wall")


def _esi(rows):
    return "".join(f"{t}\t{v}\t0\t0\t{v - 1}\t0\t0\t1\t0\t0\n" for t, v in rows)


HEAD = ESI_TABBED.split("0.01")[0]


def test_postprocessing_directory_joined(tmp_path):
    d = tmp_path / "postProcessing" / "forces"
    write(d / "0" / "moment.dat", HEAD + _esi([(0.01, 1), (0.02, 2), (0.03, 3), (0.04, 4)]))
    write(d / "0.03" / "moment.dat", HEAD + _esi([(0.03, 30), (0.04, 40), (0.05, 50)]))
    write(d / "0" / "force.dat", ESI_FORCE)
    s = io.read_series(d)
    np.testing.assert_array_equal(s.time, [0.01, 0.02, 0.03, 0.04, 0.05])
    np.testing.assert_array_equal(s.value, [1, 2, 30, 40, 50])
    assert s.notes[0].startswith("joined 2 files in write order")
    assert "replaces 2 row(s) (t = 0.03-0.04 s)" in s.notes[1]
    f = io.read_series(d, quantity="force")
    np.testing.assert_array_equal(f.value, [3.5, 4.5, 5.5])


def test_rerun_from_the_start_in_a_restart_copy_wins(tmp_path):
    d = tmp_path / "forces"
    write(d / "0" / "moment.dat", HEAD + _esi([(0.01, 1), (0.02, 2)]))
    write(d / "0" / "moment_0.dat", HEAD + _esi([(0.01, 10), (0.02, 20), (0.03, 30)]))
    np.testing.assert_array_equal(io.read_series(d).value, [10, 20, 30])


def test_mixed_generations_in_one_directory(tmp_path):
    d = tmp_path / "forces"
    grouped = "# Moment\n# Time (total_x total_y total_z) (pressure_x pressure_y pressure_z) " \
              "(viscous_x viscous_y viscous_z)\n0.01 (1 0 0) (1 0 0) (0 0 0)\n0.02 (1 0 0) (1 0 0) (0 0 0)\n"
    write(d / "0" / "moment.dat", grouped)
    write(d / "0.02" / "moment.dat", HEAD + _esi([(0.02, 2), (0.03, 3)]))
    with pytest.raises(io.InputError, match=r"0.02/moment.dat, line 4: mixed OpenFOAM generations.*esi-grouped.*"
                                            r"esi-tabbed.*`moments`"):
        io.read_series(d)
    write(d / "0.02" / "forces.dat", ORG_V10)
    with pytest.raises(io.InputError, match=r"forces: mixed OpenFOAM generations.*forces.dat.*moment.dat"):
        io.read_series(d)


# --- round trips: a table written in any supported format reads back as the same series ---

def _fluent_out(t, v):
    return '"x"\n"Convergence history"\n("Time Step" "moment-1" "flow-time")\n' + "".join(
        f"{k} {b!r} {a!r}\n" for k, (a, b) in enumerate(zip(t, v)))


def _monitor(t, v):
    return '"Moment Convergence"\r\n"Flow Time" "moment-1"\r\n' + "".join(f"{a!r} {b!r}\r\n" for a, b in zip(t, v))


def _xy(t, v):
    return '(title "m")\n(labels "Flow Time" "moment-1")\n\n((xy/key/label "wall")\n' + "".join(
        f"{a!r}\t{b!r}\n" for a, b in zip(t, v)) + ")\n"


def _csv(t, v):
    return "time,moment\n" + "".join(f"{a!r},{b!r}\n" for a, b in zip(t, v))


def _whitespace(t, v):
    return "# exported\ntime moment\n" + "".join(f"{a!r}  {b!r}\n" for a, b in zip(t, v))


def _grouped(t, v):
    return "# Moment\n# Time (total_x total_y total_z) (pressure_x pressure_y pressure_z) (viscous_x viscous_y " \
           "viscous_z)\n" + "".join(f"{a!r}\t({b!r} 0 0)\t({b!r} 0 0)\t(0 0 0)\n" for a, b in zip(t, v))


def _tabbed(t, v):
    return HEAD + "".join(f"{a!r}\t{b!r}\t0\t0\t{b!r}\t0\t0\t0\t0\t0\n" for a, b in zip(t, v))


def _org(t, v):
    return "# Forces\n# Time forces(pressure viscous) moments(pressure viscous)\n" + "".join(
        f"{a!r}\t((0 0 0) (0 0 0)) (({b!r} 0 0) (0 0 0))\n" for a, b in zip(t, v))


WRITERS = {"r.out": _fluent_out, "monitor.txt": _monitor, "m.xy": _xy, "m.csv": _csv, "m.txt": _whitespace,
           "grouped.dat": _grouped, "moment.dat": _tabbed, "forces.dat": _org}

finite = st.floats(-1e6, 1e6, allow_nan=False, allow_subnormal=False)


@settings(max_examples=25, deadline=None)
@given(steps=st.lists(st.floats(1e-4, 10.0), min_size=2, max_size=30), values=st.lists(finite, min_size=30,
                                                                                         max_size=30),
       start=st.floats(0.0, 100.0))
@pytest.mark.parametrize("name", list(WRITERS))
def test_round_trip_every_format(tmp_path_factory, name, steps, values, start):
    t = start + np.cumsum(steps)
    t = np.unique(t)
    v = np.asarray(values[: t.size]) + 0.0  # + 0.0: no negative zero (a sum of parts writes +0)
    if t.size < 2:
        return
    p = tmp_path_factory.mktemp("rt") / name
    p.write_text(WRITERS[name](t.tolist(), v.tolist()), newline="")
    s = io.read_series(p)
    np.testing.assert_array_equal(s.time, t)
    np.testing.assert_array_equal(s.value, v)


def test_run_choice_recorded_in_the_moments_attributes(tmp_path):
    text = '"m"\n"Flow Time" "moment-1"\n' + "".join(f"{0.01 * k:.2f} {k}\n" for k in range(1, 31)) + \
        "".join(f"{0.01 * k:.2f} {-k}\n" for k in range(1, 21))
    p = write(tmp_path / "m.out", text)
    ds = extraction.collect_moments([str(p)], [0.5], fmt="auto", time_column=None, moment_column=None,
                                    moment_sign=1.0, attrs={}, run="first")
    np.testing.assert_allclose(ds.moment.values[0], np.arange(1, 31), rtol=1e-9)  # linear in t: interpolation exact
    notes = json.loads(ds.attrs["read_decisions"])[0]["notes"]
    assert notes == ["2 runs in the file (lines 3-32, lines 33-52); run = 'first' kept run 0 (t = 0.01-0.3 s)"]
