"""Spin boxes and sliders take their ranges from the one table of option bounds
(:data:`shapes_core.options.BOUNDS`), so the GUI accepts exactly what a project file and the command line do."""

from __future__ import annotations

from shapes_core.options import BOUNDS


def set_range(spin, name: str) -> None:
    """Give a ``QSpinBox``/``QDoubleSpinBox`` the range of option ``name``.

    An open end (a bound the value may not reach) is moved in by one step of the spin box's last decimal.
    """
    bound = BOUNDS[name]
    step = 1.0 if bound.integer or not hasattr(spin, "decimals") else 10.0 ** -spin.decimals()
    low = bound.low + step if bound.open_low else bound.low
    high = bound.high - step if bound.open_high else bound.high
    spin.setRange(int(low), int(high)) if bound.integer else spin.setRange(low, high)


def set_percent_range(slider, name: str) -> None:
    """Give a ``QSlider`` that shows option ``name`` in percent (0.01 steps of a 0..1 option) its range."""
    bound = BOUNDS[name]
    low, high = round(100 * bound.low), round(100 * bound.high)
    slider.setRange(low + 1 if bound.open_low else low, high - 1 if bound.open_high else high)
