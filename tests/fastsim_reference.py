"""Plain NumPy/Python loops of steady and transient FASTSIM, written from the model description in
docs/contact.md (Kalker 1982, "A fast algorithm for the simplified theory of rolling contact", Vehicle
System Dynamics 11) independently of jaxcorr.creep: one element at a time, scalar math only.

Conventions as docs/contact.md: grid element centres xs (decreasing) and ys, spacings dx, dy; material
moves from xs[0] to xs[-1]; jaxcorr's sign (force along the creepage). Returns plain dicts.
"""

import math

import numpy as np


def strip_pressure(shape, load, a, b, x, y, dx):
    """(mean pressure over the element's part inside the strip, that part / dx) for one element."""
    if abs(y) >= b:
        return 0.0, 0.0
    half = a * math.sqrt(1.0 - (y / b) ** 2)
    lo = max(x - dx / 2, -half)
    hi = min(x + dx / 2, half)
    if hi <= lo:
        return 0.0, 0.0
    if shape == "parabolic":
        # p = 2N/(pi a b) (1 - x^2/a^2 - y^2/b^2) = 2N/(pi a^3 b) (half^2 - x^2)
        integral = 2 * load / (math.pi * a**3 * b) * (half * half * (hi - lo) - (hi**3 - lo**3) / 3)
    else:
        # p = 3N/(2 pi a b) sqrt(1 - x^2/a^2 - y^2/b^2) = 3N/(2 pi a^2 b) sqrt(half^2 - x^2)
        def prim(u):
            u = min(max(u, -half), half)
            return 0.5 * (u * math.sqrt(max(half * half - u * u, 0.0)) + half * half * math.asin(u / half))

        integral = 3 * load / (2 * math.pi * a * a * b) * (prim(hi) - prim(lo))
    return integral / (hi - lo), (hi - lo) / dx


def _element(px_in, py_in, x, y, half, pbar, mu, xi, eta, phi, l1, l2, l3, dx):
    """One element: (px, py, slips, sx, sy, work). work: the elastic energy the slip releases per unit
    area and rolled length, (L1 (hx^2 - px^2) + L2 (hy^2 - py^2)) / (2 step)."""
    step = min(max(half - x, 0.0), dx)
    xm = x + 0.5 * step
    hx = px_in + (xi / l1 - phi * y / l3) * step
    hy = py_in + (eta / l2 + phi * xm / l3) * step
    mag = math.hypot(hx, hy)
    bound = mu * pbar
    if mag > bound:
        f = bound / mag
        px, py = hx * f, hy * f
        sx = l1 * (hx - px) / step
        sy = l2 * (hy - py) / step
        work = (l1 * (hx * hx - px * px) + l2 * (hy * hy - py * py)) / (2 * step)
        return px, py, True, sx, sy, work
    return hx, hy, False, 0.0, 0.0, 0.0


def _sums(xs, ys, dx, dy, px, py, work, frac, mu, speed, kw, hard, release=None):
    """Forces, power, centroid and wear per strip; release (J/m^2 per element, or None): the energy the
    material carries out of the contact, booked as slip work on the element where it leaves."""
    fx = fy = mz = power = moment = 0.0
    wear = np.zeros(len(ys))
    for j, y in enumerate(ys):
        for i, x in enumerate(xs):
            da = frac[j, i] * dx * dy
            fx += px[j, i] * da
            fy += py[j, i] * da
            mz += (x * py[j, i] - y * px[j, i]) * da
            q = work[j, i] * speed
            power += q * da
            moment += x * q * da
            wear[j] += kw * work[j, i] / mu * frac[j, i] * dx / hard
            if release is not None:
                power += release[j, i] * speed * dy
                moment += x * release[j, i] * speed * dy
                wear[j] += kw * release[j, i] / (mu * hard)
    centroid = moment / power if power > 0 else 0.0
    return {"fx": fx, "fy": fy, "mz": mz, "power": power, "centroid": centroid, "wear": wear}


def steady(
    xi, eta, phi, load, a, b, mu, flex, xs, ys, dx, dy, shape="elliptic", speed=1.0, kw=1e-4, hard=2.65e9
):
    """Steady FASTSIM by loops: march each strip from xs[0]."""
    l1, l2, l3 = flex
    nyy, nxx = len(ys), len(xs)
    px = np.zeros((nyy, nxx))
    py = np.zeros((nyy, nxx))
    sx = np.zeros((nyy, nxx))
    sy = np.zeros((nyy, nxx))
    pbar = np.zeros((nyy, nxx))
    frac = np.zeros((nyy, nxx))
    slip = np.zeros((nyy, nxx), dtype=bool)
    work = np.zeros((nyy, nxx))
    for j, y in enumerate(ys):
        half = a * math.sqrt(max(1.0 - (y / b) ** 2, 0.0))
        cx = cy = 0.0
        for i, x in enumerate(xs):
            pbar[j, i], frac[j, i] = strip_pressure(shape, load, a, b, x, y, dx)
            if frac[j, i] <= 0:
                cx = cy = 0.0
                continue
            cx, cy, slip[j, i], sx[j, i], sy[j, i], work[j, i] = _element(
                cx, cy, x, y, half, pbar[j, i], mu, xi, eta, phi, l1, l2, l3, dx
            )
            px[j, i], py[j, i] = cx, cy
    out = _sums(xs, ys, dx, dy, px, py, work, frac, mu, speed, kw, hard)
    out.update(px=px, py=py, slip=slip, sx=sx * speed, sy=sy * speed, pbar=pbar, frac=frac)
    return out


def transient(
    xi_t,
    eta_t,
    phi_t,
    load_t,
    a0,
    b0,
    load0,
    mu,
    flex_of,
    xs,
    ys,
    dx,
    dy,
    shape="elliptic",
    speed=1.0,
    kw=1e-4,
    hard=2.65e9,
):
    """Transient FASTSIM by loops over steps, strips and elements. flex_of(xi, eta, phi, a, b) gives
    (L1, L2, L3). Material moves one element per step; the carried traction is scaled by a_old/a_new.
    Returns per-step fx, power, centroid, exit wear per strip and the last step's tractions."""
    nyy, nxx = len(ys), len(xs)
    px = np.zeros((nyy, nxx))
    py = np.zeros((nyy, nxx))
    acc = np.zeros((nyy, nxx))
    frac_old = np.zeros((nyy, nxx))
    a_old = a0 * (load_t[0] / load0) ** (1 / 3)
    hist = {"fx": [], "fy": [], "mz": [], "power": [], "centroid": [], "wear_exit": []}
    for n in range(len(load_t)):
        s = (load_t[n] / load0) ** (1 / 3)
        a, b = a0 * s, b0 * s
        l1, l2, l3 = flex_of(xi_t[n], eta_t[n], phi_t[n], a, b)
        new_px = np.zeros((nyy, nxx))
        new_py = np.zeros((nyy, nxx))
        new_acc = np.zeros((nyy, nxx))
        sx = np.zeros((nyy, nxx))
        sy = np.zeros((nyy, nxx))
        pbar = np.zeros((nyy, nxx))
        frac = np.zeros((nyy, nxx))
        work = np.zeros((nyy, nxx))
        release = np.zeros((nyy, nxx))
        for j, y in enumerate(ys):
            half = a * math.sqrt(max(1.0 - (y / b) ** 2, 0.0))
            for i, x in enumerate(xs):
                up_x = px[j, i - 1] * a_old / a if i > 0 else 0.0
                up_y = py[j, i - 1] * a_old / a if i > 0 else 0.0
                up_w = acc[j, i - 1] if i > 0 else 0.0
                pbar[j, i], frac[j, i] = strip_pressure(shape, load_t[n], a, b, x, y, dx)
                # the share of the element that left the contact carries the traction out: its springs'
                # energy (L1 px^2 + L2 py^2) / 2 per unit area is freed by slip
                up_f = frac_old[j, i - 1] if i > 0 else 0.0
                release[j, i] = max(up_f - frac[j, i], 0.0) * (l1 * up_x**2 + l2 * up_y**2) / 2
                if frac[j, i] > 0:
                    new_px[j, i], new_py[j, i], _, sx[j, i], sy[j, i], work[j, i] = _element(
                        up_x, up_y, x, y, half, pbar[j, i], mu, xi_t[n], eta_t[n], phi_t[n], l1, l2, l3, dx
                    )
                new_acc[j, i] = up_w + kw * (work[j, i] * frac[j, i] * dx + release[j, i]) / (mu * hard)
        px, py, acc, a_old, frac_old = new_px, new_py, new_acc, a, frac
        out = _sums(xs, ys, dx, dy, px, py, work, frac, mu, speed, kw, hard, release)
        for k in ("fx", "fy", "mz", "power", "centroid"):
            hist[k].append(out[k])
        hist["wear_exit"].append(acc[:, -1].copy())
    res = {k: np.array(v) for k, v in hist.items()}
    res.update(px=px, py=py)
    return res
