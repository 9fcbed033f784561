"""The reduced (linear, modal) state-space model and its conversions."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _native


@dataclass(frozen=True)
class DiscreteStateSpace:
    """x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k], sampled by zero-order hold.

    Attributes:
        a, b, c, d: the matrices.
        dt_s: the sample time [s].
        input_names, output_names, state_names: as the continuous model's.
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    dt_s: float
    input_names: list[str]
    output_names: list[str]
    state_names: list[str]

    def to_control(self) -> Any:
        """A discrete ``control.StateSpace`` with the names (needs python-control)."""
        import control

        return control.ss(self.a, self.b, self.c, self.d, self.dt_s, inputs=self.input_names,
                          outputs=self.output_names, states=self.state_names)


@dataclass(frozen=True)
class ReducedModel:
    """ẋ = A x + B u, y = C x + D u: the scenario's model reduced to its lowest modes.

    States x = [η; η̇] (modal coordinates of mass-normalised modes, then their rates).
    Inputs: the voltage of each actuator or exciter patch [V], then the factor of each
    scenario load ``load[i]`` [1]. Outputs: each probe's displacement along its panel's
    reference normal [m], then each sensor patch's open-circuit voltage [V]; both deviations
    from :attr:`operating_point`.

    Attributes:
        a, b, c, d: continuous matrices.
        input_names, input_units, output_names, output_units, state_names: the channels.
        frequencies_hz: natural frequency of each kept mode [Hz].
        damping_ratios: modal damping ratio of each kept mode [1].
        operating_point: each output at the linearisation point [m or V].
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    input_names: list[str]
    input_units: list[str]
    output_names: list[str]
    output_units: list[str]
    state_names: list[str]
    frequencies_hz: np.ndarray
    damping_ratios: np.ndarray
    operating_point: np.ndarray
    _native: Any = field(default=None, repr=False, compare=False)

    @classmethod
    def _from_native(cls, native: _native.ReducedModel) -> "ReducedModel":
        return cls(_native=native, **native.data())

    def to_control(self) -> Any:
        """A continuous ``control.StateSpace`` with the input, output and state names
        (python-control is an optional extra: ``pip install quell[control]``)."""
        import control

        return control.ss(self.a, self.b, self.c, self.d, inputs=self.input_names,
                          outputs=self.output_names, states=self.state_names)

    def c2d(self, dt_s: float) -> DiscreteStateSpace:
        """The zero-order-hold discretisation at ``dt_s`` [s] (computed by Quell)."""
        d = self._require_native().c2d(dt_s)
        return DiscreteStateSpace(input_names=self.input_names, output_names=self.output_names,
                                  state_names=self.state_names, **d)

    def modal_state(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """[η; η̇] of a full-model state: ηᵢ = φᵢᵀM(q − q₀), η̇ᵢ = φᵢᵀMv (free coordinates)."""
        return self._require_native().modal_state(np.ascontiguousarray(q, dtype=float),
                                                  np.ascontiguousarray(v, dtype=float))

    def coordinates(self) -> np.ndarray:
        """The free coordinates q₀ of the linearisation point."""
        return self._require_native().coordinates()

    def _require_native(self) -> Any:
        if self._native is None:
            raise ValueError("this ReducedModel was unpickled: its model is not kept; "
                             "call Scenario.reduced again")
        return self._native

    def __getstate__(self) -> dict[str, Any]:
        state = {k: getattr(self, k) for k in self.__dataclass_fields__}
        state["_native"] = None
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        for k, v in state.items():
            object.__setattr__(self, k, v)
