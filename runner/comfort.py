"""ISO 2631-1 frequency weighting Wk (vertical, seated) and weighted RMS.

Wk is the product of four sections, s = j 2 pi f, w_i = 2 pi f_i:
band limiting (Butterworth high-pass at 0.4 Hz, low-pass at 100 Hz, Q = 1/sqrt 2),
the acceleration-velocity transition (f3 = f4 = 12.5 Hz, Q4 = 0.63) and the
upward step (f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91).
"""

from __future__ import annotations

import numpy as np

_Q_BAND = 1.0 / np.sqrt(2.0)
_F1, _F2 = 0.4, 100.0
_F3, _F4, _Q4 = 12.5, 12.5, 0.63
_F5, _Q5, _F6, _Q6 = 2.37, 0.91, 3.35, 0.91


def wk(freqs_hz: object) -> np.ndarray:
    """Complex ISO 2631-1 Wk weighting at ``freqs_hz`` [Hz] (any shape)."""
    f = np.asarray(freqs_hz, dtype=float)
    s = 2j * np.pi * f
    w1, w2, w3, w4, w5, w6 = (2 * np.pi * x for x in (_F1, _F2, _F3, _F4, _F5, _F6))
    high_pass = s**2 / (s**2 + s * w1 / _Q_BAND + w1**2)
    low_pass = w2**2 / (s**2 + s * w2 / _Q_BAND + w2**2)
    transition = (1 + s / w3) / (1 + s / (_Q4 * w4) + (s / w4) ** 2)
    upward_step = (1 + s / (_Q5 * w5) + (s / w5) ** 2) / (1 + s / (_Q6 * w6) + (s / w6) ** 2) \
        * (w5 / w6) ** 2
    return high_pass * low_pass * transition * upward_step


def weighted_rms(signal: np.ndarray, dt: float) -> float:
    """RMS of ``signal`` (uniformly sampled every ``dt`` [s]) after Wk weighting.

    Computed in the frequency domain (Parseval): the weighting multiplies each
    Fourier component of the signal, taken as one period of a periodic record.
    """
    x = np.asarray(signal, dtype=float)
    n = len(x)
    spectrum = np.fft.rfft(x) * np.abs(wk(np.fft.rfftfreq(n, dt)))
    power = np.abs(spectrum) ** 2
    power[1:(n + 1) // 2] *= 2  # both halves of the two-sided spectrum, but DC and Nyquist
    return float(np.sqrt(np.sum(power)) / n)
