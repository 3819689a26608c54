"""Sweep the driver speed and the module of the paper's gear pair, and plot the peak contact force and the
driven gear's peak root stress against speed.

    pip install . matplotlib pandas
    python examples/speed_sweep.py [--end-time 10e-6] [--spacing 0.4e-3] [--out out/sweep]

Writes out/sweep/sweep.csv and out/sweep/sweep.png. The spacing is scaled with the module (a tenth of it by
default at 4 mm), so that both gears are resolved alike.
"""

import argparse
import os

import gearsph

SPEEDS_RPM = [60.0, 120.0, 240.0]
MODULES_M = [3e-3, 4e-3]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--end-time", type=float, default=10e-6, help="simulated time of each run, s")
    parser.add_argument("--spacing", type=float, default=0.4e-3, help="particle spacing at module 4 mm, m")
    parser.add_argument("--out", default="out/sweep")
    parser.add_argument("--threads", type=int, default=None)
    a = parser.parse_args()

    rows = []
    for module in MODULES_M:
        for rpm in SPEEDS_RPM:
            case = (
                gearsph.Case.embedded("paper-60rpm")
                .set("gear_pair.module", module)
                .set("gear_pair.driver.speed_rpm", rpm)
                .set("discretization.spacing", a.spacing * module / 4e-3)
                .set("solver.end_time", a.end_time)
            )
            out = os.path.join(a.out, f"m{module * 1e3:g}mm-{rpm:g}rpm")
            r = gearsph.run(case, out=out, threads=a.threads, force=True, figures=False)
            s = r.summary
            rows.append(
                {
                    "module_m": module,
                    "speed_rpm": rpm,
                    "peak_contact_force_n_per_m": s["peak_contact_force_n"],
                    "peak_driven_root_stress_pa": s["peak_root_stress_by_gear_pa"]["driven"],
                    "particles": s["particles"],
                }
            )
            print(f"m = {module * 1e3:g} mm, {rpm:g} rpm: {rows[-1]}")

    import pandas as pd

    table = pd.DataFrame(rows)
    table.to_csv(os.path.join(a.out, "sweep.csv"), index=False)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (force, stress) = plt.subplots(1, 2, figsize=(10, 4))
    for module, group in table.groupby("module_m"):
        label = f"m = {module * 1e3:g} mm"
        force.plot(group["speed_rpm"], group["peak_contact_force_n_per_m"] * 1e-3, "o-", label=label)
        stress.plot(group["speed_rpm"], group["peak_driven_root_stress_pa"] * 1e-6, "o-", label=label)
    force.set(xlabel="driver speed, rpm", ylabel="peak contact force, kN/m")
    stress.set(xlabel="driver speed, rpm", ylabel="peak driven root stress, MPa")
    for ax in (force, stress):
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "sweep.png"), dpi=120)
    print(f"wrote {a.out}/sweep.csv and {a.out}/sweep.png")


if __name__ == "__main__":
    main()
