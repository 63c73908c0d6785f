"""ISO 8608 road roughness: classes, the displacement PSD, and synthesis of a left and a right track
profile with a stated coherence between them.

Units: distances in m, spatial frequencies n in cycles/m, displacement PSD Gd in m^3 (m^2 per cycle/m).

Roughness design variable
-------------------------
The paper's "pavement roughness coefficient" is, in this workbench, the ISO 8608 displacement PSD at
the reference spatial frequency n0 = 0.1 cycles/m, Gd(n0), in m^3 (studies may quote it in units of
1e-6 m^3, the unit of ISO 8608's class table). The PSD is Gd(n) = Gd(n0) (n / n0)^(-w), waviness
w = 2 unless stated. A class letter stands for its geometric-mean Gd(n0) (A 16e-6 ... H 262144e-6
m^3, a factor 4 per class); ``classify_gd`` maps a value back to its class by the ISO boundaries 32e-6,
128e-6, ... 131072e-6 m^3 (each boundary belongs to the upper class; H is open above). Gd(n0) is the
ordinary-frequency form: the angular form Gd(Omega0 = 1 rad/m) is Gd(n0)/16 for w = 2.

Synthesis (harmonic superposition)
----------------------------------
z(x) = sum_i A_i cos(2 pi n_i x + phi_i), phi_i uniform on [0, 2 pi). The band [n_min, n_max] is cut
into N bins of equal width dn = (n_max - n_min) / N ("linear spacing"); harmonic i sits at a uniformly
random point of its bin, n_i = n_min + (i + u_i) dn, u_i uniform on [0, 1) ("frequency jitter"), so the
profile has no period (without jitter it would repeat every 1/dn metres, 710 m for the default band and
N = 2000). A_i = sqrt(2 P_i) with P_i the integral of Gd over bin i: ISO's sqrt(2 Gd(n_i) dn) with
Gd(n_i) dn replaced by the exact bin integral, so the expected mean square equals the analytic
variance (for w = 2, sigma^2 = Gd(n0) n0^2 (1/n_min - 1/n_max)) for any N, however steep Gd is.

Left/right coherence
--------------------
gamma(n) = Re S_LR(n) / sqrt(S_LL(n) S_RR(n)), the (real) coherency of the two tracks; the magnitude-
squared coherence that ``scipy.signal.coherence`` estimates is gamma^2. The right track is a part
common with the left track plus an independent part, z_R = sum_i gamma(n_i) A_i cos(2 pi n_i x + phi_i)
+ sum_j sqrt(1 - gamma(n'_j)^2) A'_j cos(2 pi n'_j x + psi_j), the second sum drawn like the left track
(own jitter n'_j, own phases psi_j): both tracks have the same expected PSD, the cross-spectrum is
gamma Gd, and the independent part shares no frequency with the left track.

- "identical": gamma = 1 (right == left); "independent": gamma = 0.
- "isotropic": the road is a homogeneous isotropic random surface (Dodds and Robson, 1973, "The
  description of road surface roughness", J. Sound Vib. 31(2)). A single-track PSD proportional to
  n^(-w) then comes from the 2-D spectrum |k|^(-(w+1)), and two parallel tracks a gauge B apart have
  gamma(n) = 2 / Gamma(w/2) (pi n B)^(w/2) K_(w/2)(2 pi n B), K the modified Bessel function of the
  second kind (the Fourier integral of the 2-D spectrum across the road; a Matern-form function). For
  w = 2: gamma = 2 pi n B K_1(2 pi n B), near 1 for wavelengths much longer than B, near 0 for short ones.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import gamma as gamma_function
from scipy.special import kv
from threadpoolctl import threadpool_limits

REFERENCE_FREQUENCY_CPM = 0.1
"""ISO 8608 reference spatial frequency n0 [cycles/m]."""

ROAD_CLASS_GD_N0_M3 = {
    "A": 16e-6, "B": 64e-6, "C": 256e-6, "D": 1024e-6,
    "E": 4096e-6, "F": 16384e-6, "G": 65536e-6, "H": 262144e-6,
}
"""Geometric-mean Gd(n0) of each ISO 8608 class [m^3]."""

ROAD_CLASS_LOWER_BOUND_M3 = {
    "B": 32e-6, "C": 128e-6, "D": 512e-6, "E": 2048e-6, "F": 8192e-6, "G": 32768e-6, "H": 131072e-6,
}
"""Lower class boundary of Gd(n0) [m^3]; class A is everything below 32e-6."""

COHERENCE_MODELS = ("identical", "independent", "isotropic")


def road_class_gd(road_class: str) -> float:
    """Geometric-mean Gd(n0) [m^3] of ISO 8608 class ``road_class`` ("A" .. "H")."""
    try:
        return ROAD_CLASS_GD_N0_M3[road_class]
    except KeyError:
        raise ValueError(f"unknown ISO 8608 road class {road_class!r}: use one of A-H") from None


def classify_gd(gd_n0_m3: float) -> str:
    """ISO 8608 class ("A" .. "H") of a displacement PSD Gd(n0) [m^3], by the class boundaries."""
    if not gd_n0_m3 > 0:
        raise ValueError(f"Gd(n0) must be positive, not {gd_n0_m3!r}")
    found = "A"
    for road_class, lower_bound in ROAD_CLASS_LOWER_BOUND_M3.items():
        if gd_n0_m3 >= lower_bound:
            found = road_class
    return found


def displacement_psd(n_cpm, gd_n0_m3: float, waviness: float = 2.0) -> np.ndarray:
    """Gd(n) = Gd(n0) (n / n0)^(-w) [m^3] at spatial frequencies ``n_cpm`` [cycles/m] (any shape)."""
    return gd_n0_m3 * (np.asarray(n_cpm, dtype=float) / REFERENCE_FREQUENCY_CPM) ** (-waviness)


def band_variance(gd_n0_m3: float, n_low_cpm, n_high_cpm, waviness: float = 2.0) -> np.ndarray:
    """Integral of Gd(n) from ``n_low_cpm`` to ``n_high_cpm`` [m^2]: the profile variance in that band.

    Broadcasts over array bounds. For w = 2 it is Gd(n0) n0^2 (1/n_low - 1/n_high).
    """
    n_low = np.asarray(n_low_cpm, dtype=float)
    n_high = np.asarray(n_high_cpm, dtype=float)
    scale = gd_n0_m3 * REFERENCE_FREQUENCY_CPM ** waviness
    if waviness == 1.0:
        return scale * np.log(n_high / n_low)
    return scale * (n_high ** (1 - waviness) - n_low ** (1 - waviness)) / (1 - waviness)


def isotropic_coherence(n_cpm, track_gauge_m: float, waviness: float = 2.0) -> np.ndarray:
    """Coherency gamma(n) [-] of two parallel tracks ``track_gauge_m`` apart on an isotropic surface.

    gamma = 2 / Gamma(w/2) (pi n B)^(w/2) K_(w/2)(2 pi n B); see the module docstring. Shape of ``n_cpm``.
    """
    argument = 2 * np.pi * np.asarray(n_cpm, dtype=float) * track_gauge_m
    half_w = waviness / 2
    with np.errstate(invalid="ignore", over="ignore"):
        coherence = 2 / gamma_function(half_w) * (argument / 2) ** half_w * kv(half_w, argument)
    return np.where(argument > 0, np.nan_to_num(coherence, nan=0.0), 1.0)


@dataclass(frozen=True)
class HarmonicSeries:
    """z(x) = Re sum_i c_i exp(2 pi i n_i x): ``frequencies_cpm`` (N,) [cycles/m], ``coefficients`` (N,)
    complex amplitudes [m] (modulus A_i, argument phi_i)."""

    frequencies_cpm: np.ndarray
    coefficients: np.ndarray

    def evaluate(self, x0_m: float, dx_m: float, count: int) -> np.ndarray:
        """Heights [m], shape (count,), at x_k = x0_m + k dx_m.

        Writing x_k = x0 + (b J + j) dx, z = Re(P @ Q) with P[b, i] = c_i exp(2 pi i n_i (x0 + b J dx))
        and Q[i, j] = exp(2 pi i n_i j dx), B and J about sqrt(count); Re(P @ Q) is computed as one real
        product [Re P, -Im P] @ [Re Q; Im Q]. The same sum as count x N cosines, exact to rounding.
        """
        block = max(1, int(np.ceil(np.sqrt(count))))
        block_count = -(-count // block)
        angular = 2 * np.pi * self.frequencies_cpm
        block_starts_m = x0_m + np.arange(block_count) * (block * dx_m)
        outer = np.exp(1j * np.outer(block_starts_m, angular)) * self.coefficients
        inner = np.exp(1j * np.outer(angular, np.arange(block) * dx_m))
        # one BLAS thread: a product this size gains nothing from threads and thrashes on a loaded
        # machine (studies run one road per worker process)
        with threadpool_limits(limits=1, user_api="blas"):
            product = np.hstack([outer.real, -outer.imag]) @ np.vstack([inner.real, inner.imag])
        return product.ravel()[:count]


@dataclass(frozen=True)
class TrackHarmonics:
    """The harmonic series of the left and of the right track profile."""

    left: HarmonicSeries
    right: HarmonicSeries

    def profiles(self, x0_m: float, dx_m: float, count: int) -> tuple[np.ndarray, np.ndarray]:
        """Left and right heights [m], each (count,), at x_k = x0_m + k dx_m."""
        z_left = self.left.evaluate(x0_m, dx_m, count)
        if self.right is self.left:
            return z_left, z_left.copy()
        return z_left, self.right.evaluate(x0_m, dx_m, count)


def track_harmonics(gd_n0_m3: float, *, waviness: float = 2.0, n_min_cpm: float = 0.011,
                    n_max_cpm: float = 2.83, harmonic_count: int = 2000, seed: int = 1,
                    coherence: str = "isotropic", track_gauge_m: float = 2.8) -> TrackHarmonics:
    """Draw the harmonics of an ISO 8608 left/right profile pair (see the module docstring).

    The random numbers are drawn in a fixed order (left jitter and phases, then those of the
    independent part) whatever the coherence model, so one seed gives the same left track under
    every model.
    """
    if coherence not in COHERENCE_MODELS:
        raise ValueError(f"unknown coherence model {coherence!r}: use one of {COHERENCE_MODELS}")
    if not 0 < n_min_cpm < n_max_cpm:
        raise ValueError(f"need 0 < n_min_cpm < n_max_cpm, got {n_min_cpm} and {n_max_cpm}")
    rng = np.random.default_rng(seed)
    bin_edges = np.linspace(n_min_cpm, n_max_cpm, harmonic_count + 1)
    amplitudes = np.sqrt(2 * band_variance(gd_n0_m3, bin_edges[:-1], bin_edges[1:], waviness))

    def draw() -> HarmonicSeries:
        frequencies = bin_edges[:-1] + rng.random(harmonic_count) * np.diff(bin_edges)
        return HarmonicSeries(frequencies, amplitudes * np.exp(1j * rng.uniform(0, 2 * np.pi, harmonic_count)))

    left, independent = draw(), draw()
    if coherence == "identical":
        return TrackHarmonics(left, left)
    if coherence == "independent":
        return TrackHarmonics(left, independent)
    common = isotropic_coherence(left.frequencies_cpm, track_gauge_m, waviness)
    rest = np.sqrt(1 - isotropic_coherence(independent.frequencies_cpm, track_gauge_m, waviness) ** 2)
    right = HarmonicSeries(np.concatenate([left.frequencies_cpm, independent.frequencies_cpm]),
                           np.concatenate([common * left.coefficients, rest * independent.coefficients]))
    return TrackHarmonics(left, right)


def ramp_in_weight(x_m, lead_in_m: float, ramp_in_m: float) -> np.ndarray:
    """Roughness weight [-] along the road: 0 on the lead-in, a raised cosine 0 -> 1 over the ramp, then 1."""
    x = np.asarray(x_m, dtype=float)
    if ramp_in_m == 0:
        return (x >= lead_in_m).astype(float)
    progress = np.clip((x - lead_in_m) / ramp_in_m, 0.0, 1.0)
    return 0.5 * (1 - np.cos(np.pi * progress))

