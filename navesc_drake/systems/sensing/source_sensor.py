"""SourceSensor: the scalar measurement of the source potential at the robot.

    f0(q, t) = sum_i q_i (q_i - p_s,i(t))^2        (the paper's Eq. (J), in R^n: n = 2 or 3, the field's)

or, for a field that measures another quantity y (``model.source_fields``: Gaussian, inverse square,
RSSI), the agent's transform f0 = g(y(q) + w) of the measurement, w the noise on y when the sensor has a
``noise`` input (``noise_input``: w in the units of y, already scaled by noise_std), and grad f0 =
g'(y) grad y (noise-free).

With ``measured_input`` (a sensor chain between y and the transform, ``config.sensors``) the sensor outputs
``y`` = y(q) + w, and its f0 is the transform of what the chain gives back on the input ``y_measured``:
f0 = max(g(y_measured), 0) (y_measured itself for the quadratic).

Ports: input ``q`` (robot position, n), and with ``source_input`` ``source_position`` (n, p_s(t) from a
SourceTrajectory; without it the sensor evaluates p_s(t) itself); outputs ``f0`` (1), the only thing the
agent measures, and ``grad_f0`` (n), the true gradient, which the ESC loop never uses; it serves the
averaged model, the true gradient flow and the analysis.
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from ...model.source_field import SourceField
from .._scalar import set_vector, template_system

__all__ = ["SourceSensor", "SourceSensor_"]


@template_system("SourceSensor_")
def SourceSensor_(T):
    class Impl(LeafSystem_[T]):
        """Measures f0(q, t) = q_x (x - x_s(t))^2 + q_y (y - y_s(t))^2 of a static or moving source.

        Args:
            field: the SourceField.
            source_input: read p_s from the input ``source_position`` instead of evaluating it.
            noise_input: read the noise w on y from the input ``noise`` (f0 = g(y + w)).
            measured_input: output ``y`` = y(q) + w and take f0 = g(y_measured) from the input ``y_measured``.
        Ports:
            inputs ``q`` (n) and, with ``source_input``, ``source_position`` (n); outputs ``f0`` (1),
            ``grad_f0`` (n, the truth, for analysis only).
        """

        def _construct(self, field: SourceField, source_input: bool = False, noise_input: bool = False,
                       measured_input: bool = False):
            self._field = field
            self._source_input = bool(source_input)
            self._noise_input = bool(noise_input)
            n = field.dimension
            q = self.DeclareVectorInputPort("q", n)
            q_ticket = {q.ticket(), self.time_ticket()}
            if self._source_input:
                self._source_port = self.DeclareVectorInputPort("source_position", n)
                q_ticket.add(self._source_port.ticket())
            if self._noise_input:
                self._noise_port = self.DeclareVectorInputPort("noise", 1)
                q_ticket.add(self._noise_port.ticket())
            if measured_input:
                self._measured_port = self.DeclareVectorInputPort("y_measured", 1)
                self.DeclareVectorOutputPort("f0", 1, self._calc_f0_of_measured,
                                             prerequisites_of_calc={self._measured_port.ticket()})
            else:
                self.DeclareVectorOutputPort("f0", 1, self._calc_f0, prerequisites_of_calc=q_ticket)
            self.DeclareVectorOutputPort(
                "grad_f0", n, self._calc_grad_f0, prerequisites_of_calc=q_ticket
            )
            if measured_input:
                self.DeclareVectorOutputPort("y", 1, self._calc_y, prerequisites_of_calc=q_ticket)

        @property
        def field(self) -> SourceField:
            return self._field

        def _source(self, context):
            if self._source_input:
                return tuple(self._source_port.Eval(context))
            return self._field.source_position(context.get_time())

        def _calc_f0(self, context, output):
            q = self.get_input_port(0).Eval(context)
            if self._noise_input:
                noise = self._noise_port.Eval(context)[0]
                output.SetAtIndex(0, self._field.measured_f0_from(*q, source=self._source(context), noise=noise))
            else:
                output.SetAtIndex(0, self._field.f0_from(*q, source=self._source(context)))

        def _calc_f0_of_measured(self, context, output):
            output.SetAtIndex(0, self._field.f0_of(self._measured_port.Eval(context)[0]))

        def _calc_y(self, context, output):
            q = self.get_input_port(0).Eval(context)
            y = self._field.measure_from(*q, source=self._source(context))
            output.SetAtIndex(0, y + self._noise_port.Eval(context)[0] if self._noise_input else y)

        def _calc_grad_f0(self, context, output):
            q = self.get_input_port(0).Eval(context)
            set_vector(output, self._field.grad_f0_from(*q, source=self._source(context)))

    return Impl


SourceSensor = SourceSensor_[None]
