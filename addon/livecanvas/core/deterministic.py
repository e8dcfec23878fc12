"""Random streams that give the same numbers everywhere: numpy's PCG64 bit generator is fixed
by its seed on every platform (unlike the legacy global RandomState functions)."""
import numpy as np


def stream(seed):
    return np.random.Generator(np.random.PCG64(int(seed)))
