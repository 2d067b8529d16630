"""attain's figures, for the objects attain.load, attain.sweep, ... return.

Each *_axes function draws into a given Axes (ax=), each *_figure into a given Figure
(fig=); without one, a new matplotlib Figure (not pyplot's: return it from a notebook cell,
or call its savefig). They are the figures of `attain plot`, drawn in attain's house style
while they draw, without changing your rcParams.

    sweep         phi_axes, phi_figure, control_axes, controls_figure, state_axes,
                  states_figure, switching_axes, costate_axes, costates_figure
    parameter sweep  tau_star_axes, tau_star_figure, switching_times_axes,
                  switching_times_figure, phi_curves_axes, phi_curves_figure
    identify      waterfall, estimates_figure, fit_axes, fit_figure
    profile       profile_axes, path_axes, profiles_figure
    traces        trace_axes, traces_figure, sweep_traces_figure, identify_traces_figure

readers (load and the result classes) is the plot package's reader, as attain.load.
"""

import functools

import matplotlib

with matplotlib.rc_context():  # the package sets its house style on import: keep yours
    from ._plot import (identify_figures, parameter_sweep_figures, profile_figures, readers, style,
                        sweep_figures, trace_figures)

MissingData = style.MissingData


def _house_style(function):
    @functools.wraps(function)
    def drawn(*args, **kwargs):
        with matplotlib.rc_context(style.HOUSE_STYLE):
            return function(*args, **kwargs)

    return drawn


_FIGURES = {
    sweep_figures: ("phi_axes", "phi_figure", "control_axes", "controls_figure", "state_axes", "states_figure",
                    "switching_axes", "costate_axes", "costates_figure"),
    parameter_sweep_figures: ("tau_star_axes", "tau_star_figure", "switching_times_axes",
                              "switching_times_figure", "phi_curves_axes", "phi_curves_figure"),
    identify_figures: ("waterfall", "estimates_figure", "fit_axes", "fit_figure"),
    profile_figures: ("profile_axes", "path_axes", "profiles_figure"),
    trace_figures: ("trace_axes", "traces_figure", "sweep_traces_figure", "identify_traces_figure"),
}
__all__ = ["readers", "MissingData"]
for _module, _names in _FIGURES.items():
    for _name in _names:
        globals()[_name] = _house_style(getattr(_module, _name))
        __all__.append(_name)
del _module, _names, _name
