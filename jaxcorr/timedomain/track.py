"""Finite rail on the supports of the receptance library, by modal superposition.

The rail is a simply supported beam of length L (Euler–Bernoulli or Timoshenko, `track.beam`) with the
modes w = sum_n W_n sin(k_n x) (and, Timoshenko, the cross-section rotation psi = sum_n Psi_n cos(k_n x)),
k_n = n pi / L. The supports are those of [`jaxcorr.receptances`][jaxcorr.receptances] with the same parameter
pytrees:

* [`ContinuousTrack`][jaxcorr.params.ContinuousTrack]: the per-support values divided by the spacing, smeared
along
  the rail. A uniform foundation is diagonal in the sine modes, so each mode n has its own pad (and, with
  two layers, its own modal sleeper layer of mass m_s L / (2 s) on the ballast).
* [`DiscreteTrack`][jaxcorr.params.DiscreteTrack]: one pad, sleeper mass and ballast per sleeper, at
  x_j = (j + 1/2) s; the pads couple the rail modes through Phi_jn = sin(k_n x_j). Phi is an S x S sine block
  B after folding the modes onto S rows (n -> 2S - n and n -> n + 2S repeat the sleeper pattern,
  `_sine_block`), and B has orthogonal rows, so in the sleeper modes zeta (z = zeta B) each pad force is
  diagonal: the integrator works in those coordinates
  ([`track_forces_in_sleeper_modes`][jaxcorr.timedomain.track.track_forces_in_sleeper_modes]), with no matrix
  product per step.

Damping: the viscous pad and ballast dampers as they are; the rail loss factor eta as modal damping of ratio
eta/2 in every mode of the free rail, C = eta M^1/2 (M^-1/2 K M^-1/2)^1/2 M^1/2 per mode block (C_n = eta
sqrt(K_n M_n) for Euler): hysteretic damping has no causal time-domain form, and this equals it at each mode's
resonance. Pad and ballast loss factors are refused by [`check_track`][jaxcorr.timedomain.track.check_track]
for that reason. Mass-normalisation is not used: the modal mass of a sine mode is m L / 2.
"""

import functools
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from ..params import ContinuousTrack, DiscreteTrack, ParameterError


class ModalTrack(NamedTuple):
    """Modal matrices of the finite track (SI). N modes, n_pts support points (N for a continuous track:
    its modal supports; the sleepers for a discrete one).

    k: wavenumbers (N,) (rad/m); m_w: rail modal mass (kg); kww, cww: rail modal stiffness/damping on W
    (N,); m_psi, kwp, kpp, cwp, cpp: the Timoshenko rotation terms (None for Euler); proj: (N, n_pts)
    sin(k_n x_j) for discrete supports, None for continuous (identity); fold: the (S, S) block of
    which proj is the folded form (`_sine_block`), None for continuous; kp, cp: pad stiffness/damping
    per point; ms, kb, cb: sleeper mass and ballast per point (None for one layer). The rail's axial modes
    U_n sin(k_n x) (only with `longitudinal`, else None): head, the running surface's height h above the
    neutral axis (m); ka, ca: axial modal stiffness EA k_n^2 L/2 and damping (N/m, N s/m; modal mass m_w);
    kx, cx: the longitudinal pad stiffness/damping per point, to ground
    ([`rail_surface`][jaxcorr.timedomain.rail_surface]).
    """

    k: Any
    m_w: Any
    kww: Any
    cww: Any
    m_psi: Any
    kwp: Any
    kpp: Any
    cwp: Any
    cpp: Any
    proj: Any
    fold: Any
    kp: Any
    cp: Any
    ms: Any
    kb: Any
    cb: Any
    head: Any = None
    ka: Any = None
    ca: Any = None
    kx: Any = None
    cx: Any = None


def check_track(track):
    """ParameterError unless `track` can be simulated in the time domain (concrete values)."""
    if not isinstance(track, (ContinuousTrack, DiscreteTrack)):
        raise ParameterError(
            f"the time-domain model needs a supported track (model = continuous or "
            f"discrete), got {type(track).__name__}"
        )
    for name in ("pad_loss_factor", "ballast_loss_factor"):
        value = float(getattr(track, name))
        if value != 0:
            raise ParameterError(
                f"track.{name} = {value:g}: hysteretic damping has no causal time-domain "
                "form; give a viscous damping (track.pad_damping / track.ballast_damping)"
            )
    if track.layers == 2 and not float(track.sleeper_mass) > 0:
        raise ParameterError(
            f"track.sleeper_mass = {float(track.sleeper_mass):g}: two layers need a "
            "sleeper mass > 0 (kg) in the time domain"
        )


def _timoshenko_blocks(rail, k, half):
    shear = rail.youngs_modulus / (2 * (1 + rail.poisson_ratio))
    kga = rail.shear_coefficient * shear * rail.area
    ej = rail.youngs_modulus * rail.second_moment
    rho_j = rail.mass_per_length * rail.second_moment / rail.area
    return rho_j * half, kga * k**2 * half, -kga * k * half, (ej * k**2 + kga) * half


def bending_frequencies(track, length, n_modes, xp=jnp):
    """omega_n (rad/s) of the bending branch of the free simply supported rail, n = 1..n_modes.
    xp: the array module (numpy for concrete planning, jax.numpy otherwise)."""
    k = xp.arange(1, n_modes + 1) * np.pi / length
    rail = track.rail
    if xp is np:
        rail = type(rail)(*(float(getattr(rail, f)) for f in rail.__dataclass_fields__))
    m_w = rail.mass_per_length * length / 2
    if track.beam == "euler":
        return xp.sqrt(rail.youngs_modulus * rail.second_moment * k**4 / rail.mass_per_length)
    m_psi, kww, kwp, kpp = _timoshenko_blocks(rail, k, length / 2)
    # lower root of det(K - lambda M) = 0 for the 2 x 2 block, in the cancellation-free form
    a, b, c = m_w * m_psi, kww * m_psi + kpp * m_w, kww * kpp - kwp**2
    return xp.sqrt(2 * c / (b + xp.sqrt(b * b - 4 * a * c)))


def modal_track(track, length, n_modes, n_supports=None, longitudinal=False):
    """The [`ModalTrack`][jaxcorr.timedomain.track.ModalTrack] of `track` on a rail of `length` (m) with
    `n_modes` modes and, for a discrete track, `n_supports` sleepers (default: length / spacing, which needs a
    concrete spacing); the sizes are static, and it is differentiable in every parameter of `track`.
    longitudinal: also the rail's n_modes axial modes on the longitudinal pads and the head height
    (`model.rail_longitudinal = "surface"`)."""
    if isinstance(track, DiscreteTrack) and n_supports is None:
        n_supports = int(round(length / float(track.spacing)))
    return _modal_track(track, length, n_modes, n_supports, bool(longitudinal))


@functools.partial(jax.jit, static_argnames=("n_modes", "n_supports", "longitudinal"))
def _modal_track(track, length, n_modes, n_supports, longitudinal=False):
    rail = track.rail
    half = length / 2
    k = jnp.arange(1, n_modes + 1) * jnp.pi / length
    m_w = rail.mass_per_length * half
    eta = rail.loss_factor
    m_psi = kwp = kpp = cwp = cpp = None
    if track.beam == "euler":
        kww = rail.youngs_modulus * rail.second_moment * k**4 * half
        cww = eta * jnp.sqrt(kww * m_w)
    else:
        m_psi, kww, kwp, kpp = _timoshenko_blocks(rail, k, half)
        # C = eta M^1/2 sqrt(M^-1/2 K M^-1/2) M^1/2: damping ratio eta/2 in both branches of each block
        a11, a12, a22 = kww / m_w, kwp / jnp.sqrt(m_w * m_psi), kpp / m_psi
        root_det = jnp.sqrt(a11 * a22 - a12**2)
        norm = eta / jnp.sqrt(a11 + a22 + 2 * root_det)
        cww = norm * m_w * (a11 + root_det)
        cwp = norm * jnp.sqrt(m_w * m_psi) * a12
        cpp = norm * m_psi * (a22 + root_det)
    fold = None
    if isinstance(track, DiscreteTrack):
        # the rail spans n_supports whole bays: the sleeper positions are fixed by the plan (a gradient
        # with respect to track.spacing is zero here)
        x_sup = (np.arange(n_supports) + 0.5) * (length / n_supports)
        proj = jnp.sin(k[:, None] * x_sup[None, :])
        fold = _sine_block(n_supports)
        scale = 1.0
    else:
        proj = None
        scale = half / track.spacing
    kp, cp = track.pad_stiffness * scale, track.pad_damping * scale
    ms = kb = cb = None
    if track.layers == 2:
        ms = track.sleeper_mass * scale
        kb, cb = track.ballast_stiffness * scale, track.ballast_damping * scale
    axial = {}
    if longitudinal:
        # fixed ends (u = 0), the sine modes of the bending: the sleepers fold the same way
        ka = rail.youngs_modulus * rail.area * k**2 * half
        axial = dict(
            head=rail.head_height,
            ka=ka,
            ca=eta * jnp.sqrt(ka * m_w),
            kx=track.pad_longitudinal_stiffness * scale,
            cx=track.pad_longitudinal_damping * scale,
        )
    return ModalTrack(
        k=k,
        m_w=m_w,
        kww=kww,
        cww=cww,
        m_psi=m_psi,
        kwp=kwp,
        kpp=kpp,
        cwp=cwp,
        cpp=cpp,
        proj=proj,
        fold=fold,
        kp=kp,
        cp=cp,
        ms=ms,
        kb=kb,
        cb=cb,
        **axial,
    )


def _sine_block(n_sup):
    """The S x S block sin(r pi (j + 1/2) / S), r = 1..S, j = 0..S-1. With sleepers at the bay centres of a
    rail of S bays, sin(n pi (j + 1/2) / S) repeats in n: n -> 2S - n keeps it, n -> n + 2S flips its sign, n
    = 2S m gives zero; so the N x S coupling is this block after folding the N modes onto S rows
    (`_fold_modes`); in sleeper-mode coordinates
    ([`to_sleeper_modes`][jaxcorr.timedomain.track.to_sleeper_modes]) it drops out of the pad forces
    altogether."""
    j = np.arange(n_sup)
    return jnp.asarray(np.sin(np.arange(1, n_sup + 1)[:, None] * np.pi * (j[None, :] + 0.5) / n_sup))


@functools.lru_cache(maxsize=64)
def _fold_tables(n_modes, n_sup):
    """Where each mode n = 1..N lands in the sine block: row r_n - 1 (0-based) and sign s_n, with
    m = n mod 2S, r_n = m (m <= S) or 2S - m, s_n = (-1)^floor(n / 2S), and s_n = 0 when m = 0; and the
    transpose as a (T, S) table of mode indices and signs (T: the most modes on one row; unused slots
    have sign 0). NumPy arrays: constants of the traced code."""
    n = np.arange(1, n_modes + 1)
    m = n % (2 * n_sup)
    row = np.where(m <= n_sup, m, 2 * n_sup - m) - 1
    sign = np.where(m == 0, 0.0, np.where((n // (2 * n_sup)) % 2 == 0, 1.0, -1.0))
    row = np.where(m == 0, 0, row)
    coupled = np.flatnonzero(sign)
    depth = max(int(np.bincount(row[coupled], minlength=n_sup).max()), 1)
    index, table_sign = np.zeros((depth, n_sup), int), np.zeros((depth, n_sup))
    used = np.zeros(n_sup, int)
    for i in coupled:
        index[used[row[i]], row[i]], table_sign[used[row[i]], row[i]] = i, sign[i]
        used[row[i]] += 1
    return row, sign, index, table_sign


def _fold_modes(values, n_sup):
    """values (..., N) of modes n = 1..N -> (..., S), so that values @ proj = fold(values) @ block
    (`_sine_block`): one gather and a sum over at most ceil(N / S) + 1 modes per row, which
    XLA fuses (a scatter or a dense N x S product costs several times more per RK4 stage)."""
    _, _, index, sign = _fold_tables(values.shape[-1], n_sup)
    return jnp.sum(values[..., index] * sign, axis=-2)


def _unfold_modes(block_values, n_modes):
    """The transpose of `_fold_modes`: proj @ pad = unfold(block @ pad), a signed gather."""
    row, sign, _, _ = _fold_tables(n_modes, block_values.shape[-1])
    return block_values[..., row] * sign


def n_points(tm):
    """Number of support points (N for a continuous track)."""
    return tm.k.shape[0] if tm.proj is None else tm.proj.shape[1]


def _rail_forces(tm, w, wd, psi, psid):
    """The free rail's modal forces (f_W, f_Psi or None), N: stiffness and modal damping."""
    f_w = -tm.kww * w - tm.cww * wd
    f_psi = None
    if tm.m_psi is not None:
        f_w = f_w - tm.kwp * psi - tm.cwp * psid
        f_psi = -tm.kwp * w - tm.kpp * psi - tm.cwp * wd - tm.cpp * psid
    return f_w, f_psi


def track_forces(tm, w, wd, psi, psid, z, zd):
    """Generalised elastic and damping forces of the track: (f_W (N,), f_Psi, f_Z) in N.

    w, wd: rail modal displacements and velocities; psi, psid: rotations (Timoshenko, else None);
    z, zd: sleeper displacements and velocities (two layers, else None).
    """
    f_w, f_psi = _rail_forces(tm, w, wd, psi, psid)
    if tm.proj is None:
        u, ud = w, wd
    else:
        u, ud = _fold_modes(jnp.stack([w, wd]), tm.fold.shape[0]) @ tm.fold
    if tm.ms is not None:
        u, ud = u - z, ud - zd
    pad = tm.kp * u + tm.cp * ud
    if tm.proj is None:
        f_w = f_w - pad
    else:
        f_w = f_w - _unfold_modes(tm.fold @ pad, tm.k.shape[0])
    f_z = None if tm.ms is None else pad - tm.kb * z - tm.cb * zd
    return f_w, f_psi, f_z


def sleeper_mode_norms(tm):
    """n_r = sum_j B_rj^2 of the sine block B (`_sine_block`): S/2 for r < S, S for r = S
    (the rows of B are orthogonal, B B^T = diag(n_r)). Shape (S,)."""
    n_sup = tm.fold.shape[0]
    return jnp.full(n_sup, 0.5 * n_sup).at[-1].set(float(n_sup))


def to_sleeper_modes(tm, z):
    """Sleeper displacements z_j (..., S) of a discrete track -> sleeper-mode amplitudes zeta_r with
    z = zeta B (`_sine_block`): zeta = z B^T / n_r. The identity for a continuous track."""
    return z if tm.fold is None or z.shape[-1] == 0 else (z @ tm.fold.T) / sleeper_mode_norms(tm)


def from_sleeper_modes(tm, zeta):
    """The inverse of [`to_sleeper_modes`][jaxcorr.timedomain.track.to_sleeper_modes]: z = zeta B."""
    return zeta if tm.fold is None or zeta.shape[-1] == 0 else zeta @ tm.fold


def track_forces_in_sleeper_modes(tm, w, wd, psi, psid, zeta, zetad):
    """[`track_forces`][jaxcorr.timedomain.track.track_forces] with a discrete track's sleepers in
    sleeper-mode coordinates (zeta, zetad: [`to_sleeper_modes`][jaxcorr.timedomain.track.to_sleeper_modes];
    f_Z is returned per sleeper mode, to be divided by the sleeper mass).

    With uniform sleepers at the bay centres, z = zeta B and rail displacement at the sleepers
    u = fold(W) B, so the pad forces are pi B with pi = k_p (fold(W) - zeta) + c_p (fold(Wd) - zetad),
    the rail feels -unfold(B B^T pi) = -unfold(n_r pi), and each sleeper mode obeys
    m_s zeta_r'' = pi_r - k_b zeta_r - c_b zeta_r': the same model with every S x S product gone
    (tested against [`track_forces`][jaxcorr.timedomain.track.track_forces]). A continuous track is already in
    this form.
    """
    if tm.proj is None:
        return track_forces(tm, w, wd, psi, psid, zeta, zetad)
    f_w, f_psi = _rail_forces(tm, w, wd, psi, psid)
    u, ud = _fold_modes(jnp.stack([w, wd]), tm.fold.shape[0])
    if tm.ms is not None:
        u, ud = u - zeta, ud - zetad
    pad = tm.kp * u + tm.cp * ud
    f_w = f_w - _unfold_modes(sleeper_mode_norms(tm) * pad, tm.k.shape[0])
    f_z = None if tm.ms is None else pad - tm.kb * zeta - tm.cb * zetad
    return f_w, f_psi, f_z


@jax.jit
def dense_matrices(tm):
    """Dense mass (diagonal, as a vector), stiffness and damping matrices of the track alone, ordered [W, Psi
    (Timoshenko), Z (two layers), U (axial modes, with `longitudinal`)]. The same model as
    [`track_forces`][jaxcorr.timedomain.track.track_forces] (tested); the axial modes are uncoupled from the
    others here (they meet the bending only at the contacts, through the head height)."""
    n, p = tm.k.shape[0], n_points(tm)
    proj = jnp.eye(n) if tm.proj is None else tm.proj
    blocks_k = [[jnp.diag(tm.kww) + tm.kp * proj @ proj.T]]
    blocks_c = [[jnp.diag(tm.cww) + tm.cp * proj @ proj.T]]
    masses = [jnp.full(n, tm.m_w)]
    if tm.m_psi is not None:
        blocks_k[0].append(jnp.diag(tm.kwp))
        blocks_k.append([jnp.diag(tm.kwp), jnp.diag(tm.kpp)])
        blocks_c[0].append(jnp.diag(tm.cwp))
        blocks_c.append([jnp.diag(tm.cwp), jnp.diag(tm.cpp)])
        masses.append(jnp.full(n, tm.m_psi))
    if tm.ms is not None:
        for blocks, coef, ground in ((blocks_k, tm.kp, tm.kb), (blocks_c, tm.cp, tm.cb)):
            for row in blocks:
                row.append(jnp.zeros((n, p)))
            blocks[0][-1] = -coef * proj
            zero_psi = [jnp.zeros((p, n))] if tm.m_psi is not None else []
            blocks.append([-coef * proj.T] + zero_psi + [(coef + ground) * jnp.eye(p)])
        masses.append(jnp.full(p, tm.ms))
    mass, stiff, damp = jnp.concatenate(masses), jnp.block(blocks_k), jnp.block(blocks_c)
    if tm.ka is None:
        return mass, stiff, damp
    k_u, c_u = jnp.diag(tm.ka) + tm.kx * proj @ proj.T, jnp.diag(tm.ca) + tm.cx * proj @ proj.T
    zero = jnp.zeros((stiff.shape[0], n))
    return (
        jnp.concatenate([mass, jnp.full(n, tm.m_w)]),
        jnp.block([[stiff, zero], [zero.T, k_u]]),
        jnp.block([[damp, zero], [zero.T, c_u]]),
    )


@jax.jit
def mode_shapes(tm, x):
    """sin(k_n x) at rail position(s) x (m): shape (..., N)."""
    return jnp.sin(jnp.asarray(x)[..., None] * tm.k)


@jax.jit
def frf(tm, omega, x):
    """Point receptance of the finite track at position x (m), angular frequencies omega (rad/s, 1-D):
    complex (len(omega),), m/N, exp(+i omega t), positive downward; from the dense matrices."""
    mass, stiff, damp = dense_matrices(tm)
    n = tm.k.shape[0]
    phi = mode_shapes(tm, x)
    rhs = jnp.zeros(mass.shape[0]).at[:n].set(phi)

    w = jnp.atleast_1d(omega)[:, None, None]
    dyn = stiff - w**2 * jnp.diag(mass) + 1j * w * damp
    sol = jnp.linalg.solve(dyn, jnp.broadcast_to(rhs + 0j, dyn.shape[:2])[..., None])[..., 0]
    return sol[:, :n] @ phi


@jax.jit
def static_deflection(tm, force, x):
    """Static track state under a downward force (N) at x (m): the full DOF vector ordered as
    [`dense_matrices`][jaxcorr.timedomain.track.dense_matrices]. x may be an array of positions (several
    wheels), each loaded by `force`."""
    _, stiff, _ = dense_matrices(tm)
    n = tm.k.shape[0]
    load = force * mode_shapes(tm, x)
    rhs = jnp.zeros(stiff.shape[0]).at[:n].set(load if load.ndim == 1 else load.sum(axis=0))
    return jnp.linalg.solve(stiff, rhs)


def n_modes_for(track, length, f_top_hz):
    """Number of modes whose bending frequency is at most f_top_hz (concrete)."""
    n = 8
    while True:
        f = bending_frequencies(track, length, n, xp=np) / (2 * np.pi)
        if f[-1] > f_top_hz:
            return int(max(np.searchsorted(f, f_top_hz, side="right"), 1))
        n *= 2


@jax.jit
def residual_compliance(track, tm, length, x, phi=None):
    """Static compliance of the modes left out, at the contact point x (m), m/N (>= 0).

    The modal-acceleration (static-correction) method: the free simply supported beam's static point
    compliance in closed form, a^2 b^2 / (3 EJ L) (+ a b / (kappa G A L) for Timoshenko), a = x,
    b = L - x, minus the sum of its retained modes. The supports barely load the left-out modes (their
    stiffness is orders above the pads'), so this restores the point receptance well below the highest
    retained mode (tested against the infinite-track receptance). It acts in series with the contact.
    phi: [`mode_shapes`][jaxcorr.timedomain.track.mode_shapes] at x, if already evaluated.
    """
    rail = track.rail
    ej = rail.youngs_modulus * rail.second_moment
    a, b = x, length - x
    total = a**2 * b**2 / (3 * ej * length)
    if tm.m_psi is None:
        modal = 1 / tm.kww
    else:
        shear = rail.youngs_modulus / (2 * (1 + rail.poisson_ratio))
        total = total + a * b / (rail.shear_coefficient * shear * rail.area * length)
        modal = tm.kpp / (tm.kww * tm.kpp - tm.kwp**2)
    phi = mode_shapes(tm, x) if phi is None else phi
    return total - jnp.sum(phi**2 * modal, axis=-1)
