"""glissando.report and glissando.run against the program: the library's
gls_pipeline_run is what both call, so the Python report is the program's
PDF byte for byte, and a batch's folders hold the program's files."""
import os
import shutil
import subprocess
import warnings

import pytest

import glissando
from conftest import EXAMPLE, SOURCE

REAL = os.environ.get("GLS_SHARED_DATA",
                      os.path.join(SOURCE, "..", "shared", "data", "real"))


def _recording(tmp_path):
    """The bundled example, dated (the report's date is the input's)."""
    path = tmp_path / "pitch_raise.csv"
    shutil.copyfile(EXAMPLE, path)
    os.utime(path, (1767225600, 1767225600))
    return path


def _same(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def test_report_is_the_programs_pdf(tmp_path, cli, monkeypatch):
    monkeypatch.chdir(tmp_path)
    rec = _recording(tmp_path)
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        got = glissando.report(rec.name, "py.pdf")
    cli("report", rec.name, "-o", "cli.pdf")
    assert got.ok and got.stage == "" and got.report == "py.pdf"
    assert _same("py.pdf", "cli.pdf")
    # The run's warnings as data and as Python warnings, the same ones.
    assert got.warnings, "the glide's jitter note"
    assert [str(w.message) for w in said] == [
        "%s: %s" % (w["severity"], w["message"]) for w in got.warnings]
    assert not [f for f in os.listdir(tmp_path) if ".tmp-" in f]


def test_report_of_contours_is_the_programs_pdf(tmp_path, cli, monkeypatch):
    contours = os.path.join(REAL, "contours", "FN003_segdata.txt")
    if not os.path.exists(contours):
        pytest.skip("no ../shared/data/real/contours (the real data) beside the checkout")
    monkeypatch.chdir(tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        got = glissando.report(contours, out="py.pdf", dir="kept")
    cli("report", contours, "-o", "cli.pdf", "--dir", "cli")
    assert got.ok and got.folder == "kept"
    assert _same("py.pdf", "cli.pdf")
    # The stages' files of the kept folder are the program's.
    for name in ("traj.csv", "params.csv", "fit.csv", "measures.csv", "report.pdf"):
        assert _same(os.path.join("kept", name), os.path.join("cli", name)), name
    # What the fit's notes say of the folder's trajectory names it as the
    # input's, in the outcome as in the program's status.
    assert any(contours + "'s trajectory" in w["message"] for w in got.warnings)


def test_report_failure_names_the_stage_and_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.csv").write_text("time_s,left_mm\n0,abc\n")
    with pytest.raises(glissando.Error) as e:
        glissando.report("bad.csv", "bad.pdf")
    # The stage, and the place in the file, as the program says it.
    assert e.value.message == "invert: not a number"
    assert (os.path.basename(e.value.file), e.value.line, e.value.column_name) == (
        "bad.csv", 2, "left_mm")
    assert not os.path.exists("bad.pdf")
    with pytest.raises(glissando.Error, match="no calibration: give mm_per_px"):
        glissando.report("clip.mp4", "clip.pdf")
    with pytest.raises(glissando.Error, match="input: missing.txt"):
        glissando.report("missing.txt", "m.pdf")
    with pytest.raises(ValueError, match="side"):
        glissando.report("bad.csv", "bad.pdf", side="up")


def test_run_folders_are_the_programs(tmp_path, cli, monkeypatch):
    monkeypatch.chdir(tmp_path)
    rec = _recording(tmp_path)
    (tmp_path / "bad.csv").write_text("time_s,left_mm\n0,abc\n")
    os.mkdir("b")
    shutil.copyfile(rec, "b/pitch_raise.csv")
    os.utime("b/pitch_raise.csv", (1767225600, 1767225600))
    inputs = [rec.name, "bad.csv", "b/pitch_raise.csv"]
    got = glissando.run(inputs, "py", jobs=2)
    with pytest.raises(subprocess.CalledProcessError) as e:
        cli("run", *inputs, "--out", "cli", "--jobs", "2")
    assert e.value.returncode == 1  # a batch with a failure
    assert [o.input for o in got] == inputs
    assert [os.path.basename(o.folder) for o in got] == [
        "pitch_raise", "bad", "pitch_raise-2"]
    assert [o.ok for o in got] == [True, False, True]
    assert got[1].stage == "invert" and "not a number" in got[1].reason
    assert got[1].report is None
    for name in ("params.csv", "fit.csv", "invert.json", "measures.csv",
                 "measures.json", "report.pdf", "status.txt"):
        assert _same(os.path.join("py", "pitch_raise", name),
                     os.path.join("cli", "pitch_raise", name)), name
    for side in ("cli", "py"):
        with open(os.path.join(side, "bad", "status.txt")) as f:
            text = f.read()
        assert "status=failed\nstage=invert\n" in text and "not a number" in text, side
