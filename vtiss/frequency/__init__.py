"""Frequency domain of the frozen-position coupled model (issue 6).

Modules: :mod:`~vtiss.frequency.frozen` (the second-order LTI system with named inputs and
outputs), :mod:`~vtiss.frequency.frf` (exact sparse FRF, irregularity components with wheelset
lags), :mod:`~vtiss.frequency.reduction` (first reduction stage: dual interpolation of the track),
:mod:`~vtiss.frequency.balanced` (second stage: weighted balanced truncation to <= 400 states),
:mod:`~vtiss.frequency.statespace` (``control.StateSpace``), :mod:`~vtiss.frequency.psd`
(output PSDs and band rms), :mod:`~vtiss.frequency.random_creep` (PSD bounds over a random lateral
creep coefficient, seed Section 4.2), :mod:`~vtiss.frequency.modes` (coupled modes, speed sweep),
:mod:`~vtiss.frequency.bench` (the frequency benchmark). See docs/frequency.md.
"""

from vtiss.frequency.frf import component_response, frequency_response, response_to_inputs
from vtiss.frequency.frozen import SecondOrderSystem, frozen

__all__ = ["SecondOrderSystem", "component_response", "frequency_response", "frozen", "response_to_inputs"]
