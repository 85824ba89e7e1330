"""The Python API: `import gyrostab` stays light, every exported name resolves, and the worked
example of docs/api.md runs and prints what the page shows."""
import contextlib
import importlib
import io
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

DOC = Path(__file__).resolve().parents[1] / "docs" / "api.md"
FACES = ("gyrostab", "gyrostab.models", "gyrostab.mpc", "gyrostab.sizing", "gyrostab.studies")


def test_import_is_light_and_has_a_version():
    code = ("import sys, gyrostab; "
            "heavy = [m for m in ('numpy', 'casadi', 'scipy', 'matplotlib') if m in sys.modules]; "
            "print(gyrostab.__version__, heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out[0] != "0+unknown" and out[1:] == ["[]"]


@pytest.mark.parametrize("face", FACES)
def test_every_exported_name_resolves(face):
    module = importlib.import_module(face)
    assert module.__all__ and len(set(module.__all__)) == len(module.__all__)
    for name in module.__all__:
        assert getattr(module, name) is not None, name
    assert set(module.__all__) <= set(dir(module))
    with pytest.raises(AttributeError):
        module.no_such_name  # noqa: B018


def test_api_results_are_the_cli_results():
    import gyrostab
    from gyrostab.studies.cli.gz import analyse

    s = gyrostab.load_scenario("thesis-water-a")
    v = s.vessel
    api = gyrostab.gz(s).report("imo-is2008-general")
    cli = analyse(v.hull, s.displacement_kg, v.kg, v.lcg_m, v.length, v.width, v.height,
                  criteria="imo-is2008-general", downflooding_deg=api["downflooding_angle_deg"])
    assert api["required_gz_added_m"] == pytest.approx(cli["required_gz_added_m"], rel=1e-12)
    assert [c["value"] for c in api["criteria"]] == pytest.approx(
        [c["value"] for c in cli["criteria"]], rel=1e-12)


def _pairs(text: str):
    """(python code, expected output) of each python block and the text block after it."""
    blocks = re.findall(r"```(python|text)\n(.*?)```", text, re.S)
    pairs = []
    for i, (kind, body) in enumerate(blocks):
        if kind == "python":
            nxt = blocks[i + 1] if i + 1 < len(blocks) else None
            pairs.append((body, nxt[1] if nxt and nxt[0] == "text" else None))
    return pairs


def _same(token: str, expected: str) -> bool:
    try:
        a, b = float(token.strip(",[]()")), float(expected.strip(",[]()"))
    except ValueError:
        return token == expected
    return math.isclose(a, b, rel_tol=1e-3, abs_tol=1e-9)


# One worker runs it with the study tests (tests/conftest.py quick_study): the study in the
# example solves the same co-design as they do, once (shared_codesign).
@pytest.mark.xdist_group("quick-study")
def test_the_worked_example_runs_and_prints_what_the_page_shows(tmp_path, monkeypatch,
                                                                shared_codesign):
    monkeypatch.chdir(tmp_path)
    pairs = _pairs(DOC.read_text())
    assert len(pairs) >= 6 and all(expected is not None for _, expected in pairs)
    namespace: dict = {}
    for code, expected in pairs:
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            exec(compile(code, str(DOC), "exec"), namespace)
        got, want = buf.getvalue().split(), expected.split()
        assert len(got) == len(want), (code, buf.getvalue())
        assert all(_same(g, w) for g, w in zip(got, want, strict=True)), (
            code, buf.getvalue(), expected)
    assert (tmp_path / "api-study" / "report.md").exists()
    assert namespace["report"]["tasks"]["codesign"]["status"] == "ok"
