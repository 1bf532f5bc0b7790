"""Turns the text outputs of an exNN_reference.m run into data/nlvib/NN_reference.json.

Usage: python3 to_json.py NN  (in the folder holding exNN_reference.txt and exNN_points.txt)
       python3 to_json.py NN solutions  (exNN_solutions.txt of exNN_solutions.m into
       NN_solutions.json: the solutions alone)

The fixed text of each example (its source, how the numbers were made, the model file, H, N, the
state order and the DOF whose first-harmonic amplitude NLvib reports, or a list of DOFs: then a
peak each, `peaks`, and every entry lists their amplitudes) is in EXAMPLES below; the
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
    "07": dict(folder="07_multiDOFoscillator_multipleNonlinearities", dofs=3, dof=[0, 1, 2],
               key="amplitudes", source="EXAMPLES/07_multiDOFoscillator_multipleNonlinearities",
               what="the example's harmonic balance continuation as written (H = 7, N = 1024, "
                    "Om 0.5 -> 2), " + REFINED.format(residual="NLvib's own HB_residual",
                                                     amplitude="fundamental amplitude of each DOF"),
               model="data/models/nlvib/07_multi_nonlinear_chain.toml", H=7, N=1024,
               order="[Q0 (x1, x2, x3), Qc1, Qs1, ..., Qc7, Qs7], u = Q0 + sum_k Qc_k cos k Om t + "
                     "Qs_k sin k Om t"),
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
    dofs = d if isinstance(d, list) else [d]

    def entry(row):
        state = row[1:]
        amplitudes = [(state[n + j] ** 2 + state[2 * n + j] ** 2) ** 0.5 for j in dofs]
        return {"omega": row[0], ex["key"]: amplitudes if isinstance(d, list) else amplitudes[0],
                "state": state}

    folds = len(summary.get("fold", []))
    peaks = len(dofs)
    doc = {
        "source": f"NLvib example {nn} ({ex['source']}, M. Krack and J. Gross, GPL-3) at commit {COMMIT}",
        "how": HOW.format(nn=nn, folder=ex["folder"], what=ex["what"]),
        "model_file": ex["model"], "harmonics": ex["H"], "samples": ex["N"],
        "state_order": "NLvib's X without Om: " + ex["order"],
        "continuation_points": int(summary["points"][0][0]),
        "continuation_seconds": round(summary["seconds"][0][0], 1),
    }
    if isinstance(d, list):
        doc["peaks"] = [dict(entry(r), dof=j) for j, r in zip(dofs, rows)]
        for j, peak in enumerate(doc["peaks"]):
            assert abs(peak[ex["key"]][j] / summary["peak"][j][0] - 1) < 1e-12
    else:
        doc["peak"] = entry(rows[0])
        assert abs(doc["peak"][ex["key"]] / summary["peak"][0][0] - 1) < 1e-12
    doc["turning_points"] = [entry(r) for r in rows[peaks:peaks + folds]]
    doc["solutions"] = [entry(r) for r in rows[peaks + folds:]]
    if "second" in ex:
        second = ex["second"]
        row = [float(v) for v in open(second["file"]).read().split()]
        state = row[1:]
        doc[second["name"]] = {"omega": row[0], second["key"]: (
            state[n + second["dof"]] ** 2 + state[2 * n + second["dof"]] ** 2) ** 0.5,
            "state": state}
    with open(f"{nn}_reference.json", "w") as out:
        json.dump(doc, out, indent=1)
        out.write("\n")


def solutions(nn):
    ex = EXAMPLES[nn]
    n = ex["dofs"]
    rows = [[float(v) for v in line.split()] for line in open(f"ex{nn}_solutions.txt") if line.strip()]
    doc = {
        "source": f"NLvib example {nn} ({ex['source']}, M. Krack and J. Gross, GPL-3) at commit {COMMIT}",
        "how": (f"data/nlvib/ex{nn}_solutions.m under GNU Octave 7.3 (octave --no-gui --eval "
                f"\"addpath('<repo>/data/nlvib'); ex{nn}_solutions\" in NLvib's EXAMPLES/{ex['folder']} "
                "folder): Newton on NLvib's own HB_residual at fixed Om from the example's linear "
                "start; the text output turned into this file by data/nlvib/to_json.py"),
        "model_file": ex["model"], "harmonics": ex["H"], "samples": ex["N"],
        "state_order": "NLvib's X without Om: " + ex["order"],
        "solutions": [{"omega": r[0], ex["key"]: [(r[1 + n + j] ** 2 + r[1 + 2 * n + j] ** 2) ** 0.5
                                                  for j in range(n)], "state": r[1:]} for r in rows],
    }
    with open(f"{nn}_solutions.json", "w") as out:
        json.dump(doc, out, indent=1)
        out.write("\n")


if __name__ == "__main__":
    (solutions if sys.argv[2:] == ["solutions"] else main)(sys.argv[1])
