"""qzscont.nma against the CLI (the same bytes), the closed-form H = 1 backbone of the conservative
Duffing oscillator, and its errors."""

import numpy as np
import pytest

import qzscont

# x'' + x + 0.5 x³ = 0: the built-in strut model without damping.
DUFFING = {"zeta": 0.0, "k1": 1.0, "k3": 0.5}


def test_h1_backbone_is_the_closed_form():
    backbone = qzscont.nma("strut", amplitude=(0.01, 3.0), set=DUFFING)
    assert backbone.amplitude[0] == pytest.approx(0.01, rel=1e-12)
    assert backbone.amplitude[-1] == pytest.approx(3.0, rel=1e-12)
    a = backbone.amplitude
    np.testing.assert_allclose(backbone.omega, np.sqrt(1.0 + 0.75 * 0.5 * a * a), rtol=1e-12)
    np.testing.assert_allclose(backbone.first_harmonic[:, 0], a, rtol=1e-12)
    assert np.abs(backbone.damping_ratio).max() < 1e-14
    assert backbone.state.shape == (len(backbone), 2, 1)
    assert backbone.linear["omega"] == pytest.approx(1.0, abs=1e-14)


def test_the_document_is_the_clis_byte_for_byte(cli, tmp_path):
    out = tmp_path / "b.json"
    run = cli(
        "nma", "--model", "strut", "--zeta", "0", "--k1", "1", "--k3", "0.5",
        "--from", "0.1", "--to", "2", "--harmonics", "5", "--out", str(out),
    )
    assert run.returncode == 0, run.stderr
    backbone = qzscont.nma("strut", amplitude=(0.1, 2.0), harmonics=5, set=DUFFING)
    assert backbone.to_json() == out.read_text()


def test_bad_input_raises_naming_the_keyword():
    with pytest.raises(ValueError, match=r"^mode: mode 2 does not exist; the system has modes 1 to 1$"):
        qzscont.nma("strut", amplitude=(0.1, 2.0), mode=2, set=DUFFING)
    with pytest.raises(ValueError, match=r'^phase_dof: unknown DOF "y"'):
        qzscont.nma("strut", amplitude=(0.1, 2.0), phase_dof="y", set=DUFFING)
    with pytest.raises(ValueError, match=r"^from: modal amplitude 0 is not allowed"):
        qzscont.nma("strut", amplitude=(0.0, 2.0), set=DUFFING)
    with pytest.raises(ValueError, match=r"^harmonics: 26 is not allowed"):
        qzscont.nma("strut", amplitude=(0.1, 2.0), harmonics=26, set=DUFFING)
