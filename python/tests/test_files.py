"""Round trips through glissando's CSV files, and extract and measure."""
import numpy as np
import pytest

import glissando
from conftest import EXAMPLE


def test_trajectory_round_trip(tmp_path):
    r = glissando.simulate(duration=0.1, fs=8000, q=1.3, ps=9, noise=0.01)
    glissando.write_trajectory(tmp_path / "t.csv", r, comments=["a test"])
    back = glissando.read_trajectory(tmp_path / "t.csv")
    assert back.meta["fs_hz"] == 8000.0
    # distances to 1 nm (6 decimals in mm), time to 1e-9 s
    for c in ("left_mm", "right_mm"):
        assert np.max(abs(back[c] - r[c])) <= 5e-7
    assert np.max(abs(back.time_s - r.time_s)) <= 1e-9
    assert back.meta["left_side"] == "the model's left fold"
    table = glissando.read_csv(tmp_path / "t.csv")
    for c in ("Q", "ps_cmH2O", "flow_ml_per_s", "glottal_area_mm2"):
        np.testing.assert_allclose(table[c], r[c], rtol=1e-8, atol=1e-9)


def test_example_reads_and_inverts_from_a_record():
    rec = glissando.read_trajectory(EXAMPLE)
    assert abs(rec.meta["fs_hz"] - 3704) < 1e-6
    a = glissando.invert(EXAMPLE)
    b = glissando.invert(rec)  # the same from memory
    # (mm -> m -> mm on the way: the last bit of a distance may differ)
    np.testing.assert_allclose(a.Q, b.Q, rtol=1e-9)
    np.testing.assert_allclose(a.ps_cmH2O, b.ps_cmH2O, rtol=1e-9)


def test_params_round_trip(tmp_path):
    p = glissando.invert(EXAMPLE)
    glissando.write_params(tmp_path / "p.csv", p)
    back = glissando.read_params(tmp_path / "p.csv")
    assert back.meta["side"] == p.meta["side"] and back.meta["method"] == "fast"
    for c, decimals in (("Q", 6), ("ps_cmH2O", 5), ("f0_exp_hz", 4),
                        ("m1_g", 6), ("k1_N_per_m", 4)):
        finite = np.isfinite(p[c])
        assert np.array_equal(finite, np.isfinite(back[c]))
        assert np.max(abs(back[c][finite] - p[c][finite])) <= 0.51 * 10.0 ** -decimals


def test_measure_of_a_simulation(cli, tmp_path):
    r = glissando.simulate(duration=0.3, fs=20000)
    m = glissando.measure(r)
    # ~136 Hz: about 40 cycles of 7.4 ms; the model's open quotient is the
    # fraction of samples with a positive glottal area.
    assert 38 <= len(m.cycle) <= 41
    assert np.all(abs(m.f0_hz[np.isfinite(m.f0_hz)] - 135.8) < 1.5)
    # With level 0 the open phase is where glottal_area_mm2 > 0 (as
    # tests/test_cli_measure.sh): within 2 samples a cycle (2 / 147).
    m0 = glissando.measure(r, level=0)
    inside = (r.time_s >= m0.t_start_s[0]) & (r.time_s < m0.t_end_s[-1])
    oq_model = np.mean(r.glottal_area_mm2[inside] > 0)
    assert abs(m0.summary["open_quotient"] - oq_model) <= 2 / 147
    # The program on the same file gives the same medians.
    cli("simulate", "--duration", 0.3, "--fs", 20000, "-o", tmp_path / "s.csv")
    cli("measure", tmp_path / "s.csv", "-o", tmp_path / "m.csv", "--summary",
        tmp_path / "m.json")
    import json
    want = json.loads((tmp_path / "m.json").read_text())
    mine = glissando.measure(tmp_path / "s.csv").summary
    for k in ("open_quotient", "speed_quotient", "f0_hz"):
        assert abs(mine[k] - want[k]) <= 1e-6 * abs(want[k]), k


def test_extract_of_a_rendered_clip(cli, tmp_path):
    r = glissando.simulate(duration=0.06, fs=4000, q=1.2, ps=9)
    glissando.write_trajectory(tmp_path / "t.csv", r)
    try:
        cli("render", tmp_path / "t.csv", "-o", tmp_path / "clip.mkv")
    except Exception as e:  # a build without the encoder
        pytest.skip("render: %s" % e)
    e = glissando.extract(tmp_path / "clip.mkv", fps=4000, mm_per_px=0.02)
    assert e.meta["fs_hz"] == 4000 and len(e.time_s) == len(r.time_s)
    cli("extract", tmp_path / "clip.mkv", "--fps", 4000, "--mm-per-px", 0.02,
        "-o", tmp_path / "e.csv")
    want = glissando.read_csv(tmp_path / "e.csv")
    for c in ("left_mm", "right_mm", "glottal_area_mm2"):
        assert np.max(abs(e[c] - want[c])) <= 5e-7, c


def test_extract_from_masks(cli, tmp_path):
    r = glissando.simulate(duration=0.06, fs=4000, q=1.2, ps=9)
    glissando.write_trajectory(tmp_path / "t.csv", r)
    try:
        cli("render", tmp_path / "t.csv", "-o", tmp_path / "clip.mkv")
    except Exception as e:  # a build without the encoder
        pytest.skip("render: %s" % e)
    cli("extract", tmp_path / "clip.mkv", "--fps", 4000, "-o", tmp_path / "e.csv",
        "--mask", tmp_path / "m.mkv")  # FFV1: the pixels only
    cli("extract", "--masks", tmp_path / "m.mkv", "--fps", 4000,
        "-o", tmp_path / "x.csv")
    want = glissando.read_csv(tmp_path / "x.csv")
    alone = glissando.extract(None, fps=4000, masks=tmp_path / "m.mkv")
    both = glissando.extract(tmp_path / "clip.mkv", fps=4000,
                             masks=tmp_path / "m.mkv")
    assert alone.meta["segmentation"] == "external:%s" % (tmp_path / "m.mkv")
    for c in ("left_px", "right_px", "glottal_area_px2"):
        assert np.max(abs(alone[c] - want[c])) <= 5e-7, c
        assert np.max(abs(both[c] - want[c])) <= 5e-7, c
    with pytest.raises(glissando.Error) as e:
        glissando.extract(None, fps=4000, masks=tmp_path / "clip.mkv")
    assert "not binary" in e.value.message
