"""Models given as model files and as dicts: the CLI's bytes for the same file, the built-in
strut model's folds for data/models/duffing.toml, and the file's one-line errors."""

import json

import pytest

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = pytest.importorskip("tomli")

import qzscont

DUFFING = "data/models/duffing.toml"


@pytest.fixture(autouse=True)
def at_root(root, monkeypatch):
    """Model paths are given relative to the repository root, as the CLI is run there."""
    monkeypatch.chdir(root)


def test_model_file_equals_the_cli_to_the_last_digit(cli, tmp_path):
    out = tmp_path / "duffing.json"
    run = cli("trace", "--model-file", DUFFING, "--from", "0.2", "--to", "3", "--harmonics", "7", "--out", str(out))
    assert run.returncode == 0, run.stderr
    branch = qzscont.trace(DUFFING, omega=(0.2, 3.0), harmonics=7)
    assert branch.to_json() == out.read_text()
    assert branch.dofs == ["x"]


def test_duffing_file_and_dict_give_the_strut_model_folds():
    builtin = qzscont.trace("strut", omega=(0.2, 3.0), harmonics=7)
    from_file = qzscont.trace(DUFFING, omega=(0.2, 3.0), harmonics=7)
    with open(DUFFING, "rb") as f:
        from_dict = qzscont.trace(tomllib.load(f), omega=(0.2, 3.0), harmonics=7)
    expected = [f["omega"] for f in builtin.folds]
    assert len(expected) == 2
    for branch in (from_file, from_dict):
        assert [f["omega"] for f in branch.folds] == pytest.approx(expected, abs=1e-12)
    assert json.loads(from_dict.to_json())["provenance"]["params_source"] == "dict"


def test_bad_model_files_raise_one_line_errors(tmp_path):
    with pytest.raises(ValueError, match=r"^missing\.toml: .*cannot read"):
        qzscont.trace("missing.toml", omega=(0.5, 2.0))
    with open(DUFFING, "rb") as f:
        spec = tomllib.load(f)
    for change, key in [
        ({"mass": [[1.0, 0.0]]}, "mass"),
        ({"mass": [[-1.0]]}, "mass"),
        ({"damping": [[-0.02]]}, "damping"),
        ({"colour": "red"}, "colour"),
        ({"nonlinear": [{"kind": "spline", "direction": [1.0]}]}, "nonlinear"),
        ({"nonlinear": [{"kind": "polynomial", "direction": [1.0, 0.0], "coefficients": {"3": 1.0}}]}, "nonlinear"),
    ]:
        with pytest.raises(ValueError) as error:
            qzscont.trace({**spec, **change}, omega=(0.5, 2.0))
        text = str(error.value)
        assert text.startswith("model: ") and key in text and "\n" not in text, text
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\ndofs = ["x"\n')
    with pytest.raises(ValueError, match=r"bad\.toml: .*line"):
        qzscont.trace(str(bad), omega=(0.5, 2.0))


def test_habib_isola_from_its_model_file_equals_the_cli(cli, tmp_path):
    """The nonlinear-damping isola of data/models/habib_isola.toml: found from Python as by the
    CLI (the same bytes), a closed detached curve with two folds, its stability by the monodromy
    (the rate law's default)."""
    model = "data/models/habib_isola.toml"
    out = tmp_path / "habib.json"
    run = cli("isolas", "--model-file", model, "--from", "0.5", "--to", "2", "--harmonics", "1", "--out", str(out))
    assert run.returncode == 0, run.stderr
    response = qzscont.isolas(model, omega=(0.5, 2.0), harmonics=1)
    assert response.to_json() == out.read_text()
    assert len(response.isolas) == 1
    isola = response.isolas[0]
    assert isola.closed and len(isola.folds) == 2
    assert response.document["provenance"]["floquet"] == "monodromy"
    assert isola.stable is not None and not isola.stable.all() and isola.stable.any()


def test_samples_equal_the_cli_and_are_checked(cli, tmp_path):
    out = tmp_path / "samples.json"
    args = ("--from", "0.2", "--to", "3", "--harmonics", "7", "--samples", "64")
    run = cli("trace", "--model-file", DUFFING, *args, "--out", str(out))
    assert run.returncode == 0, run.stderr
    branch = qzscont.trace(DUFFING, omega=(0.2, 3.0), harmonics=7, samples=64)
    assert branch.to_json() == out.read_text()
    assert json.loads(branch.to_json())["provenance"]["samples"] == 64
    with pytest.raises(ValueError, match=r"^samples: acts only with a fixed harmonics H"):
        qzscont.trace(DUFFING, omega=(0.2, 3.0), harmonics="auto", samples=64)
    with pytest.raises(ValueError, match=r"^samples: 10 is not allowed; must be an integer from 15 \(2H \+ 1 at H = 7\) to 65536"):
        qzscont.trace(DUFFING, omega=(0.2, 3.0), harmonics=7, samples=10)
