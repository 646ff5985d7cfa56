"""The Python package against the command line: every call, errors, interrupt, types, the GIL,
and results equal to the command's files to the last bit.

The command line is `$ASCENT_BIN` (default `target/release/ascent` in the checkout); `.ci/run`
builds it and the wheel from the same sources.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import ascent

ROOT = Path(__file__).resolve().parents[2]
AEROBEE = ROOT / "problems" / "aerobee150a.json"
BIN = Path(os.environ.get("ASCENT_BIN", ROOT / "target" / "release" / "ascent"))


def cli(*args: str, code: int = 0) -> subprocess.CompletedProcess:
    """Run the command line; its exit code must be `code`."""
    run = subprocess.run([str(BIN), *args], capture_output=True, text=True, cwd=ROOT)
    assert run.returncode == code, run.stderr
    return run


def same_files(a: Path, b: Path) -> list:
    """The names of the files in `a`, each byte-equal to its namesake in `b` (the two folders
    hold the same names)."""
    names = sorted(p.name for p in a.iterdir())
    assert names == sorted(p.name for p in b.iterdir())
    for n in names:
        assert (a / n).read_bytes() == (b / n).read_bytes(), n
    return names


def exactly_equal(df: pd.DataFrame, csv: Path) -> None:
    """A table equal, column by column and bit by bit, to the CSV the command wrote."""
    ref = pd.read_csv(csv, **ascent._EXACT)
    assert list(df.columns) == list(ref.columns)
    for c in ref.columns:
        x, y = df[c].to_numpy(), ref[c].to_numpy()
        if x.dtype.kind == "f" or y.dtype.kind == "f":
            assert np.array_equal(x.astype(float), y.astype(float), equal_nan=True), c
        else:
            assert (x == y).all(), c


# --- load and set ----------------------------------------------------------------------------


def test_load_reads_a_file_a_dict_and_a_problem_alike():
    p = ascent.load(AEROBEE)
    assert p.name == "Aerobee 150A, NASA flight 4.65GI"
    d = json.loads(AEROBEE.read_text())
    q = ascent.load(d, folder=AEROBEE.parent)
    assert q.to_dict() == p.to_dict()
    r = ascent.load(p)
    r.set("launch.elevation_deg", 80.0)
    assert p.overrides == [] and r.overrides == [("launch.elevation_deg", 80.0)]


def test_set_numbers_as_the_command_line_sets_them_and_any_json_in_place():
    p = ascent.load(AEROBEE).set("launch.elevation_deg", 84).set("launch.elevation_deg", 83.5)
    assert p.overrides == [("launch.elevation_deg", 83.5)]
    assert p.to_dict()["launch"]["elevation_deg"] == 83.5
    p.set("name", "renamed")
    assert p.name == "renamed"
    p.set("launch.azimuth_deg", 91)
    assert p.to_dict()["launch"]["azimuth_deg"] == 91


def test_json_set_at_a_path_replaces_the_numbers_set_under_it_and_reaches_defaults():
    p = ascent.load(AEROBEE).set("launch.elevation_deg", 84)
    launch = dict(p.to_dict()["launch"], elevation_deg=82.0)
    p.set("launch", launch)
    assert p.overrides == [] and p.to_dict()["launch"]["elevation_deg"] == 82.0
    # `stop.orbit_floor_m` is left at its default in the file: it can be set all the same.
    assert "orbit_floor_m" not in json.loads(AEROBEE.read_text())["stop"]
    p.set("stop.orbit_floor_m", 50_000).set("stop.at", "apogee")
    assert p.to_dict()["stop"]["orbit_floor_m"] == 50_000 and p.to_dict()["stop"]["at"] == "apogee"
    with pytest.raises(ascent.ProblemError) as e:
        p.set("launch.elevation_deg", float("nan"))
    assert e.value.errors[0]["path"] == "launch.elevation_deg"
    with pytest.raises(ascent.ProblemError, match="JSON"):
        p.set("launch", {"elevation_deg": float("nan")})
    with pytest.raises(ascent.ProblemError, match="empty path"):
        p.set("  ", 1.0)
    p.set("launch.azimuth_deg", np.float64(91.0)).set("name", np.str_("np"))
    assert p.to_dict()["launch"]["azimuth_deg"] == 91 and p.name == "np"


def test_a_refused_change_raises_with_its_path_and_leaves_the_problem_alone():
    p = ascent.load(AEROBEE)
    before = p.to_dict()
    with pytest.raises(ascent.ProblemError) as e:
        p.set("launch.elevation_deg", 0.0)
    assert [x["path"] for x in e.value.errors] == ["launch.elevation_deg"]
    assert e.value.errors[0]["found"] == "0"
    with pytest.raises(ascent.ProblemError) as e:
        p.set("launch.no_such_field", 1.0)
    assert "launch.no_such_field" in str(e.value)
    with pytest.raises(ascent.ProblemError):
        p.set("launch.elevation_deg", "eighty")
    assert p.to_dict() == before and p.overrides == []


def test_problem_errors_list_every_path_value_and_rule_as_the_command_line_prints_them(tmp_path):
    d = json.loads(AEROBEE.read_text())
    d["launch"]["elevation_deg"] = 0.0
    d["launch"]["latitude_deg"] = 95.0
    d["vehicle"]["payload_mass_kg"] = -1.0
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(d))
    with pytest.raises(ascent.ProblemError) as e:
        ascent.load(d, folder=AEROBEE.parent)
    errors = e.value.errors
    assert {x["path"] for x in errors} >= {
        "launch.elevation_deg",
        "launch.latitude_deg",
        "vehicle.payload_mass_kg",
    }
    printed = cli("simulate", str(bad), "--out", str(tmp_path / "out"), code=2).stderr
    for x in errors:
        assert x["message"] in printed
        assert x["allowed"] and x["found"] is not None
    assert not (tmp_path / "out").exists()


def test_unreadable_input_is_a_problem_error(tmp_path):
    with pytest.raises(ascent.ProblemError, match="cannot read"):
        ascent.load(tmp_path / "missing.json")
    broken = tmp_path / "broken.json"
    broken.write_text('{"name": "x",}')
    with pytest.raises(ascent.ProblemError, match="line 1"):
        ascent.load(broken)
    with pytest.raises(ascent.ProblemError) as e:
        ascent.load({"name": "x"})
    assert e.value.errors[0]["message"]


def test_plausibility_warnings_are_warnings_and_strict_refuses_them():
    d = json.loads(AEROBEE.read_text())
    d["launch"]["elevation_deg"] = 3.0
    with pytest.warns(ascent.AscentWarning, match="elevation"):
        ascent.load(d, folder=AEROBEE.parent)
    with pytest.raises(ascent.ProblemError, match="strict"):
        ascent.load(d, folder=AEROBEE.parent, strict=True)


# --- simulate ---------------------------------------------------------------------------------


def test_simulate_writes_what_the_command_writes_and_its_tables_are_the_files(tmp_path):
    cli("simulate", str(AEROBEE), "--out", str(tmp_path / "cli"))
    f = ascent.simulate(ascent.load(AEROBEE))
    f.to_files(tmp_path / "py")
    names = same_files(tmp_path / "cli", tmp_path / "py")
    assert {"summary.json", "trajectory.csv", "events.csv", "flight.png", "report.html"} <= set(names)
    assert f.status == "impact" and f.message is None
    assert f.summary == json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert f.orbit == f.summary["orbit"]
    assert isinstance(f.trajectory, pd.DataFrame)
    assert f.trajectory["altitude_m"].dtype == np.float64
    assert f.trajectory["stage"].dtype == np.int64
    exactly_equal(f.trajectory, tmp_path / "cli" / "trajectory.csv")
    exactly_equal(f.events, tmp_path / "cli" / "events.csv")


def test_a_number_set_in_python_is_the_command_lines_set(tmp_path):
    cli(
        "simulate", str(AEROBEE), "--set", "launch.elevation_deg=84",
        "--out", str(tmp_path / "cli"),
    )
    ascent.simulate(ascent.load(AEROBEE).set("launch.elevation_deg", 84)).to_files(tmp_path / "py")
    same_files(tmp_path / "cli", tmp_path / "py")


def test_without_pandas_tables_are_dicts_of_numpy_arrays(monkeypatch):
    monkeypatch.setattr(ascent, "_pd", None)
    f = ascent.simulate(AEROBEE)
    t = f.trajectory
    assert isinstance(t, dict) and isinstance(t["altitude_m"], np.ndarray)
    assert t["altitude_m"].dtype == np.float64 and t["stage"].dtype == np.int64
    assert isinstance(f.events, dict) and f.events["name"][0] == "liftoff"
    mc = ascent.montecarlo(AEROBEE, samples=8, seed=1, threads=1)
    s = mc.samples
    assert isinstance(s, dict) and s["apogee_altitude_m"].dtype == np.float64
    assert s["index"].tolist() == list(range(8))


# --- Monte Carlo ------------------------------------------------------------------------------


def test_montecarlo_writes_what_the_command_writes_for_any_thread_count(tmp_path):
    cli(
        "montecarlo", str(AEROBEE), "--samples", "200", "--seed", "3", "--threads", "2",
        "--out", str(tmp_path / "cli"),
    )
    p = ascent.load(AEROBEE)
    mc = ascent.montecarlo(p, samples=200, seed=3, threads=1)
    mc.to_files(tmp_path / "py")
    same_files(tmp_path / "cli", tmp_path / "py")
    assert mc.flown == 200 and not mc.interrupted
    exactly_equal(mc.samples, tmp_path / "cli" / "samples.csv")
    assert mc.statistics == json.loads((tmp_path / "cli" / "statistics.json").read_text())
    assert mc.statistics["samples_flown"] == 200


def test_montecarlo_refuses_a_bad_sample_count_and_a_problem_without_dispersions():
    with pytest.raises(ascent.ProblemError, match="samples"):
        ascent.montecarlo(AEROBEE, samples=0)
    p = ascent.load(AEROBEE).set("dispersions", [])
    with pytest.raises(ascent.ProblemError, match="dispersions"):
        ascent.montecarlo(p)
    with pytest.raises(ascent.ProblemError, match="threads"):
        ascent.montecarlo(AEROBEE, samples=2, threads=0)


@contextlib.contextmanager
def interrupt_after(seconds: float):
    """Ctrl-C, as the terminal sends it, to this process after `seconds`; cancelled if the block
    ends first (a late signal would stop the whole session)."""
    t = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT))
    t.start()
    try:
        yield
    finally:
        t.cancel()


def test_ctrl_c_stops_a_montecarlo_and_keeps_the_flights_done(tmp_path):
    started = time.perf_counter()
    with interrupt_after(1.0), pytest.raises(KeyboardInterrupt) as e:
        ascent.montecarlo(AEROBEE, samples=1_000_000, seed=1, threads=2)
    assert time.perf_counter() - started < 10.0
    assert isinstance(e.value, ascent.Interrupted)
    mc = e.value.result
    assert mc.interrupted and 0 < mc.flown < 1_000_000
    assert len(mc.samples) == mc.flown
    assert mc.statistics["interrupted"] is True
    names = mc.to_files(tmp_path)
    assert (tmp_path / "samples.csv").is_file() and names
    # The next run is not stopped by the last one's Ctrl-C.
    assert ascent.montecarlo(AEROBEE, samples=4, seed=1).flown == 4


def test_flights_release_the_gil():
    """While this thread flies (a Monte Carlo, a loop of single flights), another keeps running
    Python: its counter advances during the calls at about the rate it runs alone."""
    done = threading.Event()
    count = [0]

    def counter():
        while not done.is_set():
            count[0] += 1

    t = threading.Thread(target=counter)
    t.start()
    try:
        time.sleep(0.1)
        n0, t0 = count[0], time.perf_counter()
        time.sleep(0.3)
        alone = (count[0] - n0) / (time.perf_counter() - t0)
        p = ascent.load(AEROBEE)
        for call in (
            lambda: ascent.montecarlo(p, samples=300, seed=2, threads=1),
            lambda: [ascent.simulate(p) for _ in range(100)],
        ):
            n0, t0 = count[0], time.perf_counter()
            call()
            rate = (count[0] - n0) / (time.perf_counter() - t0)
            # Held, the GIL would leave the counter one switch interval (5 ms) per call at most.
            assert rate > 0.25 * alone, (rate, alone)
    finally:
        done.set()
        t.join()


# --- optimise and pareto ----------------------------------------------------------------------


def test_optimise_writes_what_the_command_writes(tmp_path):
    cli("optimise", str(AEROBEE), "--threads", "2", "--out", str(tmp_path / "cli"))
    o = ascent.optimise(ascent.load(AEROBEE), threads=1)
    o.to_files(tmp_path / "py")
    same_files(tmp_path / "cli", tmp_path / "py")
    record = json.loads((tmp_path / "cli" / "optimum.json").read_text())
    assert o.record == record
    assert o.status == record["status"] == "converged" and o.success
    assert o.reason == record["reason"]
    assert set(o.design) == {"launch.elevation_deg"}
    assert o.problem.to_dict() == json.loads((tmp_path / "cli" / "problem_optimised.json").read_text())
    assert o.flight.summary == json.loads((tmp_path / "cli" / "summary.json").read_text())
    exactly_equal(o.history, tmp_path / "cli" / "history.csv")


def test_optimise_refuses_a_bad_method_and_a_problem_without_a_section():
    with pytest.raises(ascent.ProblemError, match="method"):
        ascent.optimise(AEROBEE, method="newton")
    with pytest.raises(ascent.ProblemError, match="optimise"):
        ascent.optimise(ROOT / "problems" / "orbit_leo.json")


def test_ctrl_c_stops_an_optimisation_with_its_best_point():
    p = ascent.load(AEROBEE).set("optimise.swarm.iterations", 100_000)
    with interrupt_after(0.5), pytest.raises(ascent.Interrupted) as e:
        ascent.optimise(p, threads=1, method="swarm", max_evaluations=1_000_000)
    o = e.value.result
    assert o.interrupted and o.status == "interrupted" and not o.success
    assert 75.0 <= o.design["launch.elevation_deg"] <= 89.0


def test_pareto_writes_what_the_command_writes(tmp_path):
    sweep = "vehicle.payload_mass_kg=90:110:3"
    cli("pareto", str(AEROBEE), "--sweep", sweep, "--out", str(tmp_path / "cli"))
    s = ascent.pareto(AEROBEE, sweep=sweep)
    s.to_files(tmp_path / "py")
    same_files(tmp_path / "cli", tmp_path / "py")
    exactly_equal(s.points, tmp_path / "cli" / "pareto.csv")
    assert len(s.optima) == 3 and all(o["status"] == "converged" for o in s.optima)


def test_a_sweep_of_the_only_design_variable_is_refused():
    with pytest.raises(ascent.ProblemError) as e:
        ascent.pareto(AEROBEE, sweep="launch.elevation_deg=80:84:3")
    assert e.value.errors[0]["path"] == "optimise.variables"


def test_ctrl_c_stops_a_sweep_with_the_points_done(tmp_path):
    with interrupt_after(1.0), pytest.raises(ascent.Interrupted) as e:
        ascent.pareto(AEROBEE, sweep="vehicle.payload_mass_kg=60:140:400", threads=1)
    s = e.value.result
    assert s.interrupted
    s.to_files(tmp_path)
    assert (tmp_path / "pareto.csv").is_file()


# --- overhead ---------------------------------------------------------------------------------


def test_simulate_costs_at_most_a_tenth_more_than_the_flight_plus_a_tenth_of_a_millisecond():
    """`ascent.simulate` against the same call timed inside Rust (`_simulate_median_s`), the two
    interleaved in this process so that the machine's load falls on both alike."""
    p = ascent.load(AEROBEE)
    for _ in range(5):
        ascent.simulate(p)
    rust_s, python_s = [], []
    for _ in range(200):
        rust_s.append(ascent._ascent._simulate_median_s(p._native, 1))
        t = time.perf_counter()
        ascent.simulate(p)
        python_s.append(time.perf_counter() - t)
    r, py = statistics.median(rust_s), statistics.median(python_s)
    print(f"flight in Rust {r * 1e3:.3f} ms, ascent.simulate {py * 1e3:.3f} ms")
    assert py <= 1.1 * r + 1e-4, (r, py)


# --- the example ------------------------------------------------------------------------------


def test_the_example_runs_and_draws_its_figures(tmp_path):
    pytest.importorskip("matplotlib")
    env = dict(os.environ, MPLBACKEND="Agg")
    script = ROOT / "python" / "examples" / "aerobee.py"
    run = subprocess.run(
        [sys.executable, str(script), "--samples", "50", "--out", str(tmp_path)],
        capture_output=True, text=True, env=env, cwd=tmp_path,
    )
    assert run.returncode == 0, run.stderr
    assert "Monte Carlo of 50 flights" in run.stdout
    for f in ["trajectory.png", "footprint.png", "simulate/summary.json", "montecarlo/samples.csv"]:
        assert (tmp_path / f).is_file(), f
