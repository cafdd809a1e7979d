"""The finite-element reference of both pairs' mesh stiffness (`cargo xtask fe`).

For three mesh levels (each halving every element size) it computes the two
teeth's compliances along the path of contact, whole body and tooth alone, at
the paper's mesh force and at 10x and 100x; the pair stiffness, its mesh cycle
and the cycle's figures; their Richardson extrapolation with an error bar; and
spurdyn's potential-energy and ISO 6336 figures for the same pairs. Writes
docs/fe/fe-stiffness.json and the figure docs/images/fe-mesh-stiffness.png.

    python tests/fe/study.py --spurdyn target/release/spurdyn [--quick]
"""

import argparse
import json
import pathlib
import subprocess
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from tooth import Pair, report  # noqa: E402

# The paper's load torque on the output shaft (MODEL.md, section 9).
LOAD_TORQUE_NM = 0.05
LOAD_FACTORS = (1.0, 10.0, 100.0)
LEVELS = (0, 1, 2)
# Relative positions along the path of contact; the ends stay just inside it,
# where the Hertzian strip still lies on the flank, and the cycle is
# interpolated out to them.
PATH = np.linspace(0.02, 0.98, 7)
# Roache's safety factor of the grid convergence index (three grids).
SAFETY = 1.25


def paper_forces(drive):
    """The mesh force of each pair (N) under the paper's load torque: the
    output torque over the big wheel's base radius, and that torque divided by
    pair 2's ratio over the mid wheel's base radius."""
    p1, p2 = drive["pairs"]
    f2 = LOAD_TORQUE_NM / p2["wheel"]["base_radius_m"]
    f1 = LOAD_TORQUE_NM / p2["ratio"] / p1["wheel"]["base_radius_m"]
    return [f1, f2]


def richardson(values):
    """Extrapolated value, error bar and observed order of three results on
    meshes refined by two. A monotone, contracting sequence is extrapolated with
    its observed order and the error bar is the grid convergence index; any
    other keeps the finest value with three times its last change."""
    f0, f1, f2 = values
    d1, d2 = f0 - f1, f1 - f2
    if d1 * d2 > 0 and abs(d2) < abs(d1):
        order = np.log2(d1 / d2)
        extrapolated = f2 - d2 / (2.0**order - 1.0)
        return extrapolated, SAFETY * abs(extrapolated - f2), order
    return f2, 3.0 * abs(d2), None


def cycle_figures(pair, positions, stiffness):
    cycle, single_max = pair.mesh_cycle(positions, stiffness)
    return {
        "mean_n_per_m": float(cycle.mean()),
        "min_n_per_m": float(cycle.min()),
        "max_n_per_m": float(cycle.max()),
        "single_pair_max_n_per_m": single_max,
    }, cycle


def spurdyn_stiffness(spurdyn, pair, edits=()):
    args = [spurdyn, "stiffness", "--pair", str(pair), "--json", "--set", "mesh.entry_smoothing=0"]
    for edit in edits:
        args += ["--set", edit]
    out = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    return out


def pem_variants(spurdyn, drive):
    """spurdyn's figures for each choice of where Sainsot's foundation term
    holds the body: the scenario's (bore, rim or shaft), and bodies bored to
    half their root radius. Both on `sainsot`, the term those choices are
    about; the `fe` fit (the default) is checked by fe_contact.rs."""
    out = []
    for index, pair in enumerate(drive["pairs"]):
        sainsot = ["mesh.foundation=sainsot"]
        half = list(sainsot)
        for role, gear in (("pinion", "pinion_gear"), ("wheel", "wheel_gear")):
            root_mm = pair[role]["root_radius_m"] * 1e3
            half.append(f"gear{pair[gear]}.body.bore_diameter_mm={root_mm!r}")
        variants = {}
        for name, edits in (("support", sainsot), ("half_root", half)):
            out_json = spurdyn_stiffness(spurdyn, index + 1, edits)
            variants[name] = {"summary": out_json["summary"], "path": out_json["path"]}
        out.append(variants)
    return out


def run(spurdyn, quick, out_dir, figure):
    drive = report(spurdyn)
    forces = paper_forces(drive)
    levels = LEVELS[:1] if quick else LEVELS
    path = PATH[::3] if quick else PATH
    result = {"load_torque_nm": LOAD_TORQUE_NM, "load_factors": list(LOAD_FACTORS), "pairs": []}
    pem = pem_variants(spurdyn, drive)
    for index in range(2):
        pair = Pair(drive, index)
        loads = [forces[index] * k for k in LOAD_FACTORS]
        positions = pair.contact_start + path * (pair.contact_end - pair.contact_start)
        entry = {
            "pair": index + 1,
            "force_n": loads,
            "positions_m": positions.tolist(),
            "pem": pem[index],
            "levels": [],
        }
        for level in levels:
            started = time.time()
            rows = {k: [] for k in ("pinion", "wheel", "pinion_tooth", "wheel_tooth")}
            elements = 0
            for s in positions:
                for body, suffix in ((True, ""), (False, "_tooth")):
                    cp, cw, counts = pair.compliances(s, loads, level, "strain", body)
                    rows["pinion" + suffix].append(cp.tolist())
                    rows["wheel" + suffix].append(cw.tolist())
                    elements = max(elements, *counts)
            cp, cw = np.array(rows["pinion"]), np.array(rows["wheel"])
            figures = []
            for j in range(len(loads)):
                stiffness = 1.0 / (cp[:, j] + cw[:, j])
                summary, _ = cycle_figures(pair, positions, stiffness)
                figures.append(summary)
            entry["levels"].append(
                {
                    "level": level,
                    "largest_mesh_elements": elements,
                    "seconds": time.time() - started,
                    "compliance_m_per_n": rows,
                    "cycle": figures,
                }
            )
            print(f"pair {index + 1} level {level}: {time.time() - started:.0f} s, {elements} elements", flush=True)
        if len(levels) == 3:
            entry["extrapolated"] = [
                {
                    key: dict(
                        zip(
                            ("value", "error", "order"),
                            richardson([lv["cycle"][j][key] for lv in entry["levels"]]),
                        )
                    )
                    for key in entry["levels"][0]["cycle"][j]
                }
                for j in range(len(loads))
            ]
        result["pairs"].append(entry)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "fe-stiffness.json").write_text(json.dumps(result, indent=1) + "\n")
    if figure is not None:
        plot(drive, result, figure)
    return result


def plot(drive, result, path):
    """FE mesh stiffness over a cycle (finest level, each load) against the
    PEM's for both foundation choices and the ISO mean."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    u = np.arange(400) / 400
    for ax, entry in zip(axes, result["pairs"]):
        pair = Pair(drive, entry["pair"] - 1)
        positions = np.array(entry["positions_m"])
        finest = entry["levels"][-1]
        cp = np.array(finest["compliance_m_per_n"]["pinion"])
        cw = np.array(finest["compliance_m_per_n"]["wheel"])
        for j, factor in enumerate(result["load_factors"]):
            _, cycle = cycle_figures(pair, positions, 1.0 / (cp[:, j] + cw[:, j]))
            ax.plot(u, cycle / 1e6, label=f"FE, {factor:g} x paper's load")
        for name, variant in entry["pem"].items():
            s = np.array([p["loa_position_m"] for p in variant["path"]])
            k = np.array(
                [1.0 / (p["hertz"] + sum(p["pinion"].values()) + sum(p["wheel"].values())) for p in variant["path"]]
            )
            _, cycle = cycle_figures(pair, s, k)
            ax.plot(u, cycle / 1e6, ls="--", label=f"PEM, r_int {name.replace('_', ' ')}")
        iso = entry["pem"]["support"]["summary"]["iso_mesh_n_per_m"]
        ax.axhline(iso / 1e6, color="k", ls=":", label="ISO 6336 c_gamma_alpha b")
        ax.set_title(f"pair {entry['pair']}")
        ax.set_xlabel("mesh position / base pitch")
        ax.set_ylabel("mesh stiffness (N/um)")
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


# The cycle figures: their key in the FE results, in spurdyn's summary, and
# their row name.
FIGURES = (
    ("mean_n_per_m", "mean_stiffness_n_per_m", "mean"),
    ("min_n_per_m", "min_stiffness_n_per_m", "min"),
    ("max_n_per_m", "max_stiffness_n_per_m", "max"),
    ("single_pair_max_n_per_m", "single_pair_max_n_per_m", "single-pair max"),
)


def tables(result):
    """The comparison tables of docs/model.md, as markdown (N/um)."""
    lines = []
    loads = result["load_factors"]
    for entry in result["pairs"]:
        pem = {k: v["summary"] for k, v in entry["pem"].items()}
        iso = {
            "mean": pem["support"]["iso_mesh_n_per_m"],
            "single-pair max": pem["support"]["iso_single_pair_n_per_m"],
        }
        lines += [
            f"pair {entry['pair']}",
            "",
            "| N/um | PEM, held at the support | PEM, r_int = r_f / 2 | ISO 6336 |"
            + "".join(f" FE, {k:g} x load |" for k in loads),
            "|---|---|---|---|" + "---|" * len(loads),
        ]
        for fe_key, pem_key, name in FIGURES:
            cells = [name, f"{pem['support'][pem_key] / 1e6:.2f}", f"{pem['half_root'][pem_key] / 1e6:.2f}"]
            cells.append(f"{iso[name] / 1e6:.2f}" if name in iso else "")
            for fig in entry["extrapolated"]:
                cells.append(f"{fig[fe_key]['value'] / 1e6:.2f} +- {fig[fe_key]['error'] / 1e6:.2f}")
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def foundations(result):
    """Per gear, at the middle of the path of contact and the paper's load: the
    FE rim compliance (whole body minus the tooth clamped on its root circle)
    and the FE tooth alone, against the PEM's foundation term and its tooth
    (beam terms plus half the linear Hertzian term), in 1e-9 m/N."""
    lines = [
        "| gear | FE rim | PEM foundation, held at the support | PEM foundation, r_int = r_f / 2"
        " | FE tooth incl. contact | PEM tooth + half Hertz |",
        "|---|---|---|---|---|---|",
    ]
    for entry in result["pairs"]:
        middle = len(entry["positions_m"]) // 2
        for role in ("pinion", "wheel"):
            def at(lv, key):
                return lv["compliance_m_per_n"][key][middle][0]

            rim = richardson([at(lv, role) - at(lv, role + "_tooth") for lv in entry["levels"]])
            tooth = richardson([at(lv, role + "_tooth") for lv in entry["levels"]])
            pem = {}
            for name, variant in entry["pem"].items():
                path = variant["path"]
                point = path[len(path) // 2]
                pem[name] = point[role]
            beam = sum(pem["support"][k] for k in ("bending", "shear", "axial"))
            hertz = entry["pem"]["support"]["path"][len(entry["pem"]["support"]["path"]) // 2]["hertz"]
            lines.append(
                f"| pair {entry['pair']} {role} | {rim[0] * 1e9:.2f} +- {rim[1] * 1e9:.2f}"
                f" | {pem['support']['foundation'] * 1e9:.2f} | {pem['half_root']['foundation'] * 1e9:.2f}"
                f" | {tooth[0] * 1e9:.2f} +- {tooth[1] * 1e9:.2f} | {(beam + hertz / 2) * 1e9:.2f} |"
            )
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--spurdyn", required=True)
    parser.add_argument("--quick", action="store_true", help="one coarse level, three positions")
    parser.add_argument("--out", type=pathlib.Path, default=HERE.parents[1] / "docs" / "fe")
    parser.add_argument("--figure", type=pathlib.Path, default=HERE.parents[1] / "docs" / "images" / "fe-mesh-stiffness.png")
    args = parser.parse_args()
    result = run(args.spurdyn, args.quick, args.out, args.figure)
    if not args.quick:
        print(tables(result))
        print(foundations(result))


if __name__ == "__main__":
    main()
