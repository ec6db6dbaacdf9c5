"""CasADi counterparts of the model's *data*: smooth interpolants of the same tables.

The physical relations themselves are traced from the numpy code through
:mod:`design.backend`; only tabulated data needs a CasADi form.  Each interpolant here is
built from exactly the numbers the numpy path interpolates (seakeeping table cells, the
Series 60 family's coefficients, the turbine part-load table), as cubic interpolating
B-splines (exact at the table's nodes, like the grid evaluator's interpolation): smooth,
so IPOPT gets useful Hessians (CasADi's linear interpolants have zero second derivatives
and stall it).  CasADi 3.8's B-spline returns 0 outside its grid, silently; every caller
must keep its arguments inside the grid by bounds or constraints (see ``grid_bounds``).
"""

from __future__ import annotations

import functools

import casadi as ca
import numpy as np
from scipy.interpolate import make_interp_spline

from design.engine import PartLoadTable
from design.errors import UserError
from seakeeping_tables.table import AXES, QUANTITIES, SeakeepingTable

MIN_POINTS = 4  # a cubic B-spline needs at least 4 points per axis


def _bspline(name: str, grids: list[np.ndarray], values: np.ndarray) -> ca.Function:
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
    # first axis varying fastest (Fortran order).
    coefficients = np.asarray(values, float)
    knots = []
    for axis, g in enumerate(grids):
        # The coefficients are linear in the values: the spline of the identity gives the
        # axis' inverse collocation matrix, applied to all the table's lines at once (a
        # small product; fitting the lines as right-hand sides took up to 0.15 s an axis)
        basis = make_interp_spline(np.asarray(g, float), np.eye(g.size), k=3, axis=0,
                                   check_finite=False)
        coefficients = np.moveaxis(np.tensordot(basis.c, np.moveaxis(coefficients, axis, 0),
                                                axes=(1, 0)), 0, axis)
        knots.append(list(basis.t))
    return ca.Function.bspline(name, knots, coefficients.ravel(order="F").tolist(),
                               [3] * len(grids), 1, {})


class TableInterpolants:
    """B-splines of one seakeeping table's quantities in (lb, bt, cb, froude, h13/LBP)."""

    def __init__(self, table: SeakeepingTable):
        self.table = table
        self._cache: dict = {}

    def grid(self, quantity: str) -> dict[str, np.ndarray]:
        grid = self.table._grid(quantity, None)
        return {axis: grid[axis].values for axis in AXES}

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

    def bounds(self, quantity: str) -> dict[str, tuple[float, float]]:
        return {a: (float(g[0]), float(g[-1])) for a, g in self.grid(quantity).items()}


@functools.lru_cache(maxsize=1)
def series60_interpolants() -> dict[str, ca.Function]:
    """Cp, Cm, LCB, CWP (of CB) and S/(LBP T) (of CB, B/T) of the Series 60 family, sampled
    from :func:`seakeeping_tables.series60.form_coefficients` on its own grid."""
    from seakeeping_tables.series60 import BT_RANGE, CB_RANGE, form_coefficients

    cbs = np.linspace(*CB_RANGE, 71)
    bts = np.linspace(*BT_RANGE, 36)
    on_cb = form_coefficients(cbs, 3.0)
    out = {k: _bspline(f"series60_{k}", [cbs], getattr(on_cb, k))
           for k in ("cp", "cm", "lcb", "cwp")}
    grid = form_coefficients(cbs[:, None], bts[None, :])
    out["wetted_surface"] = _bspline("series60_wetted_surface", [cbs, bts], grid.wetted_surface)
    return out


def part_load_relative_sfc(table: PartLoadTable):
    """SFC(part)/SFC(100 %) as a smooth function of the power fraction (CasADi).

    The fraction is clipped to the table (the numpy path holds the end values there too,
    and flags it) so the B-spline is never asked outside its grid.
    """
    pf = np.asarray(table.power_fraction, float)
    eta = np.asarray(table.efficiency, float)
    if pf.size < MIN_POINTS:  # a flat table: constant SFC
        return lambda fraction: 1.0 + 0.0 * fraction
    spline = _bspline("part_load_efficiency", [pf], eta)

    def relative(fraction):
        return eta[-1] / spline(ca.fmin(ca.fmax(fraction, pf[0]), pf[-1]))

    return relative
