"""ESC blocks: the high-pass filters, the demodulator-integrators (continuous, sampled, normalized, Newton,
attenuating), the unicycle seekers and the averaged model."""

__all__: list[str] = []  # the modules are the API: import from them
