"""LogBarrier: an increasing transform of the measured navigation function, for the non-stalling ESC.

    psi = -log(1 - phi + delta) - offset,   grad psi = grad phi / (1 - phi + delta),   delta = 1e-12 (our choice)

Why. Far from the source f0^k >> beta, and phi = (1 + beta / f0^k)^(-1/k) ~ 1 - beta / (k f0^k): the
navigation function is flat there, |grad phi| ~ (1 - phi), and the paper's ESC, whose speed is proportional
to |grad phi|, stalls (|grad phi| ~ 1e-3 in random worlds). In that region
psi ~ k log f0 - log beta + log k, the classical log-barrier potential, whose gradient is of order one;
near the source phi -> 0 and psi = phi + phi^2 / 2 + ..., so the loop there is the paper's.

Why it keeps the paper's safety argument. psi is a strictly increasing function of phi, so the ESC on psi
has the averaged flow  p' = K [I + (h/omega) J] grad psi = (1 / (1 - phi + delta)) K [I + (h/omega) J] grad phi:
the paper's averaged vector field times a positive scalar, the same paths traversed at another speed. Along
it d phi / dt = K |grad phi|^2 / (1 - phi + delta) <= 0 (K < 0; the skew term J drops out), so the
sublevel set {phi <= phi(p(0))} < 1 is invariant and the averaged path never reaches an obstacle. Near the
boundary grad psi grows like 1 / distance; the NormalizedDemodulatorIntegrator caps the speed.

The transform acts on phi itself, clipped at 1 - phi >= 0, so a probe that samples inside an obstacle of
the map reads the finite psi = -log(delta). The map's bumpless offset (NavigationFunction's ``offset``) is
a jump of psi and is subtracted after it: subtracted from phi before, it would move the pole from phi = 1
to 1 + offset and take the barrier's gain with it.

Ports: inputs ``phi`` (1), ``offset`` (1) and ``grad_phi`` (2, needed only by ``grad_psi``); outputs
``psi`` (1) and ``grad_psi`` (2).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem_

from ...model.log_barrier import barrier_gap, psi
from .._scalar import set_vector, template_system

__all__ = ["LogBarrier", "LogBarrier_"]


@template_system("LogBarrier_")
def LogBarrier_(T):
    class Impl(LeafSystem_[T]):
        """psi = -log(1 - phi + delta) - offset, grad psi = grad phi / (1 - phi + delta). No parameters.

        Ports:
            inputs ``phi`` (1), ``offset`` (1), ``grad_phi`` (2); outputs ``psi`` (1), ``grad_psi`` (2).
        """

        def _construct(self):
            phi = self.DeclareVectorInputPort("phi", 1)
            self._offset = self.DeclareVectorInputPort("offset", 1)
            g = self.DeclareVectorInputPort("grad_phi", 2)
            self._grad_phi = g
            self.DeclareVectorOutputPort("psi", 1, self._calc_psi,
                                         prerequisites_of_calc={phi.ticket(), self._offset.ticket()})
            self.DeclareVectorOutputPort(
                "grad_psi", 2, self._calc_grad_psi, prerequisites_of_calc={phi.ticket(), g.ticket()}
            )

        def _calc_psi(self, context, output):
            phi = self.get_input_port(0).Eval(context)[0]
            offset = self._offset.Eval(context)[0] if self._offset.HasValue(context) else 0.0
            output.SetAtIndex(0, psi(phi) - offset)

        def _calc_grad_psi(self, context, output):
            phi = self.get_input_port(0).Eval(context)[0]
            g = self._grad_phi.Eval(context)
            gap = barrier_gap(phi)
            set_vector(output, (g[0] / gap, g[1] / gap))

    return Impl


LogBarrier = LogBarrier_[None]
