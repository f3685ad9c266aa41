"""Figures draw exactly the data they are given, in the paper's colours and symbols."""

import os
import sys

import numpy as np
import pytest
from matplotlib.colors import to_rgba

sys.path.insert(0, os.path.dirname(__file__))
from _diagram_synthetic import BOUND, RING, synthetic_diagram  # noqa: E402

from ddecont import plotting  # noqa: E402


@pytest.fixture(scope="module")
def diagram():
    return synthetic_diagram()


def _lines_by_color(ax):
    out = {}
    for ln in ax.lines:
        out.setdefault(to_rgba(ln.get_color()), []).append(ln)
    return out


def test_fig1a_draws_the_curves_in_blue_and_red_with_the_band(diagram):
    fig = plotting.stability_diagram_figure(diagram)
    ax = fig.axes[0]
    assert fig.get_size_inches()[0] == pytest.approx(3.4)
    by = _lines_by_color(ax)
    blue = [ln for ln in by[to_rgba("tab:blue")] if ln.get_linestyle() == "-"]
    red = [ln for ln in by[to_rgba("tab:red")] if ln.get_linestyle() == "-"]
    a = np.linspace(0.5, 5.0, 41)
    np.testing.assert_allclose(blue[0].get_xdata(), a)
    np.testing.assert_allclose(blue[0].get_ydata(), RING(a))
    np.testing.assert_allclose(red[0].get_ydata(), BOUND(a))
    band = ax.collections[0]
    path = band.get_paths()[0]
    assert path.contains_point((3.0, 0.5 * (RING(3.0) + BOUND(3.0))))  # data coordinates
    assert not path.contains_point((3.0, BOUND(3.0) - 0.05))
    assert not path.contains_point((3.0, RING(3.0) + 0.5))
    assert ax.get_xlabel() == "$a$" and ax.get_ylabel() == r"$\tau$"
    texts = {t.get_text() for t in ax.texts}
    assert {"ring", "ring + rotating", "rotating"} <= texts
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend[:3] == ["bistable", "ring: Hopf", "rotating: saddle-node / double-Hopf"]
    # simulation points: blue circle, blue square (split ring), red circle, open markers
    marks = {(ln.get_marker(), to_rgba(ln.get_markeredgecolor())): (ln.get_xdata()[0],
                                                                      ln.get_ydata()[0])
             for ln in ax.lines if ln.get_linestyle() == "None"}
    assert marks[("o", to_rgba("tab:blue"))] == pytest.approx((2.0, 2.0))
    assert marks[("s", to_rgba("tab:blue"))] == pytest.approx((2.0, 2.0))
    assert marks[("o", to_rgba("tab:red"))] == pytest.approx((3.0, 0.85))


def test_appendix_zoom_colours_and_codim2_labels(diagram):
    ax = plotting.appendix_zoom_figure(diagram).axes[0]
    by = _lines_by_color(ax)
    assert to_rgba("m") in by and to_rgba("tab:red") in by and to_rgba("tab:blue") in by
    labels = sorted(t.get_text() for t in ax.texts)
    assert labels == ["DH", "ZH"]  # duplicates across curves drawn once
    (a0, a1), (t0, t1) = ax.get_xlim(), ax.get_ylim()
    assert a0 < 2.0 < 2.5 < a1 and t0 < BOUND(2.0) < t1


def test_frequencies_plot_omega_c_against_tau_and_omega_1_against_a(diagram):
    fig = plotting.frequencies_figure(diagram)
    ax1, ax2 = fig.axes
    assert (ax1.get_xlabel(), ax1.get_ylabel()) == (r"$\tau$", r"$\omega_c$")
    assert (ax2.get_xlabel(), ax2.get_ylabel()) == ("$a$", r"$\omega_1$")
    x, y = ax1.lines[0].get_xdata(), ax1.lines[0].get_ydata()
    a = 2.0 / (x - 1.0)  # invert tau = 1 + 2/a
    np.testing.assert_allclose(y, 0.5 + 0.1 * a)
    assert x.max() <= 4.5
    x, y = ax2.lines[0].get_xdata(), ax2.lines[0].get_ydata()
    np.testing.assert_allclose(y, 0.3 * x)  # omega_1 = min(0.3 a, 0.3 a + 1)


def test_save_writes_each_format_and_vector_files_are_vector(diagram, tmp_path):
    paths = plotting.save_diagram_figures(diagram, tmp_path, "png,svg,pdf")
    names = sorted(os.path.basename(p) for p in paths)
    assert names == sorted(f"{n}.{e}" for n in ("appendix_zoom", "frequencies",
                                                 "stability_diagram") for e in ("pdf", "png", "svg"))
    png = (tmp_path / "stability_diagram.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    svg = (tmp_path / "stability_diagram.svg").read_text()
    assert "<svg" in svg and "<path" in svg and "ring + rotating" in svg  # text kept as text
    assert (tmp_path / "frequencies.pdf").read_bytes()[:5] == b"%PDF-"
    assert not [p for p in os.listdir(tmp_path) if ".tmp" in p]


@pytest.mark.parametrize("fmt", ["jpeg", "", "png,gif"])
def test_unknown_format_is_a_value_error(diagram, tmp_path, fmt):
    with pytest.raises(ValueError, match="format"):
        plotting.save_diagram_figures(diagram, tmp_path, fmt)


def test_plots_accept_the_json_dict_and_an_empty_diagram(diagram):
    import matplotlib.pyplot as plt

    ax = plotting.plot_stability_diagram(diagram.to_dict())
    assert len(ax.lines) >= 2
    empty = {"params": diagram.params, "curves": {}, "points": []}
    for fn in (plotting.plot_stability_diagram, plotting.plot_appendix_zoom,
               plotting.plot_ring_frequency, plotting.plot_double_hopf_frequency):
        fn(empty, ax=plt.figure().add_subplot(), **({"legend": False} if "zoom" in fn.__name__
                                                       else {}))
    plt.close("all")
