"""Steady FASTSIM: Kalker's simplified theory of rolling contact on an elliptic patch, in pure JAX.

J.J. Kalker, "A fast algorithm for the simplified theory of rolling contact", Vehicle System Dynamics 11
(1982) 1–13. Each surface point is a spring of flexibility L: the tangential surface displacement is
u = L p. Material enters the patch at the leading edge with zero traction and is carried to the trailing
edge; where it sticks, its traction grows by the rigid slip times the distance rolled, divided by L; where
that would exceed the Coulomb bound mu p_n, the traction is the bound in the direction of the would-be
(stick) traction and the element slips. See docs/contact.md for the derivation and the grid.

Grid (the same one serves the transient model of [`jaxcorr.creep.transient`][jaxcorr.creep.transient]): a
uniform rectangular grid of element centres x_i (along the rolling direction, decreasing: the leading edge x =
+a comes first and material moves towards -a) and y_j (strip centres), spacings dx and dy. An element is in
the patch where it overlaps its strip [-a(y_j), a(y_j)], a(y) = a sqrt(1 - y^2/b^2); its pressure is the exact
average of p over the overlap and its area the overlap times dy. Its material is loaded over the
distance rolled inside the patch during the step, clip(a(y_j) - x_i, 0, dx), so the first element of a
strip is loaded from the leading edge and the others over dx; the traction is evaluated at the element
centre. Every output then changes smoothly as the patch boundary crosses an element (needed by the
transient model) and the discretisation error is second order. `patch_grid` fits nx x ny elements to
the patch [-a, a] x [-b, b].

Sign convention: the creepages (xi, eta, phi) are Kalker's. Kalker's forces (on the body whose slip is the
creepage) are Fx = -G a b C11 xi at small creepage; jaxcorr reports the opposite sign, the force that the
friction exerts in the direction of the slip, so Fx = +G a b C11 xi, Fy = +G a b (C22 eta + sqrt(ab) C23 phi),
and the same sign as the project's Carter law Q(eps) ([`jaxcorr.contact`][jaxcorr.contact]). The tractions
(traction_x, traction_y) and moments follow the same convention; the slip (slip_x, slip_y) is Kalker's slip
and with our sign the traction is parallel to it in the slip zone.
"""

from __future__ import annotations

import functools
import math
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from .._compile import REASSOCIATE_OPTIONS, options_jit
from .kalker import creepage_flexibilities

FLEXIBILITY_OPTIONS = ("three", "weighted")
PRESSURE_OPTIONS = ("elliptic", "parabolic")

# Archard wear (Johansson & Nielsen 2007, "Rail corrugation growth - influence of powered wheelsets with
# wheel tread irregularities", Wear 262, 1296-1307, Sec. 3 and eq 4): k_w = 1.0e-4 (twin-disc data for
# UIC 900A rail on R8T wheel steel, one regime of Lewis et al.'s wear map; the paper does not say wet or
# dry), rail hardness H = 2.65 GPa.
WEAR_COEFFICIENT = 1.0e-4
HARDNESS = 2.65e9


class Grid(NamedTuple):
    """Element centres of a FASTSIM grid. x: (nx,) decreasing, leading edge first (m); y: (ny,) strip
    centres (m); dx, dy: element length along x and strip width (m)."""

    x: Any
    y: Any
    dx: Any
    dy: Any


class Fastsim(NamedTuple):
    """Steady FASTSIM solution (jaxcorr sign, see module docstring; maps are (ny, nx), row j = strip y_j,
    column i = element x_i).

    fx, fy (N); mz (N m, about the patch centre); traction_x, traction_y (Pa); pressure: mean Hertz pressure
    over the element's part inside the patch (Pa); fraction: that part's share of the element (-, > 0 in the
    patch); slip: element slips (bool, False in stick and outside); slip_x, slip_y: slip velocity (m/s,
    Kalker's slip times the rolling speed); power_density: frictional power per unit area (W/m^2), the elastic
    energy released by the slip (-> mu p |s| V as the grid is refined); power: its integral (W); centroid: x
    of the dissipation centroid (m; 0 where nothing slips); wear: Archard depth worn per strip in one passage
    of the patch over a rail point (ny,) (m); grid: the [`Grid`][jaxcorr.creep.fastsim.Grid].
    """

    fx: Any
    fy: Any
    mz: Any
    traction_x: Any
    traction_y: Any
    pressure: Any
    fraction: Any
    slip: Any
    slip_x: Any
    slip_y: Any
    power_density: Any
    power: Any
    centroid: Any
    wear: Any
    grid: Grid


class Forces(NamedTuple):
    """Reduced FASTSIM output for batches: fx, fy (N), mz (N m), power (W), slip_area: the area that slips
    (m^2)."""

    fx: Any
    fy: Any
    mz: Any
    power: Any
    slip_area: Any


def patch_grid(a, b, nx: int, ny: int) -> Grid:
    """nx x ny elements fitted to [-a, a] x [-b, b]: x_i = a - (i + 1/2) 2a/nx, y_j = -b + (j + 1/2) 2b/ny."""
    _check_count("nx", nx)
    _check_count("ny", ny)
    a, b = jnp.asarray(a), jnp.asarray(b)
    dx, dy = 2 * a / nx, 2 * b / ny
    x = a - (jnp.arange(nx) + 0.5) * dx
    y = -b + (jnp.arange(ny) + 0.5) * dy
    return Grid(x=x, y=y, dx=dx, dy=dy)


def safe_sqrt(v):
    """sqrt(max(v, 0)) with a finite gradient everywhere (zero where v <= 0)."""
    pos = v > 0
    return jnp.where(pos, jnp.sqrt(jnp.where(pos, v, 1.0)), 0.0)


def weighted_flexibility(xi, eta, phi, a, b, l1, l2, l3):
    """Kalker's (1982) single flexibility L = (L1|xi| + L2|eta| + L3 sqrt(ab)|phi|) / sqrt(xi^2 + eta^2 +
    ab phi^2) (m/Pa); L1 at zero creepage (the limit along xi), finite gradients there."""
    c = jnp.sqrt(a * b)
    num = l1 * jnp.abs(xi) + l2 * jnp.abs(eta) + l3 * c * jnp.abs(phi)
    n2 = xi * xi + eta * eta + c * c * phi * phi
    pos = n2 > 0
    return jnp.where(pos, num / jnp.sqrt(jnp.where(pos, n2, 1.0)), l1)


def flexibilities(xi, eta, phi, a, b, shear_modulus, poisson_ratio, flexibility: str = "three"):
    """(L1, L2, L3) used by the march (m/Pa): Kalker's three, or the weighted one repeated thrice."""
    _check_option("flexibility", flexibility, FLEXIBILITY_OPTIONS)
    l1, l2, l3 = creepage_flexibilities(a, b, shear_modulus, poisson_ratio)
    if flexibility == "weighted":
        ell = weighted_flexibility(xi, eta, phi, a, b, l1, l2, l3)
        return ell, ell, ell
    return l1, l2, l3


def pressure(normal_load, a, b, x, y, shape: str = "elliptic"):
    """Normal pressure at (x, y) (Pa), zero outside the patch; broadcasts. "elliptic": Hertz,
    3N/(2 pi a b) sqrt(1 - x^2/a^2 - y^2/b^2); "parabolic": Kalker's (1982) FASTSIM choice,
    2N/(pi a b) (1 - x^2/a^2 - y^2/b^2), the same load on the same ellipse."""
    arg = 1 - (x / a) ** 2 - (y / b) ** 2
    if shape == "parabolic":
        return 2 * normal_load / (math.pi * a * b) * jnp.maximum(arg, 0.0)
    return 3 * normal_load / (2 * math.pi * a * b) * safe_sqrt(arg)


def _sqrt_antiderivative(u, half):
    """G(u) = int_0^u sqrt(A^2 - s^2) ds for u clipped to [-A, A] (A = half > 0), finite gradients."""
    r = jnp.clip(u / half, -1.0, 1.0)  # u is clipped by the caller; this guards round-off
    c = safe_sqrt(1 - r * r)
    return half * half * (r * c + jnp.arctan2(r, c)) / 2


class ElementPressure(NamedTuple):
    """mean: Hertz pressure averaged over the part of each element inside the patch (Pa); fraction: that
    part's share of the element length dx (-), zero outside the patch."""

    mean: Any
    fraction: Any


def _overlap(a, b, x, y, dx):
    """The strip half-length (1 outside the patch), the ends of each element's overlap with its strip
    [-a(y), a(y)] and the overlap fraction of dx (zero outside the patch)."""
    half = strip_half_length(a, b, y)
    pos = half > 0
    h = jnp.where(pos, half, 1.0)
    hi = jnp.clip(x + dx / 2, -h, h)
    lo = jnp.clip(x - dx / 2, -h, h)
    return h, hi, lo, jnp.where(pos, (hi - lo) / dx, 0.0)


def element_fraction(a, b, x, y, dx):
    """The share of each element's length dx inside the patch of semi-axes a, b (-), as
    [`element_pressure`][jaxcorr.creep.fastsim.element_pressure] gives it (which needs the load for the
    pressure only). Broadcasts."""
    return _overlap(a, b, x, y, dx)[3]


def element_pressure(normal_load, a, b, x, y, dx, shape: str = "elliptic") -> ElementPressure:
    """The pressure of each element: the exact average of p (shape as in
    [`pressure`][jaxcorr.creep.fastsim.pressure]) over the element's overlap with its strip [-a(y), a(y)]
    along x, and the overlap fraction. Broadcasts x against y.

    An element is in the patch where the fraction is positive. The force of a saturated element,
    mu mean fraction dx dy, is the exact strip integral of mu p, so it changes smoothly as the patch
    boundary crosses the element; that keeps the response of a patch whose size oscillates linear at
    small amplitude (the transient model), and the stick traction at the trailing edge counts only inside
    the patch.
    """
    h, hi, lo, fraction = _overlap(a, b, x, y, dx)
    inside = fraction > 0
    if shape == "parabolic":
        integral = h * h * (hi - lo) - (hi**3 - lo**3) / 3  # int (a(y)^2 - x^2) dx
        scale = 2 * normal_load / (math.pi * a**3 * b)
    else:
        integral = _sqrt_antiderivative(hi, h) - _sqrt_antiderivative(lo, h)
        scale = 3 * normal_load / (2 * math.pi * a * a * b)
    mean = jnp.where(inside, integral / jnp.where(inside, fraction * dx, 1.0), 0.0)
    return ElementPressure(mean=scale * mean, fraction=fraction)


class Step(NamedTuple):
    """One element update of the march (all arrays broadcast together): traction (Pa), slip flag, slip
    (-, per unit rolling speed) and the friction work per unit area and rolled length (Pa)."""

    px: Any
    py: Any
    slip: Any
    sx: Any
    sy: Any
    work: Any


def element_update(
    px_up, py_up, contact, x, half_length, bound, inc_x, inc_y_const, spin_y, dx, lx, ly
) -> Step:
    """Traction of one element from the traction px_up, py_up that its material had one element upstream
    (zero for material not yet in the patch).

    contact: the element is in the patch; the material is loaded over the distance it rolled inside the
    patch during the step, clip(half_length - x, 0, dx) with half_length the strip's leading edge a(y)
    (so the first element of a strip is loaded from the leading edge, the others over dx); bound: mu p_n
    (Pa); inc_x: stick traction growth per rolled length along x (Pa/m); inc_y_const + spin_y x_mid: the
    same along y (the spin term is integrated exactly by the midpoint x_mid of the loading step);
    lx, ly: the flexibilities that turn a traction excess into a slip. Returns the traction (Pa), the
    slip flag, the dimensionless slip (Kalker's, per unit rolling speed) and the friction work.
    """
    step = jnp.clip(half_length - x, 0.0, dx)
    x_mid = x + step / 2
    hx = px_up + inc_x * step
    hy = py_up + (inc_y_const + spin_y * x_mid) * step
    n2 = hx * hx + hy * hy
    pos = n2 > 0
    norm = jnp.where(pos, jnp.sqrt(jnp.where(pos, n2, 1.0)), 0.0)
    slip = contact & (norm > bound)
    scale = jnp.where(slip, bound / jnp.where(slip, norm, 1.0), 1.0)
    px = jnp.where(contact, hx * scale, 0.0)
    py = jnp.where(contact, hy * scale, 0.0)
    # a slipping element has step > 0 (the traction is zero where the material has not rolled in yet)
    step_safe = jnp.where(slip & (step > 0), step, 1.0)
    sx = jnp.where(slip, lx * (hx - px) / step_safe, 0.0)
    sy = jnp.where(slip, ly * (hy - py) / step_safe, 0.0)
    # the elastic energy the slip releases, (Lx (hx^2 - px^2) + Ly (hy^2 - py^2)) / 2 per loading step:
    # the mean of the stick and the final traction times the slip, so that the power balances the
    # creepage power V (xi Fx + eta Fy + phi Mz) of steady rolling to O(dx); mu p |s| undercounts it by
    # the energy of the traction drop within the element, O(1) when the slip zone is a few elements long
    work = ((hx + px) * sx + (hy + py) * sy) / 2
    return Step(px=px, py=py, slip=slip, sx=sx, sy=sy, work=work)


def exit_release(px_up, py_up, fraction_up, fraction, lx, ly):
    """Elastic energy released, per unit element area (J/m^2), by the material that leaves the contact
    in this step, to be booked as slip work (docs/contact.md, "The energy that leaves the patch").

    px_up, py_up: the traction its material carried one element upstream, already scaled to the
    present flexibilities lx, ly (m/Pa); fraction_up: that upstream element's share in the contact one
    step earlier, fraction: this element's share now. The share max(fraction_up - fraction, 0) of the
    element carried the traction out of the contact, where the Coulomb bound mu p -> 0 makes it slip
    free: the friction work of that slip is the energy of the springs, (lx px^2 + ly py^2) / 2 per unit
    area. Zero inside the patch (both shares 1) and where the contact grows; continuous in the patch
    size, because the shares are.
    """
    gone = jnp.maximum(fraction_up - fraction, 0.0)
    return gone * (lx * px_up * px_up + ly * py_up * py_up) / 2


def release_depth(release, friction, wear_coefficient, hardness):
    """Archard depth (m) of the released energy [`exit_release`][jaxcorr.creep.fastsim.exit_release] (J/m^2):
    k_w release / (mu H), the friction work per unit area over mu as in
    [`wear_depth`][jaxcorr.creep.fastsim.wear_depth]."""
    return wear_coefficient * release / (friction * hardness)


def rigid_increments(xi, eta, phi, y, l1, l2, l3):
    """Stick traction growth per rolled length (Pa/m), jaxcorr sign: along x xi/L1 - phi y/L3, along y
    eta/L2 + phi x/L3 (returned as the constant eta/L2 and the spin coefficient phi/L3)."""
    return xi / l1 - phi * y / l3, eta / l2, phi / l3


def strip_half_length(a, b, y):
    """a(y) = a sqrt(1 - y^2/b^2) (m), zero outside the patch."""
    return a * safe_sqrt(1 - (y / b) ** 2)


def reduce_fields(
    grid: Grid, px, py, work, fraction, friction, speed, wear_coefficient, hardness, release=None
):
    """Forces (N, N, N m), power density (W/m^2), power (W), dissipation centroid (m) and wear per strip
    (m) from the (..., ny, nx) element fields; element areas are fraction dx dy. release: the energy
    [`exit_release`][jaxcorr.creep.fastsim.exit_release] per unit element area and step (J/m^2) or None; it
    adds release V dy per element to the power and its depth to the wear (the power density stays the slip
    work's)."""
    area = fraction * (grid.dx * grid.dy)
    xx = grid.x
    yy = grid.y[:, None]
    fx = jnp.sum(px * area, axis=(-2, -1))
    fy = jnp.sum(py * area, axis=(-2, -1))
    mz = jnp.sum((xx * py - yy * px) * area, axis=(-2, -1))
    density = work * speed
    element_power = density * area
    depth = wear_depth(work, fraction, grid.dx, friction, wear_coefficient, hardness)
    if release is not None:
        element_power = element_power + release * (speed * grid.dy)
        depth = depth + release_depth(release, friction, wear_coefficient, hardness)
    power = jnp.sum(element_power, axis=(-2, -1))
    moment = jnp.sum(xx * element_power, axis=(-2, -1))
    pos = power > 0
    centroid = jnp.where(pos, moment / jnp.where(pos, power, 1.0), 0.0)
    wear = jnp.sum(depth, axis=-1)
    return fx, fy, mz, density, power, centroid, wear


def wear_depth(work, fraction, dx, friction, wear_coefficient, hardness):
    """Archard depth worn in each element per passage (m): Johansson & Nielsen (2007) eq 4,
    k_w p |s| dx / H (|s| V dx / V is the sliding distance), with p |s| the friction work / mu."""
    return wear_coefficient * work / friction * fraction * dx / hardness


@functools.partial(jax.jit, static_argnames=("pressure_shape", "release"))
def fastsim_on_grid(
    xi,
    eta,
    phi,
    normal_load,
    a,
    b,
    friction,
    flex,
    grid: Grid,
    speed=1.0,
    wear_coefficient=WEAR_COEFFICIENT,
    hardness=HARDNESS,
    pressure_shape: str = "elliptic",
    release: bool = False,
) -> Fastsim:
    """Steady FASTSIM on a given grid with given flexibilities flex = (L1, L2, L3) (m/Pa) and pressure
    shape ("elliptic" or "parabolic", see [`pressure`][jaxcorr.creep.fastsim.pressure]).

    The march runs over the grid columns (lax.scan), vectorised over the strips. Use
    [`fastsim`][jaxcorr.creep.fastsim.fastsim] unless you need your own grid or flexibilities (the transient
    model and the tests do). release: also book the elastic energy that the material carries out of the patch
    as slip work ([`exit_release`][jaxcorr.creep.fastsim.exit_release]; power, centroid and wear), as the
    transient march does, whose steady state this then is in every output.
    """
    _check_option("pressure_shape", pressure_shape, PRESSURE_OPTIONS)  # static: checked when traced
    l1, l2, l3 = flex
    y = grid.y
    half = strip_half_length(a, b, y)
    inc_x, inc_y, spin_y = rigid_increments(xi, eta, phi, y, l1, l2, l3)

    def column(carry, x):
        px_up, py_up, fraction_up = carry
        pe = element_pressure(normal_load, a, b, x, y, grid.dx, pressure_shape)
        contact = pe.fraction > 0
        s = element_update(
            px_up, py_up, contact, x, half, friction * pe.mean, inc_x, inc_y, spin_y, grid.dx, l1, l2
        )
        gone = exit_release(px_up, py_up, fraction_up, pe.fraction, l1, l2)
        return (s.px, s.py, pe.fraction), (s.px, s.py, pe.mean, pe.fraction, s.slip, s.sx, s.sy, s.work, gone)

    zero = jnp.zeros(jnp.shape(y), dtype=jnp.result_type(y, xi, normal_load))
    init = (zero, zero, zero)
    _, cols = jax.lax.scan(column, init, grid.x)
    px, py, pn, fraction, slip, sx, sy, work, gone = (jnp.swapaxes(c, 0, 1) for c in cols)
    fx, fy, mz, density, power, centroid, wear = reduce_fields(
        grid, px, py, work, fraction, friction, speed, wear_coefficient, hardness, gone if release else None
    )
    return Fastsim(
        fx=fx,
        fy=fy,
        mz=mz,
        traction_x=px,
        traction_y=py,
        pressure=pn,
        fraction=fraction,
        slip=slip,
        slip_x=sx * speed,
        slip_y=sy * speed,
        power_density=density,
        power=power,
        centroid=centroid,
        wear=wear,
        grid=grid,
    )


def fastsim(
    xi,
    eta,
    phi,
    normal_load,
    a,
    b,
    friction,
    shear_modulus,
    poisson_ratio,
    speed=1.0,
    *,
    nx: int = 20,
    ny: int = 20,
    flexibility: str = "three",
    pressure_shape: str = "elliptic",
    wear_coefficient=WEAR_COEFFICIENT,
    hardness=HARDNESS,
) -> Fastsim:
    """Steady FASTSIM (Kalker 1982) on an nx x ny grid fitted to the elliptic patch.

    xi, eta: longitudinal and lateral creepage (-); phi: spin (1/m); normal_load N (N); a, b: semi-axes
    along the rolling direction and lateral (m); friction mu (-); shear_modulus G (Pa); poisson_ratio
    (-); speed V (m/s, scales the slip velocities and the power only); flexibility: "three" (L1, L2, L3
    of Kalker 1982 from the creep coefficients) or "weighted" (one L for all); pressure_shape: "elliptic"
    (Hertz) or "parabolic" (Kalker's FASTSIM choice, see [`pressure`][jaxcorr.creep.fastsim.pressure]).
    wear_coefficient k_w (-) and hardness H (Pa) of Archard's law. Differentiable in every array argument; jit
    with nx, ny, flexibility static. Returns [`Fastsim`][jaxcorr.creep.fastsim.Fastsim] (jaxcorr sign, see the
    module docstring).
    """
    _check_count("nx", nx)
    _check_count("ny", ny)
    _check_positive("normal_load", normal_load)
    _check_positive("a", a)
    _check_positive("b", b)
    _check_positive("friction", friction)
    _check_positive("shear_modulus", shear_modulus)
    flex = flexibilities(xi, eta, phi, a, b, shear_modulus, poisson_ratio, flexibility)
    grid = patch_grid(a, b, nx, ny)
    return fastsim_on_grid(
        xi,
        eta,
        phi,
        normal_load,
        a,
        b,
        friction,
        flex,
        grid,
        speed,
        wear_coefficient,
        hardness,
        pressure_shape,
    )


def fastsim_forces(
    xi,
    eta,
    phi,
    normal_load,
    a,
    b,
    friction,
    shear_modulus,
    poisson_ratio,
    speed=1.0,
    *,
    nx: int = 20,
    ny: int = 20,
    flexibility: str = "three",
    pressure_shape: str = "elliptic",
) -> Forces:
    """The reduced [`Forces`][jaxcorr.creep.fastsim.Forces] of [`fastsim`][jaxcorr.creep.fastsim.fastsim] for
    one contact state, without forming the maps.

    The same march on the same grid (equal to [`fastsim`][jaxcorr.creep.fastsim.fastsim] to round-off), with
    the element geometry of [`patch_tables`][jaxcorr.creep.fastsim.patch_tables] (the same for every contact
    state) and the sums accumulated along the march.
    """
    _check_option("pressure_shape", pressure_shape, PRESSURE_OPTIONS)
    flex = flexibilities(xi, eta, phi, a, b, shear_modulus, poisson_ratio, flexibility)
    tables = patch_tables(nx, ny, pressure_shape)
    return _patch_forces(xi, eta, phi, normal_load, a, b, friction, flex, speed, tables, pressure_shape)


class PatchTables(NamedTuple):
    """The element geometry of [`patch_grid`][jaxcorr.creep.fastsim.patch_grid] in units of the patch, the
    same for every contact state (every length along x over a, along y over b, the pressure over the peak
    pressure p0 of `pressure`); numpy arrays, strips along the rows.

    x: (nx,) element centres x_i / a; y: (ny,) strip centres y_j / b; step: (ny, nx) loading length
    clip(a(y_j) - x_i, 0, dx) / a; mid: (ny, nx) midpoint of the loading step / a; inv_step: a / step
    (zero where step = 0); pressure: (ny, nx) element pressure / p0; area: (ny, nx) element area in the
    patch / (a b). Both are zero for an element outside the patch.
    """

    x: Any
    y: Any
    step: Any
    mid: Any
    inv_step: Any
    pressure: Any
    area: Any


def patch_tables(nx: int, ny: int, shape: str = "elliptic") -> PatchTables:
    """[`PatchTables`][jaxcorr.creep.fastsim.PatchTables] of an nx x ny grid fitted to the patch, for pressure
    shape "elliptic" or "parabolic".

    On the grid fitted to the patch, x_i / a, y_j / b, a(y_j) / a and the element overlaps with the strips do
    not depend on a and b, and the element pressure of
    [`element_pressure`][jaxcorr.creep.fastsim.element_pressure] is p0 = p(0, 0) times the exact element
    average of the unit patch's pressure; so the march of a batch needs the element geometry (and the elliptic
    pressure's antiderivatives) once, not once per state.
    """
    _check_count("nx", nx)
    _check_count("ny", ny)
    _check_option("pressure_shape", shape, PRESSURE_OPTIONS)
    with jax.ensure_compile_time_eval():
        unit = patch_grid(1.0, 1.0, nx, ny)
        x = unit.x[None, :]
        y = unit.y[:, None]
        half = strip_half_length(1.0, 1.0, y)
        pe = element_pressure(1.0, 1.0, 1.0, x, y, unit.dx, shape)
        step = jnp.clip(half - x, 0.0, unit.dx)
        positive = step > 0
        tables = PatchTables(
            x=unit.x,
            y=unit.y,
            step=step,
            mid=x + step / 2,
            inv_step=jnp.where(positive, 1.0 / jnp.where(positive, step, 1.0), 0.0),
            pressure=pe.mean / pressure(1.0, 1.0, 1.0, 0.0, 0.0, shape),
            area=pe.fraction * (unit.dx * unit.dy),
        )
    return PatchTables(*(np.asarray(v) for v in tables))


def _patch_forces(
    xi, eta, phi, normal_load, a, b, friction, flex, speed, tables: PatchTables, shape: str
) -> Forces:
    """The reduced march of [`fastsim_forces`][jaxcorr.creep.fastsim.fastsim_forces] on the grid fitted to the
    patch, for contact states of any common shape S (every argument broadcasts to S; returns fields of shape
    S).

    The working arrays are `(strips, *S)`, the states inner; the loop over the columns is unrolled and the
    per-strip sums go to one reduction over the strips, which XLA compiles into a single fused loop (no
    (strips x states) temporaries in memory). The strips are marched in two halves written as separate
    operations: their dependency chains (sqrt and divide in every element step) then interleave, which
    measured 1.7x faster than one chain per strip on the benchmark's CPU.
    """
    l1, l2, l3 = flex
    states = (xi, eta, phi, normal_load, a, b, friction, l1, l2, l3, speed)
    dtype = jnp.result_type(*states, float)
    s = jnp.broadcast_shapes(*(jnp.shape(v) for v in states))
    xi, eta, phi, normal_load, a, b, friction, l1, l2, l3, speed = (
        jnp.broadcast_to(jnp.asarray(v, dtype), s) for v in states
    )
    ny, nx = tables.step.shape
    cx, cy, cs = rigid_increments(xi, eta, phi, 0.0, l1, l2, l3)
    bound0 = friction * pressure(normal_load, a, b, 0.0, 0.0, shape)
    # the state factors of the stick increment along y, (eta/L2) a step + (phi/L3) a^2 mid step, and the
    # constant tables they multiply, formed once (not per element and state)
    cy_a, cs_a2 = cy * a, cs * a * a
    mid_step = tables.mid * tables.step
    # the power's slip factor over the element: 1 / step times the area (zero outside the patch)
    power_area = tables.inv_step * tables.area

    def march(rows: slice):
        """The five per-strip sums of the strips in rows, `(strips, *S)`."""
        lead = (rows.stop - rows.start,) + (1,) * len(s)

        def table(v, i):
            return jnp.asarray(v[rows, i].reshape(lead), dtype)

        yhat = table(tables.y[:, None], 0)
        cx_a = (cx - (cs * b) * yhat) * a  # (xi/L1 - phi y_j/L3) a
        px = py = jnp.zeros(lead[:1] + s, dtype)
        sum_x = sum_y = sum_m = sum_w = sum_s = px
        for i in range(nx):
            step = table(tables.step, i)
            hx = px + cx_a * step
            hy = py + cy_a * step + cs_a2 * table(mid_step, i)
            # zero outside the patch: the traction saturates to zero there (and the area is zero)
            bound = bound0 * table(tables.pressure, i)
            n2 = hx * hx + hy * hy
            pos = n2 > 0
            norm = jnp.where(pos, jnp.sqrt(jnp.where(pos, n2, 1.0)), 0.0)
            slip = norm > bound
            f = jnp.where(slip, bound / jnp.where(slip, norm, 1.0), 1.0)
            px = hx * f
            py = hy * f
            area = table(tables.area, i)
            sum_x = sum_x + px * area
            sum_y = sum_y + py * area
            sum_m = sum_m + py * (tables.x[i] * area)
            # power density (h + p) . s, s = L (h - p) / (a step) the slip (element_update; zero in
            # stick) and p = f h: (1 - f^2)(L1 hx^2 + L2 hy^2) / (a step), f = 1 in stick; the 1/a at the end
            sum_w = sum_w + ((1 - f * f) * table(power_area, i)) * (l1 * (hx * hx) + l2 * (hy * hy))
            sum_s = sum_s + jnp.where(slip, area, 0.0)
        return sum_x, sum_y, sum_m - (b / a) * yhat * sum_x, sum_w / a, sum_s

    half = (ny + 1) // 2
    parts = [march(slice(0, half))]
    if half < ny:
        upper = march(slice(half, ny))
        if ny - half < half:  # pad the second half with an empty strip so that the two line up
            upper = tuple(jnp.concatenate([v, jnp.zeros((1,) + s, dtype)]) for v in upper)
        parts.append(upper)
    terms = parts[0] if len(parts) == 1 else tuple(u + v for u, v in zip(*parts, strict=True))
    sum_x, sum_y, sum_m, sum_w, sum_s = _strip_sums(*terms)
    ab = a * b
    return Forces(
        fx=ab * sum_x,
        fy=ab * sum_y,
        mz=a * ab * sum_m,
        power=ab * speed / 2 * sum_w,
        slip_area=ab * sum_s,
    )


@jax.custom_jvp
def _strip_sums(*terms):
    """The sums over the leading axis of each term, as one variadic reduction (one fused loop on CPU)."""
    zeros = tuple(jnp.zeros((), v.dtype) for v in terms)
    return jax.lax.reduce(terms, zeros, lambda u, v: tuple(p + q for p, q in zip(u, v, strict=True)), (0,))


@_strip_sums.defjvp
def _strip_sums_jvp(primals, tangents):
    # linear: the tangents take the plain sums (transposable, so reverse mode works)
    return _strip_sums(*primals), tuple(jnp.sum(t, axis=0) for t in tangents)


def fastsim_batch(
    xi,
    eta,
    phi,
    normal_load,
    a,
    b,
    friction,
    shear_modulus,
    poisson_ratio,
    speed=1.0,
    *,
    nx: int = 20,
    ny: int = 20,
    flexibility: str = "three",
    pressure_shape: str = "elliptic",
) -> Forces:
    """[`fastsim_forces`][jaxcorr.creep.fastsim.fastsim_forces] for a batch of contact states, jitted, the
    states along the leading axis.

    Every argument is an array of shape (n,) or a scalar shared by the batch; returns
    [`Forces`][jaxcorr.creep.fastsim.Forces] with fields of shape (n,). Timings for 10^5 states of 20 x 20
    elements on two CPU cores: benchmarks/RESULTS.md (benchmarks/bench_fastsim.py).
    """
    _check_count("nx", nx)
    _check_count("ny", ny)
    _check_option("flexibility", flexibility, FLEXIBILITY_OPTIONS)
    _check_option("pressure_shape", pressure_shape, PRESSURE_OPTIONS)
    return _batch(nx, ny, flexibility, pressure_shape)(
        xi, eta, phi, normal_load, a, b, friction, shear_modulus, poisson_ratio, speed
    )


_BATCH_CACHE: dict = {}


def _batch(nx: int, ny: int, flexibility: str, pressure_shape: str):
    key = (nx, ny, flexibility, pressure_shape)
    if key not in _BATCH_CACHE:
        tables = patch_tables(nx, ny, pressure_shape)

        def run(xi, eta, phi, normal_load, a, b, friction, shear_modulus, poisson_ratio, speed):
            args = (xi, eta, phi, normal_load, a, b, friction, shear_modulus, poisson_ratio, speed)
            n = max(jnp.shape(v)[0] for v in args if jnp.ndim(v) > 0)
            xi, eta, phi, normal_load, a, b = (jnp.broadcast_to(jnp.asarray(v), (n,)) for v in args[:6])
            # a shear modulus and a Poisson ratio shared by the batch stay scalars: the Kalker table's
            # ν weights are then computed once, not per state
            flex = flexibilities(xi, eta, phi, a, b, shear_modulus, poisson_ratio, flexibility)
            return _patch_forces(
                xi, eta, phi, normal_load, a, b, friction, flex, speed, tables, pressure_shape
            )

        _BATCH_CACHE[key] = options_jit(run, REASSOCIATE_OPTIONS)
    return _BATCH_CACHE[key]


def _check_option(name: str, value, options) -> None:
    if value not in options:
        raise ValueError(f"{name} = {value!r} is not one of {', '.join(options)}")


def _check_count(name: str, value) -> None:
    if not isinstance(value, int) or value < 1:
        raise ValueError(f"{name} = {value!r} must be a positive integer")


def _check_positive(name: str, value) -> None:
    """ValueError for a concrete value that is not > 0 (traced values are not checked)."""
    if isinstance(value, jax.core.Tracer):
        return
    try:
        v = jnp.asarray(value)
    except TypeError:
        return
    if isinstance(v, jax.core.Tracer):
        return
    if not bool(jnp.all(v > 0)):
        raise ValueError(f"{name} = {value!r} must be > 0")
