"""The oracles of the C tests, through Python: the standard set's f0
(SPEC: 135.8 Hz, within 0.3 %) as the program gives it, an inversion of a
synthetic glide against its known Q(t) and Ps(t) (verify's bars), and the
bundled recording inverted as the program inverts it, to the last printed
digit."""
import os

import numpy as np
import pytest

import glissando
from conftest import EXAMPLE, numbers


def test_package_is_the_one_under_test():
    # CTest names the tree it means (build or installed prefix).
    want = os.environ.get("GLISSANDO_EXPECT_PREFIX")
    if want:
        assert os.path.realpath(glissando.__file__).startswith(os.path.realpath(want))
        assert os.path.realpath(glissando.library_path).startswith(os.path.realpath(want))


def test_standard_set_f0_is_spec_and_the_cli(cli, tmp_path):
    r = glissando.simulate(duration=0.5, fs=20000, q=1.0, ps=8.0)
    assert isinstance(r, glissando.Record)
    assert r["left_mm"] is r.left_mm and len(r.time_s) == 10000
    assert r.meta["fs_hz"] == 20000.0
    # The gap (the default observable) peaks at 0.679 mm and the lower
    # edge at 0.723 mm (SPEC, 2 %), and the folds close.
    assert abs(r.left_mm.max() / 0.679 - 1) < 0.02 and r.left_mm.min() == 0.0
    assert abs(r.left_lower_mm.max() / 0.723 - 1) < 0.02
    assert r.meta["observable"] == "gap"
    f0 = np.nanmean(glissando.analyze(r).f0_left_hz)
    assert abs(f0 / 135.8 - 1) < 0.003, f0
    cli("simulate", "--duration", 0.5, "--fs", 20000, "--q", 1, "--ps", 8,
        "-o", tmp_path / "std.csv")
    cli("analyze", tmp_path / "std.csv", "-o", tmp_path / "frames.csv")
    printed = [float(v) for v in numbers(tmp_path / "frames.csv", "f0_left_hz")
               if v != "nan"]
    # The CLI's trajectory is written to 1 nm; f0 moves far less than 1e-5.
    assert abs(f0 / np.mean(printed) - 1) < 1e-5
    # Analysing the program's own file gives its printed numbers.
    a = glissando.analyze(tmp_path / "std.csv")
    assert ["%.4f" % v for v in a.f0_left_hz if np.isfinite(v)] == \
        ["%.4f" % v for v in printed]


def test_synthetic_glide_inverts_to_its_truth():
    # The seed's Fig. 3 glide (as tests/test_invert.c): Q 1 -> 2, Ps 8 ->
    # 15 cm H2O in 0.27 s at 3704 fps, camera noise and 0.02 mm pixels.
    # On the seed's lower-mass edge, where this test's bars were set (the
    # recording states it, and invert follows; the gap's below).
    rec = glissando.simulate(duration=0.27, fs=3704, q=(1.0, 2.0),
                             ps=(8.0, 15.0), ramp="cosine", noise=0.01,
                             quant=0.02, seed=7, observable="lower")
    p = glissando.invert(rec, side="left")
    assert p.summary["observable"] == "lower"
    assert p.meta["side"] == "left" and p.summary["converged"]
    assert p.summary["correlation"] >= 0.98
    ok = p.flags == "ok"
    assert ok.sum() > 0.8 * len(ok)
    q_true = np.interp(p.time_s[ok], rec.time_s, rec.Q)
    ps_true = np.interp(p.time_s[ok], rec.time_s, rec.ps_cmH2O)
    assert np.median(abs(p.Q[ok] / q_true - 1)) <= 0.003
    assert np.median(abs(p.ps_cmH2O[ok] / ps_true - 1)) <= 0.015
    # k = k0 Q, m = m0 / Q (k0 = 80 N/m, m0 = 0.125 g: SPEC's standard set).
    np.testing.assert_allclose(p.k1_N_per_m, 80 * p.Q, rtol=1e-12)
    np.testing.assert_allclose(p.m1_g, 0.125 / p.Q, rtol=1e-12)
    assert set(p.fit) == {"time_s", "exp_mm", "model_mm"}
    # The gap (the default): the same glide within verify's bars.
    rec = glissando.simulate(duration=0.27, fs=3704, q=(1.0, 2.0),
                             ps=(8.0, 15.0), ramp="cosine", noise=0.01,
                             quant=0.02, seed=7)
    p = glissando.invert(rec, side="left")
    assert p.summary["observable"] == "gap" and p.summary["correlation"] >= 0.98
    ok = p.flags == "ok"
    assert ok.sum() > 0.8 * len(ok)
    q_true = np.interp(p.time_s[ok], rec.time_s, rec.Q)
    ps_true = np.interp(p.time_s[ok], rec.time_s, rec.ps_cmH2O)
    assert np.median(abs(p.Q[ok] / q_true - 1)) <= 0.003
    assert np.median(abs(p.ps_cmH2O[ok] / ps_true - 1)) <= 0.015
    # The noise refits widen the intervals, never narrow them, and leave
    # the estimate as it is; without them the summary says so.
    bare = glissando.invert(rec, side="left", noise_refits=0)
    assert p.summary["ps_noise_refits"] == 4 and bare.summary["ps_noise_refits"] == 0
    np.testing.assert_array_equal(p.ps_cmH2O, bare.ps_cmH2O)
    w, w0 = p.ps_hi_cmH2O / p.ps_lo_cmH2O, bare.ps_hi_cmH2O / bare.ps_lo_cmH2O
    assert np.all(w[ok] >= w0[ok] * (1 - 1e-12)) and np.any(w[ok] > w0[ok] * 1.01)


def test_both_sides_and_paper_method():
    rec = glissando.simulate(duration=0.2, fs=4000, q=(1.2, 1.6), ps=10,
                             q_asym=1.1, noise=0.005)
    both = glissando.invert(rec)
    assert both.meta["side"] == "both" and "q_asym" in both
    ok = both.flags == "ok"
    assert abs(np.median(both.q_asym[ok]) - 1.1) < 0.02
    assert set(both.fit) == {"time_s", "exp_left_mm", "model_left_mm",
                             "exp_right_mm", "model_right_mm"}
    paper = glissando.invert(rec, method="paper", side="mean",
                             max_iterations=50)
    assert paper.meta["method"] == "paper" and paper.summary["method"] == "paper"
    assert paper.summary["iterations"] <= 50


def test_bundled_example_as_the_cli_to_the_last_digit(cli, tmp_path):
    cli("invert", EXAMPLE, "-o", tmp_path / "params.csv", "--summary",
        tmp_path / "sum.json")
    p = glissando.invert(EXAMPLE)
    for col, fmt in (("Q", "%.6f"), ("ps_cmH2O", "%.5f"),
                     ("ps_mean_cmH2O", "%.5f"), ("time_s", "%.6f")):
        mine = ["nan" if not np.isfinite(v) else fmt % v for v in p[col]]
        assert mine == numbers(tmp_path / "params.csv", col), col
    # The whole table, written by the library from Python, is the CLI's.
    glissando.write_params(tmp_path / "py.csv", p, source=EXAMPLE)
    assert (tmp_path / "py.csv").read_text() == (tmp_path / "params.csv").read_text()
    import json
    cli_sum = json.loads((tmp_path / "sum.json").read_text())
    for k in cli_sum:
        if k != "elapsed_s":
            assert p.summary[k] == cli_sum[k], k


def test_short_clip_gets_the_stationary_fit():
    # 30 ms at 4000 fps, constant Q 1.3 and Ps 10 cm H2O: fewer than two
    # whole cycles per analysis frame, so constant parameters, one row,
    # checked as a self-sustained oscillation, near the truth.
    rec = glissando.simulate(duration=0.03, fs=4000, q=1.3, ps=10.0)
    p = glissando.invert(rec)
    assert p.summary["fit_kind"] == "stationary" and p.summary["limit_cycle"]
    assert p.summary["observable"] == "gap" and len(p.Q) == 1
    assert abs(p.Q[0] / 1.3 - 1) < 0.005 and abs(p.ps_cmH2O[0] / 10 - 1) < 0.03
    fixed = glissando.invert(rec, rest_opening=(5, 5), fit_kind="stationary")
    assert abs(fixed.summary["rest_opening_mm2"] - 5) < 1e-9
    with pytest.raises(glissando.Error):
        glissando.invert(rec, fit_kind="sometimes")


def test_ps_in_two_parts_and_the_scale_invariance():
    # SPEC section 1, "Scale": the trajectories fix Ps only relative to the
    # tissue. ps_rel is Ps over its mean; a reference pressure sets the
    # absolute scale (the mean over the span is the reference) and leaves
    # ps_rel as it is; a recording without a stated tissue or a length is
    # on SH95's scale with an interval that reaches over the prior's range.
    r = glissando.simulate(q=(1.2, 2.0), ps=(8.0, 11.0), duration=0.4, noise=0.01,
                           quant=0.02, seed=3)
    res = glissando.invert(r)
    assert res.summary["ps_scale"] == "stated" and res.summary["ps_absolute_known"]
    ok = np.isfinite(res.ps_rel)
    assert abs(np.mean(res.ps_rel[ok]) - 1.0) < 1e-9
    assert np.all(res.ps_rel_lo[ok] <= res.ps_rel[ok]) and np.all(res.ps_rel[ok] <= res.ps_rel_hi[ok])
    ref = glissando.invert(r, ps_reference=(20.0, 0.02))
    assert ref.summary["ps_scale"] == "reference"
    assert abs(np.mean(ref.ps_cmH2O[ok]) / 20.0 - 1.0) < 1e-4
    assert np.allclose(ref.ps_rel[ok], res.ps_rel[ok], rtol=1e-9)
    # The masses and stiffnesses follow the scale (m / Ps is invariant).
    assert np.allclose(ref.m1_g[ok] / ref.ps_cmH2O[ok], res.m1_g[ok] / res.ps_cmH2O[ok], rtol=2e-3)
    prior = glissando.invert(r, ps_scale="prior")
    assert not prior.summary["ps_absolute_known"]
    lo, hi = prior.summary["ps_scale_interval"]
    assert lo <= 1.0 <= hi and hi / lo > 3.0
    with pytest.raises(glissando.Error):
        glissando.invert(r, ps_scale="reference")
    with pytest.raises(glissando.Error):
        glissando.invert(r, ps_reference=-3)
