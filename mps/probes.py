"""Measurements in the near field: wave gauges, pressure probes, wall forces, surge front, particle count ledger.

Each probe is built from its scene entry and samples the model state; the model records samples every
``probe_interval_s`` (at the first step ending at or after each sample time; the recorded time is the actual
time).  Spray is not taken as the water surface or the surge front (:func:`water`): fluid particles with number
density below ``SPRAY_FRACTION * n0`` (drops in the air), and fluid particles in a cluster of fewer than
``SPRAY_CLUSTER`` fluid particles linked within ``LINK_RADIUS`` d0 of each other (drops on a wall or in a corner,
whose number density the wall particles fill up).  A pressure probe reads the fluid's own field at its point (a
linear least-squares fit over the fluid particles in its disc, :class:`Pressure`), 0 in the air; a column gauge
divides the volume change by the share of the B-spline its lattice columns hold (:class:`ColumnGauge`), so walls
within 2 d0 do not lower it.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from .kernels.kinds import FLUID, WALL
from .options import (CountProbe, FrontProbe, GaugeProbe, OvertoppingProbe, PaddleProbe, PressureProbe,
                      WallForceProbe, WallMomentProbe)

SPRAY_FRACTION = 0.4
SPRAY_CLUSTER = 5
LINK_RADIUS = 1.5
#: pressure probe: the largest condition number of the fit's normal matrix (coordinates in d0) still solved; a
#: half disc on a face gives ~20, a quarter disc in a corner ~60, a sliver of particles thousands
FIT_CONDITION_MAX = 1.0e3
#: said in the comment of every probe that reads the pressure
FIRST_SAMPLE = "; the sample at t = 0 precedes the first pressure solve and reads 0"


def water(m) -> np.ndarray:
    """Mask of the fluid particles that are not spray (module docstring), at the model's present state; computed
    once per state (cached by step count and particle count, as probes sample after a step).  The number density
    it tests is the step's own (``m.n_now``: at the positions the pressure stage was solved at, r_k), one step
    behind the positions; the cluster test uses the present positions."""
    key = (m.step_count, m.particles.n)
    cached = getattr(m, "_water_cache", None)
    if cached is not None and cached[0] == key:
        return cached[1]
    P = m.particles
    mask = (P.kind == FLUID) & (m.n_now >= SPRAY_FRACTION * m.n0)
    idx = np.flatnonzero(P.kind == FLUID)
    if idx.size:
        pairs = cKDTree(np.column_stack([P.x[idx], P.z[idx]])).query_pairs(LINK_RADIUS * m.d0, output_type="ndarray")
        graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(idx.size, idx.size))
        _, label = connected_components(graph, directed=False)
        size = np.bincount(label)
        mask[idx[size[label] < SPRAY_CLUSTER]] = False
    m._water_cache = (key, mask)
    return mask


class Gauge:
    units = "m"
    long_name = "free-surface elevation above still water"
    standard_name = "sea_surface_height_above_mean_sea_level"

    def __init__(self, opt: GaugeProbe, model):
        self.name = opt.name
        self.x = opt.x_m
        self.swl = opt.still_water_level_m
        self.d0 = model.d0
        self.dry = model.opt.domain.z_min_m - self.swl
        self.attrs = {"x_m": float(self.x), "still_water_level_m": float(self.swl)}  # where, and the level it is from
        self.comment = ("top of the water column: highest non-spray fluid particle within d0 of x, plus d0/2 (spray: "
                        f"n < {SPRAY_FRACTION:g} n0, or a cluster of fewer than {SPRAY_CLUSTER} fluid particles within "
                        f"{LINK_RADIUS:g} d0 of each other); "
                        f"{self.dry:g} m where the strip is dry (also while the paddle stands over x)")

    def sample(self, m) -> float:
        P = m.particles
        sel = (np.abs(P.x - self.x) < self.d0) & water(m)
        if not sel.any():
            return self.dry
        return float(P.z[sel].max() + 0.5 * self.d0 - self.swl)


def bspline3(s: np.ndarray) -> np.ndarray:
    """Cubic B-spline of unit spacing, support |s| < 2: phi(s) = 2/3 - s^2 + |s|^3/2 (|s| <= 1),
    (2 - |s|)^3/6 (1 < |s| < 2).  Its shifts by whole numbers sum to 1 at every s (a partition of unity), so a
    column of lattice particles weighted by phi((x_j - x)/d0) counts each of its rows exactly once, wherever x is."""
    a = np.abs(s)
    return np.where(a <= 1.0, 2.0 / 3.0 - a * a + 0.5 * a**3, np.where(a < 2.0, (2.0 - a) ** 3 / 6.0, 0.0))


class ColumnGauge:
    """Elevation from the volume of the water column under x (``method: column``):

        D(x, t) = d0 * sum_j phi((x_j - x) / d0)        (fluid particles j, each of area d0^2; ``bspline3``)
        S(x)    = sum_c phi((x_c - x) / d0)             (the lattice columns c holding fluid at t = 0)
        eta(t)  = eta(0) + (D(x, t) - D(x, 0)) / S(x)

    with eta(0) the surface gauge's reading at t = 0 (the lattice's top row + d0/2, exactly the fluid region's top
    for water at rest).  S = 1 (to round-off) where all the columns within 2 d0 hold water; within 2 d0 of a solid
    face the wall-side columns are missing and S < 1 (1/2 on the face), so dividing by it restores the partition of
    unity: a level change of the whole strip reads exactly that change up to the face.  For an incompressible fluid
    with a single-valued surface this is the surface elevation; for particles it averages the whole column of ~4
    lattice columns instead of picking the top particle, so it is quieter and does not depend on how the surface
    layer packs.  It counts spray and overhanging water as part of the column (use the surface gauge where waves
    break), needs water under x at t = 0 (within d0 of x, where the surface gauge finds eta(0)), and takes the
    columns that are dry at t = 0 as walls: water arriving there later (a gauge at a shoreline) is over-weighted
    by 1/S; S is also fixed at t = 0 within 2 d0 of a moving paddle's face, whose columns the paddle opens and
    closes (keep column gauges more than 2 d0 + the stroke from it)."""

    units = "m"
    long_name = "free-surface elevation above still water (water-column volume)"
    standard_name = "sea_surface_height_above_mean_sea_level"

    def __init__(self, opt: GaugeProbe, model, index: int):
        self.name = opt.name
        self.x = opt.x_m
        self.d0 = model.d0
        self.depth0 = self._depth(model)
        if self.depth0 <= 0.0:
            raise ValueError(f"probes[{index}] ({opt.name}): a column gauge needs water under "
                             f"x = {opt.x_m:g} m at t = 0")
        P = model.particles
        if not ((np.abs(P.x - self.x) < self.d0) & water(model)).any():
            raise ValueError(f"probes[{index}] ({opt.name}): a column gauge needs water under x = {opt.x_m:g} m at "
                             "t = 0: the fluid within 2 d0 of x gives it a column, but none (spray aside) lies within "
                             "d0 of x, where the surface gauge reads eta(0)")
        self.weight = self._weight(model)
        self.eta0 = Gauge(opt, model).sample(model)
        self.attrs = {"x_m": float(self.x), "still_water_level_m": float(opt.still_water_level_m)}
        self.comment = ("eta(0) + (D(t) - D(0))/S, D = d0 sum_j phi((x_j - x)/d0) over the fluid particles (cubic "
                        "B-spline phi, a partition of unity on the lattice): the water column's volume per unit "
                        "length; S = sum of phi over the lattice columns holding fluid at t = 0 "
                        f"(here {self.weight:.6g}; below 1 within 2 d0 of a wall); spray and overhangs count as water")

    def _depth(self, m) -> float:
        P = m.particles
        sel = (P.kind == FLUID) & (np.abs(P.x - self.x) < 2.0 * self.d0)
        return float(self.d0 * bspline3((P.x[sel] - self.x) / self.d0).sum())

    def _weight(self, m) -> float:
        """S: phi summed over the distinct x of the fluid particles within 2 d0 of x (the lattice columns; x closer
        than d0/2 are one column)."""
        P = m.particles
        xs = np.sort(P.x[(P.kind == FLUID) & (np.abs(P.x - self.x) < 2.0 * self.d0)])
        first = np.r_[True, np.diff(xs) > 0.5 * self.d0]
        columns = np.add.reduceat(xs, np.flatnonzero(first)) / np.diff(np.r_[np.flatnonzero(first), xs.size])
        return float(bspline3((columns - self.x) / self.d0).sum())

    def sample(self, m) -> float:
        return self.eta0 + (self._depth(m) - self.depth0) / self.weight


class Pressure:
    """Pressure at the point (x, z) (options.PressureProbe): the value there of the least-squares linear fit

        p ~ a + b (x_j - x) + c (z_j - z)        (uniform weights; the reading is a)

    over the non-spray fluid particles j (:func:`water`) within ``radius_m`` of the point (default r_e of the number
    density).  The fit is exact for a linear field, so a probe on a wall face reads the fluid's pressure continued
    to the face whatever part of the disc the wall cuts off; the wall particles, whose deeper rows do not carry the
    fluid's field, are not used.  Where the fit is degenerate (fewer than 3 particles, or nearly collinear: the
    normal matrix, in coordinates of d0, has a condition number above ``FIT_CONDITION_MAX``) the reading is the plain
    mean of those particles.  A probe farther than d0 from every such particle is in the air and reads 0, and so
    does a negative fit at a point above the highest water particle within d0 of x (the fit would continue the
    field past the top row, which holds p = 0, to -rho g d0 at the air's edge; suction inside the water is kept)."""

    units = "Pa"
    long_name = "pressure"
    standard_name = None

    def __init__(self, opt: PressureProbe, model, index: int | None = None):
        self.name = opt.name
        self.x, self.z = opt.x_m, opt.z_m
        self.d0 = model.d0
        self.radius = opt.radius_m or model.re_n
        self.attrs = {"x_m": float(self.x), "z_m": float(self.z), "radius_m": float(self.radius)}
        if self.radius < self.d0:
            where = f"probes[{index}] ({opt.name})" if index is not None else f"pressure probe {opt.name}"
            raise ValueError(f"{where}: radius_m = {self.radius:g} m is below the particle spacing d0 = {self.d0:g} m: "
                             "the sensor would see no particle at times")
        self.comment = (f"value at the probe point of the least-squares linear fit p ~ a + b dx + c dz over the "
                        f"non-spray fluid particles within {self.radius:g} m (wall particles not used; exact for a "
                        f"linear field, so on a wall face it is the fluid's pressure continued to the face); their "
                        f"mean where the fit is degenerate (fewer than 3, or nearly collinear); 0 where no such "
                        f"particle lies within d0 (air), and no negative value above the water's top particle" + FIRST_SAMPLE)

    def sample(self, m) -> float:
        P = m.particles
        w = np.flatnonzero(water(m))
        dx = (P.x[w] - self.x) / self.d0
        dz = (P.z[w] - self.z) / self.d0
        r2 = dx * dx + dz * dz
        if not w.size or r2.min() > 1.0:
            return 0.0  # air: no water particle within d0
        sel = r2 <= (self.radius / self.d0) ** 2  # holds the nearest particle, as radius >= d0
        p = P.p[w[sel]]
        if p.size < 3:
            return float(p.mean())
        A = np.column_stack([np.ones(p.size), dx[sel], dz[sel]])
        N = A.T @ A
        if np.linalg.cond(N) > FIT_CONDITION_MAX:
            return float(p.mean())
        value = float(np.linalg.solve(N, A.T @ p)[0])
        strip = np.abs(dx) < 1.0
        if value < 0.0 and (not strip.any() or dz[strip].max() < 0.0):
            return 0.0  # above the water's top particle: the fit's continuation past the p = 0 row is no suction
        return value


class WallForce:
    """F = d0 sum_j p_j over the wall's first particle column behind the face (options.WallForceProbe).  The
    column is found once, at the start (fixed walls do not move): the wall particles on the far side of x_m from
    the water, in the z range, nearest to the face; the lattice puts their centres d0/2 to 3 d0/2 behind it
    (geometry.escape_bounds)."""

    units = "N m-1"
    long_name = "horizontal force per unit width of the water on the wall face"
    standard_name = None

    def __init__(self, opt: WallForceProbe, model, index: int):
        self.name = opt.name
        P = model.particles
        d0 = model.d0
        self.d0 = d0
        self.z0, self.z1 = opt.z_min_m, opt.z_max_m
        behind = 1.0 if opt.water_side == "-x" else -1.0  # +1: the wall lies at x > x_m
        depth = behind * (P.x - opt.x_m)
        cand = (P.kind == WALL) & (depth > 0.0) & (depth < 1.5 * d0 + 1e-9 * d0) & (P.z >= self.z0) & (P.z <= self.z1)
        if not cand.any():
            raise ValueError(f"probes[{index}] ({opt.name}): no wall particle within 1.5 d0 behind the "
                             f"face x = {opt.x_m} m (water on the {opt.water_side} side) between z = {self.z0} and "
                             f"{self.z1} m")
        self.x_col = float(P.x[cand][np.argmin(depth[cand])])
        if np.any(P.moving[self._column(P)] != 0):
            raise ValueError(f"probes[{index}] ({opt.name}): the wall behind the face x = {opt.x_m} m moves (a "
                             f"wavemaker or an inflow block); {opt.kind} measures fixed walls only")
        self.comment = (f"d0 x sum of the pressures of the wall particles at x = {self.x_col:g} m, "
                        f"{self.z0:g} <= z <= {self.z1:g} m (the first column behind the face x = {opt.x_m:g} m)"
                        + FIRST_SAMPLE)
        self.attrs = {"x_m": opt.x_m, "z_min_m": self.z0, "z_max_m": self.z1, "water_side": opt.water_side,
                      "particle_spacing_m": d0, "column_z_m": np.sort(P.z[self._column(P)]).astype(float)}

    def _column(self, P) -> np.ndarray:
        return (P.kind == WALL) & (np.abs(P.x - self.x_col) < 0.25 * self.d0) & (P.z >= self.z0) & (P.z <= self.z1)

    def sample(self, m) -> float:
        P = m.particles
        return float(self.d0 * P.p[self._column(P) & (P.moving == 0)].sum())


class WallMoment(WallForce):
    """M = d0 sum_j p_j (z_j - z_axis) over the same column as :class:`WallForce` (options.WallMomentProbe)."""

    units = "N m m-1"
    long_name = "moment per unit width of the water's horizontal force on the wall face"

    def __init__(self, opt: WallMomentProbe, model, index: int):
        super().__init__(opt, model, index)
        self.z_axis = opt.axis_z()
        self.comment = (f"d0 x sum of p (z - {self.z_axis:g} m) over the wall particles at x = {self.x_col:g} m, "
                        f"{self.z0:g} <= z <= {self.z1:g} m (the first column behind the face x = {opt.x_m:g} m)"
                        + FIRST_SAMPLE)
        self.attrs["about_z_m"] = self.z_axis

    def sample(self, m) -> float:
        P = m.particles
        c = self._column(P) & (P.moving == 0)
        return float(self.d0 * np.sum(P.p[c] * (P.z[c] - self.z_axis)))


class Front:
    units = "m"
    long_name = "surge front position"
    standard_name = None

    def __init__(self, opt: FrontProbe, model):
        self.name = opt.name
        self.origin = opt.origin_x_m
        self.sign = 1.0 if opt.direction == "+x" else -1.0
        self.d0 = model.d0
        self.comment = ("leading edge (outermost non-spray fluid particle + d0/2) measured from "
                        f"x = {self.origin:g} m in direction {opt.direction}")

    def sample(self, m) -> float:
        P = m.particles
        sel = water(m)
        if not sel.any():
            return 0.0
        return float((self.sign * (P.x[sel] - self.origin)).max() + 0.5 * self.d0)


class Count:
    units = "1"
    long_name = "number of fluid particles"
    standard_name = None
    comment = "particle ledger"

    def __init__(self, opt: CountProbe, model):
        self.name = opt.name

    def sample(self, m) -> float:
        return float(np.count_nonzero(m.particles.kind == FLUID))


class Overtopping:
    """Cumulative volume per unit width across a crest line, updated every step from the positions before
    and after it (see options.OvertoppingProbe)."""

    units = "m3 m-1"
    long_name = "cumulative overtopping volume per unit width"
    standard_name = None

    def __init__(self, opt: OvertoppingProbe, model):
        self.name = opt.name
        self.x = opt.x_m
        self.crest_z = opt.crest_z_m
        self.sign = 1.0 if opt.direction == "+x" else -1.0
        self.cell_volume = model.d0 ** 2
        self.volume = 0.0
        self.events = 0
        self.attrs = {"crest_z_m": self.crest_z, "x_m": self.x, "direction": opt.direction}
        self.comment = (f"fluid crossing x = {self.x:g} m above z = {self.crest_z:g} m, each particle d0^2; "
                        "crossings back are subtracted")

    def update(self, x_old, x_new, z_new, fluid) -> None:
        a = self.sign * (x_old - self.x)
        b = self.sign * (x_new - self.x)
        up = fluid & (z_new > self.crest_z)
        n_over = int(np.count_nonzero(up & (a < 0) & (b >= 0)))
        n_back = int(np.count_nonzero(up & (a >= 0) & (b < 0)))
        self.volume += (n_over - n_back) * self.cell_volume

    def sample(self, m) -> float:
        return self.volume


class Paddle:
    """The paddle's displacement from rest at the wall layer nearest z (options.PaddleProbe): the stroke's X
    plus the corrections, where the paddle stands after the step."""

    units = "m"
    long_name = "paddle displacement from rest"
    standard_name = None

    def __init__(self, opt: PaddleProbe, model):
        wm = model.wavemaker
        self.name = opt.name
        z = wm.swl if opt.z_m is None else opt.z_m
        self.wm = wm
        zr = wm.row_z0 + model.d0 * np.arange(len(wm.row_layer))
        self.row = int((np.abs(zr - z) + 1e-6 * model.d0 * (zr > z)).argmin())  # a tie goes to the row below
        self.attrs = {"z_m": float(zr[self.row]), "room_back_m": -wm.room[0],
                      "room_forward_m": wm.room[1]}
        self.comment = ("stroke file X plus the run's corrections (absorption, volume make-up) at the paddle row "
                        f"at z = {self.attrs['z_m']:g} m; positive towards the water")

    def sample(self, m) -> float:
        X = np.asarray(self.wm._X_placed, np.float64)
        return float(X) if X.ndim == 0 else float(X[self.wm.row_layer[self.row]])


_KINDS = {GaugeProbe: Gauge, PaddleProbe: Paddle, PressureProbe: Pressure, FrontProbe: Front, CountProbe: Count,
          OvertoppingProbe: Overtopping}


def build_probes(options, model) -> list:
    out = []
    for k, p in enumerate(options):
        if isinstance(p, GaugeProbe) and p.method == "column":
            out.append(ColumnGauge(p, model, k))
        elif isinstance(p, WallMomentProbe):
            out.append(WallMoment(p, model, k))
        elif isinstance(p, WallForceProbe):
            out.append(WallForce(p, model, k))
        elif isinstance(p, PressureProbe):
            out.append(Pressure(p, model, k))
        else:
            out.append(_KINDS[type(p)](p, model))
    return out
