"""qzscont.trace against the CLI (the same bytes) and against the closed-form H = 1 response of
the Duffing oscillator (the folds)."""

import json

import numpy as np
import pytest

import qzscont

# The built-in strut model: x'' + 2ζx' + k1 x + k3 x³ = F cos Ωt (data/strut.json).
ZETA, K1, K3, FORCE = 0.01, 0.0, 1.0, 0.05


def duffing_h1_folds(zeta, k1, k3, force, omega_range):
    """Folds in Ω of the H = 1 response y[(k1 − Ω² + ¾k3 y)² + (2ζΩ)²] = F², y = A², found
    without the library: a fold is where this cubic in y has a double root, i.e. where its
    discriminant changes sign, located by bisection in Ω."""

    def discriminant(omega):
        a, b, w = k1 - omega * omega, 0.75 * k3, omega * omega
        c3, c2, c1, c0 = b * b, 2 * a * b, a * a + 4 * zeta * zeta * w, -force * force
        return (
            18 * c3 * c2 * c1 * c0 - 4 * c2**3 * c0 + c2**2 * c1**2 - 4 * c3 * c1**3 - 27 * c3**2 * c0**2
        )

    grid = np.geomspace(*omega_range, 100_001)
    signs = np.sign(discriminant(grid))
    folds = []
    for i in np.nonzero(signs[:-1] != signs[1:])[0]:
        lo, hi = grid[i], grid[i + 1]
        for _ in range(100):
            mid = 0.5 * (lo + hi)
            if np.sign(discriminant(mid)) == signs[i]:
                lo = mid
            else:
                hi = mid
        folds.append(0.5 * (lo + hi))
    return folds


def test_h1_folds_equal_the_closed_form():
    branch = qzscont.trace("strut", omega=(0.2, 3.0), harmonics=1)
    expected = duffing_h1_folds(ZETA, K1, K3, FORCE, (0.2, 3.0))
    found = sorted(f["omega"] for f in branch.folds)
    assert len(expected) == 2
    assert found == pytest.approx(expected, abs=1e-8)


def test_h1_amplitude_is_the_harmonic_magnitude_and_the_middle_branch_is_unstable():
    branch = qzscont.trace("strut", omega=(0.2, 3.0), harmonics=1)
    cos1, sin1 = branch.state[:, 0, 0], branch.state[:, 1, 0]
    assert branch.amplitude.shape == (len(branch), 1)
    np.testing.assert_allclose(branch.amplitude[:, 0], np.hypot(cos1, sin1), rtol=1e-13)
    # The closed form holds at every point: A²[(¾A² − Ω²)² + (2ζΩ)²] = F².
    a, w = branch.amplitude[:, 0], branch.omega**2
    np.testing.assert_allclose(a * np.sqrt((K1 + 0.75 * K3 * a * a - w) ** 2 + 4 * ZETA**2 * w), FORCE, rtol=1e-8)
    for fold in branch.folds:
        a, w = branch.amplitude_of(fold)[0], fold["omega"] ** 2
        assert a * np.sqrt((K1 + 0.75 * K3 * a * a - w) ** 2 + 4 * ZETA**2 * w) == pytest.approx(FORCE, rel=1e-8)
    first, second = (p["after_point"] for p in branch.folds)
    assert branch.stable is not None
    assert not branch.stable[first + 1 : second + 1].any()
    assert branch.stable[: first - 1].all() and branch.stable[second + 2 :].all()


def test_peak_amplitude_of_a_superharmonic_orbit():
    """At H = 7 the amplitude is max_t |u(t)|: checked against a dense evaluation of the series."""
    branch = qzscont.trace("strut", omega=(0.2, 0.5), harmonics=7, stability=False)
    t = np.linspace(0.0, 2.0 * np.pi, 20_001)
    names = branch.coefficients
    assert len(names) == branch.state.shape[1]
    for i in range(0, len(branch), max(1, len(branch) // 7)):
        u = sum(
            c * (np.cos(int(n[3:]) * t) if n.startswith("cos") else np.sin(int(n[3:]) * t))
            for c, n in zip(branch.state[i, :, 0], names)
        )
        dense = np.abs(u).max()
        assert dense <= branch.amplitude[i, 0] * (1 + 1e-14)
        assert branch.amplitude[i, 0] == pytest.approx(dense, rel=1e-7)


@pytest.mark.parametrize("harmonics", [1, 7])
def test_trace_equals_the_cli_to_the_last_digit(cli, tmp_path, harmonics):
    out = tmp_path / "strut.json"
    run = cli(
        "trace", "--model", "strut", "--from", "0.2", "--to", "3", "--harmonics", str(harmonics),
        "--out", str(out),
    )
    assert run.returncode == 0, run.stderr
    branch = qzscont.trace("strut", omega=(0.2, 3.0), harmonics=harmonics)
    assert branch.to_json() == out.read_text()
    doc = json.loads(out.read_text())
    assert branch.omega.tolist() == [p["omega"] for p in doc["branches"][0]["points"]]
    assert [f["omega"] for f in branch.folds] == [
        p["omega"] for p in doc["branches"][0]["special_points"] if p["type"] == "fold"
    ]


def test_downward_trace_gives_the_same_folds():
    up = qzscont.trace("strut", omega=(0.2, 3.0), harmonics=1, stability=False)
    down = qzscont.trace("strut", omega=(3.0, 0.2), harmonics=1, stability=False)
    assert sorted(f["omega"] for f in down.folds) == pytest.approx(sorted(f["omega"] for f in up.folds), abs=1e-8)
    assert down.omega[0] == 3.0 and up.stable is None


@pytest.mark.parametrize("landings", [None, "integrate"])
def test_landings_equal_the_cli_to_the_last_digit(cli, tmp_path, landings):
    """The strut model at H = 7: the down-sweep leaves at the fold Ω = 0.48351; without the
    integration that is its one jump, with no settled motion; with it the motion past the exit
    lands and the sweep goes on to the branch point at Ω = 0.28044."""
    out = tmp_path / "strut.json"
    flags = [] if landings is None else ["--landings", landings]
    run = cli("trace", "--model", "strut", "--from", "0.2", "--to", "3", "--harmonics", "7", *flags, "--out", str(out))
    assert run.returncode == 0, run.stderr
    branch = qzscont.trace("strut", omega=(0.2, 3.0), harmonics=7, landings=landings)
    assert branch.to_json() == out.read_text()
    assert branch.document["provenance"]["landings"] == (landings or "none")
    down = [j for j in branch.document["predicted_jumps"] if j["direction"] == "down"]
    assert down[0]["omega"] == pytest.approx(0.48351, abs=5e-6)
    assert ("settled" in down[0]) == (landings == "integrate")
    if landings is None:
        assert len(down) == 1
    else:
        assert any(j["omega"] == pytest.approx(0.28044, abs=5e-6) for j in down[1:])


def test_vary_equals_the_cli_and_the_closed_form_turning_points_in_f(cli, tmp_path):
    """``trace(model, omega=W, vary="forcing.scale", range=(a, b))`` is ``qzs-cont trace --vary
    forcing.scale --omega W --from a --to b`` to the byte; for the H = 1 Duffing oscillator (k1 =
    1) at Ω = 1.5 its folds in F are the turning points of F² = y[(d + qy)² + c²] (y = A², d = k1 −
    Ω², q = ¾k3, c = 2ζΩ): dF²/dy = 3q²y² + 4dqy + d² + c² = 0."""
    out = tmp_path / "vary.json"
    run = cli(
        "trace", "--model", "strut", "--k1", "1", "--vary", "forcing.scale", "--omega", "1.5",
        "--from", "0.01", "--to", "1", "--out", str(out),
    )
    assert run.returncode == 0, run.stderr
    branch = qzscont.trace(
        "strut", omega=1.5, vary="forcing.scale", range=(0.01, 1.0), set={"k1": 1.0}
    )
    assert branch.to_json() == out.read_text()
    assert (branch.omega == 1.5).all() and branch.parameter[0] == 0.01
    d, q, c = 1.0 - 1.5**2, 0.75 * K3, 2 * ZETA * 1.5
    root = np.sqrt(d * d - 3 * c * c)
    turning = [np.sqrt(y * ((d + q * y) ** 2 + c * c)) for y in ((-2 * d - root) / (3 * q), (-2 * d + root) / (3 * q))]
    assert [f["parameter"] for f in branch.folds] == pytest.approx(turning, rel=1e-10)
    with pytest.raises(ValueError, match=r"^vary: unknown key \"eta\"; must be one of forcing.scale, zeta, gamma$"):
        qzscont.trace("strut", omega=1.5, vary="eta", range=(0.01, 1.0))
    with pytest.raises(ValueError, match=r"^range: acts only with vary"):
        qzscont.trace("strut", omega=(0.2, 3.0), range=(0.01, 1.0))
