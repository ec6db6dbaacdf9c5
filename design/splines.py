"""CasADi counterparts of the model's *data*: smooth interpolants of the same tables.

The physical relations themselves are traced from the numpy code through
:mod:`design.backend`; only tabulated data needs a CasADi form.  Each interpolant here is
built from exactly the numbers the numpy path interpolates, as cubic interpolating
B-splines (exact at the table's nodes): smooth, so IPOPT gets useful Hessians (CasADi's
linear interpolants have zero second derivatives and stall it).  The modules that own the
data offer their CasADi form through these (the seakeeping table: :class:`TableInterpolants`;
the Series 60 coefficients: :func:`design.series60.form_coefficients`; the part-load
table: :meth:`design.engine.PartLoadTable.relative_sfc`).  CasADi 3.8's B-spline returns 0
outside its grid, silently; every caller must keep its arguments inside the grid by bounds
or constraints.  Imported only where CasADi symbols are present.
"""

from __future__ import annotations


import casadi as ca
import numpy as np
from scipy.interpolate import make_interp_spline

from design.errors import UserError
from design.seakeeping_table import AXES, QUANTITIES, SeakeepingTable
from design.transfer_table import covering_nodes
from design.transfer_table import ADDED_RESISTANCE
from design.units import G

MIN_POINTS = 3  # per axis: cubic splines on 4 or more points, quadratic on 3


def _degree(points: int) -> int:
    """The spline degree on an axis of ``points`` nodes: cubic, or quadratic on three (the
    transfer table's L/B axis: 5.5, 7, 8.5)."""
    return min(3, points - 1)


def _bspline(name: str, grids: list[np.ndarray], values: np.ndarray,
             box: list | None = None) -> ca.Function:
    """The cubic interpolating B-spline of ``values`` on ``grids`` (quadratic along an axis
    of three nodes, :func:`_degree`); ``values`` may carry one
    more, leading axis: several quantities on the same grid, one spline of that many
    outputs (CasADi then evaluates the basis once for all of them).

    ``box``: per axis, None or the (lo, hi) range its argument is kept in (by the NLP's
    variable bounds); the spline is then handed to CasADi with only the knot intervals
    covering that range (and their coefficients): the same function there, fitted to the
    whole table, and fewer numbers to build (see :func:`_crop`).
    """
    values = np.asarray(values, float)
    stacked = values.ndim == len(grids) + 1
    if not stacked:
        values = values[None]
    for axis, g in enumerate(grids):
        if g.size < MIN_POINTS:
            raise UserError(f"{name}: axis {axis} has {g.size} points; the CasADi optimiser "
                            f"needs at least {MIN_POINTS} per axis (use the regenerated table)")
    if not np.all(np.isfinite(values)):
        raise UserError(f"{name}: the table has missing cells; the CasADi optimiser needs a "
                        "complete grid")
    # The tensor-product cubic interpolating spline (not-a-knot), fitted one axis at a time
    # with scipy (CasADi's own 'bspline' interpolant fits all axes at once and takes minutes
    # for a 5-D table); CasADi then evaluates it from knots and coefficients, with the
    # outputs varying fastest, then the first axis (Fortran order).
    coefficients = values
    knots, degrees = [], [_degree(g.size) for g in grids]
    for axis, (g, k) in enumerate(zip(grids, degrees), start=1):
        # The coefficients are linear in the values: the spline of the identity gives the
        # axis' inverse collocation matrix, applied to all the table's lines at once (a
        # small product; fitting the lines as right-hand sides took up to 0.15 s an axis)
        basis = make_interp_spline(np.asarray(g, float), np.eye(g.size), k=k, axis=0,
                                   check_finite=False)
        coefficients = np.moveaxis(np.tensordot(basis.c, np.moveaxis(coefficients, axis, 0),
                                                axes=(1, 0)), 0, axis)
        knots.append(np.asarray(basis.t, float))
    if box is not None:
        knots, coefficients = _crop(knots, coefficients, box, degrees)
    return _spline_function(name, knots, coefficients, degrees)


def _crop(knots: list[np.ndarray], coefficients: np.ndarray, box: list, degrees: list):
    """The knots and coefficients of a tensor-product B-spline (coefficients' axis 0: the
    outputs) restricted to the knot intervals that cover each axis' range in ``box``
    (None: the whole axis), with a margin of 1e-6 of the axis for the solver's bound
    relaxation.  On interval j the spline depends on coefficients j - degree ... j only, and
    CasADi evaluates a spline on the knots t[degree] ... t[-degree - 1], so the cropped
    spline is the same function on the kept intervals."""
    knots, slices = list(knots), [slice(None)] * coefficients.ndim
    for axis, (limits, degree) in enumerate(zip(box, degrees)):
        if limits is None:
            continue
        t = knots[axis]
        n = t.size - degree - 1  # coefficients along the axis
        margin = 1e-6 * (t[-1] - t[0])
        first, last = (int(np.clip(np.searchsorted(t, v, side="right") - 1, degree, n - 1))
                       for v in (limits[0] - margin, limits[1] + margin))
        slices[axis + 1] = slice(first - degree, last + 1)
        knots[axis] = t[first - degree:last + degree + 2]
    return knots, coefficients[tuple(slices)]


def _spline_function(name: str, knots: list[np.ndarray], coefficients: np.ndarray,
                     degrees: list[int] | None = None, *, jacobian: bool = True) -> ca.Function:
    """A CasADi function of the tensor-product B-spline with these knots and coefficients
    (axis 0 of ``coefficients``: the outputs; then one axis per knot vector).

    Its Jacobian is given to CasADi explicitly, as the derivative B-splines along each axis
    (coefficients differenced here in numpy): CasADi's own B-spline derivative computes the
    same coefficients with sparse-matrix operations, about 0.15 s for each 5-D seakeeping
    table on the first solve.  Higher derivatives (exact Hessians) are CasADi's own.
    """
    degrees = [3] * len(knots) if degrees is None else list(degrees)
    m = coefficients.shape[0]
    spline = ca.Function.bspline(name, [t.tolist() for t in knots],
                                 coefficients.ravel(order="F").tolist(), degrees, m, {})
    if not jacobian:
        return spline
    x = ca.MX.sym("x", len(knots))
    columns = []
    for axis, (t, p) in enumerate(zip(knots, degrees)):
        # d/dx sum_i c_i B_i,p = sum_i p (c_i+1 - c_i) / (t_i+p+1 - t_i+1) B_i,p-1 on t[1:-1]
        shape = [-1 if a == axis + 1 else 1 for a in range(coefficients.ndim)]
        derivative = p * np.diff(coefficients, axis=axis + 1) / (t[p + 1:-1] - t[1:-p - 1]
                                                                 ).reshape(shape)
        columns.append(_spline_function(
            f"{name}_d{axis}", [u[1:-1] if a == axis else u for a, u in enumerate(knots)],
            derivative, [q - 1 if a == axis else q for a, q in enumerate(degrees)],
            jacobian=False)(x))
    out = ca.MX.sym("out", m)
    jac = ca.Function(f"jac_{name}", [x, out], [ca.horzcat(*columns)])
    return ca.Function(name, [x], [spline(x)], {"custom_jacobian": jac, "jac_penalty": 0})


class TableInterpolants:
    """B-splines of one seakeeping table's quantities in (lb, bt, cb, froude, h13/LBP)."""

    def __init__(self, table: SeakeepingTable, box: dict | None = None):
        """``box``: optional ranges of some axes (axis name -> (lo, hi)) that the arguments
        stay in; the splines of :meth:`stacked` are then cropped to them (:func:`_bspline`)."""
        self.table = table
        self.box = dict(box or {})
        self._cache: dict = {}

    def __call__(self, quantity: str, station=None) -> ca.Function:
        key = (quantity, station)
        if key not in self._cache:
            grid = self.table._grid(quantity, station)
            station_dim = QUANTITIES[quantity][0]
            if station_dim is not None and station is None:
                raise UserError(f"{quantity}: give a station for the CasADi interpolant")
            name = quantity if station is None else f"{quantity}_st{station}"
            self._cache[key] = _bspline(name, [grid[a].values for a in AXES],
                                        grid.transpose(*AXES).values)
        return self._cache[key]

    def stacked(self, keys) -> list[tuple[ca.Function, list[int]]]:
        """Several (quantity, station) interpolants as few multi-output splines: one per
        group of keys on the same grid, with the positions in ``keys`` of its outputs."""
        keys = tuple(keys)
        if keys not in self._cache:
            groups: dict = {}
            for k, (quantity, station) in enumerate(keys):
                grid = self.table._grid(quantity, station).transpose(*AXES)
                nodes = tuple(tuple(grid[a].values.tolist()) for a in AXES)
                groups.setdefault(nodes, []).append((k, grid.values))
            self._cache[keys] = [
                (_bspline("seakeeping_" + "_".join(str(k) for k, _ in members),
                          [np.asarray(n) for n in nodes], np.stack([v for _, v in members]),
                          [self.box.get(a) for a in AXES]),
                 [k for k, _ in members])
                for nodes, members in groups.items()]
        return self._cache[keys]

    # ------------------------------------------------------------ sea states
    # A sea state's splines are chosen by its ``group`` (numbers) and evaluated at its
    # ``parameters`` (numbers, or symbols of a function mapped over sea states); here the
    # head sea of H13 (the 1972 model): one group, the parameter H13.
    @staticmethod
    def group(sea: dict):
        return None

    @staticmethod
    def parameters(sea: dict) -> list[float]:
        return [float(sea["h13_m"])]

    def values_at(self, keys: dict, hull, froude, group, parameters) -> dict:
        """Every (quantity, station) of ``keys`` (name -> key) at Froude number ``froude``
        in the sea state of ``parameters``: one call of each multi-output spline, shared
        by the resistance and the limits."""
        arg = ca.vertcat(hull.lb, hull.bt, hull.cb, froude, parameters[0] / hull.lbp)
        names, values = list(keys), {}
        for spline, positions in self.stacked(keys.values()):
            out = spline(arg)
            values.update({names[k]: out[row] for row, k in enumerate(positions)})
        return values

    def ranges_at(self, quantities, hull, froude, group, parameters) -> tuple[tuple, list]:
        """The Froude range (lo, froude, hi), and (lo, expression, hi) for each other table
        axis a sea state's arguments must stay in, functions of the LBP (the B-splines
        return 0 outside their grid, silently); elementwise on rows of sea states."""
        fn_lo, fn_hi = self.table.common_range("froude", quantities)
        h_lo, h_hi = self.table.common_range("h13_over_lbp", quantities)
        return (fn_lo, froude, fn_hi), [(h_lo, parameters[0, :] / hull.lbp, h_hi)]


# Peak periods Tp sqrt(g / LBP) of the climate splines: a geometric grid 3 % apart (the
# statistics between two lattice lengths of design.climate_statistics, 2 % apart in LBP, are
# 1 % apart in this period; tests/test_casadi_climate.py measures the spline's deviation
# from ClimateStatistics)
PERIOD_RATIO = 1.03


class ClimateInterpolants:
    """B-splines of a climate route's statistics
    (:class:`design.climate_statistics.ClimateStatistics`) in (lb, bt, cb, froude,
    ln(Tp sqrt(g / LBP))), per unit wave height: one multi-output spline per mean heading
    (and spectrum: a climate of Hs alone is the fully developed PM sea), shared by every sea
    state of that heading, times Hs / LBP (RMS values) or its square (the mean added
    resistance) in :meth:`values_at` (exact: the statistics are quadratic in Hs / LBP
    at a given non-dimensional period).

    ``box``: the hull axes' ranges (axis -> (lo, hi)) the designs stay in; the splines are
    fitted on the transfer table's nodes covering it.
    ``period_range``: the range of Tp sqrt(g / LBP) the route's sea states reach for the
    lengths of the design space."""

    def __init__(self, climate, box: dict, period_range: tuple[float, float]):
        self.climate, self.box = climate, dict(box)
        lo, hi = period_range
        n = max(MIN_POINTS + 1, int(np.ceil(np.log(hi / lo) / np.log(PERIOD_RATIO))) + 1)
        self.period_nd = np.geomspace(lo, hi, n)
        axes = climate.transfer.axes
        # the nodes whose added resistance the table holds (design.added_resistance_table)
        self.hull_nodes = {a: np.flatnonzero(covering_nodes(axes[a], box[a]))
                           for a in ("lb", "bt", "cb")}
        self._cache: dict = {}

    def _spline(self, keys: tuple, heading_deg: float, fully_developed: bool) -> ca.Function:
        key = (keys, float(heading_deg), bool(fully_developed))
        if key not in self._cache:
            values = self.climate.unit_height_statistics(
                list(keys), hull_nodes=self.hull_nodes, period_nd=self.period_nd,
                heading_deg=heading_deg, fully_developed=fully_developed)
            axes = self.climate.transfer.axes
            grids = [axes[a][self.hull_nodes[a]] for a in ("lb", "bt", "cb")]
            grids += [self.climate.froude, np.log(self.period_nd)]
            box = [self.box[a] for a in ("lb", "bt", "cb")] + [None, None]
            name = f"climate_{heading_deg:g}deg" + ("_pm" if fully_developed else "")
            self._cache[key] = _bspline(name, grids, values, box)
        return self._cache[key]

    @staticmethod
    def group(sea: dict):
        """The spline of a sea state: its mean heading, and whether it is the fully
        developed PM sea of a climate of Hs alone."""
        heading, fully_developed, _ = _sea_key(sea)
        return heading, fully_developed

    @staticmethod
    def parameters(sea: dict) -> list[float]:
        """Hs and the peak period (that of the fully developed sea where Tp is NaN)."""
        return [float(sea["h13_m"]), _sea_key(sea)[2]]

    def values_at(self, keys: dict, hull, froude, group, parameters) -> dict:
        """Every (quantity, station) of ``keys`` (name -> key) at Froude number ``froude``
        in the sea state of ``parameters`` (Hs, Tp) of ``group``."""
        hs, tp = parameters[0], parameters[1]
        spline = self._spline(tuple(keys.values()), *group)
        out = spline(ca.vertcat(hull.lb, hull.bt, hull.cb, froude,
                                ca.log(tp * ca.sqrt(G / hull.lbp))))
        scale = hs / hull.lbp
        return {name: out[row] * (scale**2 if quantity == ADDED_RESISTANCE else scale)
                for row, (name, (quantity, _)) in enumerate(keys.items())}

    def ranges_at(self, quantities, hull, froude, group, parameters) -> tuple[tuple, list]:
        """The Froude range (lo, froude, hi), and (lo, expression, hi) for the period axis,
        a function of the LBP; elementwise on rows of sea states."""
        fn_lo, fn_hi = self.climate.common_range("froude")
        return (fn_lo, froude, fn_hi), [(float(self.period_nd[0]),
                                         parameters[1, :] * ca.sqrt(G / hull.lbp),
                                         float(self.period_nd[-1]))]


def climate_periods(sea_states: dict) -> np.ndarray:
    """The peak period [s] of each sea state (that of the fully developed PM sea where a
    climate gives Hs alone), as :class:`design.climate_statistics.ClimateStatistics`."""
    from design.climate_statistics import sea_rows

    return sea_rows(np.asarray(sea_states["h13_m"], float),
                    np.asarray(sea_states["tp_s"], float))[:, 1]


def _sea_key(sea: dict):
    """(mean heading, fully developed, peak period) of one sea state."""
    tp = float(sea["tp_s"])
    fully_developed = not np.isfinite(tp)
    return float(sea["heading_deg"]), fully_developed, float(climate_periods(
        {"h13_m": [sea["h13_m"]], "tp_s": [tp]})[0])
