"""Bad input raises glissando.Error with the library's message (and where
it applies, the file, line and column); nothing crashes."""
import numpy as np
import pytest

import glissando
from conftest import SOURCE

GOOD = glissando.simulate(duration=0.1, fs=4000)


def test_missing_file(tmp_path):
    for call in (glissando.invert, glissando.analyze, glissando.read_trajectory,
                 glissando.read_csv, glissando.measure, glissando.extract):
        with pytest.raises(glissando.Error) as e:
            call(tmp_path / "missing.csv")
        assert "missing.csv" in str(e.value), call
        assert e.value.status < 0


def test_nan_and_negative_distances():
    for bad, what in ((np.nan, "nan"), (-0.1, "-0.1")):
        left = GOOD.left_mm.copy()
        left[5] = bad
        with pytest.raises(glissando.Error) as e:
            glissando.invert({"time_s": GOOD.time_s, "left_mm": left})
        # The library's message (gls_traj_check), with the sample.
        assert "left distance %s mm at sample 6" % what in e.value.message
        assert e.value.line == 6 and e.value.column_name == "left_mm"
        with pytest.raises(glissando.Error):
            glissando.analyze({"time_s": GOOD.time_s, "left_mm": left})


def test_wrong_shapes():
    with pytest.raises(glissando.Error, match="1-D"):
        glissando.invert({"time_s": GOOD.time_s,
                          "left_mm": np.vstack([GOOD.left_mm, GOOD.left_mm])})
    with pytest.raises(glissando.Error, match="as many as time_s"):
        glissando.invert({"time_s": GOOD.time_s, "left_mm": GOOD.left_mm[:-3]})
    with pytest.raises(glissando.Error, match="not an array of numbers"):
        glissando.analyze({"time_s": GOOD.time_s, "left_mm": ["a"] * 400})
    with pytest.raises(glissando.Error, match="at least 2"):
        glissando.invert({"left_mm": [0.1], "time_s": [0.0]})
    with pytest.raises(glissando.Error, match="left_mm or right_mm"):
        glissando.invert({"time_s": GOOD.time_s})
    with pytest.raises(glissando.Error):
        glissando.measure({"time_s": GOOD.time_s,
                           "glottal_area_mm2": GOOD.glottal_area_mm2[:10]})


def test_bad_options_say_what_the_library_says():
    with pytest.raises(glissando.Error) as e:
        glissando.simulate(fs=-5)
    assert e.value.status_name == "GLS_ERANGE"
    assert "sampling rate -5 Hz" in e.value.message
    with pytest.raises(glissando.Error, match="Q = -1 must be finite and > 0"):
        glissando.simulate(q=(1.0, -1.0))
    with pytest.raises(glissando.Error, match="integer multiple"):
        glissando.simulate(fs=4000, rate=10001)
    with pytest.raises(glissando.Error, match="use fast or paper"):
        glissando.invert(GOOD, method="newton")
    with pytest.raises(glissando.Error, match="no right trajectory"):
        glissando.invert({"time_s": GOOD.time_s, "left_mm": GOOD.left_mm},
                         side="right")
    with pytest.raises(glissando.Error):
        glissando.analyze(GOOD, fmin=900, fmax=100)
    with pytest.raises(glissando.Error):
        glissando.invert(GOOD, max_passes=0)
    with pytest.raises(glissando.Error, match="noise_refits 33: use 0 to 32"):
        glissando.invert(GOOD, noise_refits=33)


def test_bad_files_name_line_and_column(tmp_path):
    f = tmp_path / "bad.csv"
    f.write_text("time_s,left_mm\n0,0.1\n0.00025,abc\n0.0005,0.2\n")
    with pytest.raises(glissando.Error) as e:
        glissando.invert(f)
    assert e.value.file.endswith("bad.csv") and e.value.line == 3
    assert e.value.column == 2 and e.value.column_name == "left_mm"
    assert "bad.csv:3:2" in str(e.value)
    with pytest.raises(glissando.Error) as e:
        glissando.extract(f)  # not a video: FFmpeg's refusal, as a message
    assert e.value.message
    with pytest.raises(glissando.Error):
        glissando.write_trajectory(tmp_path / "no" / "dir.csv", GOOD)


def test_a_recording_without_phonation():
    flat = {"time_s": GOOD.time_s, "left_mm": np.full(len(GOOD.time_s), 0.1)}
    with pytest.raises(glissando.Error) as e:
        glissando.invert(flat)
    assert e.value.status_name == "GLS_ENODATA" and e.value.message
