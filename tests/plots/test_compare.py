"""The figures of lwa compare (lwa.plots.compare): selection, fixed layouts, the data drawn."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from lwa.compare import sweep  # noqa: E402
from lwa.models import get_model  # noqa: E402
from lwa.plots import compare as pc  # noqa: E402


@pytest.fixture(scope="module", params=[1.5, 2.0])
def sw(request):
    # every model (twofield and pade use the default curve, a loop over predict)
    return sweep(
        [0.1, 0.27, 1.0],
        request.param,
        velocities=(0.5, 1.0),
        beads=160,
        workers=1,
        progress=False,
        models="m1,m2,sum,twofield,pade",
    )


def test_theory_curves_equal_each_models_curve(sw):
    # the default-curve models are predicted once for every quantity: the same numbers
    # as Model.curve, bit for bit (NaN where the model has no pulse)
    pc._predicted.cache_clear()
    for q in ("fwhm_strain", "fwhm_force", "width", "amplitude_constant"):
        grid, curves = pc.theory_curves(sw, q)
        for lab in sw.labellings:
            ot = pc._theory_on(grid, lab)
            for name in sw.models:
                ref = get_model(name).curve(q, ot, sw.k)
                np.testing.assert_array_equal(curves[(lab, name)], ref)
    assert pc._predicted.cache_info().misses == 2 * 2  # twofield, pade x two labellings


def test_theory_curves_returns_writable_copies(sw):
    for name in ("twofield", "m1"):  # a default curve, a model's own (both kept)
        _, a = pc.theory_curves(sw, "fwhm_strain")
        a[("heavy", name)][:] = -1.0
        _, b = pc.theory_curves(sw, "fwhm_strain")
        assert not np.any(b[("heavy", name)] == -1.0)


def test_fixed_layouts_keep_every_artist_inside_the_figure(sw):
    # a fixed layout must not clip: the tight bounding box of everything drawn (labels,
    # titles, the legends) lies inside the figure, and the axes do not overlap
    for name in pc.FIGURES:
        ax = pc.draw(sw, name)
        fig = ax.figure
        fig.canvas.draw()
        r = fig.canvas.get_renderer()
        bb = fig.get_tightbbox(r)  # inches
        w, h = fig.get_size_inches()
        assert bb.x0 >= -1e-6 and bb.y0 >= -1e-6, name
        assert bb.x1 <= w + 1e-6 and bb.y1 <= h + 1e-6, name
        axes = fig.axes
        if len(axes) == 2:
            right_of_first = axes[0].get_tightbbox(r).x1
            assert right_of_first <= axes[1].get_tightbbox(r).x0, name
        plt.close(fig)


def test_save_all_names(sw, tmp_path):
    out = pc.save_all(sw, tmp_path / "a", names=["errors", "fwhm"])
    assert set(out) == {"errors", "fwhm"}
    assert sorted(p.name for p in (tmp_path / "a").iterdir()) == ["errors.png", "fwhm.png"]
    out = pc.save_all(sw, tmp_path / "b")
    assert tuple(out) == pc.FIGURES
    for p in out.values():
        with open(p, "rb") as fh:
            assert fh.read(8) == b"\x89PNG\r\n\x1a\n"
    assert plt.get_fignums() == []  # every figure closed


@pytest.mark.parametrize("names", [["map"], ["fwhm", "fwhm.png"]])
def test_save_all_bad_names(sw, tmp_path, names):
    with pytest.raises(ValueError) as exc:
        pc.save_all(sw, tmp_path, names=names)
    msg = str(exc.value)
    assert msg.startswith("names=") and "fwhm_force" in msg and "\n" not in msg
    assert not any(tmp_path.iterdir())  # nothing drawn before the check


def test_draw_bad_name(sw):
    with pytest.raises(ValueError, match="name='x' is not allowed"):
        pc.draw(sw, "x")


def test_drawn_data_unchanged_by_the_layout(sw):
    # the data behind the figures of save_all are those of the plot functions
    ax = pc.draw(sw, "fwhm")
    d = pc.plot_fwhm(sw)
    lines = [ln for ln in ax.get_lines() if ln.get_label().startswith("theory")]
    ref = [ln for ln in d.ax.get_lines() if ln.get_label().startswith("theory")]
    assert len(lines) == len(ref) == 2 * len(sw.models)
    for a, b in zip(lines, ref):
        np.testing.assert_array_equal(a.get_ydata(), b.get_ydata())
    plt.close("all")


def test_prepare_computes_the_curves_the_figures_draw(sw):
    """``prepare(plan)`` before the sweep exists computes the very curves that
    :func:`theory_curves` of the finished sweep returns (they are then read back)."""
    from lwa.compare.results import SweepPlan
    from lwa.plots import compare as pc

    caches = (pc._predicted, pc._own_curve)  # the default curve's, the models' own
    for c in caches:
        c.cache_clear()
    fresh = {q: pc.theory_curves(sw, q)[1] for q in ("fwhm_strain", "amplitude_constant")}
    for c in caches:
        c.cache_clear()
    pc.prepare(SweepPlan(sw.omegas.copy(), sw.k, sw.models))
    misses = [c.cache_info().misses for c in caches]
    assert all(m > 0 for m in misses)  # both kinds of model are in the sweep
    for q, curves in fresh.items():
        _, again = pc.theory_curves(sw, q)
        assert set(again) == {(lab, m) for lab in sw.labellings for m in sw.models}
        for key in curves:
            np.testing.assert_array_equal(again[key], curves[key])
    assert [c.cache_info().misses for c in caches] == misses  # all read from prepare's
