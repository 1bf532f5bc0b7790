"""Turns the text outputs of an exNN_reference.m run into data/nlvib/NN_reference.json.

Usage: python3 to_json.py NN  (in the folder holding exNN_reference.txt and exNN_points.txt)

The fixed text of each example (its source, how the numbers were made, the model file, H, N, the
state order and the DOF whose first-harmonic amplitude NLvib reports) is in EXAMPLES below; the
numbers are copied as they are (Python's float repr round-trips the 17 digits Octave wrote).
"""
import json
import sys

COMMIT = "69598c5 of github.com/maltekrack/NLvib"
HOW = ("data/nlvib/ex{nn}_reference.m under GNU Octave 7.3 (octave --no-gui --eval "
       "\"addpath('<repo>/data/nlvib'); ex{nn}_reference\" in NLvib's EXAMPLES/{folder} folder): {what}; "
       "the text outputs turned into this file by data/nlvib/to_json.py")
REFINED = ("then on {residual} every turning point of Om and the peak of the {amplitude} refined by "
           "golden section along the secant of the bracketing continuation points (each trial solved "
           "with the secant's hyperplane by Newton to |R| < 1e-13), and Newton at fixed Om for the "
           "solutions")
EXAMPLES = {
    "01": dict(folder="01_Duffing", dofs=1, dof=0, key="amplitude",
               source="EXAMPLES/01_Duffing",
               what="the example's harmonic balance continuation as written (its own "
                    "HB_residual_Duffing, H = 7, N = 29, Om 0.5 -> 1.6, finite-difference "
                    "Jacobians), " + REFINED.format(residual="the same residual",
                                                   amplitude="fundamental amplitude"),
               model="data/models/nlvib/01_duffing.toml", H=7, N=29,
               order="[Q0, Qc1, Qs1, ..., Qc7, Qs7], q = Q0 + sum_k Qc_k cos k Om t + Qs_k sin k Om t"),
    "02": dict(folder="02_twoDOFoscillator_cubicSpring", dofs=2, dof=0, key="x1_amplitude",
               source="EXAMPLES/02_twoDOFoscillator_cubicSpring",
               what="the example's harmonic balance continuation as written (H = 7, N = 29, "
                    "Om 0.8 -> 1.4), " + REFINED.format(residual="NLvib's own HB_residual",
                                                       amplitude="x1 fundamental amplitude"),
               model="data/models/nlvib/02_two_dof_cubic.toml", H=7, N=29,
               order="[Q0 (x1, x2), Qc1, Qs1, ..., Qc7, Qs7], u = Q0 + sum_k Qc_k cos k Om t + "
                     "Qs_k sin k Om t"),
    "06": dict(folder="06_twoSprings_geometricNonlinearity", dofs=2, dof=0, key="q1_amplitude",
               source="EXAMPLES/06_twoSprings_geometricNonlinearity",
               what="the example's frequency response continuation at the excitation level 1e-3 "
                    "(Fex1 = [1; 1] x 1e-3, of its levels 3e-4 5e-4 1e-3 3e-3) as its FRF loop "
                    "runs it (H = 7, N = 29, Om 1.6 -> 0.8, ds = 0.005), "
                    + REFINED.format(residual="NLvib's own HB_residual",
                                     amplitude="q1 fundamental amplitude")
                    + "; the peak of the q2 fundamental amplitude refined likewise",
               model="data/models/nlvib/06_two_springs_geometric.toml", H=7, N=29,
               order="[Q0 (q1, q2), Qc1, Qs1, ..., Qc7, Qs7], u = Q0 + sum_k Qc_k cos k Om t + "
                     "Qs_k sin k Om t",
               second=dict(file="ex06_q2_peak.txt", dof=1, key="q2_amplitude",
                           name="q2_peak")),
    "08": dict(folder="08_beam_tanhDryFriction", dofs=16, dof=14, key="tip_amplitude",
               source="EXAMPLES/08_beam_tanhDryFriction, beam_tanhDryFriction_simple.m and beam.mat",
               what="the example's harmonic balance run as written (H = 7, N = 128, Om 370 -> 110 "
                    "in sequential steps of 5, no turning point), then on NLvib's own HB_residual "
                    "the peak of the tip's fundamental amplitude by golden section on Om to 1e-11 "
                    "relative (Newton at each Om to a step below 1e-13 of |Q|), and Newton at fixed "
                    "Om for the solutions. The same script writes the beam's matrices (beam.mat's "
                    "M, D, K, Fex1, W, T_tip) as the .npy files beside the model file",
               model="data/models/nlvib/08_beam_friction.toml", H=7, N=128,
               order="[Q0 (16 DOFs), Qc1, Qs1, ..., Qc7, Qs7], u = Q0 + sum_k Qc_k cos k Om t + "
                     "Qs_k sin k Om t; the tip is DOF 15 (T_tip = e15)"),
}


def main(nn):
    ex = EXAMPLES[nn]
    summary = {}
    for line in open(f"ex{nn}_reference.txt"):
        key, *values = line.split()
        summary.setdefault(key, []).append([float(v) for v in values])
    rows = [[float(v) for v in line.split()] for line in open(f"ex{nn}_points.txt") if line.strip()]
    n, d = ex["dofs"], ex["dof"]

    def entry(row):
        state = row[1:]
        return {"omega": row[0], ex["key"]: (state[n + d] ** 2 + state[2 * n + d] ** 2) ** 0.5,
                "state": state}

    folds = len(summary.get("fold", []))
    doc = {
        "source": f"NLvib example {nn} ({ex['source']}, M. Krack and J. Gross, GPL-3) at commit {COMMIT}",
        "how": HOW.format(nn=nn, folder=ex["folder"], what=ex["what"]),
        "model_file": ex["model"], "harmonics": ex["H"], "samples": ex["N"],
        "state_order": "NLvib's X without Om: " + ex["order"],
        "continuation_points": int(summary["points"][0][0]),
        "continuation_seconds": round(summary["seconds"][0][0], 1),
        "peak": entry(rows[0]),
        "turning_points": [entry(r) for r in rows[1:1 + folds]],
        "solutions": [entry(r) for r in rows[1 + folds:]],
    }
    if "second" in ex:
        second = ex["second"]
        row = [float(v) for v in open(second["file"]).read().split()]
        state = row[1:]
        doc[second["name"]] = {"omega": row[0], second["key"]: (
            state[n + second["dof"]] ** 2 + state[2 * n + second["dof"]] ** 2) ** 0.5,
            "state": state}
    assert abs(doc["peak"][ex["key"]] / summary["peak"][0][0] - 1) < 1e-12
    with open(f"{nn}_reference.json", "w") as out:
        json.dump(doc, out, indent=1)
        out.write("\n")


if __name__ == "__main__":
    main(sys.argv[1])
