"""ParticlePlant: the velocity-actuated point mass of the paper's Section IV.

    q' = u

Ports: input ``velocity`` (n, the command u); output ``q`` (n, the position, state only); n = len(q0), 2 or 3. Commanded with
the ESC reference velocity u = p_hat' + alpha omega (cos omega t, sin omega t) from q(0) = p_hat(0) + alpha z(0),
it sits exactly at q = p_hat + alpha z(omega t).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from .._scalar import basic_vector, template_system

__all__ = ["ParticlePlant", "ParticlePlant_"]


@template_system("ParticlePlant_")
def ParticlePlant_(T):
    class Impl(LeafSystem_[T]):
        """q' = u.

        Args:
            q0: q(0).
        Ports:
            input ``velocity`` (n); output ``q`` (n).
        """

        def _construct(self, q0=(0.0, 0.0)):
            self._q0 = tuple(float(v) for v in q0)
            self.DeclareContinuousState(basic_vector(T, self._q0))
            self.DeclareVectorInputPort("velocity", len(self._q0))
            self.DeclareVectorOutputPort(
                "q", len(self._q0), self._calc_q, prerequisites_of_calc={self.all_state_ticket()}
            )

        def DoCalcTimeDerivatives(self, context, derivatives):
            derivatives.get_mutable_vector().SetFromVector(self.get_input_port(0).Eval(context))

        def _calc_q(self, context, output):
            output.SetFromVector(context.get_continuous_state_vector().CopyToVector())

    return Impl


ParticlePlant = ParticlePlant_[None]
