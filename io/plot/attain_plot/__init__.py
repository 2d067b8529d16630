"""Figures of attain results files (HDF5), as run by `attain plot FILE -o DIR`.

    readers           load(path) -> Sweep | ParameterSweep | Identify | Profile (plain
                      objects; the file is closed)
    layout            Attributes(group): a group's attributes by its layout's names
    legacy            what files of older attain versions lack, and the readers' fall-backs
    values            HDF5 values as plain str, float arrays, optional datasets
    style             sizes, colours, labels, saving (sets matplotlib's rcParams)
    sweep_figures     phi_figure, controls_figure, states_figure, costates_figure
    parameter_sweep_figures
                      tau_star_figure, switching_times_figure, phi_curves_figure
    identify_figures  waterfall, estimates_figure, fit_figure
    profile_figures   profiles_figure (profile_axes, path_axes)
    trace_figures     traces_figure (identify_traces_figure, sweep_traces_figure,
                      trace_axes): the per-iteration traces
    cli               main(argv): the command line

Every figure function draws on a given Axes (ax=) or Figure (fig=), or makes its own.
"""
