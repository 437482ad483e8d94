"""Quantizer: the measurement rounded to a step (an RSSI in whole dBm),

    y_out = Delta floor(y / Delta + 1/2)        (``model.sensor_models.quantize``)

stateless. In the loop it reads a held measurement (a SampleHold before or after it in the sensor chain),
so the integrator never sees its jumps inside a step.

Ports: input ``y`` (1); output ``y_out`` (1, direct feedthrough).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from ...model.sensor_models import quantize
from .._scalar import template_system

__all__ = ["Quantizer", "Quantizer_"]


@template_system("Quantizer_")
def Quantizer_(T):
    class Impl(LeafSystem_[T]):
        """y_out = step floor(y / step + 1/2).

        Args:
            step: the quantisation step Delta (> 0, in the units of y).
        Ports:
            input ``y`` (1); output ``y_out`` (1).
        """

        def _construct(self, step: float):
            if not step > 0.0:
                raise ValueError(f"Quantizer: step must be positive, got {step}")
            self._step = float(step)
            y = self.DeclareVectorInputPort("y", 1)
            self.DeclareVectorOutputPort("y_out", 1, self._calc, prerequisites_of_calc={y.ticket()})

        step = property(lambda self: self._step)

        def _calc(self, context, output):
            output.SetAtIndex(0, quantize(self.get_input_port(0).Eval(context)[0], self._step))

    return Impl


Quantizer = Quantizer_[None]
