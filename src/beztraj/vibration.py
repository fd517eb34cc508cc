r"""Residual vibration of a flexible machine base driven by a motion (Han et al. 2026, §4.2).

The base is a single-DOF mass-spring-damper excited by the reaction of the moving
mass (eq 21-22). Eq 22 as printed drops :math:`\omega_n` from the damping term; the
correct equation, used here, is

.. math:: \ddot x + 2\xi\omega_n\dot x + \omega_n^2 x = \frac{m_2}{m_1}\, a(t),

with ``a`` the acceleration of one joint of the motion. After the motion ends
(``t >= T``) the base rings freely; the *residual vibration* is the peak-to-peak
of ``x`` over ``[T, T + window]``.

Two independent computations are provided:

* :func:`simulate_base` discretizes the system exactly for a piecewise-linear
  input (first-order hold, closed-form matrix exponential of the complex modal
  form) on a uniform grid of period ``dt`` to which every breakpoint of the
  motion is added, so piecewise-linear accelerations (constant-jerk S-curves) are
  integrated without discretization error and smooth ones with an error
  :math:`O(dt^2)`;
* :func:`residual_vibration` also evaluates the Duhamel integral for the state at
  ``T`` by Gauss-Legendre quadrature on panels shorter than 1/8 of the damped
  period (split at the motion's breakpoints) and then the free response after
  ``T`` in closed form, including the exact peak-to-peak over the window.

With the modal variable :math:`z' = \lambda z + f`, :math:`\lambda = -\xi\omega_n +
i\omega_d`, :math:`\omega_d = \omega_n\sqrt{1 - \xi^2}`, one has
:math:`x = \mathrm{Im}(z)/\omega_d` and :math:`\dot x = \mathrm{Im}(\lambda z)/\omega_d`
(the impulse response is :math:`e^{-\xi\omega_n t}\sin(\omega_d t)/\omega_d`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from beztraj._types import FloatArray
from beztraj.errors import InputError
from beztraj.modal import modal_response_foh
from beztraj.modes import Mode
from beztraj.motion import Motion
from beztraj.option_ranges import (
    DAMPING_RATIO_MAX,
    MASS_RATIO_RANGE,
    NATURAL_FREQUENCY_RANGE,
    check_in_range,
)

__all__ = [
    "DAMPING_RATIO_MAX",
    "MASS_RATIO_RANGE",
    "NATURAL_FREQUENCY_RANGE",
    "FlexibleBase",
    "BaseResponse",
    "ResidualVibration",
    "SensitivityCurve",
    "TABLE4_BASE",
    "residual_vibration",
    "sensitivity_curve",
    "simulate_base",
]

ComplexArray = NDArray[np.complex128]

#: Default simulation samples per damped period: the sampled peak-to-peak then
#: under-estimates the true one by at most ``1 - cos(pi / 1000) = 4.9e-6``.
_SAMPLES_PER_PERIOD = 1000
#: Upper bound on the default simulation step, s (resolves the motion itself).
_MAX_DEFAULT_DT = 1e-4
#: Gauss-Legendre nodes per quadrature panel of the Duhamel integral.
_GAUSS_NODES = 16
#: Panels per damped period: with 16 nodes on a panel of 1/8 period the rule is
#: exact to rounding for the smooth integrands here (checked against solve_ivp).
_PANELS_PER_PERIOD = 8
#: Most samples one simulation may use.
_MAX_SAMPLES = 20_000_000


def _finite_number(name: str, value: object, *, lower: float, upper: float = math.inf) -> float:
    """Validate a real number in ``(lower, upper]``; returns it as float."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InputError(f"{name}: must be a number, got {type(value).__name__}")
    out = float(value)
    if not math.isfinite(out) or not lower < out <= upper:
        where = f"> {lower:g}" if upper == math.inf else f"in ({lower:g}, {upper:g}]"
        raise InputError(f"{name}: must be a finite number {where}, got {out!r}")
    return out


@dataclass(frozen=True)
class FlexibleBase:
    r"""The flexible base of eq 21-22: a mass ratio and a :class:`~beztraj.modes.Mode`.

    The base's mode (natural frequency and damping ratio) is a
    :class:`~beztraj.modes.Mode`, validated by it (one range for every use of a mode,
    docs/numerical_range.md); :attr:`mode` holds it. Build from a mode with
    :meth:`from_mode`.

    Parameters
    ----------
    mass_ratio : float
        :math:`m_2 / m_1`, moving mass over base mass, dimensionless, in
        :data:`MASS_RATIO_RANGE`.
    natural_frequency : float
        Undamped angular natural frequency :math:`\omega_n`, rad/s, in
        :data:`NATURAL_FREQUENCY_RANGE`.
    damping_ratio : float
        :math:`\xi`, dimensionless, ``0 <= xi <= DAMPING_RATIO_MAX`` (0.99, underdamped).

    Examples
    --------
    >>> base = FlexibleBase()
    >>> round(base.natural_frequency / (2 * math.pi), 3)     # 24 Hz (Table 4 case)
    24.001
    >>> round(base.damped_period, 6)
    0.041684
    >>> FlexibleBase.from_mode(Mode(150.8, 0.03)) == base
    True
    """

    mass_ratio: float = 0.1
    natural_frequency: float = 150.8
    damping_ratio: float = 0.03
    #: The base's mode (derived from the two numbers above; a nominal Mode).
    mode: Mode = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        low, high = MASS_RATIO_RANGE
        ratio = _finite_number("mass_ratio", self.mass_ratio, lower=0.0)
        set_(self, "mass_ratio", check_in_range("mass_ratio", ratio, low, high))
        mode = Mode(self.natural_frequency, self.damping_ratio)  # the one validation
        set_(self, "mode", mode)
        set_(self, "natural_frequency", mode.natural_frequency)
        set_(self, "damping_ratio", mode.damping_ratio)

    @classmethod
    def from_mode(cls, mode: Mode, mass_ratio: float = 0.1) -> FlexibleBase:
        """The base of ``mass_ratio`` whose mode is ``mode`` (its tolerance and joints unused)."""
        if not isinstance(mode, Mode):
            raise InputError(f"mode: must be a beztraj.Mode, got {type(mode).__name__}")
        return cls(mass_ratio, mode.natural_frequency, mode.damping_ratio)

    @property
    def damped_frequency(self) -> float:
        r""":math:`\omega_d = \omega_n \sqrt{1 - \xi^2}`, rad/s."""
        return self.mode.damped_frequency

    @property
    def damped_period(self) -> float:
        r""":math:`2\pi / \omega_d`, s."""
        return self.mode.damped_period

    @property
    def pole(self) -> complex:
        r"""The modal pole :math:`\lambda = -\xi\omega_n + i\omega_d`, 1/s."""
        return self.mode.pole

    def with_natural_frequency(self, natural_frequency: float) -> FlexibleBase:
        """The same base with another natural frequency, rad/s."""
        return FlexibleBase(self.mass_ratio, natural_frequency, self.damping_ratio)


#: The paper's base (§4.2): m2/m1 = 0.1, 24 Hz, 3 % damping.
TABLE4_BASE = FlexibleBase(mass_ratio=0.1, natural_frequency=150.8, damping_ratio=0.03)


@dataclass(frozen=True)
class BaseResponse:
    """A simulated base response on its time grid.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Times, s, nondecreasing (breakpoints appear twice, as left and right limit).
    x, xd : ndarray, shape (n,)
        Base displacement, m (position unit of the motion), and velocity, m/s.
    motion_duration : float
        ``T``, s; the residual window starts here.
    dt : float
        Uniform grid period, s, before breakpoints were inserted.
    """

    t: FloatArray
    x: FloatArray
    xd: FloatArray
    motion_duration: float
    dt: float


@dataclass(frozen=True)
class ResidualVibration:
    """Residual vibration after the motion, by simulation and in closed form.

    Attributes
    ----------
    peak_to_peak : float
        ``max x - min x`` over ``[T, T + window]`` of the simulated samples, m.
    peak_to_peak_closed_form : float
        The same from the Duhamel state at ``T`` and the exact free response, m.
    amplitude : float
        Envelope of the free response at ``T``, m: ``|z(T)| / omega_d``.
    window : float
        Length of the observation window, s.
    dt : float
        Simulation grid period, s.
    """

    peak_to_peak: float
    peak_to_peak_closed_form: float
    amplitude: float
    window: float
    dt: float


@dataclass(frozen=True)
class SensitivityCurve:
    """Residual vibration against the base's natural frequency.

    Attributes
    ----------
    frequencies_hz : ndarray, shape (n,)
        Natural frequencies, Hz.
    peak_to_peak : ndarray, shape (n,)
        Closed-form residual peak-to-peak at each frequency, m.
    amplitude : ndarray, shape (n,)
        Free-response envelope at ``T`` at each frequency, m.
    """

    frequencies_hz: FloatArray = field(repr=False)
    peak_to_peak: FloatArray = field(repr=False)
    amplitude: FloatArray = field(repr=False)


# --------------------------------------------------------------------------- kernels


def _grid(duration: float, horizon: float, dt: float, breakpoints: FloatArray) -> FloatArray:
    """Uniform grid on ``[0, horizon]`` plus each breakpoint twice (left and right limit)."""
    n = int(math.ceil(horizon / dt))
    uniform = np.linspace(0.0, horizon, n + 1)
    inner = breakpoints[(breakpoints > 0.0) & (breakpoints < horizon)]
    inner = np.union1d(inner, [duration]) if 0.0 < duration < horizon else inner
    keep = ~np.isin(uniform, inner)
    return np.sort(np.concatenate([uniform[keep], inner, inner]))


def _acceleration_on_grid(motion: Motion, joint: int, t: FloatArray) -> FloatArray:
    """Acceleration at sorted ``t``; at a repeated time, the left then the right limit.

    After the motion's duration a motion rests at its goal (zero acceleration, the
    :class:`~beztraj.motion.Motion` contract), so only the times up to it are evaluated.
    """
    repeated_first = np.zeros(t.size, dtype=bool)
    repeated_first[:-1] = t[1:] == t[:-1]
    repeated_second = np.zeros(t.size, dtype=bool)
    repeated_second[1:] = t[1:] == t[:-1]
    query = t.copy()
    query[repeated_first] = np.nextafter(t[repeated_first], -np.inf)
    query[repeated_second] = np.nextafter(t[repeated_second], np.inf)
    moving = int(np.searchsorted(query, motion.duration, side="right"))
    acc = np.zeros(t.size)
    acc[:moving] = motion.rates_unchecked(query[:moving])[1][:, joint]
    return acc


def _check_common(motion: Motion, joint: int, window: float) -> tuple[int, float]:
    if not isinstance(motion, Motion):
        raise InputError(f"motion: must be a beztraj Motion, got {type(motion).__name__}")
    if (
        isinstance(joint, bool)
        or not isinstance(joint, (int, np.integer))
        or not (0 <= int(joint) < motion.n_dof)
    ):
        raise InputError(f"joint: must be an integer in [0, {motion.n_dof - 1}], got {joint!r}")
    window = _finite_number("window", window, lower=0.0, upper=1e3)
    return int(joint), window


def _default_dt(model: FlexibleBase) -> float:
    return min(_MAX_DEFAULT_DT, model.damped_period / _SAMPLES_PER_PERIOD)


def simulate_base(
    motion: Motion,
    model: FlexibleBase = TABLE4_BASE,
    *,
    joint: int = 0,
    window: float = 1.0,
    dt: float | None = None,
) -> BaseResponse:
    r"""Simulate the base (eq 22, corrected) from rest over ``[0, T + window]``.

    Parameters
    ----------
    motion : Motion
        Any beztraj motion; joint ``joint`` drives the base.
    model : FlexibleBase
        The base.
    joint : int
        Index of the driving joint.
    window : float
        Time simulated after the motion ends, s, ``> 0``.
    dt : float, optional
        Grid period, s. Default ``min(1e-4, damped_period / 1000)``.

    Returns
    -------
    BaseResponse
        ``t``, ``x`` (m), ``xd`` (m/s) on the grid.

    Examples
    --------
    >>> from beztraj.baselines import SCurve
    >>> move = SCurve([0.0], [0.8], [1.24], [6.0], [80.0])
    >>> resp = simulate_base(move, FlexibleBase(), window=0.5)
    >>> bool(resp.t[-1] == move.duration + 0.5), bool(abs(resp.x[0]) == 0.0)
    (True, True)
    """
    joint, window = _check_common(motion, joint, window)
    horizon = motion.duration + window
    if dt is None:
        dt = _default_dt(model)
        if horizon / dt > _MAX_SAMPLES:  # the default step: name what sets it
            field = "natural_frequency" if dt < _MAX_DEFAULT_DT else "window"
            raise InputError(
                f"{field}: simulating {horizon:g} s at {model.natural_frequency:g} rad/s needs "
                f"{horizon / dt:.3g} steps of {dt:.3g} s, more than {_MAX_SAMPLES:,}"
            )
    dt = _finite_number("dt", dt, lower=0.0, upper=1.0)
    if horizon / dt > _MAX_SAMPLES:
        raise InputError(f"dt: {dt!r} s gives more than {_MAX_SAMPLES} samples")
    t = _grid(motion.duration, horizon, dt, np.asarray(motion.breakpoints, dtype=np.float64))
    force = model.mass_ratio * _acceleration_on_grid(motion, joint, t)
    z = modal_response_foh(t, force, model.pole)
    wd = model.damped_frequency
    x = np.imag(z) / wd
    xd = np.imag(model.pole * z) / wd
    return BaseResponse(t=t, x=x, xd=xd, motion_duration=motion.duration, dt=dt)


def _quadrature_panels(motion: Motion, shortest_period: float) -> list[tuple[FloatArray, float]]:
    """Gauss-Legendre panels on ``[0, T]``, split at breakpoints: (centers (s), half-width (s)).

    Between two breakpoints the panels are equal, at most 1/8 of ``shortest_period``.
    """
    duration = motion.duration
    cuts = np.asarray(motion.breakpoints, dtype=np.float64)
    edges = np.union1d(np.clip(cuts, 0.0, duration), [0.0, duration])
    panel = shortest_period / _PANELS_PER_PERIOD
    out = []
    for lo, hi in zip(edges[:-1], edges[1:], strict=False):
        if hi <= lo:
            continue
        count = int(math.ceil((hi - lo) / panel))
        half = 0.5 * (hi - lo) / count
        out.append((lo + half * (2.0 * np.arange(count) + 1.0), half))
    return out


def _end_states(motion: Motion, joint: int, mass_ratio: float, poles: ComplexArray) -> ComplexArray:
    r"""Duhamel integral :math:`z(T) = \int_0^T e^{\lambda (T - \tau)} f(\tau) d\tau` per pole.

    Gauss-Legendre, :data:`_GAUSS_NODES` nodes on each panel of
    :func:`_quadrature_panels`. With the nodes :math:`\tau = c_p + h s_k` of the panels
    of one half-width :math:`h`, the kernel factors as
    :math:`e^{\lambda (T - c_p)} e^{-\lambda h s_k}`: one exponential per panel and
    per node offset instead of one per node, and a matrix product.
    """
    shortest = 2.0 * math.pi / float(np.max(np.abs(poles.imag)))
    panels = _quadrature_panels(motion, shortest)
    out = np.zeros(poles.shape, dtype=np.complex128)
    if not panels:
        return out
    nodes_std, weights_std = np.polynomial.legendre.leggauss(_GAUSS_NODES)
    tau = np.concatenate([(c[:, None] + h * nodes_std[None, :]).ravel() for c, h in panels])
    force = mass_ratio * motion.rates_unchecked(tau)[1][:, joint]
    start = 0
    for centers, half in panels:
        stop = start + centers.size * _GAUSS_NODES
        weighted = force[start:stop].reshape(centers.size, _GAUSS_NODES) * (half * weights_std)
        start = stop
        across = np.exp(poles[:, None] * (motion.duration - centers)[None, :])  # (poles, P)
        within = np.exp(-poles[:, None] * (half * nodes_std)[None, :])  # (poles, nodes)
        out += np.sum(across * (within @ weighted.T), axis=1)
    return out


def free_peak_to_peak(z0: ComplexArray, pole: ComplexArray, window: float) -> FloatArray:
    r"""Exact peak-to-peak of the free response after the motion.

    The response is :math:`x(\tau) = \mathrm{Im}(z_0 e^{\lambda\tau})/\omega_d`.

    The extrema are where :math:`\mathrm{Im}(\lambda z_0 e^{\lambda \tau}) = 0`, i.e. at
    :math:`\tau_k = (k\pi - \arg\lambda - \arg z_0)/\omega_d`; the result is the
    range of ``x`` over those in ``[0, window]`` and the two window ends.

    Parameters
    ----------
    z0 : ndarray, shape (n,)
        Modal state at the start of the window, m/s.
    pole : ndarray, shape (n,)
        :math:`\lambda` per entry, 1/s.
    window : float
        Window length, s.

    Returns
    -------
    ndarray, shape (n,)
        Peak-to-peak of ``x`` over the window, m.

    Examples
    --------
    >>> lam = np.array([1j * 2 * np.pi])           # undamped 1 Hz, amplitude 1 m
    >>> float(free_peak_to_peak(np.array([2 * np.pi + 0j]), lam, 1.0)[0])
    2.0
    """
    wd = pole.imag
    n_max = int(math.ceil(float(np.max(wd)) * window / math.pi)) + 2
    k = np.arange(-2, n_max + 2)
    phase = np.angle(pole) + np.angle(z0)
    tau = (k[None, :] * math.pi - phase[:, None]) / wd[:, None]
    inside = (tau >= 0.0) & (tau <= window)
    tau = np.concatenate(
        [np.where(inside, tau, 0.0), np.zeros((z0.size, 1)), np.full((z0.size, 1), window)], axis=1
    )
    x = np.imag(z0[:, None] * np.exp(pole[:, None] * tau)) / wd[:, None]
    out: FloatArray = x.max(axis=1) - x.min(axis=1)
    return out


def residual_vibration(
    motion: Motion,
    model: FlexibleBase = TABLE4_BASE,
    *,
    joint: int = 0,
    window: float = 1.0,
    dt: float | None = None,
) -> ResidualVibration:
    r"""Residual peak-to-peak base vibration after the motion (§4.2, Figure 8).

    Parameters
    ----------
    motion : Motion
        Any beztraj motion; joint ``joint`` drives the base.
    model : FlexibleBase
        The base (eq 22 with the corrected damping term).
    joint : int
        Index of the driving joint.
    window : float
        Observation window after the motion ends, s (default 1 s).
    dt : float, optional
        Simulation grid period, s; default ``min(1e-4, damped_period / 1000)``.

    Returns
    -------
    ResidualVibration
        Simulated and closed-form peak-to-peak (m) and the envelope at ``T`` (m).

    Examples
    --------
    >>> from beztraj.baselines import SCurve
    >>> r = residual_vibration(SCurve([0.0], [0.8], [1.24], [6.0], [80.0]))
    >>> bool(abs(r.peak_to_peak - r.peak_to_peak_closed_form) < 1e-4 * r.peak_to_peak)
    True
    """
    response = simulate_base(motion, model, joint=joint, window=window, dt=dt)
    in_window = response.t >= motion.duration
    p2p_sim = float(np.ptp(response.x[in_window]))
    poles = np.array([model.pole])
    z0 = _end_states(motion, int(joint), model.mass_ratio, poles)
    p2p_exact = float(free_peak_to_peak(z0, poles, response.t[-1] - motion.duration)[0])
    amplitude = float(abs(z0[0]) / model.damped_frequency)
    return ResidualVibration(
        peak_to_peak=p2p_sim,
        peak_to_peak_closed_form=p2p_exact,
        amplitude=amplitude,
        window=float(window),
        dt=response.dt,
    )


def sensitivity_curve(
    motion: Motion,
    model: FlexibleBase = TABLE4_BASE,
    frequencies_hz: ArrayLike | None = None,
    *,
    joint: int = 0,
    window: float = 1.0,
) -> SensitivityCurve:
    r"""Closed-form residual vibration against the base's natural frequency.

    Mass ratio and damping ratio come from ``model``; the natural frequency sweeps
    ``frequencies_hz`` (default 5 to 60 Hz in steps of 0.25 Hz). Each point is the
    Duhamel integral plus the exact free response (as
    ``residual_vibration(...).peak_to_peak_closed_form``). Returns arrays for
    plotting; nothing is drawn here.

    Parameters
    ----------
    motion : Motion
        Any beztraj motion.
    model : FlexibleBase
        Supplies mass ratio and damping ratio.
    frequencies_hz : array_like, shape (n,), optional
        Natural frequencies, Hz, each in the range of a :class:`~beztraj.modes.Mode`
        (``2 pi f`` in :data:`NATURAL_FREQUENCY_RANGE`, ``[1e-30, 1e30]`` rad/s).
    joint : int
        Driving joint.
    window : float
        Observation window, s.

    Returns
    -------
    SensitivityCurve
        ``frequencies_hz`` (Hz), ``peak_to_peak`` (m), ``amplitude`` (m), shape (n,).

    Examples
    --------
    >>> from beztraj.baselines import SCurve
    >>> curve = sensitivity_curve(SCurve([0.0], [0.8], [1.24], [6.0], [80.0]),
    ...                           frequencies_hz=[10.0, 24.0])
    >>> curve.peak_to_peak.shape
    (2,)
    """
    joint, window = _check_common(motion, joint, window)
    if frequencies_hz is None:
        freqs = np.arange(5.0, 60.0 + 1e-9, 0.25)
    else:
        try:
            freqs = np.asarray(frequencies_hz, dtype=np.float64).ravel()
        except (TypeError, ValueError):
            raise InputError("frequencies_hz: must be an array of numbers") from None
    wn = 2.0 * math.pi * freqs
    low, high = NATURAL_FREQUENCY_RANGE  # a Mode's range
    if freqs.size == 0 or not np.all((wn >= low) & (wn <= high)):  # nan fails too
        raise InputError(
            "frequencies_hz: must be a non-empty array, each 2 pi f in "
            f"[{low:g}, {high:g}] rad/s (certified numerical range)"
        )
    xi = model.damping_ratio
    poles = (-xi * wn + 1j * wn * math.sqrt(1.0 - xi**2)).astype(np.complex128)
    z0 = _end_states(motion, joint, model.mass_ratio, poles)
    p2p = free_peak_to_peak(z0, poles, window)
    amplitude = np.abs(z0) / poles.imag
    return SensitivityCurve(frequencies_hz=freqs, peak_to_peak=p2p, amplitude=amplitude)
