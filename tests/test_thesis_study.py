"""The thesis's design study (eq. 2.14): study definition, best-of-nine, continuous optimum,
least-squares refit, cross-validation, Sobol indices and the fitted law's JSON."""

from __future__ import annotations

import math

import numpy as np
import pytest

import smoothride as sr
from smoothride.design import laws
from smoothride.design.equations import (
    EQ_2_14_COEFFICIENTS,
    EQ_2_14_RANGES,
    valve_frequency_polynomial,
    valve_natural_frequency,
)
from smoothride.errors import ConfigError, ParameterError
from smoothride.studies import regression, sobol
from smoothride.thesis import analysis as ta
from smoothride.thesis import study as ts
from tests.conftest import run_cli

INCH = 0.0254


# --------------------------------------------------------------------------- test functions


def normal_equations(terms: laws.TermSet, area_ratio, wheel_frequency, target) -> np.ndarray:
    """CURVEFIT's own route (Appendix F): solve X^T X a = X^T y, unscaled, by elimination.

    Parameters
    ----------
    terms : TermSet
        The law's terms.
    area_ratio, wheel_frequency : array_like
        A/Ac [-] and omega_2 [rad/s] of the data points.
    target : array_like
        The best valve natural frequency [rad/s] at those points.

    Returns
    -------
    ndarray
        One coefficient per term, as :func:`least_squares` gives them [rad/s per term unit].
    """
    x = terms.design_matrix(area_ratio, wheel_frequency)
    y = regression._target(terms, target)
    return np.linalg.solve(x.T @ x, x.T @ y)


def ishigami(x, a: float = 7.0, b: float = 0.1) -> np.ndarray:
    """Ishigami test function on [-pi, pi]^3: sin x1 + a sin^2 x2 + b x3^4 sin x1.

    Parameters
    ----------
    x : array_like
        Inputs, shape (m, 3), each in [-pi, pi] [-].
    a, b : float
        The function's constants [-].

    Returns
    -------
    ndarray
        f(x), shape (m,) [-].
    """
    x = np.asarray(x, dtype=float)
    return np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0])


def ishigami_indices(a: float = 7.0, b: float = 0.1) -> tuple[np.ndarray, np.ndarray]:
    """Analytic first-order and total Sobol indices of :func:`ishigami`.

    Parameters
    ----------
    a, b : float
        The function's constants [-].

    Returns
    -------
    first, total : ndarray
        The three first-order and total indices [-].
    """
    v1 = 0.5 * (1 + b * math.pi**4 / 5) ** 2
    v2 = a**2 / 8
    v13 = b**2 * math.pi**8 * (1 / 18 - 1 / 50)
    v = v1 + v2 + v13
    return np.array([v1, v2, 0.0]) / v, np.array([v1 + v13, v2, v13]) / v


@pytest.fixture(scope="module")
def small_study():
    """The shipped study with 6 combinations (same file, same Sobol engine, fewer rows)."""
    return ts.load_thesis_study(n_combinations=6)


@pytest.fixture(scope="module")
def small_search(small_study):
    return ts.continuous_optimum(small_study)


def test_study_file_ships_with_the_package_and_has_669_combinations_by_9_frequencies():
    study = ts.load_thesis_study()
    assert study.n_combinations == 669
    np.testing.assert_allclose(study.frequencies, np.arange(20.0, 181.0, 20.0))
    assert dict(study.fixed) == {"valve.area_ratio": 2.5, "valve.damping_ratio": 0.25}
    assert study.duration == pytest.approx(1.3)
    assert study.raw["input"] == {"type": "step", "height": "1 in"}
    assert study.raw["base"]["valve_travel"] == "needed"
    assert len(study.names) == 8


def test_study_ranges_match_those_printed_with_eq_2_14():
    study = ts.load_thesis_study()
    paths = {"orifice_area": "damper.orifice_area", "piston_area": "damper.piston_area",
             "tire_rate": "vehicle.tire_rate", "unsprung_mass": "vehicle.unsprung_mass"}
    for name, low, high, _, _ in EQ_2_14_RANGES:
        lo, hi = study.bounds[study.names.index(paths[name])]
        assert lo == pytest.approx(low, rel=1e-9) and hi == pytest.approx(high, rel=1e-9)
        col = study.column(paths[name])
        assert low <= col.min() and col.max() <= high
    # and the printed values in inch-pound-second
    ips = {ts.SYMBOLS[p][0]: study.bounds[study.names.index(p)] * ts.SYMBOLS[p][1] for p in study.names}
    np.testing.assert_allclose(ips["Ac"], [0.005, 0.09], rtol=1e-9)
    np.testing.assert_allclose(ips["A"], [0.375, 1.6], rtol=1e-9)
    np.testing.assert_allclose(ips["Kt"], [600, 1850], rtol=1e-9)
    np.testing.assert_allclose(ips["m2"], [0.2, 0.55], rtol=1e-9)
    # our ranges around the medium car (3.0, 100, 0.1, 0.0001) contain it
    for sym, medium in (("m1", 3.0), ("k", 100.0), ("Cv", 0.1), ("Cb", 0.0001)):
        assert ips[sym][0] < medium < ips[sym][1]


def test_reduced_study_uses_the_first_rows_of_the_same_sobol_sequence(small_study):
    full = ts.load_thesis_study()
    np.testing.assert_allclose(small_study.combinations, full.combinations[:6])


def test_best_of_nine_is_the_grid_minimum_of_independent_simulations(small_study, small_search):
    grid, _ = small_search
    from smoothride.studies.cases import apply
    from smoothride.thesis.presets import thesis_car

    car0 = thesis_car(1)
    names = small_study.names + ("valve.area_ratio", "valve.damping_ratio", "valve.natural_frequency")
    for i in (0, 3):
        jerks = []
        for w in small_study.frequencies:
            row = np.concatenate([small_study.combinations[i], [2.5, 0.25, w]])
            car = apply(car0, names, row, {"base": {"valve_travel": "needed", "design_step": "1 in"}})
            jerks.append(sr.simulate(car, sr.Step(INCH), 1.3).summary().max_jerk)
        jerks = np.array(jerks)
        np.testing.assert_allclose(grid.jerk[i], jerks, rtol=1e-9)
        assert grid.best_frequency[i] == small_study.frequencies[np.argmin(jerks)]
        assert grid.best_jerk[i] == pytest.approx(jerks.min(), rel=1e-12)


def test_continuous_optimum_is_never_worse_than_best_of_nine(small_study, small_search):
    grid, opt = small_search
    assert np.all(opt.jerk <= grid.best_jerk)
    # the reported optimum is the objective at the reported frequency (same objective, re-run)
    again = ts.peak_jerk(small_study, small_study.combinations, opt.frequency)
    np.testing.assert_allclose(again, opt.jerk, rtol=1e-12)
    # inside the bracket around the best grid value, bracket narrowed to xtol = 1 rad/s
    f = small_study.frequencies
    lo = f[np.maximum(grid.best_index - 1, 0)]
    hi = f[np.minimum(grid.best_index + 1, f.size - 1)]
    assert np.all((lo <= opt.frequency) & (opt.frequency <= hi))
    assert np.all(np.diff(opt.bracket, axis=1) <= 1.0)


def test_refine_finds_the_minimum_of_a_known_kinked_objective(monkeypatch, small_study):
    """Golden section on max(first peak, second peak): the kink at 77 rad/s is found to xtol."""
    kink = 77.0

    def fake(study, rows, frequencies, setup=None):
        w = np.broadcast_to(np.asarray(frequencies, dtype=float), (np.atleast_2d(rows).shape[0],))
        return np.maximum(200.0 - w, 3.0 * (w - kink) + 200.0 - kink)

    monkeypatch.setattr(ts, "peak_jerk", fake)
    monkeypatch.setattr(ts, "_setup", lambda study: None)
    grid, opt = ts.continuous_optimum(small_study, xtol=0.1)
    assert np.all(grid.best_frequency == 80.0)
    np.testing.assert_allclose(opt.frequency, kink, atol=0.1)


def test_least_squares_recovers_eq_2_14_from_its_own_values():
    rng = np.random.default_rng(3)
    ac, a_ = rng.uniform(0.005, 0.09, 300), rng.uniform(0.375, 1.6, 300)
    kt, m2 = rng.uniform(600, 1850, 300), rng.uniform(0.2, 0.55, 300)
    r, w = a_ / ac, np.sqrt(kt / m2)
    coef = regression.least_squares(laws.EQ_2_14_TERMS, r, w, valve_frequency_polynomial(r, w))
    np.testing.assert_allclose(coef, EQ_2_14_COEFFICIENTS, rtol=1e-8)
    np.testing.assert_allclose(laws.evaluate(laws.EQ_2_14_TERMS, coef, r, w), valve_frequency_polynomial(r, w),
                               rtol=1e-10, atol=1e-9)
    assert len(laws.EQ_2_14_TERMS) == 14  # as printed (CURVEFIT's listing shows its 12-term example)


def test_curvefits_normal_equations_give_the_least_squares_coefficients():
    """CURVEFIT's own route (the normal equations, Appendix F) and :func:`least_squares` (scaled
    orthogonal factorisation) give the same coefficients: eq. 2.14's from its own values, and
    those of a noisy linear law."""
    rng = np.random.default_rng(3)
    ac, a_ = rng.uniform(0.005, 0.09, 300), rng.uniform(0.375, 1.6, 300)
    kt, m2 = rng.uniform(600, 1850, 300), rng.uniform(0.2, 0.55, 300)
    r, w = a_ / ac, np.sqrt(kt / m2)
    np.testing.assert_allclose(normal_equations(laws.EQ_2_14_TERMS, r, w, valve_frequency_polynomial(r, w)),
                               EQ_2_14_COEFFICIENTS, rtol=1e-8)
    y = 50 + 0.2 * r + 0.3 * w + rng.normal(0, 2, 300)
    lin = laws.TermSet("lin", ((0, 0), (1, 0), (0, 1)))
    np.testing.assert_allclose(normal_equations(lin, r, w, y), regression.least_squares(lin, r, w, y), rtol=1e-10)


def test_kfold_predictions_come_from_laws_that_never_saw_the_point():
    rng = np.random.default_rng(0)
    a, w = rng.uniform(5, 300, 97), rng.uniform(30, 100, 97)
    y = 50 + 0.2 * a + 0.3 * w + rng.normal(0, 2, 97)
    folds = regression.kfold_indices(97, 10, seed=4)
    assert sorted(np.concatenate(folds).tolist()) == list(range(97))
    assert max(map(len, folds)) - min(map(len, folds)) <= 1

    def spy(at, wt, yt):
        seen = set(at.tolist())
        inner = regression.fixed_terms(laws.TermSet("lin", ((0, 0), (1, 0), (0, 1))))(at, wt, yt)

        def law(a2, w2):
            assert not seen.intersection(a2.tolist()), "a held-out point was in the training fold"
            return inner(a2, w2)

        return law

    pred, cv = regression.cross_validate(spy, a, w, y, k=10, seed=4)
    terms = laws.TermSet("lin", ((0, 0), (1, 0), (0, 1)))
    for fold in folds:
        train = np.setdiff1d(np.arange(97), fold)
        coef = regression.least_squares(terms, a[train], w[train], y[train])
        np.testing.assert_allclose(pred[fold], laws.evaluate(terms, coef, a[fold], w[fold]), rtol=1e-12)
    in_sample = regression.fit_errors(laws.evaluate(terms, regression.least_squares(terms, a, w, y), a, w), y)
    assert cv["rms"] > in_sample["rms"]  # held-out error exceeds the training error on noisy data
    assert cv["n"] == 97


def test_sobol_indices_reproduce_the_analytic_ishigami_indices():
    """Ishigami (a = 7, b = 0.1): S = (0.314, 0.442, 0), ST = (0.558, 0.442, 0.244); scipy's
    Saltelli 2010 estimator at N = 2048 within 0.01, and each 95 % interval holds the exact value."""
    first, total = ishigami_indices()
    np.testing.assert_allclose(first, [0.3139, 0.4424, 0.0], atol=5e-4)
    np.testing.assert_allclose(total, [0.5576, 0.4424, 0.2437], atol=5e-4)
    s = sobol.sobol_indices(ishigami, [[-math.pi, math.pi]] * 3, n=2048, seed=1, n_bootstrap=200)
    assert s.names == ("x1", "x2", "x3") and s.n_base == 2048
    np.testing.assert_allclose(s.first, first, atol=0.01)
    np.testing.assert_allclose(s.total, total, atol=0.01)
    assert np.all((s.first_ci[:, 0] <= first) & (first <= s.first_ci[:, 1]))
    assert np.all((s.total_ci[:, 0] <= total) & (total <= s.total_ci[:, 1]))


def test_sobol_indices_of_several_outputs_equal_those_of_each_alone():
    bounds = [[-math.pi, math.pi]] * 3

    def two(x):
        return np.stack([ishigami(x), x[:, 0] + 2 * x[:, 1] + x[:, 2]], axis=1)

    both = sobol.sobol_indices(two, bounds, n=256, seed=2, n_bootstrap=50)
    alone = sobol.sobol_indices(ishigami, bounds, n=256, seed=2, n_bootstrap=50)
    assert len(both) == 2
    np.testing.assert_allclose(both[0].first, alone.first, rtol=0, atol=1e-12)
    np.testing.assert_allclose(both[0].total_ci, alone.total_ci, rtol=0, atol=1e-12)
    # x1 + 2 x2 + x3 on equal ranges: S = ST = (1, 4, 1) / 6
    np.testing.assert_allclose(both[1].first, np.array([1, 4, 1]) / 6, atol=0.01)
    np.testing.assert_allclose(both[1].total, np.array([1, 4, 1]) / 6, atol=0.01)


def test_sobol_indices_refuse_a_base_sample_not_a_power_of_two_and_failed_runs():
    bounds = [[-math.pi, math.pi]] * 3
    with pytest.raises(ParameterError, match="n = 1000: must be a power of 2"):
        sobol.sobol_indices(ishigami, bounds, n=1000)
    with pytest.raises(ParameterError, match="non-finite outputs"):
        sobol.sobol_indices(lambda x: np.where(x[:, 0] > 3.0, np.nan, ishigami(x)), bounds, n=64)
    refused = run_cli("thesis-study", "--n", "6", "--sobol", "100")
    assert refused.exit_code == 2 and "power of 2" in refused.stderr


def test_sensitivity_of_the_optimum_is_carried_by_eq_2_14s_four_inputs(small_study):
    """Sobol indices of the thesis study on a small base sample (N = 32, 320 optimisations): the
    optimum omega_n depends on Ac, A, Kt, m2 (eq. 2.14's inputs) far more than on m1, k, Cv, Cb,
    and hardly on the sprung mass, as the N = 1024 study finds."""
    s_opt, s_pen = ta.sensitivity(small_study, n_base=32, n_bootstrap=100)
    assert s_opt.names == s_pen.names == ("Ac", "A", "Kt", "m2", "m1", "k", "Cv", "Cb")
    assert s_opt.n_base == s_pen.n_base == 32
    total = dict(zip(s_opt.names, s_opt.total))
    assert min(total[n] for n in ("Ac", "A", "Kt", "m2")) > 2 * max(total[n] for n in ("m1", "k", "Cv", "Cb"))
    assert total["m1"] < 0.01
    assert np.all(np.isfinite(s_pen.first)) and np.all(s_pen.total_ci[:, 0] <= s_pen.total_ci[:, 1])


def test_fitted_law_json_round_trips(tmp_path):
    terms = regression.log_polynomial(2)
    c = laws.FittedCoefficients(terms, (4.1, 0.2, -0.01, 0.003, 0.004, -0.002),
                               valid={"area_ratio": [4.0, 320.0]}, info={"note": "test"})
    path = laws.save_coefficients(c, tmp_path / "law.json")
    back = laws.load_coefficients(path)
    assert back == c
    r, w = np.array([5.0, 50.0, 300.0]), np.array([35.0, 60.0, 95.0])
    np.testing.assert_array_equal(laws.fitted_law(back)(r, w), laws.fitted_law(c)(r, w))
    assert laws.fitted_law(back.to_dict())(50.0, 60.0) == laws.fitted_law(c)(50.0, 60.0)


def test_eq_2_14_as_coefficients_is_the_design_equation():
    law = laws.fitted_law(laws.eq_2_14_coefficients())
    r, w = np.linspace(4.2, 320, 40), np.linspace(33, 96, 40)
    np.testing.assert_allclose(law(r, w), valve_natural_frequency(r, w), rtol=1e-12)


def test_load_coefficients_rejects_other_json(tmp_path):
    p = tmp_path / "x.json"
    p.write_text('{"coefficients": [1]}')
    with pytest.raises(ConfigError, match="format"):
        laws.load_coefficients(p)


def test_run_thesis_study_table_and_eq_2_14_penalty(small_study):
    frame = ts.run_thesis_study(small_study)
    assert len(frame) == 6
    assert np.all(frame["optimum_jerk"] <= frame["best_of_grid_jerk"])
    np.testing.assert_allclose(frame["eq_2_14"], valve_natural_frequency(frame["area_ratio"], frame["wheel_frequency"]))
    np.testing.assert_allclose(frame["eq_2_14_penalty"], frame["eq_2_14_jerk"] / frame["optimum_jerk"])
    again = ts.peak_jerk(small_study, small_study.combinations, frame["eq_2_14"].to_numpy())
    np.testing.assert_allclose(frame["eq_2_14_jerk"], again, rtol=1e-12)


def test_shipped_fitted_law_is_sane_for_the_thesis_car():
    """The refitted law at the medium car (A/Ac = 1/0.0183, omega_2 = sqrt(1200/0.3)) gives about
    the 94 rad/s our simulation finds best there, not eq. 2.14's 65."""
    law = laws.fitted_law(laws.thesis_study_coefficients())
    w = law(1.0 / 0.0183, math.sqrt(1200 / 0.3))
    assert 85.0 < w < 105.0
    assert valve_natural_frequency(1.0 / 0.0183, math.sqrt(1200 / 0.3)) == pytest.approx(65.0, abs=2.0)


def test_run_and_write_writes_results_report_and_a_loadable_law(tmp_path):
    import json

    import pandas as pd

    ta.run_and_write(24, out=tmp_path)
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["combinations"] == 24 and report["recommended"] in ta.CANDIDATES
    law = laws.fitted_law(laws.load_coefficients(tmp_path / "fitted_law.json"))
    frame = pd.read_parquet(tmp_path / "results.parquet")
    assert np.all(np.isfinite(law(frame["area_ratio"].to_numpy(), frame["wheel_frequency"].to_numpy())))
    assert report["jerk_penalty"]["best of nine"]["p05"] >= 1.0
