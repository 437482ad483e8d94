"""ESC blocks: the high-pass filters, the demodulator-integrators (continuous, sampled, normalized) and the averaged model."""
