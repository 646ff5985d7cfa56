"""Fly the Aerobee 150A, plot its trajectory, run a 1,000-sample Monte Carlo and plot where the
payload and the spent booster come down. Runs as a script or cell by cell in a notebook (each
`# %%` is a cell).

    pip install ./python matplotlib pandas
    python python/examples/aerobee.py [--samples N] [--out DIR]
"""

# %% Set up
import argparse
from pathlib import Path

import matplotlib

if __name__ == "__main__" and not matplotlib.get_backend().lower().startswith("module://"):
    matplotlib.use("Agg")  # a script writes files; a notebook keeps its inline backend
import matplotlib.pyplot as plt
import numpy as np

import ascent

ROOT = Path(__file__).resolve().parents[2]
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--samples", type=int, default=1000)
parser.add_argument("--out", type=Path, default=Path("aerobee_example"))
args, _ = parser.parse_known_args()
args.out.mkdir(parents=True, exist_ok=True)

# %% Fly the problem file
problem = ascent.load(ROOT / "problems" / "aerobee150a.json")
flight = ascent.simulate(problem)
s = flight.summary
print(f"{problem.name}: {flight.status}")
print(f"  apogee {s['apogee_altitude_m'] / 1e3:.1f} km at {s['apogee_time_s']:.1f} s")
print(f"  impact {s['impact_downrange_m'] / 1e3:.1f} km downrange at {s['impact_time_s']:.1f} s")

# %% Plot the trajectory: altitude against downrange, and speed against time
t = flight.trajectory
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
ax1.plot(t["downrange_m"] / 1e3, t["altitude_m"] / 1e3)
ax1.set_xlabel("downrange [km]")
ax1.set_ylabel("altitude [km]")
ax1.set_aspect("equal")
ax1.set_title("trajectory (to scale)")
ax2.plot(t["time_s"], t["speed_m_s"])
events = flight.events
burnouts = events[events["name"].str.endswith("burnout")].drop_duplicates("time_s")
for _, e in burnouts.iterrows():
    ax2.axvline(e["time_s"], color="grey", lw=0.8, ls="--")
    ax2.annotate(e["name"], (e["time_s"], 1.0), xycoords=("data", "axes fraction"),
                 xytext=(3, -4), textcoords="offset points", rotation=90, va="top", fontsize=7)
ax2.set_xlabel("time [s]")
ax2.set_ylabel("speed [m/s]")
ax2.set_title("speed, with the burnouts")
fig.suptitle(problem.name)
fig.savefig(args.out / "trajectory.png", dpi=120)

# %% A Monte Carlo under the file's dispersions (the same draws for any thread count)
mc = ascent.montecarlo(problem, samples=args.samples, seed=1)
stats = mc.statistics
apogee = stats["outputs"]["apogee_altitude_m"]
print(f"  Monte Carlo of {mc.flown} flights: apogee {apogee['mean'] / 1e3:.1f} km "
      f"+/- {apogee['standard_deviation'] / 1e3:.1f} km (1 sigma)")

# %% Plot the footprint: each body's impact points, at its own scale and to scale
samples = mc.samples
launch = problem.to_dict()["launch"]
lat0, lon0 = launch["latitude_deg"], launch["longitude_deg"]
suffix = "_impact_geodetic_latitude_deg"
bodies = [c[: -len(suffix)] for c in samples.columns if c.endswith(suffix)]
fig, axes = plt.subplots(1, len(bodies), figsize=(5.5 * len(bodies), 5), constrained_layout=True,
                         squeeze=False)
for ax, body in zip(axes[0], bodies):
    lat = samples[f"{body}{suffix}"]
    lon = samples[f"{body}_impact_longitude_deg"]
    # Local east and north of the launcher, km (a sphere's degree: enough for a picture).
    north_km = (lat - lat0) * 111.2
    east_km = (lon - lon0) * 111.2 * np.cos(np.radians(lat0))
    ax.scatter(east_km, north_km, s=4, alpha=0.6)
    ax.set_xlabel("east of the launcher [km]")
    ax.set_ylabel("north of the launcher [km]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"{body}: {lat.notna().sum()} impacts")
fig.suptitle(f"{problem.name}: {mc.flown} dispersed flights")
fig.savefig(args.out / "footprint.png", dpi=120)

# %% The command line's files too, for a design review
flight.to_files(args.out / "simulate")
mc.to_files(args.out / "montecarlo")
print(f"  figures and files in {args.out}")
