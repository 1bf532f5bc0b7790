"""Parameter studies (``qzscont.study``) and the ``set`` keyword: folds over a grid against the
closed-form H = 1 folds of the Duffing oscillator, the CLI's bytes for ``--set``, a dask
``LocalCluster`` of 2 workers against the local run (bit for bit), and the one-line errors."""

import json

import numpy as np
import pytest

import qzscont

pandas = pytest.importorskip("pandas")

DUFFING = "data/models/duffing.toml"  # x'' + c x' + x^3 = F cos(Omega t), c = 0.02, F = 0.05
TWO_DOF = "data/models/two_dof.toml"


@pytest.fixture(autouse=True)
def at_root(root, monkeypatch):
    """Model paths are given relative to the repository root, as the CLI is run there."""
    monkeypatch.chdir(root)


def duffing_folds_h1(k1, k3, c, force):
    """Omega of the folds of x'' + c x' + k1 x + k3 x^3 = F cos(Omega t) at H = 1, increasing.

    With x = a cos(Omega t - phi) the balance is G(a, w) = (A - w)^2 + c^2 w - F^2/a^2 = 0,
    A = k1 + 3/4 k3 a^2, w = Omega^2. Omega turns where dG/da = 0: 2(A - w)(3/2 k3 a) +
    2F^2/a^3 = 0, so w = A + q with q = F^2/(3/2 k3 a^4), and G = 0 becomes
    h(a) = q^2 + c^2 (A + q) - F^2/a^2 = 0, solved by bisection from a sign scan.
    """

    def h(a):
        q = force**2 / (1.5 * k3 * a**4)
        return q**2 + c**2 * (k1 + 0.75 * k3 * a**2 + q) - force**2 / a**2

    a = np.logspace(-3, 2, 20001)
    values = h(a)
    omegas = []
    for i in np.nonzero(np.sign(values[:-1]) != np.sign(values[1:]))[0]:
        lo, hi = a[i], a[i + 1]
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if np.sign(h(mid)) == np.sign(h(lo)) else (lo, mid)
        am = 0.5 * (lo + hi)
        omegas.append(np.sqrt(k1 + 0.75 * k3 * am**2 + force**2 / (1.5 * k3 * am**4)))
    return sorted(omegas)


def test_fold_study_equals_the_closed_form_folds_in_grid_order():
    grid = {"forcing.cos.0": [0.02, 0.05], "damping.0.0": [0.02, 0.04]}
    table = qzscont.study(DUFFING, grid=grid, what="folds", omega=(0.2, 3.0), harmonics=1)
    assert list(table["forcing.cos.0"]) == [0.02, 0.02, 0.05, 0.05]
    assert list(table["damping.0.0"]) == [0.02, 0.04, 0.02, 0.04]
    assert table["error"].isna().all()
    for _, row in table.iterrows():
        expected = duffing_folds_h1(0.0, 1.0, row["damping.0.0"], row["forcing.cos.0"])
        assert row["folds"] == 2
        assert sorted(row["fold_omega"]) == pytest.approx(expected, rel=1e-8)


def test_set_gives_the_cli_bytes_and_is_recorded(cli, tmp_path):
    out = tmp_path / "set.json"
    run = cli(
        "trace", "--model-file", DUFFING, "--from", "0.2", "--to", "3", "--harmonics", "3",
        "--set", "forcing.cos.0=0.1", "--out", str(out),
    )
    assert run.returncode == 0, run.stderr
    branch = qzscont.trace(DUFFING, omega=(0.2, 3.0), harmonics=3, set={"forcing.cos.0": 0.1})
    assert branch.to_json() == out.read_text()
    assert json.loads(branch.to_json())["provenance"]["overrides"]["set"] == ["forcing.cos.0=0.1"]
    hexapod = qzscont.trace("hexapod", omega=(2.0, 3.0), stability=False, set={"zeta": 0.05})
    assert hexapod.document["provenance"]["overrides"]["zeta"] == 0.05


def test_a_local_cluster_gives_the_local_dataframe_bit_for_bit():
    distributed = pytest.importorskip("dask.distributed")
    grid = {"forcing.cos.1": [0.05, 0.1, 0.2], "damping.1.1": [0.04, 0.08]}
    options = dict(what="peaks", omega=(0.5, 2.5), harmonics=3, stability=False)
    local = qzscont.study(TWO_DOF, grid=grid, **options)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            remote = qzscont.study(TWO_DOF, grid=grid, client=client, **options)
    pandas.testing.assert_frame_equal(local, remote, check_exact=True)
    assert len(local) == 6 and local["error"].isna().all()
    # A row is the trace of its settings: the same located peak as a trace with `set`.
    branch = qzscont.trace(TWO_DOF, omega=(0.5, 2.5), harmonics=3, stability=False,
                           set={"forcing.cos.1": 0.2, "damping.1.1": 0.08})
    peaks = {p["dof"]: p for p in branch.document["branches"][0]["peaks"]}
    assert sorted(peaks) == ["x1", "x2"]  # one located peak per DOF
    last = local.iloc[-1]
    for dof, peak in peaks.items():
        assert last[f"peak_omega.{dof}"] == peak["omega"]
        assert last[f"peak_amplitude.{dof}"] == peak["amplitude"]


def test_bad_studies_raise_one_line_errors_before_anything_runs():
    cases = [
        (dict(model="hexapod", grid={"k9": [1.0]}), r"set\[\"k9\"\]: not a setting of the hexapod; its settings are zeta, eta"),
        (dict(model=DUFFING, grid={"forcing.cos.7": [1.0]}), r"grid point \{'forcing.cos.7': 1.0\}: set\[\"forcing.cos.7\"\]"),
        (dict(model=DUFFING, grid={"damping.0.0": [0.02, -1.0]}), r"grid point \{'damping.0.0': -1.0\}: .*damping"),
        (dict(model=DUFFING, grid={"damping.0.0": []}), r"grid\['damping.0.0'\]: no values"),
        (dict(model=DUFFING, grid={"damping.0.0": [float("nan")]}), r"must be finite"),
        (dict(model=DUFFING, grid={}), r"^grid: give a non-empty mapping"),
        (dict(model=DUFFING, grid={"damping.0.0": [0.1]}, what="modes"), r"^what: 'modes' is not allowed"),
        (dict(model=DUFFING, grid={"damping.0.0": [0.1]}, grid_size=3), r"^grid_size: not an option"),
        (dict(model="strut", grid={"zeta": [0.1]}, what="peaks"), r"^what: 'peaks' are located for model files"),
    ]
    for arguments, message in cases:
        with pytest.raises(ValueError, match=message) as error:
            qzscont.study(omega=(0.2, 3.0), **arguments)
        assert "\n" not in str(error.value)
