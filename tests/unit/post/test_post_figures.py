"""Figures: axis labels carry units (checked on the Axes before saving); every plot_* function
writes a non-empty PNG (smoke)."""

import re

import numpy as np
import pytest

from aajet.post import (
    axial_profile,
    axial_profile_figure,
    concentration_figure,
    gas_exit_figure,
    gas_exit_profile,
    plane_statistics,
    plane_summary,
    plot_axial_profile,
    plot_concentration,
    plot_gas_exit,
    plot_radial_velocity,
    plot_region_shares,
    plot_theory_comparison,
    plot_turbophoresis,
    radial_velocity_figure,
    region_shares_figure,
    theory_comparison_figure,
    turbophoresis_figure,
)
from aajet.theory.particle_velocity import centreline_velocity

R, L = 0.14e-3, 7e-3
D = 27e-6  # particle diameter
UNIT = re.compile(r"\[[^\]]+\]")


@pytest.fixture(scope="module")
def results():
    rng = np.random.default_rng(0)

    def crossings(n, radius, seed):
        g = np.random.default_rng(seed)
        r = radius * np.sqrt(g.random(n))
        phi = 2 * np.pi * g.random(n)
        pos = np.column_stack([r * np.cos(phi), r * np.sin(phi), np.zeros(n)])
        ur = (1 + 3 * (r / radius) ** 2) * g.standard_normal(n)
        vel = np.column_stack([ur * np.cos(phi), ur * np.sin(phi), 90 * (1 - 0.5 * (r / R) ** 2)])
        return {"time": 0.3e-3 + 1.2e-3 * g.random(n), "position": pos, "velocity": vel}

    ex = plane_statistics(
        crossings(3000, R, 1),
        R,
        name="exit",
        z=L,
        end_time=1.5e-3,
        gas_centerline_exit_velocity=300.0,
    )
    jet = plane_statistics(
        crossings(3000, 1.5 * R, 2),
        R,
        name="free_jet",
        z=L + 0.5e-3,
        outer_radius=2 * R,
        end_time=1.5e-3,
        gas_centerline_exit_velocity=300.0,
    )
    z = rng.uniform(0, L + 0.5e-3, 2000)
    snap = {
        "time": 1e-3,
        "position": np.column_stack([0 * z, 0 * z, z]),
        "velocity": np.column_stack([0 * z, 0 * z, 90 * np.sqrt(z / L)]),
        "drag_force": np.column_stack([0 * z, 0 * z, 2e-6 * np.exp(-z / 2e-3)]),
    }
    ax = axial_profile([snap], z_max=L + 0.5e-3, nozzle_radius=R, nozzle_length=L)
    g = (np.arange(-6, 6) + 0.5) * 25e-6
    x, y = (a.ravel() for a in np.meshgrid(g, g))
    c = np.vstack([np.column_stack([x, y, np.full(x.size, L + s)]) for s in (-20e-6, 20e-6)])
    r2 = c[:, 0] ** 2 + c[:, 1] ** 2
    n = len(c)
    u = np.column_stack([np.zeros(n), np.zeros(n), 300 * (1 - r2 / (2 * R) ** 2)])
    gas = gas_exit_profile(
        c, np.full(n, 2.0), u, np.full(n, 1.9e5), 50 + 1e10 * r2, 1e8 * (1 + r2 / R**2), L, R
    )
    theory = centreline_velocity(
        0.70e6, 293.15, 101325.0, 2 * R, L, 27e-6, 3950.0, free_jet_length=0.5e-3
    )
    return {"exit": ex, "jet": jet, "axial": ax, "gas": gas, "theory": theory}


def builders(res):
    cases = {"exit": res["exit"], "free jet": plane_summary(res["jet"])}
    return {
        "axial": lambda: axial_profile_figure(res["axial"]),
        "theory": lambda: theory_comparison_figure(res["axial"], res["theory"], res["axial"]),
        "radial_velocity": lambda: radial_velocity_figure([res["exit"], res["jet"]], D),
        "concentration": lambda: concentration_figure([res["exit"], res["jet"]], D),
        "regions": lambda: region_shares_figure(cases),
        "turbophoresis": lambda: turbophoresis_figure([res["exit"], res["jet"]], D),
        "gas": lambda: gas_exit_figure({"0.60 MPa": res["gas"], "copy": res["gas"]}),
    }


@pytest.mark.parametrize(
    "name",
    ["axial", "theory", "radial_velocity", "concentration", "regions", "turbophoresis", "gas"],
)
def test_axis_labels_carry_units_and_axes_have_data(results, name):
    fig = builders(results)[name]()
    axes = fig.axes
    assert axes
    xlabels = [a.get_xlabel() for a in axes if a.get_xlabel()]
    assert xlabels, "no x label"
    for a in axes:
        assert UNIT.search(a.get_ylabel()), f"{name}: y label {a.get_ylabel()!r} without unit"
        assert a.has_data()
    for xl in xlabels:
        assert UNIT.search(xl), f"{name}: x label {xl!r} without unit"
    assert any(a.get_legend() is not None for a in axes) or fig.legends


@pytest.mark.smoke
def test_each_plot_function_writes_a_png(results, tmp_path):
    r = results
    paths = [
        plot_axial_profile(r["axial"], tmp_path / "axial.png"),
        plot_theory_comparison(r["axial"], r["theory"], tmp_path / "theory.png"),
        plot_radial_velocity([r["exit"], r["jet"]], tmp_path / "radial.png"),
        plot_concentration(r["exit"], tmp_path / "conc.png"),
        plot_region_shares({"exit": r["exit"], "jet": r["jet"]}, tmp_path / "regions.png"),
        plot_turbophoresis(r["exit"], tmp_path / "gstar.png"),
        plot_gas_exit(r["gas"], tmp_path / "figures" / "gas.png"),
    ]
    for p in paths:
        data = p.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
    assert not list(tmp_path.rglob(".*.tmp"))


def _texts(fig):
    """Every title, axis label and legend text of a figure."""
    out = [fig.get_suptitle()] if fig.get_suptitle() else []
    for legend in fig.legends:
        out += [t.get_text() for t in legend.get_texts()]
    for a in fig.axes:
        out += [a.get_title(), a.get_xlabel(), a.get_ylabel()]
        legend = a.get_legend()
        if legend is not None:
            out += [t.get_text() for t in legend.get_texts()]
    return [t for t in out if t]


def _reference_lines(ax):
    """axvline / axhline lines of an Axes: (line, 'v' or 'h', position)."""
    out = []
    for line in ax.get_lines():
        x, y = np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)
        if x.size == 2 and x[0] == x[1] and list(y) == [0.0, 1.0]:
            out.append((line, "v", x[0]))
        elif y.size == 2 and y[0] == y[1] and list(x) == [0.0, 1.0]:
            out.append((line, "h", y[0]))
    return out


@pytest.mark.parametrize(
    "name",
    ["axial", "theory", "radial_velocity", "concentration", "regions", "turbophoresis", "gas"],
)
def test_figures_read_as_a_paper_reader_expects(results, name):
    """A title; no registry code name in any text; error bars explained where drawn; every
    reference line labelled in the legend or annotated beside it."""
    from aajet.post.names import WORDS

    fig = builders(results)[name]()
    texts = _texts(fig)
    assert any(a.get_title() for a in fig.axes) or fig.get_suptitle(), f"{name}: no title"
    for code in (k for k in WORDS if "_" in k):
        assert not any(code in t for t in texts), f"{name}: code name {code!r} in {texts}"
    has_error_bars = any(c.__class__.__name__ == "ErrorbarContainer"
                         for a in fig.axes for c in a.containers)  # fmt: skip
    if has_error_bars:
        assert any("standard error" in t for t in texts), f"{name}: error bars unexplained"
    # a reference line is explained by the legend entry of its style, or by a note beside it
    labelled = {(str(line.get_color()), line.get_linestyle()) for a in fig.axes
                for line in a.get_lines() if not line.get_label().startswith("_")}  # fmt: skip
    for a in fig.axes:
        notes = [t.xy for t in a.texts if hasattr(t, "xy")]
        for line, kind, pos in _reference_lines(a):
            annotated = any(abs(xy[0] - pos) < 1e-12 for xy in notes) if kind == "v" else False
            style = (str(line.get_color()), line.get_linestyle())
            assert style in labelled or annotated, (
                f"{name}: unexplained reference line at {kind} = {pos}"
            )


def test_concentration_axis_fits_the_data(results):
    """The radial axis ends one bin beyond the outermost crossing, at least at the wall."""
    fig = concentration_figure([results["exit"]])
    right = fig.axes[0].get_xlim()[1]
    p = results["exit"]
    last = np.flatnonzero(p.concentration.count > 0)[-1]
    assert R * 1e3 <= right <= 1.02 * p.bins.edges[min(last + 2, p.bins.size)] * 1e3 + 1e-12
    # the free-jet plane's bins reach 2 R; the axis follows the data, not the bins
    jet = results["jet"]
    fig = concentration_figure([jet])
    last = np.flatnonzero(jet.concentration.count > 0)[-1]
    assert fig.axes[0].get_xlim()[1] <= 1.02 * jet.bins.edges[min(last + 2, jet.bins.size)] * 1e3


@pytest.mark.parametrize("name", ["radial_velocity", "concentration", "turbophoresis"])
def test_the_band_no_particle_centre_reaches_is_shaded_and_labelled(results, name):
    """R − d/2 < r′ < R holds no exit crossing: shaded, with the radius in the legend."""
    fig = builders(results)[name]()
    assert any("r′ > R − d/2 = 0.1265 mm: no particle centre fits in the nozzle" in t
               for t in _texts(fig))  # fmt: skip
    spans = [p for a in fig.axes for p in a.patches if (p.get_label() or "").startswith("r′ > R")]
    extent = spans[0].get_window_extent().transformed(spans[0].axes.transData.inverted())
    assert extent.x0 == pytest.approx((R - D / 2) * 1e3) and extent.x1 == pytest.approx(R * 1e3)


def test_a_bin_of_one_crossing_is_an_open_marker_without_error_bar(results):
    """One crossing has no standard error: not drawn as if it were exact."""
    from dataclasses import replace

    v = results["exit"].axial_velocity
    count, sem = v.count.copy(), v.sem.copy()
    count[0], sem[0] = 1, np.nan
    p = replace(results["exit"], axial_velocity=replace(v, count=count, sem=sem))
    fig = radial_velocity_figure([p])
    ax = fig.axes[0]
    open_markers = [line for line in ax.get_lines() if line.get_markerfacecolor() == "none"]
    assert len(open_markers) == 1 and open_markers[0].get_xdata()[0] == p.bins.centres[0] * 1e3
    assert "one crossing in the bin: no standard error" in _texts(fig)
    bars = next(c for c in ax.containers if c.__class__.__name__ == "ErrorbarContainer")
    assert np.isnan(bars.lines[0].get_ydata()[0])  # the error-bar series leaves it out


def test_the_drag_panel_has_its_standard_error_band(results):
    fig = axial_profile_figure(results["axial"])
    assert "magnitude |F_d|: ± 1 standard error" in _texts(fig)
