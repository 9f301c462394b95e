"""The one definition of "centreline" used by every statistic, table and figure of a run.

The paper's centreline quantities (Zhu et al. 2021, Figs. 5–6: the particle velocity on the jet
axis; Eq. 21: the gas centreline velocity U_g,c) are values *on* the axis. A finite number of
particles never crosses the axis itself, so aajet averages over a thin core around it:

    centreline  ≡  r′ < R/4,    R the nozzle radius (0.035 mm for the 0.28 mm nozzle),

for the particle crossings of a plane (``centerline_axial_velocity``), for the particle samples
along the axis (``axis_*`` columns of ``axial.csv``, the "centreline" curves of the figures) and
for the gas (U_g,c, volume-weighted over the cells whose centres lie in the core, at least the
cells nearest to the axis). The core is 1/16 of the section; for a profile u(r′) = u₀(1 − r′²/R²)
its mean is u₀(1 − 1/32), 3 % below the axis value, which is why the velocity fit at r′ = 0
(``centerline_axial_velocity_fit``) is reported beside it.
"""

from __future__ import annotations

#: Radius of the centreline core as a fraction of the nozzle radius R.
CENTRELINE_FRACTION = 0.25

#: How the definition is written in reports and figure legends.
CENTRELINE_DEFINITION = "r′ < R/4"


def centreline_radius(nozzle_radius: float) -> float:
    """Radius of the centreline core [m] for a nozzle of radius ``nozzle_radius`` [m]."""
    return CENTRELINE_FRACTION * float(nozzle_radius)


def centreline_text(nozzle_radius: float) -> str:
    """``'r′ < R/4 = 0.035 mm'`` for the given nozzle radius [m]."""
    return f"{CENTRELINE_DEFINITION} = {centreline_radius(nozzle_radius) * 1e3:.3g} mm"
