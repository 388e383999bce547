"""The bivariate normal density as a cost function (reference section 4, ``gaussian``)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import KW_ONLY, dataclass
from functools import cached_property
from typing import ClassVar, cast

import numpy as np

from ...errors import InvalidInputError
from ..grid import Grid
from ..workspace import Workspace
from .base import MATRIX_DTYPE, CostFunction

# A 1-D factor below this fraction of its peak is set to 0: the product of two factors then
# stays above ~1e-30 of the peak, out of float32's slow denormal range.
_FACTOR_FLUSH = 1e-15
_EXPONENT_FLOOR = -110.0  # exp() of anything lower is 0.0 in float32
# The fast parameter check accepts det > this * a * c only (see GaussianCost._plain_parameters).
_DEFINITE_MARGIN = 1e-6


@dataclass(frozen=True)
class GaussianCost(CostFunction):
    """``N(p) = exp(-1/2 (p - mean)^T cov^-1 (p - mean)) / (2 pi sqrt(det cov))``.

    Not clipped to [0, 1]: the peak is ``1 / (2 pi sqrt(det cov))`` (0.159155 for the identity).
    A diagonal covariance is evaluated as the outer product of two 1-D gaussians (one pass over
    the matrix); a full covariance costs about four passes. Values below ~1e-30 of the peak may
    be flushed to 0. Unbounded (:meth:`bounds` is None).

    Attributes:
        mean_xy_m: The mean ``(x, y)``, metres; a 3-vector's z is ignored.
        covariance_m2: The symmetric positive-definite 2x2 covariance, m^2.
        name: Default derived from the parameters, so equal gaussians deduplicate and others
            not.
        score: Default 6 (the 2012 gaussian-generator score).
    """

    mean_xy_m: tuple[float, float]
    covariance_m2: tuple[tuple[float, float], tuple[float, float]] = ((1.0, 0.0), (0.0, 1.0))
    _: KW_ONLY
    name: str = ""
    score: float = 6.0
    _nonnegative: ClassVar[bool] = True

    def __post_init__(self) -> None:
        if not self._plain_parameters():
            self._check_parameters()
        a, b, c = (float(v) for v in (*self.covariance_m2[0], self.covariance_m2[1][1]))
        object.__setattr__(self, "mean_xy_m", (float(self.mean_xy_m[0]), float(self.mean_xy_m[1])))
        object.__setattr__(self, "covariance_m2", ((a, b), (b, c)))
        if not self.name:
            mx, my = self.mean_xy_m
            object.__setattr__(self, "name", f"gaussian({mx:.6g},{my:.6g};{a:.6g},{b:.6g},{c:.6g})")
        self._check_name_and_score()

    def _plain_parameters(self) -> bool:
        """Whether mean and covariance are valid tuples of finite numbers (checked without numpy).

        The rules pass plain tuples; numpy's checks of two small arrays cost ~15 us, half of
        building a gaussian (bench/costmaps.py builds its functions for every window).
        """
        mean, cov = self.mean_xy_m, self.covariance_m2
        if not (type(mean) is tuple and len(mean) in (2, 3) and type(cov) is tuple):
            return False
        if len(cov) != 2 or not all(type(row) is tuple and len(row) == 2 for row in cov):
            return False
        numbers = (*mean, *cov[0], *cov[1])
        if not all(type(v) is float and math.isfinite(v) for v in numbers):
            return False  # ints (exact, possibly huge) and the rest take numpy's path
        (a, b), (b2, c) = cov
        # clearly positive definite only: near-singular matrices take numpy's determinant, whose
        # rounding may differ from a * c - b * b
        return b == b2 and a > 0.0 and a * c - b * b > _DEFINITE_MARGIN * a * c

    def _check_parameters(self) -> None:
        """Check mean and covariance of any array-like form (raise InvalidInputError)."""
        mean = np.asarray(self.mean_xy_m, dtype=float).ravel()
        cov = np.asarray(self.covariance_m2, dtype=float)
        if mean.size not in (2, 3) or not np.all(np.isfinite(mean)):
            raise InvalidInputError(
                f"mean_xy_m must be 2 (or 3) finite numbers, got {self.mean_xy_m!r}"
            )
        if cov.shape != (2, 2) or not np.all(np.isfinite(cov)):
            raise InvalidInputError(
                f"covariance_m2 must be a finite 2x2 matrix, got {self.covariance_m2!r}"
            )
        if abs(cov[0, 1] - cov[1, 0]) > 1e-12 * max(abs(cov[0, 0]), abs(cov[1, 1]), 1e-300):
            raise InvalidInputError(f"covariance_m2 must be symmetric, got {cov.tolist()}")
        if cov[0, 0] <= 0.0 or np.linalg.det(cov) <= 0.0:
            raise InvalidInputError(f"covariance_m2 must be positive definite, got {cov.tolist()}")
        object.__setattr__(self, "mean_xy_m", (float(mean[0]), float(mean[1])))
        object.__setattr__(self, "covariance_m2", tuple(tuple(float(v) for v in r) for r in cov))

    @classmethod
    def isotropic(
        cls, mean_xy_m: Sequence[float], sigma_m: float, *, name: str = "", score: float = 6.0
    ) -> GaussianCost:
        """The reference's ``location(pose, sigma)``: covariance ``diag(sigma^2, sigma^2)``."""
        s2 = float(sigma_m) ** 2
        mean = cast(tuple[float, float], tuple(mean_xy_m))  # checked (2 or 3) by __post_init__
        return cls(mean, ((s2, 0.0), (0.0, s2)), name=name, score=score)

    @cached_property
    def peak(self) -> float:
        """The value at the mean, ``1 / (2 pi sqrt(det cov))``, 1/m^2."""
        (a, b), (_, c) = self.covariance_m2
        return 1.0 / (2.0 * math.pi * math.sqrt(a * c - b * b))

    @property
    def separable(self) -> bool:
        """Whether the covariance is diagonal (the fast outer-product path applies)."""
        return self.covariance_m2[0][1] == 0.0

    @property
    def cheap(self) -> bool:
        """True for a diagonal covariance (two passes), False for a full one."""
        return self.separable

    @cached_property
    def _inverse(self) -> tuple[float, float, float]:
        (a, b), (_, c) = self.covariance_m2
        det = a * c - b * b
        return (c / det, -b / det, a / det)

    def values(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """Density at the points (1/m^2), float64, broadcast shape of the inputs."""
        ia, ib, ic = self._inverse
        dx = np.asarray(x_m, dtype=float) - self.mean_xy_m[0]
        dy = np.asarray(y_m, dtype=float) - self.mean_xy_m[1]
        q = ia * dx * dx + 2.0 * ib * dx * dy + ic * dy * dy
        return self.peak * np.exp(-0.5 * q)

    def _factors(self, grid: Grid) -> tuple[np.ndarray, np.ndarray]:
        """1-D factors (float32) with ``N = gy[:, None] * gx[None, :]`` for diagonal cov."""
        sx2 = self.covariance_m2[0][0]
        sy2 = self.covariance_m2[1][1]
        dx = grid.xs - self.mean_xy_m[0]
        dy = grid.ys - self.mean_xy_m[1]
        gx = np.exp(-0.5 / sx2 * dx * dx)
        gy = np.exp(-0.5 / sy2 * dy * dy)
        gx[gx < _FACTOR_FLUSH] = 0.0
        gy[gy < _FACTOR_FLUSH] = 0.0
        gy *= self.peak
        return gx.astype(MATRIX_DTYPE), gy.astype(MATRIX_DTYPE)

    def _exponent_into(self, grid: Grid, buf: np.ndarray) -> None:
        """Write ``log N`` at the cell centres into ``buf`` (float32, ``grid.shape``)."""
        ia, ib, ic = self._inverse
        dx = grid.xs - self.mean_xy_m[0]
        dy = grid.ys - self.mean_xy_m[1]
        ex = (-0.5 * ia * dx * dx).astype(MATRIX_DTYPE)
        ey = (-0.5 * ic * dy * dy + math.log(self.peak)).astype(MATRIX_DTYPE)
        np.multiply.outer((-ib * dy).astype(MATRIX_DTYPE), dx.astype(MATRIX_DTYPE), out=buf)
        buf += ex[None, :]
        buf += ey[:, None]
        np.maximum(buf, _EXPONENT_FLOOR, out=buf)

    def multiply_into(self, grid: Grid, out: np.ndarray, work: Workspace) -> None:
        """Multiply the density into ``out`` (float32, ``grid.shape``) in place."""
        if self.separable:
            gx, gy = self._factors(grid)
            np.multiply(out, gy[:, None], out=out)
            np.multiply(out, gx[None, :], out=out)
            return
        buf = work.scratch(grid.shape, 0)
        self._exponent_into(grid, buf)
        np.exp(buf, out=buf)
        np.multiply(out, buf, out=out)

    def assign_into(self, grid: Grid, out: np.ndarray, work: Workspace) -> None:
        """Write the density at the cell centres into ``out`` (float32, ``grid.shape``)."""
        if self.separable:
            gx, gy = self._factors(grid)
            np.multiply.outer(gy, gx, out=out)
            return
        self._exponent_into(grid, out)
        np.exp(out, out=out)
