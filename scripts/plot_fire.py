#!/usr/bin/env python3
"""Plots of a tms-fire run (the paper's figures 3-10 for this run) as PNG files in the run's folder.

    python3 scripts/plot_fire.py OUTPUT_DIR [--beside OTHER_DIR]

Reads series.csv, profiles.csv, neck_histogram.csv, section.csv (and defects.csv if present), written by
tms-fire; needs matplotlib (Debian: python3-matplotlib). Writes:
  fig3_temperatures.png       furnace, centre, surface and mean temperature over time
  fig4_temperature_gap.png    T_furnace - T_centre over time
  fig5_temperature_profiles.png  radial temperature profiles at the profile times
  fig6_coordination.png       mean coordination number and mean r_c/R over time, radial profiles
  fig7_density.png            relative density (bulk, local, neck) and densification rate over time
  fig9_shrinkage.png          radial and axial shrinkage over time
  fig8_section_temperature.png, fig8_section_density.png   half-section two particle layers thick
  necks.png                   neck-size histograms
  fig10_defects.png           void fraction of each pore over time (with defects)
  fig11_layers.png            with walls: radial shrinkage of the bottom and top layers, and the axial
  fig12_walls.png             with walls: each wall's load, and a punch's pressure and travel
  fig7_density_beside.png     with --beside OTHER_DIR: bulk relative density of both runs over time
"""
import csv
import os
import sys


def read(path):
    if not os.path.exists(path):  # an output left out (e.g. a big section.csv not copied): no plot from it
        return {}
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in (rows[0].keys() if rows else [])}


def groups(table, key="time_s"):
    out = {}
    for i, t in enumerate(table.get(key, [])):
        out.setdefault(t, []).append(i)
    return out


def main():
    if len(sys.argv) not in (2, 4) or (len(sys.argv) == 4 and sys.argv[2] != "--beside"):
        print(__doc__)
        return 2
    d = sys.argv[1]
    other = sys.argv[3] if len(sys.argv) == 4 else None
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot_fire.py: matplotlib is missing (Debian: apt install python3-matplotlib)", file=sys.stderr)
        return 1
    s = read(os.path.join(d, "series.csv"))
    t = s["time_s"]
    made = []

    def save(fig, name):
        fig.tight_layout()
        fig.savefig(os.path.join(d, name), dpi=120)
        plt.close(fig)
        made.append(name)

    fig, ax = plt.subplots(figsize=(6, 4))
    for k, label in [("furnace_K", "furnace"), ("surface_K", "surface"), ("mean_K", "mean"), ("centre_K", "centre")]:
        ax.plot(t, [v - 273.15 for v in s[k]], label=label)
    ax.set(xlabel="time [s]", ylabel="temperature [°C]", title="Fig. 3: temperatures")
    ax.legend()
    save(fig, "fig3_temperatures.png")

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(t, [a - b for a, b in zip(s["furnace_K"], s["centre_K"])])
    ax.set(xlabel="time [s]", ylabel="T_furnace - T_centre [K]", title="Fig. 4: temperature gap")
    save(fig, "fig4_temperature_gap.png")

    p = read(os.path.join(d, "profiles.csv"))
    g = groups(p)
    fig, axs = plt.subplots(1, 3, figsize=(13, 4))
    for time, idx in sorted(g.items()):
        x = [p["distance"][i] for i in idx]
        axs[0].plot(x, [p["temperature_K"][i] - 273.15 for i in idx], marker="o", label=f"{time:g} s")
        axs[1].plot(x, [p["coordination"][i] for i in idx], marker="o", label=f"{time:g} s")
        axs[2].plot(x, [p["relative_density"][i] for i in idx], marker="o", label=f"{time:g} s")
    axs[0].set(xlabel="normalised distance", ylabel="temperature [°C]", title="Fig. 5: temperature profiles")
    axs[1].set(xlabel="normalised distance", ylabel="coordination", title="coordination profiles")
    axs[2].set(xlabel="normalised distance", ylabel="local relative density", title="density profiles")
    axs[0].legend(fontsize=7)
    save(fig, "fig5_temperature_profiles.png")

    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(t, s["coordination"])
    ax[0].set(xlabel="time [s]", ylabel="mean coordination number", title="Fig. 6: coordination")
    ax[1].plot(t, s["neck_ratio"])
    ax[1].set(xlabel="time [s]", ylabel="mean r_c/R", title="neck size")
    save(fig, "fig6_coordination.png")

    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for k, label in [("relative_density_bulk", "bulk"), ("relative_density_local", "local (centre)"),
                     ("relative_density_neck", "neck-based")]:
        ax[0].plot(t, s[k], label=label)
    ax[0].set(xlabel="time [s]", ylabel="relative density", title="Fig. 7: relative density")
    ax[0].legend()
    ax[1].plot(t, s["densification_rate_per_s"])
    ax[1].set(xlabel="time [s]", ylabel="densification rate [1/s]", title="densification rate")
    save(fig, "fig7_density.png")

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(t, [100 * v for v in s["radial_shrinkage"]], label="radial (eq. 28)")
    ax.plot(t, [100 * v for v in s["axial_shrinkage"]], label="axial")
    ax.set(xlabel="time [s]", ylabel="shrinkage [%]", title="Fig. 9: shrinkage")
    ax.legend()
    save(fig, "fig9_shrinkage.png")

    h = read(os.path.join(d, "neck_histogram.csv"))
    if h:
        fig, ax = plt.subplots(figsize=(6, 4))
        for time, idx in sorted(groups(h).items()):
            ax.step([h["neck_ratio_low"][i] for i in idx], [h["contacts"][i] for i in idx], where="post", label=f"{time:g} s")
        ax.set(xlabel="r_c/R", ylabel="contacts", title="neck-size distribution")
        ax.legend(fontsize=7)
        save(fig, "necks.png")

    sec = read(os.path.join(d, "section.csv"))
    if sec:
        times = sorted(groups(sec).items())
        for field, label, name in [("temperature_K", "temperature [K]", "fig8_section_temperature.png"),
                                   ("relative_density_neck", "relative density (neck-based)", "fig8_section_density.png")]:
            n = len(times)
            fig, axs = plt.subplots(1, n, figsize=(2.2 * n + 1, 3.6), squeeze=False)
            vals = sec[field]
            lo, hi = min(vals), max(vals)
            for ax, (time, idx) in zip(axs[0], times):
                sc = ax.scatter([sec["x_m"][i] * 1e6 for i in idx], [sec["z_m"][i] * 1e6 for i in idx],
                                c=[vals[i] for i in idx], s=8, vmin=lo, vmax=hi, cmap="inferno")
                ax.set_aspect("equal")
                ax.set(title=f"{time:g} s", xlabel="r [um]")
            axs[0][0].set(ylabel="z [um]")
            fig.colorbar(sc, ax=axs[0].tolist(), label=label)
            fig.suptitle("Fig. 8: half-section, two particle layers thick")
            fig.savefig(os.path.join(d, name), dpi=120)
            plt.close(fig)
            made.append(name)

    dp = os.path.join(d, "defects.csv")
    if os.path.exists(dp):
        df = read(dp)
        if df:
            fig, ax = plt.subplots(figsize=(6, 4))
            for pore, idx in sorted(groups(df, "pore").items()):
                ax.plot([df["time_s"][i] for i in idx], [df["void_fraction"][i] for i in idx], label=f"pore {pore:g}")
            ax.set(xlabel="time [s]", ylabel="void fraction in the original pore", title="Fig. 10: pores")
            ax.legend(fontsize=7)
            save(fig, "fig10_defects.png")

    if "bottom_diameter_m" in s:  # a run with walls
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot(t, [100 * v for v in s["bottom_radial_shrinkage"]], label="bottom layer (radial)")
        ax.plot(t, [100 * v for v in s["top_radial_shrinkage"]], label="top layer (radial)")
        ax.plot(t, [100 * v for v in s["radial_shrinkage"]], "--", label="mid-height (radial)")
        ax.plot(t, [100 * v for v in s["axial_shrinkage"]], ":", label="axial")
        ax.set(xlabel="time [s]", ylabel="shrinkage [%]", title="Shrinkage of the end layers")
        ax.legend(fontsize=8)
        save(fig, "fig11_layers.png")
        walls = sorted({int(k[4:k.index("_")]) for k in s if k.startswith("wall") and k.endswith("_load_N")})
        punches = [w for w in walls if any(v != 0 for v in s[f"wall{w}_travel_m"])]
        fig, axs = plt.subplots(1, 2 if punches else 1, figsize=(10 if punches else 6, 4), squeeze=False)
        for w in walls:
            axs[0][0].plot(t, s[f"wall{w}_load_N"], label=f"wall {w}")
        axs[0][0].set(xlabel="time [s]", ylabel="load [N]", title="Walls: compressive load")
        axs[0][0].legend(fontsize=8)
        if punches:
            ax2 = axs[0][1]
            for w in punches:
                ax2.plot(t, [v * 1e-6 for v in s[f"wall{w}_pressure_Pa"]], label=f"wall {w} pressure [MPa]")
            ax3 = ax2.twinx()
            for w in punches:
                ax3.plot(t, [v * 1e9 for v in s[f"wall{w}_travel_m"]], "--", color="gray", label=f"wall {w} travel [nm]")
            ax2.set(xlabel="time [s]", ylabel="pressure [MPa]", title="Punch")
            ax3.set(ylabel="travel [nm]")
            ax2.legend(fontsize=8, loc="lower right")
        save(fig, "fig12_walls.png")

    if other:
        o = read(os.path.join(other, "series.csv"))
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot(t, s["relative_density_bulk"], label=os.path.basename(os.path.normpath(d)))
        ax.plot(o["time_s"], o["relative_density_bulk"], "--", label=os.path.basename(os.path.normpath(other)))
        ax.set(xlabel="time [s]", ylabel="relative density (bulk)", title="Density against time")
        ax.legend(fontsize=8)
        save(fig, "fig7_density_beside.png")

    print("plot_fire.py: wrote " + ", ".join(made) + " in " + d)
    return 0


if __name__ == "__main__":
    sys.exit(main())
