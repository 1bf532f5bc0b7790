"""qzscont.sweep and qzscont.isolas against the CLI: the same document, byte for byte."""

import pytest

import qzscont


def test_sweep_equals_the_cli(cli, tmp_path):
    out = tmp_path / "sweep.json"
    run = cli("sweep", "--model", "strut", "--from", "0.5", "--to", "2", "--points", "12", "--out", str(out))
    assert run.returncode == 0, run.stderr
    result = qzscont.sweep("strut", omega=(0.5, 2.0), points=12)
    assert result.to_json() == out.read_text()
    up, down = result.sweeps
    assert (up.direction, down.direction) == ("up", "down")
    assert up.omega[0] == pytest.approx(0.5) and up.omega[-1] == pytest.approx(2.0)
    assert up.omega.size == 12 and down.omega[0] == pytest.approx(2.0)


def test_isolas_equals_the_cli(cli, tmp_path):
    out = tmp_path / "isolas.json"
    args = ["--model", "strut", "--from", "0.5", "--to", "2", "--grid", "20", "--seeds", "4"]
    run = cli("isolas", *args, "--out", str(out))
    assert run.returncode == 0, run.stderr
    response = qzscont.isolas("strut", omega=(0.5, 2.0), grid=20, seeds=4)
    assert response.to_json() == out.read_text()
    assert response.main.kind == "main"
    assert response.isola_search is not None
