"""aajet.post: statistics, tables, figures and report of a run (paper §4.3–4.4; physics.md §11).

Typical use by the run driver::

    gas = gas_exit_profile(centres, rho, u, p, k, eps, plane_z=L, nozzle_radius=R, cell_volumes=V)
    ugc = gas.gas_centerline_exit_velocity
    exit_ = plane_statistics(exit_rec.to_dict(), R, name="exit", z=L, end_time=t_end,
                             gas_centerline_exit_velocity=ugc)
    jet = plane_statistics(jet_rec.to_dict(), R, name="free_jet", z=L + Lj, outer_radius=2 * R,
                           end_time=t_end, gas_centerline_exit_velocity=ugc)
    axial = axial_profile(snapshots, z_max=L + Lj, nozzle_radius=R, nozzle_length=L)
    summary = build_summary(exit_, jet, axial, gas, run={...})
"""

from aajet.post.axial import AxialProfile, axial_edges, axial_profile
from aajet.post.crossings import (
    STATISTICS_START,
    CrossingSelection,
    PlaneStatistics,
    plane_statistics,
    select_crossings,
)
from aajet.post.figures_axial import (
    axial_profile_figure,
    centreline_comparison_figure,
    plot_axial_profile,
    plot_theory_comparison,
    theory_comparison_figure,
)
from aajet.post.figures_gas import gas_exit_figure, plot_gas_exit
from aajet.post.figures_radial import (
    concentration_figure,
    plot_concentration,
    plot_radial_velocity,
    plot_region_shares,
    plot_turbophoresis,
    radial_velocity_figure,
    region_shares_figure,
    turbophoresis_figure,
)
from aajet.post.gas_profiles import GasExitProfile, bracketing_layer_spacing, gas_exit_profile
from aajet.post.radial import (
    BinnedStatistic,
    Concentration,
    EvenPolynomialFit,
    RadialBins,
    RegionShares,
    binned_statistic,
    concentration,
    fit_even_polynomial,
    radial_bins,
    radial_coordinate,
    region_edges,
    region_shares,
)
from aajet.post.report import markdown_table, write_report
from aajet.post.summary import (
    SCHEMA_VERSION,
    axial_summary,
    build_summary,
    gas_summary,
    json_ready,
    plane_summary,
    validate_summary,
    write_summary_json,
)
from aajet.post.tables import (
    read_axial_csv,
    write_axial_csv,
    write_csv,
    write_gas_exit_csv,
    write_plane_csv,
    write_regions_csv,
)
from aajet.post.turbophoresis import (
    GStarZones,
    Turbophoresis,
    derivative_on_centres,
    gstar_zones,
    radial_velocity,
    turbophoresis,
)

__all__ = [
    "STATISTICS_START",
    "SCHEMA_VERSION",
    "AxialProfile",
    "BinnedStatistic",
    "Concentration",
    "CrossingSelection",
    "EvenPolynomialFit",
    "GStarZones",
    "GasExitProfile",
    "PlaneStatistics",
    "RadialBins",
    "RegionShares",
    "Turbophoresis",
    "axial_edges",
    "axial_profile",
    "axial_profile_figure",
    "axial_summary",
    "binned_statistic",
    "bracketing_layer_spacing",
    "build_summary",
    "concentration",
    "concentration_figure",
    "derivative_on_centres",
    "fit_even_polynomial",
    "gas_exit_figure",
    "gas_exit_profile",
    "gas_summary",
    "gstar_zones",
    "json_ready",
    "markdown_table",
    "plane_statistics",
    "plane_summary",
    "plot_axial_profile",
    "plot_concentration",
    "plot_gas_exit",
    "plot_radial_velocity",
    "plot_region_shares",
    "centreline_comparison_figure",
    "plot_theory_comparison",
    "plot_turbophoresis",
    "radial_bins",
    "radial_coordinate",
    "radial_velocity",
    "radial_velocity_figure",
    "region_edges",
    "region_shares",
    "region_shares_figure",
    "select_crossings",
    "theory_comparison_figure",
    "turbophoresis",
    "turbophoresis_figure",
    "validate_summary",
    "read_axial_csv",
    "write_axial_csv",
    "write_csv",
    "write_gas_exit_csv",
    "write_plane_csv",
    "write_regions_csv",
    "write_report",
    "write_summary_json",
]
