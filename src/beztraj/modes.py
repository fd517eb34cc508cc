r"""A vibration mode of the machine: the one description used by planners and analysis.

A :class:`Mode` is a lightly damped linear oscillator excited by a joint's
acceleration, as the paper's flexible base is (Han et al. 2026, eq 21-22, with the
damping term corrected):

.. math:: \ddot y + 2\xi\omega\,\dot y + \omega^2 y = a(t).

``y`` is the mode's deflection per unit coupling (position units of the joint); a
base with mass ratio ``m2/m1`` deflects ``(m2/m1) y``. After a rest-to-rest move of
duration ``T`` the mode rings freely with the amplitude

.. math:: R = \sqrt{y(T)^2 + \big((\dot y(T) + \xi\omega y(T))/\omega_d\big)^2},
          \qquad \omega_d = \omega\sqrt{1 - \xi^2},

its *residual*; the peak-to-peak of the free ringing is at most ``2 R``.

A :class:`Mode` is the one description of a mode everywhere: the optimal planner's
``modes=``, the ZV/ZVD shapers (:func:`beztraj.shapers.make_shaper`), the flexible
base of the simulation (:class:`beztraj.vibration.FlexibleBase` holds one) and the
CLI's ``--mode``, ``--natural-frequency``, ``--damping``/``--damping-ratio`` all build
one, so one validation and one numerical range serve them all
(docs/numerical_range.md): ``natural_frequency`` in
:data:`~beztraj.option_ranges.NATURAL_FREQUENCY_RANGE` (``[1e-30, 1e30]`` rad/s),
``damping_ratio`` in ``[0, DAMPING_RATIO_MAX]`` (``[0, 0.99]``), ``tolerance`` in
``[0, 0.5)``.

``tolerance`` ``tau`` says the frequency is only known to ``+-tau``: a planner must
then keep the residual small over the whole band ``[(1 - tau) omega, (1 + tau) omega]``
(same damping ratio), not only at ``omega``. A nominal mode (``tolerance == 0``)
asks for zero residual at ``omega``.

The bound on a band's residual (a design decision; the residual cannot be zero over
a whole band) is scale-aware: unless ``max_residual`` is given in position units,
it is :data:`DEFAULT_RESIDUAL_RATIO` times the mode's static deflection under the
joint's acceleration limit, ``a_max / omega^2``. The ratio does not depend on units
or on a mass ratio that scales the deflection (both sides scale alike). On the
paper's Table 4 stage (``a_max`` 6 m/s², 150.8 rad/s, ``m2/m1`` 0.1) it bounds the
base's residual peak-to-peak by ``2 * 1e-4 * 0.1 * 6 / 150.8**2 = 5.3e-9`` m,
inside the issue's 0.01 µm target, at about a tenth of a percent of extra time.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from beztraj.errors import InputError
from beztraj.option_ranges import DAMPING_RATIO_MAX, NATURAL_FREQUENCY_RANGE

__all__ = ["DEFAULT_RESIDUAL_RATIO", "Mode", "as_modes"]

FloatArray = NDArray[np.float64]

#: Residual amplitude allowed over a band, relative to the static deflection
#: ``a_max / omega^2`` (see the module docstring for why, and what it gives on Table 4).
DEFAULT_RESIDUAL_RATIO = 1e-4
#: Largest accepted tolerance: a band wider than +-50 % is not one mode any more.
MAX_TOLERANCE = 0.5


def _number(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InputError(f"{name}: must be a number, got {type(value).__name__}")
    try:
        return float(value)
    except OverflowError:  # an int beyond the float range
        raise InputError(f"{name}: must be a finite number, got an integer beyond 1e308") from None


@dataclass(frozen=True)
class Mode:
    r"""One vibration mode: natural frequency, damping ratio, frequency tolerance.

    Parameters
    ----------
    natural_frequency : float
        Undamped angular frequency :math:`\omega`, rad/s, in
        :data:`~beztraj.option_ranges.NATURAL_FREQUENCY_RANGE` (``[1e-30, 1e30]``).
    damping_ratio : float
        :math:`\xi`, dimensionless, ``0 <= xi <= DAMPING_RATIO_MAX`` (0.99).
    tolerance : float
        Relative uncertainty of the frequency, ``0 <= tau < 0.5``: the residual is
        bounded over ``[(1 - tau) omega, (1 + tau) omega]``. 0: zero residual at
        ``omega``.
    max_residual : float, optional
        Bound on the residual amplitude over the band, position units of the joint
        (the deflection per unit coupling, see the module docstring), finite and
        ``> 0``. Default: ``DEFAULT_RESIDUAL_RATIO * a_max / omega**2`` for each joint.
        Ignored when ``tolerance == 0``.
    joints : tuple of int or str, optional
        Indices or names of the joints the mode applies to; ``None`` (default): all.

    Examples
    --------
    >>> m = Mode(150.8, 0.03, tolerance=0.1)
    >>> round(m.damped_frequency, 3), [round(w, 6) for w in m.band]
    (150.732, [135.72, 165.88])
    >>> Mode(-1.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: natural_frequency: must be in [1e-30, 1e+30] rad/s ...
    """

    natural_frequency: float
    damping_ratio: float = 0.0
    tolerance: float = 0.0
    max_residual: float | None = None
    joints: tuple[int | str, ...] | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        w = _number("natural_frequency", self.natural_frequency)
        low, high = NATURAL_FREQUENCY_RANGE
        if not (low <= w <= high):  # also refuses nan and inf
            raise InputError(
                f"natural_frequency: must be in [{low:g}, {high:g}] rad/s "
                f"(certified numerical range), got {w!r}"
            )
        xi = _number("damping_ratio", self.damping_ratio)
        if not (0.0 <= xi <= DAMPING_RATIO_MAX):
            raise InputError(
                f"damping_ratio: must be in [0, {DAMPING_RATIO_MAX:g}] "
                f"(underdamped; certified numerical range), got {xi!r}"
            )
        tol = _number("tolerance", self.tolerance)
        if not (0.0 <= tol < MAX_TOLERANCE):
            raise InputError(f"tolerance: must be in [0, {MAX_TOLERANCE:g}), got {tol!r}")
        set_(self, "natural_frequency", w)
        set_(self, "damping_ratio", xi)
        set_(self, "tolerance", tol)
        if self.max_residual is not None:
            bound = _number("max_residual", self.max_residual)
            if not math.isfinite(bound) or bound <= 0.0:
                raise InputError(f"max_residual: must be a finite number > 0, got {bound!r}")
            set_(self, "max_residual", bound)
        if self.joints is not None:
            joints: object = self.joints
            if isinstance(joints, (str, int, Mapping)) or not isinstance(joints, Iterable):
                raise InputError("joints: must be a sequence of joint indices or names")
            items = tuple(joints)
            for item in items:
                ok_index = isinstance(item, (int, np.integer)) and not isinstance(item, bool)
                if not (ok_index and int(item) >= 0) and not isinstance(item, str):
                    raise InputError(
                        f"joints: each entry must be an index >= 0 or a name, got {item!r}"
                    )
            if not items:
                raise InputError("joints: must name at least one joint (None means all)")
            given = tuple(int(i) if not isinstance(i, str) else i for i in items)
            repeated = [item for k, item in enumerate(given) if item in given[:k]]
            if repeated:
                raise InputError(f"joints: {repeated[0]!r} is given twice")
            set_(self, "joints", given)

    @property
    def damped_frequency(self) -> float:
        r""":math:`\omega_d = \omega\sqrt{1 - \xi^2}`, rad/s."""
        return self.natural_frequency * math.sqrt(1.0 - self.damping_ratio**2)

    @property
    def damped_period(self) -> float:
        r""":math:`2\pi / \omega_d`, s."""
        return 2.0 * math.pi / self.damped_frequency

    @property
    def pole(self) -> complex:
        r"""The modal pole :math:`\lambda = -\xi\omega + i\omega_d`, 1/s."""
        return complex(-self.damping_ratio * self.natural_frequency, self.damped_frequency)

    @property
    def band(self) -> tuple[float, float]:
        """The frequency band ``((1 - tau) omega, (1 + tau) omega)``, rad/s."""
        w, tau = self.natural_frequency, self.tolerance
        return (w * (1.0 - tau), w * (1.0 + tau))

    @property
    def is_nominal(self) -> bool:
        """``True`` when the mode asks for zero residual at one frequency."""
        return self.tolerance == 0.0

    def residual_bound(self, max_acceleration: float) -> float:
        """The band's residual bound for a joint with this acceleration limit, position units.

        ``max_residual`` when given, else ``DEFAULT_RESIDUAL_RATIO * a_max / omega**2``.

        Examples
        --------
        >>> round(Mode(150.8, 0.03, 0.1).residual_bound(6.0), 12)
        2.6384e-08
        """
        if self.max_residual is not None:
            return self.max_residual
        return DEFAULT_RESIDUAL_RATIO * max_acceleration / self.natural_frequency**2

    def band_frequencies(self, count: int) -> FloatArray:
        """``count`` frequencies evenly covering the band, ends included, rad/s; shape (count,).

        A nominal mode returns its one frequency.
        """
        if self.is_nominal:
            return np.array([self.natural_frequency])
        low, high = self.band
        return np.linspace(low, high, count)

    def applies_to(self, index: int, name: str | None = None) -> bool:
        """Whether the mode constrains joint ``index`` (named ``name``)."""
        if self.joints is None:
            return True
        return index in self.joints or (name is not None and name in self.joints)


def as_modes(modes: object) -> tuple[Mode, ...]:
    """Validate a sequence of :class:`Mode` (the public ``modes=`` argument).

    Examples
    --------
    >>> as_modes([Mode(10.0)])[0].natural_frequency
    10.0
    >>> as_modes(Mode(10.0))[0].natural_frequency
    10.0
    """
    if isinstance(modes, Mode):
        return (modes,)
    if modes is None:
        return ()
    if isinstance(modes, (str, bytes, np.ndarray)) or not isinstance(modes, Iterable):
        raise InputError(f"modes: must be a sequence of Mode, got {type(modes).__name__}")
    out = tuple(modes)
    for item in out:
        if not isinstance(item, Mode):
            raise InputError(f"modes: each entry must be a beztraj.Mode, got {type(item).__name__}")
    return out
